// Per-sphere colour masks from a BGR image (docs/fitness.md §1): hue window with wrap-around at 360°,
// gated by minimum saturation and value. Computed once per frame with a lookup table;
// the fitness then reads one byte per sample point, never converting colours itself.
// Optionally adapted to the water once per frame (docs/colour.md): a white balance that
// makes the estimated water colour grey, and gates relative to it.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "stereodock/marker/marker_model.h"
#include "stereodock/vision/hue_kernel.h"

namespace stereodock::vision {

/// Colour-code image of one camera: CV_8UC1, bit i set where the pixel matches sphere i.
using CodeImage = cv::Mat;

/// Colour codes of both cameras of a stereo frame (index 0 left, 1 right).
struct StereoCodes {
  CodeImage code[2];
};

/// How the masks follow the water (docs/colour.md). With `adaptive`, HueMasker::ComputeStereo
/// first estimates, from a subsample of both images, the frame's background (water) colour W
/// (per-channel median) and its sensor noise σ (median difference of horizontal neighbours).
/// Every pixel is then white-balanced with gains (mean(W) / W_c)^white_balance_strength, so
/// that the water turns (nearly) grey and a sphere seen through it keeps its hue, and the
/// fixed saturation gate becomes a chroma gate on the balanced pixel,
///   d >= alpha · V + beta   (d = max - min, V = max, 8-bit),
/// with beta = max(min_chroma_dn, noise_factor · σ) and alpha = min_saturation, except for
/// the spheres whose hue window lies within grey_hue_margin_deg of the hue a grey surface
/// takes from the balance (the water's opposite, red in cyan water): there alpha =
/// max(min_saturation, grey_factor · that grey's saturation). alpha never exceeds the
/// marker's saturation_min; the value gate becomes min(value_min, value_fraction × median V).
/// Hue windows stay the marker's.
struct MaskOptions {
  bool adaptive = true;             ///< false: the marker file's fixed gates (docs/files.md), no white balance
  int stats_step_px = 8;            ///< statistics from every n-th pixel in x and y
  double white_balance_strength = 0.85;  ///< exponent of the gains (0: none, 1: water exactly grey)
  double max_gain = 1.6;            ///< gains limited to [1 / max_gain, max_gain]
  double min_saturation = 0.06;     ///< alpha of the windows away from the grey hue (and the least)
  double grey_factor = 0.6;         ///< alpha >= this × the balanced grey's saturation
  double grey_hue_margin_deg = 15.0;  ///< a window within this of the grey's hue takes that alpha
  double noise_factor = 3.0;        ///< beta >= this × σ
  double min_chroma_dn = 6.0;       ///< beta never below this, DN
  /// The value gate becomes min(marker value_min, value_fraction × median V of the samples).
  double value_fraction = 0.25;
  /// A grey surface is taken to be in view (and the grey-hue windows get the line of a neutral
  /// grey, alpha = that grey's saturation) when more than this fraction of the samples is
  /// explainable as one: in a grey-hue window, passing the lenient line but not the neutral
  /// grey's. The largest image area the marker's spheres in those windows can cover (1: never).
  double grey_surface_area_fraction = 0.02;

  bool IsValid(std::string* why) const;
};

/// The gates of the last ComputeStereo / Adapt (or the fixed ones).
struct FrameGates {
  bool adapted = false;                ///< false: the marker's fixed gates, no white balance
  std::array<double, 3> water_bgr{};   ///< estimated water colour W (DN, B G R)
  std::array<int, 3> gain_q7{128, 128, 128};  ///< white-balance gains × 128 (B G R)
  double saturation_slope = 0.0;       ///< alpha (adapted gates)
  double grey_slope = 0.0;             ///< alpha of the spheres in grey_bits
  std::uint8_t grey_bits = 0;          ///< spheres whose window holds the balanced grey's hue
  double grey_hue_deg = 0.0;           ///< hue of a grey surface after the white balance
  double chroma_floor_dn = 0.0;        ///< beta (adapted gates)
  double noise_sigma_dn = 0.0;         ///< estimated sensor noise σ (adapted gates)
  int value_min = 0;                   ///< 8-bit V gate
  double grey_like_fraction = 0.0;     ///< samples explainable as a neutral grey surface
  bool grey_surface = false;           ///< grey_like_fraction above the option: grey_slope strict
};

/// Builds colour-code images. Hue is quantised to 256 bins over 360° (1.41° per bin, from
/// OpenCV's 8-bit HSV_FULL conversion); a bin matches a sphere when the bin's centre hue
/// lies within that sphere's tolerance. Compute runs on the active SIMD target (common/simd.h;
/// simd::ScopedTarget chooses one; every target gives the same codes). Not thread-safe (one
/// masker per thread).
class HueMasker {
 public:
  /// Starts with the marker's fixed gates; `options` only matter for Adapt/ComputeStereo.
  explicit HueMasker(const marker::MarkerModel& marker, const MaskOptions& options = MaskOptions{});

  /// `bgr`: CV_8UC3. Writes a CV_8UC1 code image of the same size into `codes`, with the
  /// gates in force (fixed, or those of the last Adapt).
  void Compute(const cv::Mat& bgr, CodeImage* codes);

  /// With options().adaptive: sets the white balance and gates from `count` images (CV_8UC3,
  /// e.g. both cameras of a frame). Otherwise does nothing.
  void Adapt(const cv::Mat* images, int count);
  /// Adapt on both images, then Compute each.
  void ComputeStereo(const cv::Mat& left_bgr, const cv::Mat& right_bgr, StereoCodes* codes);
  /// Back to the marker's fixed gates (no white balance).
  void UseFixedGates();
  /// Use these adapted gates (white balance gain_q7, chroma line, value_min) as they are;
  /// what Adapt does with the gates it estimated.
  void UseGates(const FrameGates& gates);

  const MaskOptions& options() const { return options_; }
  const FrameGates& gates() const { return gates_; }

  /// The 256-entry hue table: bit i of entry h set when hue bin h matches sphere i.
  const std::array<std::uint8_t, 256>& hue_table() const { return kernel_.table; }
  std::uint8_t saturation_min_u8() const { return s_min_; }
  /// The table and gates in force as the kernel takes them (benchmarks, tests).
  const internal::HueKernelParams& kernel_params() const { return kernel_; }
  std::uint8_t value_min_u8() const { return v_min_; }

 private:
  void SetFixedSaturationGate();

  MaskOptions options_;
  FrameGates gates_;
  std::uint8_t fixed_s_min_ = 0, fixed_v_min_ = 0;
  std::uint8_t s_min_ = 0, v_min_ = 0;
  std::vector<std::pair<double, double>> sphere_hues_;  ///< (hue_deg, hue_tol_deg) per sphere
  /// The table, its arcs and the gates in force, as the kernel takes them (vision/hue_kernel.h).
  /// Fixed gates test S >= s_min as d >= a line in V where one takes the same decision for
  /// every d <= V (found and verified at construction), else with OpenCV's reciprocal.
  internal::HueKernelParams kernel_;
};

/// Binary 0/255 mask of sphere `index` from a code image (for display and tests).
cv::Mat SphereMask(const CodeImage& codes, int index);

/// Circular distance between two hues in degrees, in [0, 180].
double HueDistanceDeg(double a_deg, double b_deg);

}  // namespace stereodock::vision
