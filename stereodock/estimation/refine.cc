// Silhouette-edge refinement of the sphere centres and the marker pose.
#include "stereodock/estimation/refine.h"
#include "stereodock/estimation/refine_fields.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include <Eigen/Dense>
#include <unsupported/Eigen/NonLinearOptimization>

#include "stereodock/geometry/sphere_silhouette.h"
#include "stereodock/optim/full_search.h"

namespace stereodock::estimation {

using geometry::Isometry3;
using geometry::Side;
using geometry::Vec2;
using geometry::Vec3;

bool RefineOptions::IsValid(std::string* why) const {
  // Every range is the field table's (refine_fields.cc); one condition joins two fields.
  if (!params::CheckFields(RefineFields(), *this, why)) return false;
  if (!(colour_edge_max_px >= colour_edge_min_px)) {
    if (why) *why = "colour edge windows must satisfy 0.5 <= colour_edge_min_px <= colour_edge_max_px";
    return false;
  }
  return true;
}

const char* PartialRollName(PartialRoll r) {
  switch (r) {
    case PartialRoll::kLevel: return "level";
    case PartialRoll::kInitial: return "initial";
  }
  return "unknown";
}

int SpheresUsedCount(std::uint32_t mask) {
  int n = 0;
  for (; mask; mask &= mask - 1) ++n;
  return n;
}

namespace {

// Bilinear interpolation of one bit of the code image at a pixel position; empty when
// the 2x2 neighbourhood leaves the raster.
inline std::optional<double> SampleBit(const cv::Mat& code, std::uint8_t bit, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  if (x0 < 0 || y0 < 0 || x0 + 1 >= code.cols || y0 + 1 >= code.rows) return std::nullopt;
  const double ax = x - fx, ay = y - fy;
  const std::uint8_t* r0 = code.ptr<std::uint8_t>(y0);
  const std::uint8_t* r1 = code.ptr<std::uint8_t>(y0 + 1);
  const double v00 = (r0[x0] & bit) ? 1.0 : 0.0, v01 = (r0[x0 + 1] & bit) ? 1.0 : 0.0;
  const double v10 = (r1[x0] & bit) ? 1.0 : 0.0, v11 = (r1[x0 + 1] & bit) ? 1.0 : 0.0;
  return (1 - ay) * ((1 - ax) * v00 + ax * v01) + ay * ((1 - ax) * v10 + ax * v11);
}

struct EdgeRay {
  int camera;
  Vec3 ray_C;  // unit
};

// Residuals of one sphere: for every edge ray m (unit, camera frame) the sine of its
// angle from the tangent cone of a sphere at c_C with radius r,
//   sin(θ - α) = (|m × c| sqrt(|c|² - r²) - (m·c) r) / |c|²,
// (θ the angle between m and c, α = asin(r/|c|) the cone's half-angle), scaled to pixels by
// the focal length and weighted; plus the prior on the log radius scale σ (r = r0 e^σ).
// The sine form equals the angle to 1e-7 rad at the residuals met here and needs no
// trigonometric calls; the Jacobian is analytic.
struct SphereFit {
  using Scalar = double;
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };

  const geometry::StereoRig* rig;
  const std::vector<EdgeRay>* rays;
  const std::vector<double>* weights;
  double radius;
  bool fit_radius;
  double prior_sigma;

  int inputs() const { return fit_radius ? 4 : 3; }
  int values() const { return static_cast<int>(rays->size()) + (fit_radius ? 1 : 0); }

  // Residual of ray k and, if `grad` is set, its gradient w.r.t. (c_H, σ).
  double Residual(std::size_t k, const Vec3& c_H, double r, Eigen::Vector4d* grad) const {
    const EdgeRay& e = (*rays)[k];
    const Side side = geometry::kSides[e.camera];
    const auto& C_T_H = rig->C_T_H(side);
    const Vec3 c = C_T_H * c_H;
    const Vec3& m = e.ray_C;
    const double scale = std::sqrt((*weights)[k]) * rig->camera(side).intrinsics().fx;
    const Vec3 v = m.cross(c);
    const double s = v.norm(), q = m.dot(c), d2 = c.squaredNorm();
    const double g = std::sqrt(std::max(d2 - r * r, 1e-12));
    const double num = s * g - q * r;
    if (grad) {
      const Vec3 ds = s > 1e-15 ? Vec3(v.cross(m) / s) : Vec3::Zero();
      const Vec3 dnum = g * ds + (s / g) * c - r * m;
      const Vec3 df_C = dnum / d2 - (2.0 * num / (d2 * d2)) * c;
      grad->head<3>() = scale * (C_T_H.linear().transpose() * df_C);
      (*grad)[3] = scale * r * (-s * r / g - q) / d2;
    }
    return scale * num / d2;
  }

  int operator()(const Eigen::VectorXd& p, Eigen::VectorXd& f) const {
    const Vec3 c_H = p.head<3>();
    const double r = fit_radius ? radius * std::exp(p[3]) : radius;
    for (std::size_t k = 0; k < rays->size(); ++k) f[k] = Residual(k, c_H, r, nullptr);
    if (fit_radius) f[rays->size()] = p[3] / prior_sigma;
    return 0;
  }

  int df(const Eigen::VectorXd& p, Eigen::MatrixXd& J) const {
    const Vec3 c_H = p.head<3>();
    const double r = fit_radius ? radius * std::exp(p[3]) : radius;
    Eigen::Vector4d g;
    for (std::size_t k = 0; k < rays->size(); ++k) {
      Residual(k, c_H, r, &g);
      J.row(k) = g.head(inputs()).transpose();
    }
    if (fit_radius) {
      J.row(rays->size()).setZero();
      J(rays->size(), 3) = 1.0 / prior_sigma;
    }
    return 0;
  }
};

}  // namespace

namespace {

// Bilinear BGR sample at a pixel position, clamped to the raster, of the pixels' linear
// light (`linear`: each 8-bit value's, on the 0..255 scale).
Eigen::Vector3d SampleBgr(const cv::Mat& bgr, const LinearizingTable& linear, const Vec2& p) {
  const int x0 = static_cast<int>(std::floor(p.x())), y0 = static_cast<int>(std::floor(p.y()));
  const double ax = p.x() - x0, ay = p.y() - y0;
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int dy = 0; dy < 2; ++dy) {
    const std::uint8_t* row = bgr.ptr<std::uint8_t>(std::clamp(y0 + dy, 0, bgr.rows - 1));
    for (int dx = 0; dx < 2; ++dx) {
      const std::uint8_t* px = row + 3 * std::clamp(x0 + dx, 0, bgr.cols - 1);
      out += ((dx ? ax : 1.0 - ax) * (dy ? ay : 1.0 - ay)) * Eigen::Vector3d(linear[px[0]], linear[px[1]], linear[px[2]]);
    }
  }
  return out;
}

// Per-channel median of samples [from, to).
Eigen::Vector3d MedianBgr(const std::vector<Eigen::Vector3d>& c, int from, int to) {
  Eigen::Vector3d m;
  std::vector<double> v(static_cast<std::size_t>(to - from));
  for (int ch = 0; ch < 3; ++ch) {
    for (int j = from; j < to; ++j) v[static_cast<std::size_t>(j - from)] = c[static_cast<std::size_t>(j)][ch];
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    m[ch] = v[v.size() / 2];
  }
  return m;
}

