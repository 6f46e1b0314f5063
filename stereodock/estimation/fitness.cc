// Fitness of a candidate pose: inner-minus-outer mask overlap of every sphere's exact
// silhouette, in both cameras. This is the hot path of the RM-GA (docs/benchmarks.md):
// each candidate reads 2 cameras x 3 spheres x (64 + 64) mask bytes.
//
// Fast path (undistorted cameras): the silhouette and the map from pattern coordinates to
// pixels are set up once per sphere and camera in double; the per-point work is float,
// done relative to an integer pixel origin just outside the pattern's footprint so that the
// float values stay small (rounding error ~1e-5 px instead of ~3e-5 px at x ~ 320) and
// truncation equals floor. The points become byte offsets into the code image a vector at a
// time, and the bytes are then gathered by scalar loads (estimation/fitness_section.h, one
// Highway kernel on every SIMD target). A footprint
// wholly outside the image scores nothing without reading; one wholly inside skips the
// per-point bounds test. internal::CountMatchesReference is the obvious double version
// that tests compare against (tests/estimation/fitness_fast_equivalence_test.cc).
#include "stereodock/estimation/fitness.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "stereodock/common/check.h"
#include "stereodock/estimation/fitness_fields.h"
#include "stereodock/estimation/fitness_section.h"
#include "stereodock/geometry/sphere_silhouette.h"

