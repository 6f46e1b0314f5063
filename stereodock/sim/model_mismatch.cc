// The estimator's perturbed copies of the rig and the marker (model mismatch).
#include "stereodock/sim/model_mismatch.h"

#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

namespace stereodock::sim {

using geometry::Mat3;
using geometry::Vec2;
using geometry::Vec3;

namespace {

constexpr double kDeg = M_PI / 180.0;

// Reader ranges (docs/scenarios.md "mismatch"), the same in IsValid.
constexpr double kMaxFocalRel = 0.10;
constexpr double kMaxPrincipalPx = 50.0;
constexpr double kMaxBaselineM = 0.05;
constexpr double kMaxRotationRad = 5.0 * kDeg;
constexpr double kMaxCenterM = 0.01;
constexpr double kMaxRadiusM = 0.01;
constexpr double kMinRadiusM = 0.002;
constexpr double kMaxHueDeg = 90.0;

bool Fail(std::string* field, std::string* why, const std::string& f, const std::string& w) {
  if (field) *field = f;
  if (why) *why = w;
  return false;
}

bool Within(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

std::string Range(double lo, double hi) {
  std::ostringstream os;
  os << "must be in " << lo << ".." << hi;
  return os.str();
}

}  // namespace

bool CalibrationMismatch::IsZero() const {
  return focal_error_rel == 0.0 && focal_error_left_rel == 0.0 && focal_error_right_rel == 0.0 &&
         principal_point_error_left_px.isZero(0.0) && principal_point_error_right_px.isZero(0.0) &&
         baseline_error_m == 0.0 && rotation_error_rad == 0.0 && distortion_ignored_fraction == 0.0;
}

bool CalibrationMismatch::IsValid(std::string* field, std::string* why) const {
  const std::pair<const char*, double> focal[] = {{"focal_error_pct", focal_error_rel},
                                                  {"focal_error_left_pct", focal_error_left_rel},
                                                  {"focal_error_right_pct", focal_error_right_rel}};
  for (const auto& [name, v] : focal)
    if (!Within(v, -kMaxFocalRel, kMaxFocalRel)) return Fail(field, why, name, Range(-100 * kMaxFocalRel, 100 * kMaxFocalRel));
  const std::pair<const char*, Vec2> pp[] = {{"principal_point_error_left_px", principal_point_error_left_px},
                                             {"principal_point_error_right_px", principal_point_error_right_px}};
  for (const auto& [name, v] : pp)
    if (!Within(v.x(), -kMaxPrincipalPx, kMaxPrincipalPx) || !Within(v.y(), -kMaxPrincipalPx, kMaxPrincipalPx))
      return Fail(field, why, name, "both components " + Range(-kMaxPrincipalPx, kMaxPrincipalPx));
  if (!Within(baseline_error_m, -kMaxBaselineM, kMaxBaselineM))
    return Fail(field, why, "baseline_error_m", Range(-kMaxBaselineM, kMaxBaselineM));
  if (!Within(rotation_error_rad, -kMaxRotationRad, kMaxRotationRad))
    return Fail(field, why, "rotation_error_deg", Range(-kMaxRotationRad / kDeg, kMaxRotationRad / kDeg));
  if (!Within(distortion_ignored_fraction, 0.0, 1.0)) return Fail(field, why, "distortion_ignored_fraction", Range(0, 1));
  return true;
}

bool CalibrationMismatch::FitsRig(const geometry::StereoRig& truth, std::string* field, std::string* why) const {
  const double b = truth.baseline_m();
  if (!(b + baseline_error_m > 0.25 * b)) {
    std::ostringstream os;
    os << "a baseline error of " << baseline_error_m << " m leaves " << b + baseline_error_m << " m of the rig's "
       << b << " m: the estimator's baseline must stay above a quarter of the true one";
    return Fail(field, why, "baseline_error_m", os.str());
  }
  return true;
}

geometry::StereoRig EstimatorRig(const geometry::StereoRig& truth, const CalibrationMismatch& m) {
  if (m.IsZero()) return truth;
  std::string field, why;
  if (!m.IsValid(&field, &why) || !m.FitsRig(truth, &field, &why))
    throw std::invalid_argument("mismatch.calibration." + field + ": " + why);
  geometry::CameraIntrinsics k[2] = {truth.camera(geometry::Side::kLeft).intrinsics(),
                                     truth.camera(geometry::Side::kRight).intrinsics()};
  const double focal[2] = {m.focal_error_rel + m.focal_error_left_rel, m.focal_error_rel + m.focal_error_right_rel};
  const Vec2 pp[2] = {m.principal_point_error_left_px, m.principal_point_error_right_px};
  for (int c = 0; c < 2; ++c) {
    // Each change only when asked for, so that an untouched value stays bit-identical.
    if (focal[c] != 0.0) {
      k[c].fx *= 1.0 + focal[c];
      k[c].fy *= 1.0 + focal[c];
    }
    k[c].cx += pp[c].x();
    k[c].cy += pp[c].y();
    if (m.distortion_ignored_fraction != 0.0)
      for (double& d : k[c].distortion) d *= 1.0 - m.distortion_ignored_fraction;
  }
  Mat3 R = truth.R_R_L();
  Vec3 T = truth.t_R_L();
  if (m.rotation_error_rad != 0.0) {
    // The right camera turned about its own y axis through its centre: X_R = Ry X_R', so
    // X_R' = Ryᵀ (R X_L + T); its centre −Rᵀ T is unchanged.
    const Mat3 Ry_t = Eigen::AngleAxisd(m.rotation_error_rad, Vec3::UnitY()).toRotationMatrix().transpose();
    R = Ry_t * R;
    T = Ry_t * T;
  }
  if (m.baseline_error_m != 0.0) T *= 1.0 + m.baseline_error_m / T.norm();
  return geometry::StereoRig(k[0], k[1], R, T);
}

bool MarkerMismatch::IsZero() const {
  bool offsets = false;
  for (const auto& o : sphere_center_offsets) offsets |= !o.offset_M.isZero(0.0);
  return sphere_center_error_m == 0.0 && !offsets && sphere_radius_error_m == 0.0 && sphere_hue_error_deg == 0.0;
}

bool MarkerMismatch::IsValid(const marker::MarkerModel& truth, std::string* field, std::string* why) const {
  if (!Within(sphere_center_error_m, 0.0, kMaxCenterM)) return Fail(field, why, "sphere_center_error_m", Range(0, kMaxCenterM));
  for (std::size_t i = 0; i < sphere_center_offsets.size(); ++i) {
    const auto& o = sphere_center_offsets[i];
    const std::string f = "sphere_center_offsets[" + std::to_string(i) + "]";
    bool known = false;
    std::string names;
    for (const auto& sp : truth.spheres) {
      known |= sp.name == o.sphere;
      names += (names.empty() ? "" : ", ") + sp.name;
    }
    if (!known) return Fail(field, why, f + ".sphere", "no marker sphere is named '" + o.sphere + "' (expected one of: " + names + ")");
    for (std::size_t j = i + 1; j < sphere_center_offsets.size(); ++j)
      if (sphere_center_offsets[j].sphere == o.sphere)
        return Fail(field, why, "sphere_center_offsets[" + std::to_string(j) + "].sphere", "sphere '" + o.sphere + "' given twice");
    for (int k = 0; k < 3; ++k)
      if (!Within(o.offset_M[k], -kMaxCenterM, kMaxCenterM))
        return Fail(field, why, f + ".offset_m", "each component " + Range(-kMaxCenterM, kMaxCenterM));
  }
  if (!Within(sphere_radius_error_m, -kMaxRadiusM, kMaxRadiusM))
    return Fail(field, why, "sphere_radius_error_m", Range(-kMaxRadiusM, kMaxRadiusM));
  for (const auto& sp : truth.spheres)
    if (sp.radius_m + sphere_radius_error_m < kMinRadiusM) {
      std::ostringstream os;
      os << "leaves sphere '" << sp.name << "' (radius " << sp.radius_m << " m) with " << sp.radius_m + sphere_radius_error_m
         << " m; the estimator's radii must stay at least " << kMinRadiusM << " m";
      return Fail(field, why, "sphere_radius_error_m", os.str());
    }
  if (!Within(sphere_hue_error_deg, -kMaxHueDeg, kMaxHueDeg))
    return Fail(field, why, "sphere_hue_error_deg", Range(-kMaxHueDeg, kMaxHueDeg));
  return true;
}

marker::MarkerModel EstimatorMarker(const marker::MarkerModel& truth, const MarkerMismatch& m, std::uint64_t run_seed) {
  if (m.IsZero()) return truth;
  std::string field, why;
  if (!m.IsValid(truth, &field, &why)) throw std::invalid_argument("mismatch.marker." + field + ": " + why);
  marker::MarkerModel out = truth;
  std::mt19937_64 rng(m.seed.value_or(run_seed) * 0x9E3779B97F4A7C15ull + 0x4D15u);
  std::normal_distribution<double> n(0.0, 1.0);
  for (auto& sp : out.spheres) {
    if (m.sphere_center_error_m > 0.0) {
      // A direction uniform on the unit sphere: a normalised standard normal vector.
      Vec3 d;
      do {
        // One draw at a time, z first (as GCC evaluated the former one-expression draw on
        // x86-64; a call's argument order is unspecified, and aarch64 evaluates it the other way).
        const double z = n(rng), y = n(rng), x = n(rng);
        d = Vec3(x, y, z);
      } while (d.norm() < 1e-9);
      sp.center_M += m.sphere_center_error_m * d.normalized();
    }
    for (const auto& o : m.sphere_center_offsets)
      if (o.sphere == sp.name) sp.center_M += o.offset_M;
    sp.radius_m += m.sphere_radius_error_m;
    if (m.sphere_hue_error_deg != 0.0) sp.hue_deg = std::fmod(std::fmod(sp.hue_deg + m.sphere_hue_error_deg, 360.0) + 360.0, 360.0);
  }
  return out;
}

geometry::Isometry3 EstimatorFrame_T_H(const geometry::StereoRig& truth, const geometry::StereoRig& estimator) {
  return estimator.H_T_C(geometry::Side::kLeft) * truth.C_T_H(geometry::Side::kLeft);
}

}  // namespace stereodock::sim