// A camera's image with its tone curve: samples in linear light, and the encoded values of
// linear colours for the gates that concern the sensor (contrast against its noise, clipping).
// The decoding table of `t`, computed once per thread and tone curve (a frame searches edges
// ~18 times; the two cameras may have different curves, so two are kept).
const LinearizingTable& CachedLinearizingTable(const ToneResponse& t) {
  struct Entry {
    ToneResponse tone;
    LinearizingTable table;
  };
  thread_local std::vector<Entry> cache;
  for (const Entry& e : cache)
    if (e.tone.curve == t.curve && e.tone.gamma == t.gamma) return e.table;
  if (cache.size() >= 2) cache.erase(cache.begin());
  cache.push_back({t, LinearizingTableOf(t)});
  return cache.back().table;
}

struct ToneImage {
  const cv::Mat& bgr;
  ToneResponse tone;
  LinearizingTable linear;
  ToneImage(const cv::Mat& image, const ToneResponse& t) : bgr(image), tone(t), linear(CachedLinearizingTable(t)) {}
  Eigen::Vector3d Encoded(const Eigen::Vector3d& linear_dn) const {
    if (tone.IsLinear()) return linear_dn;
    Eigen::Vector3d out;
    for (int c = 0; c < 3; ++c) out[c] = 255.0 * EncodeTone(tone.curve, tone.gamma, linear_dn[c] / 255.0);
    return out;
  }
};

// Bilinear BGR samples (linear light) along the normal through an edge point: s px outwards
// along `dir`.
struct ColourProfile {
  const ToneImage& image;
  Vec2 edge, dir;
  Eigen::Vector3d At(double s_px) const { return SampleBgr(image.bgr, image.linear, edge + s_px * dir); }
};

constexpr double kColourStepPx = 0.25;  // the colour profiles' sample spacing

// Per-channel median of the profile's samples at from, from + step, ... up to `to`.
Eigen::Vector3d MedianAlong(const ColourProfile& p, double from_px, double to_px) {
  std::vector<Eigen::Vector3d> c;
  const int n = static_cast<int>(std::floor((to_px - from_px) / kColourStepPx + 1e-9)) + 1;
  for (int j = 0; j < n; ++j) c.push_back(p.At(from_px + j * kColourStepPx));
  return MedianBgr(c, 0, static_cast<int>(c.size()));
}

// Where the profile, sampled every step over [from, to], is half-way between `inside` and
// `outside` (linear light, projected on their difference); empty for an encoded contrast
// below `min_contrast_dn` or not exactly one crossing.
std::optional<double> HalfwayCrossing(const ColourProfile& p, double from_px, double to_px,
                                      const Eigen::Vector3d& inside, const Eigen::Vector3d& outside,
                                      double min_contrast_dn) {
  const Eigen::Vector3d d = inside - outside;
  if ((p.image.Encoded(inside) - p.image.Encoded(outside)).norm() < min_contrast_dn) return std::nullopt;
  const double inv = 1.0 / d.squaredNorm();
  const int n = static_cast<int>(std::floor((to_px - from_px) / kColourStepPx + 1e-9)) + 1;
  int crossings = 0;
  double at_px = 0.0;
  double f0 = (p.At(from_px) - outside).dot(d) * inv;
  for (int j = 0; j + 1 < n; ++j) {
    const double f1 = (p.At(from_px + (j + 1) * kColourStepPx) - outside).dot(d) * inv;
    if ((f0 >= 0.5) != (f1 >= 0.5)) {
      if (++crossings > 1) return std::nullopt;
      at_px = from_px + (j + (f0 - 0.5) / (f0 - f1)) * kColourStepPx;
    }
    f0 = f1;
  }
  if (crossings != 1) return std::nullopt;
  return at_px;
}

// The outside's change between the local plateau and one gap further out, as a fraction of
// the local contrast, that a sharp edge leaves: a Gaussian edge of σ = the gap (the sharp
// edge's transition half-width), Φ(−(g + w/2)/g) − Φ(−(2g + w/2)/g) (0.093 at the defaults).
// An outside changing more is a wider transition (a blur), where the local plateaus are
// points on its ramp and the limb model does not hold.
double SharpEdgeOutsideChange(const RefineOptions& options) {
  const double g = options.colour_edge_plateau_gap_px, w = options.colour_edge_plateau_width_px;
  auto phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  return phi(-(g + 0.5 * w) / g) - phi(-(2.0 * g + 0.5 * w) / g);
}

// The limb darkening at one colour profile's crossing `shift` (docs/fitness.md §4, 2a "The
// limb"): a Lambertian sphere's shading rises as I(t) = A + B·√t at t px inside its outline,
// so the sphere's part of the half-covered pixel, A + ⅔·B·√½, is darker than the local
// inside plateau I(t1) by the returned fraction k of it. B is the inside's rise from the
// local plateau to one gap deeper (t2) beyond the mirrored outside's change: a symmetric blur
// changes both sides alike, so only the inside's excess is the limb's. Empty where the
// outside is not flat as beside a sharp edge (SharpEdgeOutsideChange) or the inside is black.
std::optional<double> LimbDarkening(const ColourProfile& p, double shift, const RefineOptions& options) {
  const double gap = options.colour_edge_plateau_gap_px, width = options.colour_edge_plateau_width_px;
  const Eigen::Vector3d in_local = MedianAlong(p, shift - gap - width, shift - gap);
  const Eigen::Vector3d in_deep = MedianAlong(p, shift - 2.0 * gap - width, shift - 2.0 * gap);
  const Eigen::Vector3d out_local = MedianAlong(p, shift + gap, shift + gap + width);
  const Eigen::Vector3d out_far = MedianAlong(p, shift + 2.0 * gap, shift + 2.0 * gap + width);
  const Eigen::Vector3d contrast = in_local - out_local;
  if (!(contrast.squaredNorm() > 0.0) || !(in_local.squaredNorm() > 1.0)) return std::nullopt;
  const double outside_change = std::abs((out_local - out_far).dot(contrast)) / contrast.squaredNorm();
  if (outside_change > SharpEdgeOutsideChange(options)) return std::nullopt;
  const Eigen::Vector3d limb_rise = (in_deep - in_local) - (out_local - out_far);
  const double t1 = gap + 0.5 * width, t2 = 2.0 * gap + 0.5 * width;
  const double b = limb_rise.dot(in_local) / in_local.squaredNorm() / (std::sqrt(t2) - std::sqrt(t1));
  return b * (std::sqrt(t1) - (2.0 / 3.0) * std::sqrt(0.5));
}