namespace stereodock::estimation {

using geometry::Isometry3;
using geometry::Vec3;

bool FitnessOptions::IsValid(std::string* why) const {
  // Every range is the field table's (fitness_fields.cc).
  return params::CheckFields(FitnessFields(), *this, why);
}

namespace {

// Copy of one pattern section, zero-padded to a multiple of the widest SIMD vector.
std::vector<float> Padded(const std::vector<float>& v) {
  constexpr std::size_t kPad = internal::kSectionPadding;
  std::vector<float> out(v);
  out.resize((v.size() + kPad - 1) / kPad * kPad, 0.0f);
  return out;
}

// Footprints wider than this (a sphere almost touching the camera) take the reference
// path: the packed 16-bit local coordinates below need local offsets < 32768.
constexpr double kMaxExtentPx = 8000.0;
// Safety margin for the all-inside / all-outside decisions, px; much larger than the float
// rounding of a point (~1e-5 px), much smaller than a pixel.
constexpr double kMarginPx = 0.01;

// floor() for |x| < 2^31 without a libm call (the SSE2 baseline has no roundsd).
inline int FloorToInt(double x) {
  const int t = static_cast<int>(x);
  return t - (x < t);
}

// Affine map of pattern coordinates to local pixel coordinates (internal::SectionMap); the
// caller keeps the local coordinates >= 0 for every pattern point, so truncation is floor.
using LocalMap = internal::SectionMap;

// What the fast path does with one sphere-camera pair.
enum class PairMode {
  kEmpty,      // no silhouette, or a footprint wholly off the raster: no match
  kInside,     // footprint wholly on the raster: no per-point bounds test
  kClip,       // footprint across the raster's border
  kReference,  // lens distortion, or a degenerate case: internal::CountMatchesReference
};

struct PairPlan {
  PairMode mode = PairMode::kEmpty;
  LocalMap map{};
};

// The silhouette of a sphere (radius r, centre p_C in an undistorted camera) in pixels:
// pixel + 0.5 = (cxp, cyp) + M (u, v), and a box (+-ext_x, +-ext_y) around every pattern
// point. Same ellipse as geometry::SphereSilhouette: with s = |(X, Y)|, q = Z^2 - r^2, the
// semi-axes a = r sqrt(s^2 + q) / q along (X, Y) / s and b = r / sqrt(q), written with three
// independent square roots and one division. Branch-free (degenerate inputs are replaced
// by harmless ones and flagged), so that the chains of all pairs of a candidate overlap.
struct Footprint {
  double cxp, cyp, m00, m01, m10, m11, ext_x, ext_y;
  bool in_front;  // Z > r: the silhouette exists
  bool on_axis;   // X = Y = 0: the major axis is arbitrary, left to the reference
};

inline Footprint SilhouetteFootprint(const geometry::CameraIntrinsics& k, double r,
                                     double pattern_radius, const Vec3& p_C) {
  Footprint f;
  const double X = p_C.x(), Y = p_C.y(), Z = p_C.z();
  f.in_front = Z > r;
  const double s2_raw = X * X + Y * Y;
  f.on_axis = !(s2_raw > 0.0);
  const double q = f.in_front ? Z * Z - r * r : 1.0;
  const double s2 = f.on_axis ? 1.0 : s2_raw;
  const double sq = std::sqrt(q), ss = std::sqrt(s2), sa = std::sqrt(s2 + q);
  const double d = 1.0 / (q * sq * ss);
  const double inv_q = sq * ss * d;
  const double a_over_s = r * sa * sq * d;  // a / s
  const double b_over_s = r * q * d;        // b / s
  // M's columns are the semi-axes a (X, Y) / s and b (-Y, X) / s scaled by the focal lengths.
  f.cxp = k.fx * X * Z * inv_q + k.cx + 0.5;
  f.cyp = k.fy * Y * Z * inv_q + k.cy + 0.5;
  f.m00 = k.fx * a_over_s * X;
  f.m01 = -k.fx * b_over_s * Y;
  f.m10 = k.fy * a_over_s * Y;
  f.m11 = k.fy * b_over_s * X;
  // |M (u, v)| <= f a |(u, v)| since b <= a.
  const double a = a_over_s * ss;
  f.ext_x = pattern_radius * k.fx * a;
  f.ext_y = pattern_radius * k.fy * a;
  return f;
}

// How to count a footprint on a w x h raster.
inline PairPlan ClassifyFootprint(const Footprint& f, int w, int h) {
  PairPlan plan;
  if (!f.in_front) return plan;  // sphere not wholly in front of the camera: no match
  if (f.on_axis || !(f.ext_x < kMaxExtentPx && f.ext_y < kMaxExtentPx)) {
    plan.mode = PairMode::kReference;
    return plan;
  }
  if (f.cxp + f.ext_x < -kMarginPx || f.cxp - f.ext_x >= w + kMarginPx ||
      f.cyp + f.ext_y < -kMarginPx || f.cyp - f.ext_y >= h + kMarginPx)
    return plan;  // every point's nearest pixel is off the raster
  const bool inside = f.cxp - f.ext_x >= kMarginPx && f.cxp + f.ext_x < w - kMarginPx &&
                      f.cyp - f.ext_y >= kMarginPx && f.cyp + f.ext_y < h - kMarginPx;
  plan.mode = inside ? PairMode::kInside : PairMode::kClip;
  // Integer origin at least one pixel outside the footprint: local coordinates >= 1.
  LocalMap& m = plan.map;
  m.x0 = FloorToInt(f.cxp - f.ext_x) - 1;
  m.y0 = FloorToInt(f.cyp - f.ext_y) - 1;
  m.ox = static_cast<float>(f.cxp - m.x0);
  m.oy = static_cast<float>(f.cyp - m.y0);
  m.m00 = static_cast<float>(f.m00);
  m.m01 = static_cast<float>(f.m01);
  m.m10 = static_cast<float>(f.m10);
  m.m11 = static_cast<float>(f.m11);
  return plan;
}

// The fast path's view of the (padded) sample pattern.
struct PatternView {
  const float *inner_u, *inner_v, *outer_u, *outer_v;
  int inner_points, outer_points;
};

// True when the raster's offsets fit the section sums' limits (16-bit local coordinates).
bool FastRaster(const cv::Mat& code) {
  return code.cols < 32768 && code.rows < 32768 && code.step < 32768;
}

// Inner and outer counts of a planned pair (kInside or kClip) of sphere `i`.
void CountPlanned(const PairPlan& plan, const PatternView& p, const cv::Mat& code, int i,
                  int* inner, int* outer) {
  const internal::SectionPoints sections[2] = {{p.inner_u, p.inner_v, p.inner_points},
                                               {p.outer_u, p.outer_v, p.outer_points}};
  const internal::SectionJob job{plan.map, {code.data, static_cast<int>(code.step), code.cols, code.rows}, 1u << i,
                                 plan.mode == PairMode::kClip};
  std::uint32_t sums[2];
  internal::SumSections(&job, 1, sections, 2, sums);
  *inner = static_cast<int>(sums[0] >> i);
  *outer = static_cast<int>(sums[1] >> i);
}

}  // namespace

FitnessFunction::FitnessFunction(const geometry::StereoRig& rig,
                                 const marker::MarkerModel& marker,
                                 const FitnessOptions& options)
    : rig_(rig), marker_(marker), options_(options) {
  std::string why;
  STEREODOCK_CHECK_MSG(options_.IsValid(&why), why);
  STEREODOCK_CHECK_MSG(marker_.IsValid(&why), why);
  pattern_ = MakeSunflowerPattern(options_.inner_points, options_.outer_points,
                                  options_.outer_scale);
  inner_u_ = Padded(pattern_.inner_u);
  inner_v_ = Padded(pattern_.inner_v);
  outer_u_ = Padded(pattern_.outer_u);
  outer_v_ = Padded(pattern_.outer_v);
  double r2 = 0.0;
  for (std::size_t j = 0; j < pattern_.inner_u.size(); ++j)
    r2 = std::max(r2, double(pattern_.inner_u[j]) * pattern_.inner_u[j] +
                          double(pattern_.inner_v[j]) * pattern_.inner_v[j]);
  for (std::size_t j = 0; j < pattern_.outer_u.size(); ++j)
    r2 = std::max(r2, double(pattern_.outer_u[j]) * pattern_.outer_u[j] +
                          double(pattern_.outer_v[j]) * pattern_.outer_v[j]);
  pattern_radius_ = std::sqrt(r2) * (1.0 + 1e-9);
}

void FitnessFunction::CountMatches(const cv::Mat& code, int c, int i, const Vec3& center_C,
                                   int* inner, int* outer) const {
  *inner = 0;
  *outer = 0;
  const geometry::PinholeCamera& cam = rig_.camera(geometry::kSides[c]);
  const PairPlan plan =
      cam.has_distortion() || !FastRaster(code)
          ? PairPlan{PairMode::kReference, {}}
          : ClassifyFootprint(SilhouetteFootprint(cam.intrinsics(), marker_.spheres[i].radius_m,
                                                  pattern_radius_, center_C),
                              code.cols, code.rows);
  switch (plan.mode) {
    case PairMode::kEmpty: return;
    case PairMode::kReference:
      // Lens model per point (docs/frames.md "Pixels"), or a degenerate footprint.
      internal::CountMatchesReference(*this, code, geometry::kSides[c], i, center_C, inner,
                                      outer);
      return;
    default:
      CountPlanned(plan, {inner_u_.data(), inner_v_.data(), outer_u_.data(), outer_v_.data(),
                          options_.inner_points, options_.outer_points},
                   code, i, inner, outer);
  }
}

FitnessDetail FitnessFunction::EvaluateDetail(const vision::StereoCodes& codes,
                                              const Isometry3& H_T_M) const {
  FitnessDetail d;
  const int n = marker_.size();
  const double wi = 1.0 / options_.inner_points, wo = options_.outer_weight / options_.outer_points;
  // Centres computed exactly as in Evaluate, so that both see the same counts.
  std::array<Vec3, marker::MarkerModel::kMaxSpheres> center_H;
  for (int i = 0; i < n; ++i) center_H[i] = H_T_M * marker_.spheres[i].center_M;
  for (int c = 0; c < 2; ++c) {
    const cv::Mat& code = codes.code[c];
    STEREODOCK_CHECK(code.type() == CV_8UC1 && code.cols == rig_.width() &&
                     code.rows == rig_.height());
    const Isometry3& C_T_H = rig_.C_T_H(geometry::kSides[c]);
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      int inner = 0, outer = 0;
      CountMatches(code, c, i, C_T_H * center_H[i], &inner, &outer);
      d.inner_fraction[c][i] = inner * wi;
      d.outer_fraction[c][i] = outer / double(options_.outer_points);
      d.f[c][i] = inner * wi - outer * wo;
      sum += d.f[c][i];
    }
    d.camera_fitness[c] = sum / n;
  }
  d.fitness = 0.5 * (d.camera_fitness[0] + d.camera_fitness[1]);
  return d;
}

