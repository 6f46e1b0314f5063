// Frame guard: dropped, frozen, black and stale stereo frames.
#include "stereodock/estimation/frame_guard.h"

#include "stereodock/estimation/frame_digest.h"
#include "stereodock/estimation/frame_guard_fields.h"

namespace stereodock::estimation {

const char* FrameCheckName(FrameCheck c) {
  switch (c) {
    case FrameCheck::kFresh: return "fresh";
    case FrameCheck::kDropped: return "dropped";
    case FrameCheck::kFrozen: return "frozen";
    case FrameCheck::kBlack: return "black";
    case FrameCheck::kStale: return "stale";
  }
  return "unknown";
}

bool FrameGuardOptions::IsValid(std::string* why) const {
  // Every range is the field table's (frame_guard_fields.cc).
  return params::CheckFields(FrameGuardFields(), *this, why);
}

FrameGuard::FrameGuard(const FrameGuardOptions& options) : options_(options) {}

FrameGuard::Digest FrameGuard::Digest8U(const cv::Mat& image) {
  // One pass on the active SIMD target (estimation/frame_digest.h): the eight-lane FNV-1a
  // hash and the byte sum.
  const std::size_t row_bytes = image.cols * image.elemSize();
  const internal::FrameDigest fd = internal::DigestRows(image.data, image.step[0], image.rows, row_bytes);
  const std::uint64_t total = fd.total;
  Digest d;
  d.hash = fd.hash;
  if (image.depth() == CV_8U) {
    const double n = static_cast<double>(row_bytes) * image.rows;
    d.mean = n > 0 ? static_cast<double>(total) / n : 0.0;
  } else {
    const cv::Scalar m = cv::mean(image);
    d.mean = 0.0;
    for (int c = 0; c < image.channels(); ++c) d.mean += m[c] / image.channels();
  }
  return d;
}

std::uint64_t FrameGuard::Hash(const cv::Mat& image) { return Digest8U(image).hash; }

FrameCheck FrameGuard::Check(const cv::Mat& left, const cv::Mat& right, double t) {
  if (left.empty() || right.empty()) return FrameCheck::kDropped;
  if (!(t > last_time_s_)) return FrameCheck::kStale;
  last_time_s_ = t;
  const cv::Mat* im[2] = {&left, &right};
  bool frozen = false, black = false;
  for (int c = 0; c < 2; ++c) {
    const Digest d = Digest8U(*im[c]);
    const std::uint64_t h = d.hash;
    if (have_last_ && h == last_hash_[c]) {
      frozen |= ++repeats_[c] >= options_.frozen_after;
    } else {
      repeats_[c] = 0;
    }
    last_hash_[c] = h;
    black |= d.mean <= options_.black_max_mean;
  }
  have_last_ = true;
  // A dead camera delivers the same black frame again and again: report the more specific
  // cause.
  if (black) return FrameCheck::kBlack;
  if (frozen) return FrameCheck::kFrozen;
  return FrameCheck::kFresh;
}

}  // namespace stereodock::estimation