// The crossing within the gap around `shift` with the inside plateau darkened by the limb
// fraction `k`; empty where there is no single one within colour_edge_max_shift_px.
std::optional<double> LimbCrossing(const ColourProfile& p, double shift, double k, const RefineOptions& options) {
  const double gap = options.colour_edge_plateau_gap_px, width = options.colour_edge_plateau_width_px;
  const auto c = HalfwayCrossing(p, shift - gap, shift + gap, (1.0 - k) * MedianAlong(p, shift - gap - width, shift - gap),
                                 MedianAlong(p, shift + gap, shift + gap + width), options.colour_edge_min_contrast_dn);
  if (!c || std::abs(*c) > options.colour_edge_max_shift_px) return std::nullopt;
  return c;
}

// One edge point's colour profile, for the limb pass after all of a silhouette's profiles.
struct LimbProfile {
  std::size_t edge;      // index in the edge points
  Vec2 mask_edge, dir;   // the profile (the mask's point and the outward normal, px)
  double shift = 0.0;    // its colour crossing from the mask's point, px
  double limb = std::numeric_limits<double>::quiet_NaN();  // LimbDarkening, NaN where none
};

// Moves each colour edge point by the limb darkening: the median over the profiles within
// ±colour_edge_limb_neighbours directions around the outline (a sphere's shading changes
// slowly around it; one profile's estimate is noisy), clamped to [0, colour_edge_limb_max].
// A profile without its own estimate, or whose neighbourhood has fewer than 3, stays.
void CorrectForLimb(const ToneImage& image, const std::vector<LimbProfile>& profiles, const RefineOptions& options,
                    std::vector<Vec2>* edges) {
  const int m = static_cast<int>(profiles.size());
  const int half = options.colour_edge_limb_neighbours;
  std::vector<double> near;
  for (int a = 0; a < m; ++a) {
    const LimbProfile& lp = profiles[a];
    if (std::isnan(lp.limb)) continue;
    near.clear();
    for (int d = -half; d <= half; ++d) {
      const double k = profiles[((a + d) % m + m) % m].limb;
      if (!std::isnan(k)) near.push_back(k);
    }
    if (near.size() < 3) continue;
    std::nth_element(near.begin(), near.begin() + near.size() / 2, near.end());
    const double k = std::clamp(near[near.size() / 2], 0.0, options.colour_edge_limb_max);
    if (k <= 0.0) continue;
    if (const auto c = LimbCrossing(ColourProfile{image, lp.mask_edge, lp.dir}, lp.shift, k, options))
      (*edges)[lp.edge] = lp.mask_edge + *c * lp.dir;
  }
}

// Moves an edge point found on the binary mask to where the colour profile across it is
// half-way between the sphere's colour just inside the transition and the background's just
// outside (for a blend of the two that is half the pixel covered, whatever the two colours
// are). The mask's own edge sits where the blend first passes the colour gates, a few per
// cent of coverage, and so moves with the sphere's shading at its rim, which differs between
// the two viewpoints (docs/fitness.md §4). First the transition is located between the
// plateaus of the profile's outer quarters (`half_px` inside to `half_px` outside along the
// outward `dir`); then, colour_edge_local_passes times, the plateaus are taken again just
// beside it (colour_edge_plateau_gap_px from the crossing, colour_edge_plateau_width_px
// wide) and the crossing found between them within the gap: a sphere darkening towards its
// rim (the limb's shading) or a background that changes away from the edge no longer moves
// the half-way point. Empty (keep the mask's point) for a low contrast, an ambiguous profile
// (not exactly one crossing) or a shift beyond colour_edge_max_shift_px. `clipped` is set
// when an outer plateau has a channel at colour_edge_clip_dn or above (whatever the shift).
// With colour_edge_limb, `limb` gets the profile's LimbDarkening (NaN where it has none).
std::optional<double> ColourEdgeShift(const ToneImage& image, const Vec2& edge, const Vec2& dir,
                                      double half_px, const RefineOptions& options, bool* clipped,
                                      double* limb) {
  const ColourProfile p{image, edge, dir};
  const int n = static_cast<int>(std::lround(2.0 * half_px / kColourStepPx)) + 1;
  const double quarter_px = (std::max(2, n / 4) - 1) * kColourStepPx;  // its samples' span
  const Eigen::Vector3d inside = MedianAlong(p, -half_px, -half_px + quarter_px);
  const double last_px = -half_px + (n - 1) * kColourStepPx;  // about half_px
  const Eigen::Vector3d outside = MedianAlong(p, last_px - quarter_px, last_px);
  *clipped = std::max(image.Encoded(inside).maxCoeff(), image.Encoded(outside).maxCoeff()) >= options.colour_edge_clip_dn;
  const auto first = HalfwayCrossing(p, -half_px, last_px, inside, outside, options.colour_edge_min_contrast_dn);
  auto within = [&](const std::optional<double>& s) { return s && std::abs(*s) <= options.colour_edge_max_shift_px; };
  if (!within(first)) return std::nullopt;
  // The local passes; where one finds no single crossing or moves it beyond the limit (a
  // transition wider than the gap, e.g. a lens blur of σ ≳ 0.8 px), the last crossing found
  // stands.
  double shift = *first;
  const double gap = options.colour_edge_plateau_gap_px, width = options.colour_edge_plateau_width_px;
  for (int pass = 0; pass < options.colour_edge_local_passes; ++pass) {
    const auto local = HalfwayCrossing(p, shift - gap, shift + gap, MedianAlong(p, shift - gap - width, shift - gap),
                                       MedianAlong(p, shift + gap, shift + gap + width),
                                       options.colour_edge_min_contrast_dn);
    if (!within(local)) break;
    shift = *local;
  }
  if (options.colour_edge_limb) *limb = LimbDarkening(p, shift, options).value_or(std::numeric_limits<double>::quiet_NaN());
  return shift;
}

// Amplitude of the second harmonic of `offset_px` against `angle_rad` (least squares over
// harmonics 0-2); 0 with fewer than 12 points.
double SecondHarmonic(const std::vector<double>& angle_rad, const std::vector<double>& offset_px) {
  const std::size_t m = angle_rad.size();
  if (m < 12) return 0.0;
  Eigen::MatrixXd a(m, 5);
  Eigen::VectorXd b(m);
  for (std::size_t k = 0; k < m; ++k) {
    const double t = angle_rad[k];
    a.row(static_cast<Eigen::Index>(k)) << 1.0, std::cos(t), std::sin(t), std::cos(2.0 * t), std::sin(2.0 * t);
    b[static_cast<Eigen::Index>(k)] = offset_px[k];
  }
  const Eigen::VectorXd x = a.colPivHouseholderQr().solve(b);
  return std::hypot(x[3], x[4]);
}

}  // namespace

bool SilhouetteEdgeStats::ColourModelHolds(const RefineOptions& options) const {
  if (colour_half_px <= 0.0) return true;
  return mask_smear_px <= options.colour_edge_max_smear * colour_half_px &&
         clipped_profiles <= options.colour_edge_max_clipped * edge_points;
}