double FitnessFunction::SphereFitness(const vision::StereoCodes& codes, int index,
                                      const Vec3& center_H) const {
  const double wi = 1.0 / options_.inner_points, wo = options_.outer_weight / options_.outer_points;
  double total = 0.0;
  for (int c = 0; c < 2; ++c) {
    int inner = 0, outer = 0;
    CountMatches(codes.code[c], c, index, rig_.C_T_H(geometry::kSides[c]) * center_H, &inner,
                 &outer);
    total += inner * wi - outer * wo;
  }
  return 0.5 * total;
}

double FitnessFunction::Evaluate(const vision::StereoCodes& codes,
                                 const Isometry3& H_T_M) const {
  constexpr int kMax = marker::MarkerModel::kMaxSpheres;
  const int n = marker_.size();
  const double wi = 1.0 / options_.inner_points, wo = options_.outer_weight / options_.outer_points;
  // Sphere centres in H once, then into each camera: two small products per sphere and
  // camera instead of an Isometry product per camera.
  std::array<Vec3, kMax> center_H;
  for (int i = 0; i < n; ++i) center_H[i] = H_T_M * marker_.spheres[i].center_M;
  // The footprints of all pairs first, without branches: their square roots and divisions
  // are independent chains that the core overlaps, instead of one long chain per pair.
  std::array<std::array<Vec3, kMax>, 2> center_C;
  std::array<std::array<Footprint, kMax>, 2> footprints;
  for (int c = 0; c < 2; ++c) {
    const Isometry3& C_T_H = rig_.C_T_H(geometry::kSides[c]);
    const geometry::CameraIntrinsics& k = rig_.camera(geometry::kSides[c]).intrinsics();
    for (int i = 0; i < n; ++i) {
      center_C[c][i] = C_T_H * center_H[i];
      footprints[c][i] = SilhouetteFootprint(k, marker_.spheres[i].radius_m, pattern_radius_,
                                             center_C[c][i]);
    }
  }
  std::array<std::array<PairPlan, kMax>, 2> plans;
  for (int c = 0; c < 2; ++c) {
    const cv::Mat& code = codes.code[c];
    const bool fast = !rig_.camera(geometry::kSides[c]).has_distortion() && FastRaster(code);
    for (int i = 0; i < n; ++i)
      plans[c][i] = fast ? ClassifyFootprint(footprints[c][i], code.cols, code.rows)
                         : PairPlan{PairMode::kReference, {}};
  }
  // The inner and outer sums of every planned pair (kInside, kClip) in one kernel call.
  const internal::SectionPoints sections[2] = {{inner_u_.data(), inner_v_.data(), options_.inner_points},
                                               {outer_u_.data(), outer_v_.data(), options_.outer_points}};
  std::array<internal::SectionJob, 2 * kMax> jobs;
  std::array<std::array<int, kMax>, 2> job_of{};
  int num_jobs = 0;
  for (int c = 0; c < 2; ++c) {
    const cv::Mat& code = codes.code[c];
    for (int i = 0; i < n; ++i) {
      const PairPlan& plan = plans[c][i];
      if (plan.mode != PairMode::kInside && plan.mode != PairMode::kClip) continue;
      job_of[c][i] = num_jobs;
      jobs[num_jobs++] = {plan.map, {code.data, static_cast<int>(code.step), code.cols, code.rows}, 1u << i,
                          plan.mode == PairMode::kClip};
    }
  }
  std::array<std::uint32_t, 2 * 2 * kMax> sums;
  if (num_jobs > 0) internal::SumSections(jobs.data(), num_jobs, sections, 2, sums.data());
  double total = 0.0;
  for (int c = 0; c < 2; ++c) {
    for (int i = 0; i < n; ++i) {
      int inner = 0, outer = 0;
      switch (plans[c][i].mode) {
        case PairMode::kEmpty: break;
        case PairMode::kReference:
          internal::CountMatchesReference(*this, codes.code[c], geometry::kSides[c], i,
                                          center_C[c][i], &inner, &outer);
          break;
        default:
          inner = static_cast<int>(sums[2 * job_of[c][i]] >> i);
          outer = static_cast<int>(sums[2 * job_of[c][i] + 1] >> i);
      }
      total += inner * wi - outer * wo;
    }
  }
  return total / (2.0 * n);
}

