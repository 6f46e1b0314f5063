// Frame guard: dropped, frozen, black and stale stereo frames.
#include "stereodock/estimation/frame_guard.h"

#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include "stereodock/common/avx512_kernels.h"
#include "stereodock/common/cpu_features.h"

namespace stereodock::estimation {

#if defined(__x86_64__) && defined(__GNUC__)
namespace {

// Digest8U's 64-byte steps of one row with AVX-512 (chosen at run time): the eight FNV lanes
// in one register (vpmullq is the same 64-bit multiply, low half), the byte sum with vpsadbw.
// Returns how many bytes it took; h and total are updated as the scalar steps would.
STEREODOCK_AVX512_KERNELS_BEGIN  // GCC 12 bug 105593 (common/avx512_kernels.h)
__attribute__((target("avx512f,avx512bw,avx512dq"))) std::size_t DigestRowAvx512(
    const unsigned char* p, std::size_t row_bytes, std::uint64_t prime, std::uint64_t* h, std::uint64_t* total) {
  __m512i hv = _mm512_loadu_si512(h);
  const __m512i vp = _mm512_set1_epi64(static_cast<long long>(prime));
  __m512i sum = _mm512_setzero_si512();
  std::size_t i = 0;
  for (; i + 64 <= row_bytes; i += 64) {
    const __m512i w = _mm512_loadu_si512(p + i);
    hv = _mm512_mullo_epi64(_mm512_xor_si512(hv, w), vp);
    sum = _mm512_add_epi64(sum, _mm512_sad_epu8(w, _mm512_setzero_si512()));
  }
  _mm512_storeu_si512(h, hv);
  *total += static_cast<std::uint64_t>(_mm512_reduce_add_epi64(sum));
  return i;
}
STEREODOCK_AVX512_KERNELS_END

}  // namespace
#endif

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
  if (!(black_max_mean >= 0.0 && black_max_mean < 255.0)) {
    if (why) *why = "black_max_mean must be in [0, 255)";
    return false;
  }
  if (frozen_after < 1) {
    if (why) *why = "frozen_after must be >= 1";
    return false;
  }
  return true;
}

FrameGuard::FrameGuard(const FrameGuardOptions& options) : options_(options) {}

FrameGuard::Digest FrameGuard::Digest8U(const cv::Mat& image) {
  // FNV-1a over the 64-bit words of every row in eight interleaved lanes (independent
  // multiply chains, so the pass is not latency-bound), combined at the end; any change of
  // sensor noise changes it. The byte sum rides along (SSE2 psadbw where available).
  constexpr std::uint64_t kPrime = 1099511628211ull;
  constexpr int kLanes = 8;
  std::uint64_t h[kLanes];
  for (int k = 0; k < kLanes; ++k) h[k] = 1469598103934665603ull + 0x9e3779b97f4a7c15ull * k;
  std::uint64_t total = 0;
  const std::size_t row_bytes = image.cols * image.elemSize();
  for (int y = 0; y < image.rows; ++y) {
    const unsigned char* p = image.ptr<unsigned char>(y);
    std::size_t i = 0;
#if defined(__x86_64__) && defined(__GNUC__)
    if (stereodock::internal::CpuHasAvx512()) i = DigestRowAvx512(p, row_bytes, kPrime, h, &total);
#endif
#if defined(__SSE2__)
    __m128i sum = _mm_setzero_si128();
#endif
    for (; i + 8 * kLanes <= row_bytes; i += 8 * kLanes) {
      std::uint64_t w[kLanes];
      std::memcpy(w, p + i, sizeof w);
      for (int k = 0; k < kLanes; ++k) h[k] = (h[k] ^ w[k]) * kPrime;
#if defined(__SSE2__)
      for (int k = 0; k < kLanes; k += 2) {
        const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + i + 8 * k));
        sum = _mm_add_epi64(sum, _mm_sad_epu8(v, _mm_setzero_si128()));
      }
#else
      for (int b = 0; b < 8 * kLanes; ++b) total += p[i + b];
#endif
    }
#if defined(__SSE2__)
    total += static_cast<std::uint64_t>(_mm_cvtsi128_si64(sum)) +
             static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm_unpackhi_epi64(sum, sum)));
#endif
    for (; i < row_bytes; ++i) {
      h[0] = (h[0] ^ p[i]) * kPrime;
      total += p[i];
    }
  }
  Digest d;
  d.hash = h[0];
  for (int k = 1; k < kLanes; ++k) d.hash = (d.hash ^ h[k]) * kPrime;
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