std::vector<Vec2> FindSilhouetteEdges(const geometry::PinholeCamera& camera,
                                      const cv::Mat& code, int index, const Vec3& center_C,
                                      double radius_m, double half_window_px,
                                      const RefineOptions& options, const cv::Mat* bgr,
                                      SilhouetteEdgeStats* stats, const ToneResponse& tone) {
  std::vector<Vec2> edges;
  if (stats) *stats = SilhouetteEdgeStats{};
  const auto e = geometry::SphereSilhouette(center_C, radius_m);
  if (!e) return edges;
  const std::uint8_t bit = static_cast<std::uint8_t>(1u << index);
  const Vec2 u = e->major_dir, v(-u.y(), u.x());
  const int steps = static_cast<int>(std::ceil(half_window_px / options.profile_step_px));
  const double step = options.profile_step_px;
  // Colour profiles (when an image is given): half-width from the sphere's image radius.
  const bool colour = options.colour_edges && bgr != nullptr && !bgr->empty() && bgr->type() == CV_8UC3 &&
                      bgr->cols == code.cols && bgr->rows == code.rows;
  const double colour_half_px =
      colour ? std::clamp(options.colour_edge_window_fraction * camera.intrinsics().fx * e->semi_minor,
                          options.colour_edge_min_px, options.colour_edge_max_px)
             : 0.0;
  std::optional<ToneImage> tone_image;
  if (colour) tone_image.emplace(*bgr, tone);
  // Profile samples j = 0 .. 2·steps at q0 + (j - steps)·step·dir, computed lazily (NaN:
  // not yet sampled).
  std::vector<double> prof(2 * steps + 1);
  std::vector<double> normal_angle_rad, mask_offset_px;  // per point found, for stats
  int clipped_profiles = 0;
  std::vector<LimbProfile> limb_profiles;
  for (int k = 0; k < options.profile_directions; ++k) {
    const double t = 2.0 * M_PI * (k + 0.5) / options.profile_directions;
    const Vec2 p0 = e->center + e->semi_major * std::cos(t) * u + e->semi_minor * std::sin(t) * v;
    // Outward normal of the ellipse in the normalized plane, mapped into pixels.
    const Vec2 n = (std::cos(t) / e->semi_major * u + std::sin(t) / e->semi_minor * v).normalized();
    const Vec2 q0 = camera.NormalizedToPixel(p0);
    const Vec2 q1 = camera.NormalizedToPixel(p0 + 1e-4 * n);
    const Vec2 dir = (q1 - q0).normalized();
    auto at = [&](int j) { return Vec2(q0 + ((j - steps) * step) * dir); };
    // A direction counts only when its whole window lies in the raster. The sample
    // positions are monotone in j (also as rounded), and SampleBit's domain is convex, so
    // the two ends decide.
    const Vec2 qa = at(0), qb = at(2 * steps);
    if (!SampleBit(code, bit, qa.x(), qa.y()) || !SampleBit(code, bit, qb.x(), qb.y())) continue;
    std::fill(prof.begin(), prof.end(), std::numeric_limits<double>::quiet_NaN());
    auto sample = [&](int j) {
      if (std::isnan(prof[j])) {
        const Vec2 q = at(j);
        prof[j] = *SampleBit(code, bit, q.x(), q.y());
      }
      return prof[j];
    };
    // The inside->outside crossing of 0.5 nearest to the prediction (ties: the lower j).
    // Pairs (j, j+1) are visited outwards from the centre; the pair d steps out on either
    // side lies at |s| >= d·step, so the search stops once that bound passes the best.
    double best_s = 0.0, best_abs = 1e30;
    int best_j = 0;
    auto consider = [&](int j) {
      const double a0 = sample(j);
      if (!(a0 >= 0.5)) return;
      const double a1 = sample(j + 1);
      if (!(a1 < 0.5)) return;
      const double a = (a0 - 0.5) / (a0 - a1);
      const double s_px = (j - steps + a) * step;
      const double abs_s = std::abs(s_px);
      if (abs_s < best_abs || (abs_s == best_abs && j < best_j)) {
        best_abs = abs_s;
        best_s = s_px;
        best_j = j;
      }
    };
    for (int d = 0;; ++d) {
      if (d * step > best_abs) break;
      const int right = steps + d, left = steps - d - 1;  // pairs (right, right+1), (left, left+1)
      if (right + 1 > 2 * steps && left < 0) break;
      if (left >= 0) consider(left);
      if (right + 1 <= 2 * steps) consider(right);
    }
    if (best_abs >= 1e29) continue;
    Vec2 edge = q0 + best_s * dir;
    if (colour_half_px > 0.0) {
      bool clipped = false;
      LimbProfile lp{edges.size(), edge, dir};
      if (const auto shift = ColourEdgeShift(*tone_image, edge, dir, colour_half_px, options, &clipped, &lp.limb)) {
        edge += *shift * dir;
        lp.shift = *shift;
        if (options.colour_edge_limb) limb_profiles.push_back(lp);
      }
      clipped_profiles += clipped;
    }
    if (stats) {
      normal_angle_rad.push_back(std::atan2(dir.y(), dir.x()));
      mask_offset_px.push_back(best_s);
    }
    edges.push_back(edge);
  }
  if (!limb_profiles.empty()) CorrectForLimb(*tone_image, limb_profiles, options, &edges);
  if (stats) {
    stats->edge_points = static_cast<int>(edges.size());
    stats->clipped_profiles = clipped_profiles;
    stats->colour_half_px = colour_half_px;
    stats->mask_smear_px = SecondHarmonic(normal_angle_rad, mask_offset_px);
  }
  return edges;
}

namespace {

// Least-squares rigid transform taking the columns of `src` onto those of `dst`; with
// `yaw_only` the rotation is a turn about z only (closed form on the centred x-y
// coordinates).
Isometry3 FitPoints(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst, bool yaw_only) {
  if (!yaw_only) {
    Isometry3 T = Isometry3::Identity();
    T.matrix() = Eigen::umeyama(src, dst, false);
    return T;
  }
  const Vec3 ms = src.rowwise().mean(), md = dst.rowwise().mean();
  double sxx = 0.0, sxy = 0.0;
  for (Eigen::Index i = 0; i < src.cols(); ++i) {
    const Vec3 a = src.col(i) - ms, b = dst.col(i) - md;
    sxx += a.x() * b.x() + a.y() * b.y();
    sxy += a.x() * b.y() - a.y() * b.x();
  }
  const double yaw = std::atan2(sxy, sxx);
  const geometry::Mat3 R = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  return geometry::MakeIsometry(R, md - R * ms);
}

// Two centres: the rotation taking the model axis a->b onto the measured one, turned about
// it by the prior; the translation puts the midpoints together.
Isometry3 FitTwoPoints(const Vec3& ma, const Vec3& mb, const Vec3& ca, const Vec3& cb,
                       PartialRoll roll, const geometry::Mat3& initial_R) {
  const Vec3 u = (mb - ma).normalized(), h = (cb - ca).normalized();
  const geometry::Mat3 R0 = Eigen::Quaterniond::FromTwoVectors(u, h).toRotationMatrix();
  // R(phi) = Rot(h, phi) R0; Rot(h, phi) = cos I + sin [h]x + (1 - cos) h h^T.
  double A = 0.0, B = 0.0;
  if (roll == PartialRoll::kLevel) {
    // maximise z_H . R(phi) z_M
    const Vec3 w = R0 * Vec3::UnitZ();
    A = w.z() - h.z() * h.dot(w);
    B = h.cross(w).z();
  } else {
    // maximise trace(initial_R^T R(phi)) = trace(Rot(h, phi) Q), Q = R0 initial_R^T
    const geometry::Mat3 Q = R0 * initial_R.transpose();
    geometry::Mat3 S;
    S << 0, -h.z(), h.y(), h.z(), 0, -h.x(), -h.y(), h.x(), 0;
    A = Q.trace() - h.dot(Q * h);
    B = (S * Q).trace();
  }
  const double phi = std::hypot(A, B) > 1e-12 ? std::atan2(B, A) : 0.0;
  const geometry::Mat3 R = Eigen::AngleAxisd(phi, h).toRotationMatrix() * R0;
  return geometry::MakeIsometry(R, 0.5 * (ca + cb) - R * (0.5 * (ma + mb)));
}

}  // namespace