namespace internal {

void CountMatchesReference(const FitnessFunction& fitness, const cv::Mat& code,
                           geometry::Side side, int index, const Vec3& center_C, int* inner,
                           int* outer) {
  *inner = 0;
  *outer = 0;
  const auto e = geometry::SphereSilhouette(center_C, fitness.marker().spheres[index].radius_m);
  if (!e) return;
  const geometry::PinholeCamera& cam = fitness.rig().camera(side);
  const geometry::Vec2 u = e->major_dir;
  const geometry::Vec2 v(-u.y(), u.x());
  const SamplePattern& p = fitness.pattern();
  auto count = [&](const std::vector<float>& pu, const std::vector<float>& pv) {
    int hits = 0;
    for (std::size_t j = 0; j < pu.size(); ++j) {
      const geometry::Vec2 xn = e->center + e->semi_major * double(pu[j]) * u +
                                e->semi_minor * double(pv[j]) * v;
      const geometry::Vec2 px = cam.NormalizedToPixel(xn);
      if (!cam.InImage(px)) continue;  // nearest pixel off the raster: no match
      const int ix = static_cast<int>(std::floor(px.x() + 0.5));
      const int iy = static_cast<int>(std::floor(px.y() + 0.5));
      hits += (code.ptr<std::uint8_t>(iy)[ix] >> index) & 1;
    }
    return hits;
  };
  *inner = count(p.inner_u, p.inner_v);
  *outer = count(p.outer_u, p.outer_v);
}

double EvaluateReference(const FitnessFunction& fitness, const vision::StereoCodes& codes,
                         const Isometry3& H_T_M) {
  const FitnessOptions& o = fitness.options();
  const marker::MarkerModel& m = fitness.marker();
  // Same weights and summation order as Evaluate: equal counts give an identical F.
  const double wi = 1.0 / o.inner_points, wo = o.outer_weight / o.outer_points;
  double total = 0.0;
  for (int c = 0; c < 2; ++c) {
    const Isometry3 C_T_M = fitness.rig().C_T_H(geometry::kSides[c]) * H_T_M;
    for (int i = 0; i < m.size(); ++i) {
      int inner = 0, outer = 0;
      CountMatchesReference(fitness, codes.code[c], geometry::kSides[c], i,
                            C_T_M * m.spheres[i].center_M, &inner, &outer);
      total += inner * wi - outer * wo;
    }
  }
  return total / (2.0 * m.size());
}

}  // namespace internal
}  // namespace stereodock::estimation
