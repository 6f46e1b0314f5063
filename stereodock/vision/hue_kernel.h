// The colour-code kernel of HueMasker (internal; vision/hue_masks.cc uses it): BGR rows to
// code bytes, code = table[H] & gate, with OpenCV's 8-bit HSV_FULL hue H of the (optionally
// white-balanced) pixel and the gates of vision/hue_masks.h. On raw rows so that it builds
// without OpenCV (scripts/cross-aarch64.sh). Written once with Highway beside its scalar
// reference (common/simd.h, docs/simd.md); every target gives the reference's bytes.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace stereodock::vision::internal {

/// A run of hue bins [lo, lo + len_minus_1] (mod 256) whose table entries equal `bits`.
struct HueArc {
  std::uint8_t lo = 0, len_minus_1 = 0, bits = 0;
};
inline constexpr int kMaxHueArcs = 32;

/// How a pixel's saturation is tested (d = max - min, V = max of the channels, 8-bit).
enum class SaturationTest {
  kNone,    ///< every pixel passes
  kLine,    ///< d >= floor((line_a V + 256 line_b) / 2^15) (arithmetic shift); the spheres in
            ///< grey_bits take grey_line_a instead of line_a
  kOpenCv,  ///< OpenCV's S = (d · sdiv[V] + 2^11) >> 12 >= s_min
};

/// What the kernel needs of a HueMasker: its table, the table as arcs, and the gates.
struct HueKernelParams {
  std::array<std::uint8_t, 256> table{};  ///< bit i of entry h: hue bin h matches sphere i
  /// `table` as runs of equal non-zero entries; use_arcs false (a table of more than
  /// kMaxHueArcs runs) sends every target to the reference.
  std::array<HueArc, kMaxHueArcs> arcs{};
  int num_arcs = 0;
  bool use_arcs = false;
  /// White balance first: x' = min(255, (x · gain_q7 + 64) >> 7) per channel (B G R).
  bool balance = false;
  std::array<int, 3> gain_q7{128, 128, 128};  ///< each in 1..255
  SaturationTest saturation = SaturationTest::kOpenCv;
  std::int16_t line_a = 0, line_b = 0, grey_line_a = 0;  ///< kLine (line_a, grey_line_a >= 0)
  std::uint8_t grey_bits = 0;                            ///< kLine: spheres on the grey line
  std::uint8_t s_min = 0;                                ///< kOpenCv
  std::uint8_t v_min = 0;                                ///< V >= v_min
};

/// Splits `p->table` into arcs (p->arcs, num_arcs, use_arcs).
void BuildHueArcs(HueKernelParams* p);

/// OpenCV's fixed-point reciprocals (imgproc RGB2HSV_b, hsv_shift 12, hue range 256):
/// sdiv[v] = round(255 · 2^12 / v), hdiv[d] = round(256 · 2^12 / (6 d)), both 0 at 0.
const std::array<int, 256>& SaturationDivisors();
const std::array<int, 256>& HueDivisors();

/// Codes of `rows` rows of `width` BGR pixels (rows `bgr_step` bytes apart) into rows of
/// `codes_step` bytes, on the active SIMD target (simd::ActiveTarget).
void CodeRows(const HueKernelParams& p, const std::uint8_t* bgr, std::size_t bgr_step, std::uint8_t* codes,
              std::size_t codes_step, int rows, int width);

/// The same in plain C++ (OpenCV's integer formula and the table): the reference every target
/// is compared with.
void CodeRowsScalar(const HueKernelParams& p, const std::uint8_t* bgr, std::size_t bgr_step, std::uint8_t* codes,
                    std::size_t codes_step, int rows, int width);

}  // namespace stereodock::vision::internal