Isometry3 FitMarkerPose(const marker::MarkerModel& marker, const std::vector<Vec3>& centers_H,
                        bool yaw_only) {
  const int n = marker.size();
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (int i = 0; i < n; ++i) {
    src.col(i) = marker.spheres[i].center_M;
    dst.col(i) = centers_H[i];
  }
  return FitPoints(src, dst, yaw_only);
}

Isometry3 FitMarkerPoseSubset(const marker::MarkerModel& marker,
                              const std::vector<Vec3>& centers_H, std::uint32_t used,
                              bool yaw_only, PartialRoll roll, const geometry::Mat3& initial_R) {
  std::vector<int> idx;
  for (int i = 0; i < marker.size(); ++i)
    if (used & (1u << i)) idx.push_back(i);
  const int k = static_cast<int>(idx.size());
  if (k < 2) return Isometry3::Identity();
  if (k == 2 && !yaw_only)
    return FitTwoPoints(marker.spheres[idx[0]].center_M, marker.spheres[idx[1]].center_M,
                        centers_H[idx[0]], centers_H[idx[1]], roll, initial_R);
  Eigen::Matrix3Xd src(3, k), dst(3, k);
  for (int j = 0; j < k; ++j) {
    src.col(j) = marker.spheres[idx[j]].center_M;
    dst.col(j) = centers_H[idx[j]];
  }
  return FitPoints(src, dst, yaw_only);
}

namespace {

// Multi-resolution grid search of one sphere's centre maximising its own fitness.
Vec3 AcquireSphere(const FitnessFunction& fitness, const vision::StereoCodes& codes, int index,
                   const Vec3& predicted_H, const RefineOptions& options) {
  optim::SearchBox box;
  const Vec3 half(options.acquire_depth_m, options.acquire_lateral_m, options.acquire_lateral_m);
  for (int d = 0; d < 3; ++d) {
    box.lower.push_back(predicted_H[d] - half[d]);
    box.upper.push_back(predicted_H[d] + half[d]);
  }
  optim::FullSearchOptions fs;
  fs.counts.assign(3, options.acquire_grid);
  fs.refine_levels = options.acquire_levels - 1;
  fs.refine_span_cells = 1.0;
  const auto result = optim::FullSearch(box, fs, [&](const double* p, int n, double* f) {
    for (int k = 0; k < n; ++k)
      f[k] = fitness.SphereFitness(codes, index, Vec3(p[3 * k], p[3 * k + 1], p[3 * k + 2]));
  });
  return Vec3(result.best[0], result.best[1], result.best[2]);
}

}  // namespace

namespace {

struct SphereEdgeFit {
  Vec3 center_H;
  double rms_px = 0.0;
  int edge_points = 0;
  double coverage = 0.0;  // edge points / profile directions, the smaller camera, last round
};

// True when the step from `from` to `to` (both in H) is within the allowed correction:
// max_correction_m across the line of sight (y_H, z_H), three times that along it (x_H),
// where the images constrain a sphere about five times less.
bool WithinCorrection(const Vec3& from, const Vec3& to, double max_m) {
  const Vec3 d = to - from;
  const double q = (d.x() / (3.0 * max_m)) * (d.x() / (3.0 * max_m)) +
                   (d.y() * d.y() + d.z() * d.z()) / (max_m * max_m);
  return q <= 1.0;
}

// Edge search and robust tangent-cone fit of sphere `i`, starting at `start_H`.
std::optional<SphereEdgeFit> FitSphereEdges(const geometry::StereoRig& rig,
                                            const vision::StereoCodes& codes,
                                            const std::array<cv::Mat, 2>* images, int i,
                                            double radius_m, const Vec3& start_H,
                                            const RefineOptions& options) {
  Eigen::VectorXd p(options.fit_radius ? 4 : 3);
  p.head<3>() = start_H;
  if (options.fit_radius) p[3] = 0.0;
  std::vector<EdgeRay> rays;
  std::vector<double> weights;
  double window_scale = options.window_fraction;
  double coverage = 0.0;
  for (int it = 0; it < options.iterations; ++it) {
    const Vec3 before = p.head<3>();
    rays.clear();
    coverage = 1.0;
    const double r_now = options.fit_radius ? radius_m * std::exp(p[3]) : radius_m;
    // Colour edges for this sphere in both cameras, or the mask's in both: where the blend
    // model does not hold in either camera (SilhouetteEdgeStats::ColourModelHolds), both
    // take the mask's, so that the two views' edges are found alike and the disparity keeps
    // no bias from mixing the two kinds of point.
    std::array<std::vector<Vec2>, 2> edges;
    for (bool colour = images != nullptr;; colour = false) {
      bool model_holds = true;
      for (int c = 0; c < 2; ++c) {
        const Side s = geometry::kSides[c];
        const auto& cam = rig.camera(s);
        const Vec3 c_C = rig.C_T_H(s) * Vec3(p.head<3>());
        if (!(c_C.z() > r_now)) return std::nullopt;
        const double r_px = cam.intrinsics().fx * r_now / c_C.z();
        const double window = std::max(options.window_min_px, window_scale * r_px);
        SilhouetteEdgeStats stats;
        edges[c] = FindSilhouetteEdges(cam, codes.code[c], i, c_C, r_now, window, options,
                                       colour ? &(*images)[c] : nullptr, colour ? &stats : nullptr,
                                       options.camera_tone[c]);
        if (static_cast<int>(edges[c].size()) < options.min_edges_per_camera) return std::nullopt;
        model_holds = model_holds && stats.ColourModelHolds(options);
      }
      if (!colour || model_holds) break;
    }
    for (int c = 0; c < 2; ++c) {
      const auto& cam = rig.camera(geometry::kSides[c]);
      coverage = std::min(coverage, static_cast<double>(edges[c].size()) / options.profile_directions);
      for (const Vec2& q : edges[c]) rays.push_back({c, cam.PixelRay(q)});
    }
    window_scale *= 0.5;
    // Huber weights from the residuals at the current estimate (iteratively reweighted
    // across the rounds: the first round starts unweighted).
    std::vector<double> ones(rays.size(), 1.0);
    SphereFit plain{&rig, &rays, &ones, radius_m, options.fit_radius, options.radius_prior_sigma};
    Eigen::VectorXd f(plain.values());
    weights.assign(rays.size(), 1.0);
    if (it > 0) {
      plain(p, f);
      for (std::size_t k = 0; k < rays.size(); ++k) {
        const double a = std::abs(f[k]);
        weights[k] = a <= options.huber_px ? 1.0 : options.huber_px / a;
      }
    }
    SphereFit fit{&rig, &rays, &weights, radius_m, options.fit_radius, options.radius_prior_sigma};
    Eigen::LevenbergMarquardt<SphereFit> lm(fit);
    lm.parameters.maxfev = 50;
    lm.minimize(p);
    if (!p.allFinite() || !WithinCorrection(start_H, p.head<3>(), options.max_correction_m))
      return std::nullopt;
    // Converged: a further round would find the same edges (tracking usually stops here
    // after two rounds; a cold start uses all of them).
    if (it > 0 && (Vec3(p.head<3>()) - before).norm() < options.converged_m) break;
  }
  std::vector<double> ones(rays.size(), 1.0);
  SphereFit plain{&rig, &rays, &ones, radius_m, options.fit_radius, options.radius_prior_sigma};
  Eigen::VectorXd f(plain.values());
  plain(p, f);
  SphereEdgeFit out;
  out.center_H = p.head<3>();
  out.edge_points = static_cast<int>(rays.size());
  out.rms_px = std::sqrt(f.head(rays.size()).squaredNorm() / rays.size());
  out.coverage = coverage;
  return out;
}

}  // namespace

