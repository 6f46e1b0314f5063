// Guards the estimator's input against faulty cameras before any pose is computed from it:
// a missing image (dropped frame or disconnected camera), a frozen camera (the same image
// delivered again), a black camera, or timestamps that do not advance. The docking state
// machine then sees "no fresh pose" and never thrusts on a stale one.
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace stereodock::estimation {

enum class FrameCheck {
  kFresh,     ///< both images present, new, and plausible
  kDropped,   ///< an image is missing (empty)
  kFrozen,    ///< an image is bit-identical to that camera's previous one
  kBlack,     ///< an image is (nearly) uniformly dark: camera dead or covered
  kStale,     ///< the capture time did not advance
};
const char* FrameCheckName(FrameCheck c);

struct FrameGuardOptions {
  double black_max_mean = 4.0;  ///< mean intensity (0..255) at or below which a frame is black
  int frozen_after = 1;         ///< this many identical repeats in a row count as frozen

  bool IsValid(std::string* why) const;
};

class FrameGuard {
 public:
  explicit FrameGuard(const FrameGuardOptions& options = {});

  /// Check one stereo frame captured at `capture_time_s`. Cheap: one 64-bit hash per image.
  FrameCheck Check(const cv::Mat& left, const cv::Mat& right, double capture_time_s);

  /// Content hash used for freeze detection (exposed for tests).
  static std::uint64_t Hash(const cv::Mat& image);

  /// One pass over the image: its content hash and the mean of all its bytes (0..255, the
  /// mean intensity over channels for 8-bit images).
  struct Digest {
    std::uint64_t hash = 0;
    double mean = 0.0;
  };
  static Digest Digest8U(const cv::Mat& image);

 private:
  FrameGuardOptions options_;
  std::uint64_t last_hash_[2] = {0, 0};
  int repeats_[2] = {0, 0};
  bool have_last_ = false;
  double last_time_s_ = -1e300;
};

}  // namespace stereodock::estimation