namespace {

// The pose T turned by `phi_rad` about the axis through `pivot_H` along `axis_H` (unit).
Isometry3 TurnAbout(const Isometry3& T, const Vec3& pivot_H, const Vec3& axis_H, double phi_rad) {
  const geometry::Mat3 R = Eigen::AngleAxisd(phi_rad, axis_H).toRotationMatrix();
  return geometry::MakeIsometry(R, pivot_H - R * pivot_H) * T;
}

// The left-out sphere's pixels near where its turned silhouettes can fall, as unit rays in
// each camera: all of them, and those on the mask's boundary (a 4-neighbour without the bit).
struct VisiblePart {
  std::array<std::vector<Vec3>, 2> rays_C, boundary_C;
};

VisiblePart CollectVisiblePart(const geometry::StereoRig& rig, const vision::StereoCodes& codes,
                               int index, double radius_m, const std::vector<Vec3>& centres_H) {
  VisiblePart part;
  const std::uint8_t bit = static_cast<std::uint8_t>(1u << index);
  for (int c = 0; c < 2; ++c) {
    const Side side = geometry::kSides[c];
    const auto& cam = rig.camera(side);
    const cv::Mat& code = codes.code[c];
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (const Vec3& c_H : centres_H) {
      const Vec3 c_C = rig.C_T_H(side) * c_H;
      if (!(c_C.z() > radius_m)) continue;
      const auto q = cam.Project(c_C);
      if (!q) continue;
      const double reach = 1.5 * cam.intrinsics().fx * radius_m / c_C.z() + 2.0;
      x0 = std::min(x0, q->x() - reach);
      x1 = std::max(x1, q->x() + reach);
      y0 = std::min(y0, q->y() - reach);
      y1 = std::max(y1, q->y() + reach);
    }
    const int xa = std::max(0, static_cast<int>(std::floor(x0))), xb = std::min(code.cols - 1, static_cast<int>(std::ceil(x1)));
    const int ya = std::max(0, static_cast<int>(std::floor(y0))), yb = std::min(code.rows - 1, static_cast<int>(std::ceil(y1)));
    for (int y = ya; y <= yb; ++y) {
      const std::uint8_t* row = code.ptr<std::uint8_t>(y);
      for (int x = xa; x <= xb; ++x) {
        if (!(row[x] & bit)) continue;
        const Vec3 ray = cam.PixelRay(Vec2(x, y));
        part.rays_C[c].push_back(ray);
        const bool inner = x > 0 && y > 0 && x + 1 < code.cols && y + 1 < code.rows && (row[x - 1] & bit) &&
                           (row[x + 1] & bit) && (code.ptr<std::uint8_t>(y - 1)[x] & bit) &&
                           (code.ptr<std::uint8_t>(y + 1)[x] & bit);
        if (!inner) part.boundary_C[c].push_back(ray);
      }
    }
  }
  return part;
}

// Completes a two-sphere pose `T` (spheres a, b fitted, `missing` left out) with the turn
// about the pair's axis that the missing sphere's visible part shows: a sphere hidden in
// one image and partly visible in the other, or partly in both. The turn phi moves the
// missing sphere on a circle about the axis at a known depth and image size. Its visible
// pixels must all lie inside its silhouette, and the real part of its outline (where it
// meets the background, not an occluder) must run along the silhouette's edge:
//  1. coarse: over turns in 0.25 degree steps, the turn whose silhouette contains the
//     visible pixels (at most a few outside) and runs along the most boundary pixels;
//  2. fine: sub-pixel edges along the normals of that silhouette; the edge rays on its
//     tangent cone (within huber_px) fit phi by least squares, twice.
// Returns the turn, or empty when the sphere shows too little of its outline.
std::optional<double> TurnFromMissingSphere(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
                                            const vision::StereoCodes& codes,
                                            const std::array<cv::Mat, 2>* images, const Isometry3& T,
                                            const Vec3& pivot_H, const Vec3& axis_H, int missing,
                                            const RefineOptions& options) {
  const double r = marker.spheres[missing].radius_m;
  const Vec3 m_M = marker.spheres[missing].center_M;
  const double max_rad = options.partial_turn_max_deg * M_PI / 180.0;
  auto centre_at = [&](double phi) { return Vec3(TurnAbout(T, pivot_H, axis_H, phi) * m_M); };
  // Signed distance (px) of a ray from the tangent cone of the sphere at c_H: > 0 outside.
  auto residual_px = [&](int c, const Vec3& ray_C, const Vec3& c_H) {
    const Side side = geometry::kSides[c];
    return rig.camera(side).intrinsics().fx *
           geometry::SilhouetteAngularResidual(ray_C, rig.C_T_H(side) * c_H, r);
  };
  std::vector<Vec3> swept;
  for (double phi = -max_rad; phi <= max_rad + 1e-9; phi += max_rad / 8) swept.push_back(centre_at(phi));
  const VisiblePart part = CollectVisiblePart(rig, codes, missing, r, swept);
  // 1. Coarse.
  const double coarse_step = 0.25 * M_PI / 180.0;
  const int coarse_n = static_cast<int>(std::floor(max_rad / coarse_step));
  int best_support = -1, best_lo = 0, best_hi = 0;
  for (int k = -coarse_n; k <= coarse_n; ++k) {
    const Vec3 c_H = centre_at(k * coarse_step);
    int outside = 0, pixels = 0, support = 0;
    for (int c = 0; c < 2; ++c) {
      pixels += static_cast<int>(part.rays_C[c].size());
      for (const Vec3& ray : part.rays_C[c]) outside += residual_px(c, ray, c_H) > 1.0;
      // A boundary pixel's centre lies about half a pixel inside the true outline.
      for (const Vec3& ray : part.boundary_C[c]) support += std::abs(residual_px(c, ray, c_H) + 0.5) <= 1.0;
    }
    if (outside > std::max(3, pixels / 30)) continue;
    if (support > best_support) {
      best_support = support;
      best_lo = best_hi = k;
    } else if (support == best_support && k == best_hi + 1) {
      best_hi = k;
    }
  }
  if (best_support < options.partial_turn_min_edges) return std::nullopt;
  double phi = 0.5 * (best_lo + best_hi) * coarse_step;
  // 2. Fine.
  int on_cone = 0, outside = 0, total = 0;
  for (int it = 0; it < 2; ++it) {
    std::vector<std::pair<int, Vec3>> arc;  // (camera, ray) of the edges on the cone
    const Vec3 c_H = centre_at(phi);
    outside = total = 0;
    for (int c = 0; c < 2; ++c) {
      const Side side = geometry::kSides[c];
      const auto& cam = rig.camera(side);
      const Vec3 c_C = rig.C_T_H(side) * c_H;
      if (!(c_C.z() > r)) return std::nullopt;
      const double window = std::max(options.window_min_px, 0.25 * cam.intrinsics().fx * r / c_C.z());
      for (const Vec2& q : FindSilhouetteEdges(cam, codes.code[c], missing, c_C, r, window, options,
                                               images ? &(*images)[c] : nullptr, nullptr,
                                               options.camera_tone[c])) {
        const Vec3 ray = cam.PixelRay(q);
        const double e = residual_px(c, ray, c_H);
        ++total;
        outside += e > options.huber_px;
        if (std::abs(e) <= options.huber_px) arc.emplace_back(c, ray);
      }
    }
    on_cone = static_cast<int>(arc.size());
    if (on_cone < options.partial_turn_min_edges) return std::nullopt;
    auto sq = [&](double turn) {
      const Vec3 c_t = centre_at(turn);
      double sum = 0.0;
      for (const auto& [c, ray] : arc) {
        const double e = residual_px(c, ray, c_t);
        sum += e * e;
      }
      return sum;
    };
    const double step = 0.01 * M_PI / 180.0, span = 1.0 * M_PI / 180.0;
    double best = phi, best_sq = sq(phi);
    for (double d = -span; d <= span + 1e-12; d += step) {
      const double t = std::clamp(phi + d, -max_rad, max_rad);
      const double v = sq(t);
      if (v < best_sq) {
        best_sq = v;
        best = t;
      }
    }
    const double l0 = sq(best - step), l2 = sq(best + step), den = l0 - 2.0 * best_sq + l2;
    phi = best + (den > 0.0 ? std::clamp(0.5 * step * (l0 - l2) / den, -step, step) : 0.0);
  }
  // Edges well outside the turned silhouette contradict it.
  if (outside > total * options.partial_turn_max_outside_fraction) return std::nullopt;
  return phi;
}

// The marker pose from the refined sphere centres in a RefineResult: from all of them, or
// from all but one (the partial pose, docs/occlusion.md), with the checks that decide which.
class PoseFromCentres {
 public:
  PoseFromCentres(const marker::MarkerModel& marker, const geometry::StereoRig& rig, const vision::StereoCodes& codes,
                  const std::array<cv::Mat, 2>* images, const Isometry3& initial_H_T_M, const RefineOptions& options,
                  bool yaw_only, RefineResult* out)
      : marker_(marker), rig_(rig), codes_(codes), images_(images), initial_H_T_M_(initial_H_T_M),
        options_(options), yaw_only_(yaw_only), out_(*out), n_(marker.size()), all_((1u << n_) - 1u) {}

  // `good` of the n >= 3 spheres were localised (out.sphere_ok).
  void Solve(int good) {
    RefineResult& out = out_;
    if (good == n_) {
      out.H_T_M = FitMarkerPose(marker_, out.centers_H, yaw_only_);
      out.fit_rms_m = FitRms(out.H_T_M, all_);
      if (out.fit_rms_m <= options_.max_fit_rms_m) {
        out.spheres_used = all_;
        out.ok = true;
        if (options_.partial_pose) TurnByWeakSphere();
        return;
      }
      out.why_failed = "refined centres do not fit the marker geometry";
    } else {
      out.why_failed = "a sphere could not be localised";
    }
    if (!options_.partial_pose || good < n_ - 1) return;
    PartialPose(good);
  }

 private:
  // RMS distance of the used centres from the fitted marker's (m).
  double FitRms(const Isometry3& T, std::uint32_t used) const {
    double sq = 0.0;
    int k = 0;
    for (int i = 0; i < n_; ++i) {
      if (!(used & (1u << i))) continue;
      sq += (T * marker_.spheres[i].center_M - out_.centers_H[i]).squaredNorm();
      ++k;
    }
    return k ? std::sqrt(sq / k) : 0.0;
  }

  // A sphere's image radius, the larger of the two cameras' (px).
  double RadiusPx(int i) const {
    double r_px = 0.0;
    for (const geometry::Side s : {geometry::Side::kLeft, geometry::Side::kRight}) {
      const double z = (rig_.C_T_H(s) * out_.centers_H[i]).z();
      if (z > 0.0) r_px = std::max(r_px, rig_.camera(s).intrinsics().fx * marker_.spheres[i].radius_m / z);
    }
    return r_px;
  }

  // A sphere the partial pose may rest on must be clearly seen.
  bool Strong(int i) const {
    return out_.sphere_ok[i] && out_.coverage[i] >= options_.partial_min_coverage &&
           out_.rms_px[i] <= std::max(options_.partial_max_rms_px, options_.partial_max_rms_frac * RadiusPx(i));
  }

  // The pose from all spheres but `m`, and its error measure (pair distance error, or
  // subset fit RMS), when the others are strong and consistent with the marker.
  std::optional<std::pair<Isometry3, double>> PartialWithout(int m) const {
    const std::uint32_t used = all_ & ~(1u << m);
    for (int i = 0; i < n_; ++i)
      if (i != m && !Strong(i)) return std::nullopt;
    double err = 0.0;
    if (n_ - 1 == 2) {
      const int a = m == 0 ? 1 : 0, b = m == 2 ? 1 : 2;
      const double model = (marker_.spheres[a].center_M - marker_.spheres[b].center_M).norm();
      err = std::abs((out_.centers_H[a] - out_.centers_H[b]).norm() - model);
      if (err > options_.partial_pair_tol_m) return std::nullopt;
      // A level marker (roll = pitch = 0) keeps each axis's elevation; two spheres whose
      // axis is tilted away from the model's are not the marker's pair (e.g. two
      // distractors) or the level prior would be wrong for them.
      const Vec3 u = (marker_.spheres[b].center_M - marker_.spheres[a].center_M).normalized();
      const Vec3 h = (out_.centers_H[b] - out_.centers_H[a]).normalized();
      const double tilt = std::abs(std::asin(std::clamp(h.z(), -1.0, 1.0)) -
                                   std::asin(std::clamp(u.z(), -1.0, 1.0)));
      if (tilt > options_.partial_max_tilt_deg * M_PI / 180.0) return std::nullopt;
    }
    const Isometry3 T = FitMarkerPoseSubset(marker_, out_.centers_H, used, yaw_only_, options_.partial_roll,
                                            initial_H_T_M_.linear());
    const double rms = FitRms(T, used);
    if (n_ - 1 > 2) {
      err = rms;
      if (err > options_.max_fit_rms_m) return std::nullopt;
    } else if (yaw_only_ && rms > options_.max_fit_rms_m) {
      return std::nullopt;  // the pair's axis is not level enough for a yaw-only marker
    }
    return std::make_pair(T, err);
  }

  // The two-sphere pose without `m`, turned by m's visible outline (empty if it shows too little).
  std::optional<Isometry3> TurnedWithout(int m, const Isometry3& T) const {
    if (n_ - 1 != 2 || yaw_only_ || !options_.partial_turn_from_missing) return std::nullopt;
    const int a = m == 0 ? 1 : 0, b = m == 2 ? 1 : 2;
    const Vec3 pivot = 0.5 * (out_.centers_H[a] + out_.centers_H[b]);
    const Vec3 axis = (out_.centers_H[b] - out_.centers_H[a]).normalized();
    const auto phi = TurnFromMissingSphere(rig_, marker_, codes_, images_, T, pivot, axis, m, options_);
    if (!phi) return std::nullopt;
    return TurnAbout(T, pivot, axis, *phi);
  }

  void TakePartial(int m, const Isometry3& T_pair, const std::optional<Isometry3>& turned) {
    out_.H_T_M = turned ? *turned : T_pair;
    out_.turn_from_missing = turned.has_value();
    out_.missing = m;
    out_.spheres_used = all_ & ~(1u << m);
    out_.fit_rms_m = FitRms(T_pair, out_.spheres_used);
    out_.why_failed.clear();
    out_.ok = true;
  }

  // One sphere seen poorly (an occluder over part of it: its edge fit follows the
  // occluder's border) beside two clearly seen ones: its centre would set the turn about
  // the other two's axis. Its outline, taken occlusion-aware, sets it instead.
  void TurnByWeakSphere() {
    int weak = -1, weak_count = 0;
    for (int i = 0; i < n_; ++i)
      if (!Strong(i)) {
        weak = i;
        ++weak_count;
      }
    if (weak_count != 1) return;
    if (const auto pair = PartialWithout(weak)) {
      if (const auto turned = TurnedWithout(weak, pair->first)) TakePartial(weak, pair->first, turned);
    }
  }

  // All spheres but one: the one not localised, or, when all were, each in turn (the
  // one whose centre does not fit the others).
  void PartialPose(int good) {
    int best_missing = -1;
    double best_err = 0.0;
    Isometry3 best_T = Isometry3::Identity();
    for (int m = 0; m < n_; ++m) {
      if (good < n_ && out_.sphere_ok[m]) continue;  // the one not localised is left out
      const auto cand = PartialWithout(m);
      if (!cand) continue;
      if (best_missing < 0 || cand->second < best_err) {
        best_missing = m;
        best_err = cand->second;
        best_T = cand->first;
      }
    }
    if (best_missing < 0) {
      out_.why_failed += "; no partial pose from the others";
      return;
    }
    TakePartial(best_missing, best_T, TurnedWithout(best_missing, best_T));
  }

  const marker::MarkerModel& marker_;
  const geometry::StereoRig& rig_;
  const vision::StereoCodes& codes_;
  const std::array<cv::Mat, 2>* images_;
  const Isometry3& initial_H_T_M_;
  const RefineOptions& options_;
  const bool yaw_only_;
  RefineResult& out_;
  const int n_;
  const std::uint32_t all_;  // every sphere's bit
};

// Whether each camera's codes have the size of its rig (the edges' and the fitness's).
bool CodesFitRigs(const vision::StereoCodes& codes, const geometry::StereoRig& rig,
                  const vision::StereoCodes& fitness_codes, const geometry::StereoRig& scored) {
  for (int c = 0; c < 2; ++c) {
    const cv::Mat& a = codes.code[c];
    const cv::Mat& b = fitness_codes.code[c];
    if (a.empty() || a.type() != CV_8UC1 || a.cols != rig.width() || a.rows != rig.height() || b.empty() ||
        b.type() != CV_8UC1 || b.cols != scored.width() || b.rows != scored.height())
      return false;
  }
  return true;
}

}  // namespace

RefineResult RefinePose(const FitnessFunction& fitness, const vision::StereoCodes& codes,
                        const Isometry3& initial_H_T_M, const RefineOptions& options,
                        bool yaw_only, const std::array<cv::Mat, 2>* images) {
  return RefinePose(fitness, codes, fitness.rig(), codes, initial_H_T_M, options, yaw_only, images);
}

RefineResult RefinePose(const FitnessFunction& fitness, const vision::StereoCodes& fitness_codes,
                        const geometry::StereoRig& rig, const vision::StereoCodes& codes,
                        const Isometry3& initial_H_T_M, const RefineOptions& options,
                        bool yaw_only, const std::array<cv::Mat, 2>* images) {
  const marker::MarkerModel& marker = fitness.marker();
  RefineResult out;
  const int n = marker.size();
  out.centers_H.resize(n);
  out.sphere_ok.assign(n, false);
  out.edge_points.assign(n, 0);
  out.rms_px.assign(n, 0.0);
  out.acquired.assign(n, false);
  if (!CodesFitRigs(codes, rig, fitness_codes, fitness.rig())) {
    out.why_failed = "colour codes do not match the rig";
    return out;
  }
  out.coverage.assign(n, 0.0);
  int good = 0;
  for (int i = 0; i < n; ++i) {
    const double r = marker.spheres[i].radius_m;
    const Vec3 predicted_H = initial_H_T_M * marker.spheres[i].center_M;
    std::optional<SphereEdgeFit> fit;
    // A sphere that already scores well is fitted from the GA's prediction; otherwise,
    // or when that fit fails, it is first acquired by its own local search.
    if (fitness.SphereFitness(fitness_codes, i, predicted_H) >= options.acquire_below)
      fit = FitSphereEdges(rig, codes, images, i, r, predicted_H, options);
    if (!fit) {
      out.acquired[i] = true;
      const Vec3 acquired_H = AcquireSphere(fitness, fitness_codes, i, predicted_H, options);
      fit = FitSphereEdges(rig, codes, images, i, r, acquired_H, options);
    }
    if (!fit) continue;
    out.rms_px[i] = fit->rms_px;
    out.edge_points[i] = fit->edge_points;
    out.coverage[i] = fit->coverage;
    out.centers_H[i] = fit->center_H;
    out.sphere_ok[i] = true;
    ++good;
  }
  if (n < 3) {
    out.why_failed = "fewer than 3 spheres";
    return out;
  }
  PoseFromCentres(marker, rig, codes, images, initial_H_T_M, options, yaw_only, &out).Solve(good);
  return out;
}

}  // namespace stereodock::estimation
