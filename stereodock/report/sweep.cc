// Robustness sweep: config, poses, image disturbances, cell evaluation, CSV and markdown.
#include "stereodock/report/sweep.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "stereodock/common/errors.h"
#include "stereodock/geometry/sphere_silhouette.h"
#include "stereodock/io/file_util.h"
#include "stereodock/io/yaml_overrides.h"
#include "stereodock/io/yaml_reader.h"
#include "stereodock/marker/marker_view.h"
#include "stereodock/render/occluder_placement.h"
#include "stereodock/report/number_format.h"
#include "stereodock/report/sweep_fidelity.h"
#include "stereodock/report/mismatch_prediction.h"

namespace stereodock::report {

using geometry::Isometry3;
using geometry::Vec3;

namespace {

constexpr double kDegToRad = M_PI / 180.0;

struct KindInfo {
  DisturbanceKind kind;
  const char* name;
  double lo, hi;   // accepted severities
  bool integer;    // severities must be whole numbers
};
const std::vector<KindInfo>& Kinds() {
  static const std::vector<KindInfo> k = {
      {DisturbanceKind::kClean, "clean", 0, 0, false},
      {DisturbanceKind::kBubbles, "bubbles", 0, 1000, true},
      {DisturbanceKind::kOcclusion, "occlusion", 0, 1, false},
      {DisturbanceKind::kTurbidity, "turbidity", 0, 1, false},
      {DisturbanceKind::kLight, "light", 0.01, 10, false},
      {DisturbanceKind::kLed, "led", 0, 20, false},
      {DisturbanceKind::kNoise, "noise", 0, 100, false},
      {DisturbanceKind::kSaltPepper, "salt_pepper", 0, 1, false},
      {DisturbanceKind::kDistractors, "distractors", 0, 24, true},
      {DisturbanceKind::kMotionBlur, "motion_blur", 1, 101, true},
      {DisturbanceKind::kNoMarkerAway, "no_marker_away", 0, 24, true},
      {DisturbanceKind::kNoMarkerFar, "no_marker_far", 0, 24, true},
      {DisturbanceKind::kKeyLight, "key_light", 0, 0.98, false},
      {DisturbanceKind::kShadows, "shadows", 0, 0.98, false},
      {DisturbanceKind::kHardShadows, "hard_shadows", 0, 0.98, false},
      {DisturbanceKind::kArmGrey, "arm_grey", 0, 1, false},
      {DisturbanceKind::kWhitePlate, "white_plate", 0, 1, false},
      {DisturbanceKind::kPalePool, "pale_pool", 0, 1, false},
      {DisturbanceKind::kSpherePx, "sphere_px", 2, 60, false},
      {DisturbanceKind::kGamma, "gamma", 0.2, 5, false},
      {DisturbanceKind::kGammaRight, "gamma_right", 0.2, 5, false},
      {DisturbanceKind::kWhiteBalanceRight, "white_balance_right", -0.5, 0.5, false},
      {DisturbanceKind::kMismatchFocal, "mismatch_focal", -10, 10, false},
      {DisturbanceKind::kMismatchPrincipalPoint, "mismatch_principal_point", -50, 50, false},
      {DisturbanceKind::kMismatchBaseline, "mismatch_baseline", -50, 50, false},
      {DisturbanceKind::kMismatchRotation, "mismatch_rotation", -5, 5, false},
      {DisturbanceKind::kMismatchDistortion, "mismatch_distortion", 0, 1, false},
      {DisturbanceKind::kMismatchSphereCenter, "mismatch_sphere_center", 0, 10, false},
      {DisturbanceKind::kMismatchSphereRadius, "mismatch_sphere_radius", -10, 10, false},
      {DisturbanceKind::kMismatchSphereHue, "mismatch_sphere_hue", -90, 90, false},
  };
  return k;
}
const KindInfo& Info(DisturbanceKind kind) {
  for (const auto& k : Kinds())
    if (k.kind == kind) return k;
  return Kinds().front();
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - (q > 0 ? 1 : 0);
  return v[std::min(k, v.size() - 1)];
}


// Distance from point p to the segment [a, b].
double PointSegmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(1e-12, ab.squaredNorm()), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

// True when the segment [a, b] passes through the axis-aligned box [lo, hi] (slab test).
bool SegmentHitsBox(const Vec3& a, const Vec3& b, const Vec3& lo, const Vec3& hi) {
  double t0 = 0.0, t1 = 1.0;
  const Vec3 d = b - a;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - a[k]) / d[k], tb = (hi[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

// True when no marker sphere is hidden, even in part, from either camera by the docking
// block (grown by 5 mm) or the vehicle's rod (radius + 5 mm): lines of sight to the centre
// and to 8 points on the rim of each sphere's silhouette are tested. Poses seen from the
// side otherwise have the block in front of the blue sphere, and the rod enters the right
// camera's view: the sweep measures the disturbances, not these.
bool SpheresUnobstructed(const geometry::StereoRig& rig, const world::World& world, const Isometry3& H_T_M) {
  const auto& st = world.station;
  const Vec3 lo(st.face_x_m - 0.005, st.block_y_min_m - 0.005, st.block_z_min_m - 0.005);
  const Vec3 hi(st.back_x_m + 0.005, st.block_y_max_m + 0.005, st.block_z_max_m + 0.005);
  const Isometry3 M_T_H = H_T_M.inverse();
  const double rod_clear = world.vehicle.rod_radius_m + 0.005;
  for (geometry::Side s : geometry::kSides) {
    const Vec3 eye_H = rig.H_T_C(s).translation();
    for (const auto& sp : world.marker.spheres) {
      const Vec3 c_H = H_T_M * sp.center_M;
      const Vec3 u = (c_H - eye_H).normalized();
      const Vec3 e1 = u.unitOrthogonal(), e2 = u.cross(e1);
      for (int j = 0; j <= 8; ++j) {
        const double phi = 2.0 * M_PI * j / 8.0;
        const Vec3 p_H = j == 8 ? c_H : Vec3(c_H + sp.radius_m * (std::cos(phi) * e1 + std::sin(phi) * e2));
        if (SegmentHitsBox(M_T_H * eye_H, M_T_H * p_H, lo, hi)) return false;
        for (int k = 1; k < 40; ++k) {
          const Vec3 q = eye_H + (p_H - eye_H) * (k / 40.0);
          if (PointSegmentDistance(q, world.vehicle.rod_base_H, world.vehicle.rod_tip_H) < rod_clear) return false;
        }
      }
    }
  }
  return true;
}

std::vector<Vec3> EyesH(const geometry::StereoRig& rig) {
  return {rig.H_T_C(geometry::Side::kLeft).translation(), rig.H_T_C(geometry::Side::kRight).translation()};
}

// Bubbles for one frame: spheres of radius 2-5 mm between the cameras and the marker, on
// random lines of sight from the rig's centre to a point near the marker (within 0.11 m of
// its origin in y and z), so that the count sets the density in front of the marker.
std::vector<render::Bubble> MakeBubbles(int count, const Isometry3& H_T_M, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<render::Bubble> out;
  const Vec3 m = H_T_M.translation();
  for (int k = 0; k < count; ++k) {
    // One draw at a time, z first, as GCC evaluated the former one-expression draw on x86-64;
    // a call's argument order is unspecified and aarch64 evaluates it the other way.
    const double dz = u(rng), dy = u(rng);
    const Vec3 target = m + Vec3(0.0, 0.22 * (dy - 0.5), 0.22 * (dz - 0.5));
    const double x = 0.08 + (m.x() - 0.14) * u(rng);
    render::Bubble b;
    b.center_H = target * (x / target.x());
    b.radius_m = 0.002 + 0.003 * u(rng);
    out.push_back(b);
  }
  return out;
}

// Coloured spheres of the marker's size and look, cycling through the sphere hues, placed
// in front of the cameras (x 0.25 m .. x_max in H) with their centres at least 40 px inside
// both images and their angular discs at least 1.5 discs away from every marker sphere and
// from each other (so they never hide the marker). Returned in H.
std::vector<render::Occluder> MakeDistractorsH(int count, const geometry::StereoRig& rig,
                                               const marker::MarkerModel& marker,
                                               const render::AppearanceOptions& look,
                                               const Isometry3* H_T_M, double x_max_m,
                                               std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<render::Occluder> out;
  const std::vector<Vec3> eyes = EyesH(rig);
  std::vector<std::pair<Vec3, double>> taken;  // centre in H, radius
  if (H_T_M)
    for (const auto& sp : marker.spheres) taken.emplace_back(*H_T_M * sp.center_M, sp.radius_m);
  const double r = marker.spheres.empty() ? 0.02 : marker.spheres[0].radius_m;
  for (int k = 0; k < count; ++k) {
    const auto& sp = marker.spheres[static_cast<std::size_t>(k) % marker.spheres.size()];
    for (int attempt = 0; attempt < 2000; ++attempt) {
      const double x = 0.25 + std::max(0.05, x_max_m - 0.25) * u(rng);
      const double uz = u(rng), uy = u(rng);  // one at a time, z first (as above)
      const Vec3 p(x, x * 0.75 * (2 * uy - 1), x * 0.55 * (2 * uz - 1));
      bool ok = true;
      for (geometry::Side s : geometry::kSides) {
        const auto px = rig.Project(s, p);
        ok &= px && px->x() > 40 && px->y() > 40 && px->x() < rig.width() - 41 && px->y() < rig.height() - 41;
      }
      for (const auto& [c, rc] : taken)
        for (const Vec3& e : eyes) {
          const double a = std::asin(std::min(1.0, rc / (c - e).norm())), b = std::asin(r / (p - e).norm());
          const double th = std::acos(std::clamp((c - e).normalized().dot((p - e).normalized()), -1.0, 1.0));
          ok &= th > 1.5 * (a + b);
        }
      if (!ok) continue;
      render::Occluder o;
      o.center_W = p;  // in H here; the caller moves it into W
      o.radius_m = r;
      o.bgr = render::HsvToBgr(sp.hue_deg, look.sphere_saturation, look.sphere_value) / 255.0;
      out.push_back(o);
      taken.emplace_back(p, r);
      break;
    }
  }
  return out;
}

}  // namespace

const char* DisturbanceKindName(DisturbanceKind kind) { return Info(kind).name; }

bool IsNoMarker(DisturbanceKind kind) {
  return kind == DisturbanceKind::kNoMarkerAway || kind == DisturbanceKind::kNoMarkerFar;
}

bool IsMismatch(DisturbanceKind kind) {
  switch (kind) {
    case DisturbanceKind::kMismatchFocal:
    case DisturbanceKind::kMismatchPrincipalPoint:
    case DisturbanceKind::kMismatchBaseline:
    case DisturbanceKind::kMismatchRotation:
    case DisturbanceKind::kMismatchDistortion:
    case DisturbanceKind::kMismatchSphereCenter:
    case DisturbanceKind::kMismatchSphereRadius:
    case DisturbanceKind::kMismatchSphereHue: return true;
    default: return false;
  }
}

sim::ModelMismatch MismatchFor(const DisturbanceSpec& spec, double severity, std::uint64_t marker_seed) {
  sim::ModelMismatch m;
  auto& cal = m.calibration;
  const bool left = spec.camera != "right", right = spec.camera != "left";
  switch (spec.kind) {
    case DisturbanceKind::kMismatchFocal:
      if (left && right) cal.focal_error_rel = 0.01 * severity;
      else if (left) cal.focal_error_left_rel = 0.01 * severity;
      else cal.focal_error_right_rel = 0.01 * severity;
      break;
    case DisturbanceKind::kMismatchPrincipalPoint:
      if (left) cal.principal_point_error_left_px.x() = severity;
      if (right) cal.principal_point_error_right_px.x() = severity;
      break;
    case DisturbanceKind::kMismatchBaseline: cal.baseline_error_m = 1e-3 * severity; break;
    case DisturbanceKind::kMismatchRotation: cal.rotation_error_rad = severity * kDegToRad; break;
    case DisturbanceKind::kMismatchDistortion: cal.distortion_ignored_fraction = severity; break;
    case DisturbanceKind::kMismatchSphereCenter: m.marker.sphere_center_error_m = 1e-3 * severity; break;
    case DisturbanceKind::kMismatchSphereRadius: m.marker.sphere_radius_error_m = 1e-3 * severity; break;
    case DisturbanceKind::kMismatchSphereHue: m.marker.sphere_hue_error_deg = severity; break;
    default: break;
  }
  m.marker.seed = marker_seed;
  return m;
}

bool SweepConfig::IsValid(std::string* field, std::string* why) const {
  auto fail = [&](const std::string& f, const std::string& w) {
    if (field) *field = f;
    if (why) *why = w;
    return false;
  };
  if (poses < 1 || poses > 100000) return fail("poses", "must be in 1..100000");
  if (frames < 1 || frames > 1000) return fail("frames", "must be in 1..1000");
  if (generations < 1 || generations > 100000) return fail("generations", "must be in 1..100000");
  if (!(marker_min_m >= 0.25 && marker_max_m <= 1.0 && marker_min_m < marker_max_m))
    return fail("marker_distance_m", "must be [min, max] with 0.25 <= min < max <= 1.0");
  if (!(yaw_abs_deg >= 0 && yaw_abs_deg <= 17)) return fail("yaw_abs_deg", "must be in 0..17");
  if (!(roll_pitch_abs_deg >= 0 && roll_pitch_abs_deg <= 10)) return fail("roll_pitch_abs_deg", "must be in 0..10");
  if (!(false_lock_mm > 0)) return fail("false_lock_mm", "must be > 0");
  if (rmga_unconfirmed_threshold > 1.0) return fail("rmga_unconfirmed_threshold", "must be in 0..1");
  if (estimators.empty()) return fail("estimators", "must name at least one estimator");
  if (disturbances.empty()) return fail("disturbances", "must list at least one disturbance");
  std::set<std::string> names;
  for (std::size_t i = 0; i < disturbances.size(); ++i) {
    const auto& d = disturbances[i];
    const std::string f = "disturbances[" + std::to_string(i) + "]";
    if (!names.insert(d.name).second) return fail(f + ".name", "duplicate name '" + d.name + "'");
    if (d.severities.empty()) return fail(f + ".severities", "must not be empty");
    const KindInfo& k = Info(d.kind);
    for (std::size_t j = 0; j < d.severities.size(); ++j) {
      const double s = d.severities[j];
      const std::string g = f + ".severities[" + std::to_string(j) + "]";
      if (!(s >= k.lo && s <= k.hi))
        return fail(g, "must be in " + io::FormatDouble(k.lo) + ".." + io::FormatDouble(k.hi) + " for " + k.name);
      if (k.integer && s != std::floor(s)) return fail(g, std::string("must be a whole number for ") + k.name);
    }
  }
  return true;
}

namespace {
// The sweep's mismatched marker for a pose: the sphere-centre directions differ per pose.
std::uint64_t MarkerSeed(const SweepConfig& c, int pose) {
  return c.seed * 1000003ull + static_cast<std::uint64_t>(pose) * 104729ull + 5ull;
}
}  // namespace

void CheckSweepFitsRig(const SweepConfig& config, const geometry::StereoRig& rig, const std::string& source) {
  for (std::size_t i = 0; i < config.disturbances.size(); ++i) {
    const auto& d = config.disturbances[i];
    if (!IsMismatch(d.kind)) continue;
    const std::string f = "disturbances[" + std::to_string(i) + "]";
    bool distorted = false;
    for (const auto side : geometry::kSides)
      for (double k : rig.camera(side).intrinsics().distortion) distorted |= k != 0.0;
    if (d.kind == DisturbanceKind::kMismatchDistortion && !distorted)
      throw InputError(source, f + ".kind", "mismatch_distortion needs a rig with lens distortion: name one with `calibration`");
    for (std::size_t j = 0; j < d.severities.size(); ++j) {
      std::string field, why;
      if (!MismatchFor(d, d.severities[j]).calibration.FitsRig(rig, &field, &why))
        throw InputError(source, f + ".severities[" + std::to_string(j) + "]", why);
    }
  }
}

namespace {

// The sweep file's map `root`, read with `r` (ParseSweepConfig).
SweepConfig ReadSweepTree(const io::YamlReader& r, const YAML::Node& root, const marker::MarkerModel& marker) {
  r.CheckKeys(root, "", {"seed", "poses", "frames", "generations", "marker_distance_m", "yaw_abs_deg",
                         "roll_pitch_abs_deg", "false_lock_mm", "rmga_unconfirmed_threshold", "rmga_partial_pose", "estimators",
                         "disturbances", "calibration", "docs"});
  SweepConfig c;
  auto integer = [&](const YAML::Node& n, const std::string& f, long long lo, long long hi) {
    const long long v = r.Integer(n, f);
    if (v < lo || v > hi) r.Fail(f, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + io::YamlReader::LineOf(n));
    return v;
  };
  r.Maybe(root, "seed", "", &c.seed, [&](const YAML::Node& n, const std::string& f) {
    return static_cast<std::uint64_t>(integer(n, f, 0, 1LL << 62));
  });
  r.Maybe(root, "poses", "", &c.poses, [&](const YAML::Node& n, const std::string& f) {
    return static_cast<int>(integer(n, f, 1, 100000));
  });
  r.Maybe(root, "frames", "", &c.frames, [&](const YAML::Node& n, const std::string& f) {
    return static_cast<int>(integer(n, f, 1, 1000));
  });
  r.Maybe(root, "generations", "", &c.generations, [&](const YAML::Node& n, const std::string& f) {
    return static_cast<int>(integer(n, f, 1, 100000));
  });
  if (const YAML::Node n = io::YamlReader::Optional(root, "marker_distance_m"); n.IsDefined()) {
    if (!n.IsSequence() || n.size() != 2) r.Fail("marker_distance_m", "must be a list [min, max] in m" + io::YamlReader::LineOf(n));
    c.marker_min_m = r.Number(n[0], "marker_distance_m[0]");
    c.marker_max_m = r.Number(n[1], "marker_distance_m[1]");
  }
  r.Maybe(root, "yaw_abs_deg", "", &c.yaw_abs_deg, [&](const YAML::Node& n, const std::string& f) { return r.Number(n, f); });
  r.Maybe(root, "roll_pitch_abs_deg", "", &c.roll_pitch_abs_deg,
          [&](const YAML::Node& n, const std::string& f) { return r.Number(n, f); });
  r.Maybe(root, "false_lock_mm", "", &c.false_lock_mm, [&](const YAML::Node& n, const std::string& f) { return r.Number(n, f); });
  r.Maybe(root, "rmga_unconfirmed_threshold", "", &c.rmga_unconfirmed_threshold,
          [&](const YAML::Node& n, const std::string& f) { return r.InRange(n, f, 0.0, 1.0); });
  r.Maybe(root, "rmga_partial_pose", "", &c.rmga_partial_pose,
          [&](const YAML::Node& n, const std::string& f) { return r.Bool(n, f); });
  r.Maybe(root, "calibration", "", &c.calibration, [&](const YAML::Node& n, const std::string& f) {
    const std::string path = r.String(n, f);
    if (path.empty()) r.Fail(f, "must name a stereo calibration file" + io::YamlReader::LineOf(n));
    return path;
  });
  if (const YAML::Node n = io::YamlReader::Optional(root, "docs"); n.IsDefined()) {
    if (!n.IsSequence()) r.Fail("docs", "must be a list of pages of docs/" + io::YamlReader::LineOf(n));
    for (std::size_t i = 0; i < n.size(); ++i) c.docs.push_back(r.String(n[i], "docs[" + std::to_string(i) + "]"));
  }
  if (const YAML::Node n = io::YamlReader::Optional(root, "estimators"); n.IsDefined()) {
    if (!n.IsSequence()) r.Fail("estimators", "must be a list of rmga, blob" + io::YamlReader::LineOf(n));
    c.estimators.clear();
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string f = "estimators[" + std::to_string(i) + "]";
      const auto kind = r.Choice(n[i], f, {"rmga", "blob"}) == 0 ? estimation::EstimatorKind::kRmga
                                                                  : estimation::EstimatorKind::kBlob;
      if (std::find(c.estimators.begin(), c.estimators.end(), kind) != c.estimators.end())
        r.Fail(f, "duplicate estimator" + io::YamlReader::LineOf(n[i]));
      c.estimators.push_back(kind);
    }
  }
  std::vector<std::string> kind_names;
  for (const auto& k : Kinds()) kind_names.push_back(k.name);
  const YAML::Node list = r.List(root, "disturbances", "disturbances");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node d = list[i];
    const std::string f = "disturbances[" + std::to_string(i) + "]";
    if (!d.IsMap()) r.Fail(f, std::string("must be a map, got ") + io::YamlReader::KindName(d) + io::YamlReader::LineOf(d));
    r.CheckKeys(d, f + ".", {"kind", "name", "sphere", "camera", "severities"});
    DisturbanceSpec s;
    s.kind = Kinds()[static_cast<std::size_t>(r.Choice(r.Required(d, "kind", f + ".kind"), f + ".kind", kind_names))].kind;
    if (s.kind == DisturbanceKind::kOcclusion) {
      s.sphere = r.String(r.Required(d, "sphere", f + ".sphere"), f + ".sphere");
      bool known = s.sphere == "all";
      std::string names = "all";
      for (const auto& sp : marker.spheres) {
        known |= sp.name == s.sphere;
        names += ", " + sp.name;
      }
      if (!known) r.Fail(f + ".sphere", "unknown sphere '" + s.sphere + "' (expected one of: " + names + ")" + io::YamlReader::LineOf(d["sphere"]));
    } else if (io::YamlReader::Optional(d, "sphere").IsDefined()) {
      r.Fail(f + ".sphere", "only for kind occlusion" + io::YamlReader::LineOf(d["sphere"]));
    }
    const bool per_camera = s.kind == DisturbanceKind::kMismatchFocal || s.kind == DisturbanceKind::kMismatchPrincipalPoint;
    if (const YAML::Node cam = io::YamlReader::Optional(d, "camera"); cam.IsDefined()) {
      if (!per_camera) r.Fail(f + ".camera", "only for kinds mismatch_focal and mismatch_principal_point" + io::YamlReader::LineOf(cam));
      const std::vector<std::string> cams = {"left", "right", "both"};
      s.camera = cams[static_cast<std::size_t>(r.Choice(cam, f + ".camera", cams))];
    }
    s.name = s.kind == DisturbanceKind::kOcclusion ? "occlusion_" + s.sphere : DisturbanceKindName(s.kind);
    if (per_camera && s.camera != "both") s.name += "_" + s.camera;
    if (io::YamlReader::Optional(d, "name").IsDefined()) s.name = r.String(d["name"], f + ".name");
    const YAML::Node sev = io::YamlReader::Optional(d, "severities");
    if (sev.IsDefined()) {
      if (!sev.IsSequence()) r.Fail(f + ".severities", std::string("must be a list of numbers, got ") + io::YamlReader::KindName(sev) + io::YamlReader::LineOf(sev));
      s.severities.clear();
      for (std::size_t j = 0; j < sev.size(); ++j)
        s.severities.push_back(r.Number(sev[j], f + ".severities[" + std::to_string(j) + "]"));
    } else if (s.kind != DisturbanceKind::kClean) {
      r.Fail(f + ".severities", "missing" + io::YamlReader::LineOf(d));
    }
    if (s.kind == DisturbanceKind::kMismatchSphereRadius)
      for (std::size_t j = 0; j < s.severities.size(); ++j) {
        std::string field, why;
        const double mm = s.severities[j];  // out of the kind's range: IsValid below says so
        if (std::abs(mm) <= Info(s.kind).hi && !MismatchFor(s, mm).marker.IsValid(marker, &field, &why))
          r.Fail(f + ".severities[" + std::to_string(j) + "]", why + " (severity in mm)" + io::YamlReader::LineOf(sev[j]));
      }
    c.disturbances.push_back(s);
  }
  std::string field, why;
  if (!c.IsValid(&field, &why)) r.Fail(field, why);
  return c;
}

}  // namespace

SweepConfig ParseSweepConfig(const std::string& text, const std::string& source,
                             const marker::MarkerModel& marker, const std::vector<io::YamlOverride>& overrides) {
  const io::YamlReader r(source);
  YAML::Node root = r.LoadMap(text);
  io::ApplyYamlOverrides(root, overrides, source);
  try {
    return ReadSweepTree(r, root, marker);
  } catch (const InputError& e) {
    throw io::AttributeToOverrides(e, overrides);
  }
}

SweepConfig LoadSweepConfig(const std::string& path, const marker::MarkerModel& marker) {
  return ParseSweepFile(io::ReadFileBytes(path), path, marker);
}

SweepConfig ParseSweepFile(const std::string& text, const std::string& path, const marker::MarkerModel& marker,
                           const std::vector<io::YamlOverride>& overrides) {
  SweepConfig c = ParseSweepConfig(text, path, marker, overrides);
  if (!c.calibration.empty() && std::filesystem::path(c.calibration).is_relative())
    c.calibration = (std::filesystem::path(path).parent_path() / c.calibration).lexically_normal().string();
  return c;
}

std::string SweepTextWithOverrides(const std::string& text, const std::string& path,
                                   const std::vector<io::YamlOverride>& overrides) {
  if (overrides.empty()) return text;
  YAML::Node root = io::YamlReader(path).LoadMap(text);
  io::ApplyYamlOverrides(root, overrides, path);
  YAML::Emitter e;
  e << root;
  std::string header = "# " + path + " with";
  for (const auto& o : overrides) header += " " + o.option + " " + o.key + "=" + o.value_text;
  return header + "\n" + e.c_str() + "\n";
}

std::vector<Isometry3> SweepPoses(const SweepConfig& c, const geometry::StereoRig& rig,
                                  const world::World& world, bool far) {
  const marker::MarkerModel& marker = world.marker;
  std::mt19937_64 rng(c.seed * 0x9E3779B97F4A7C15ull + (far ? 2 : 1));
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Isometry3> out;
  const double x0 = far ? 1.15 : c.marker_min_m, x1 = far ? 1.6 : c.marker_max_m;
  while (static_cast<int>(out.size()) < c.poses) {
    Isometry3 T = Isometry3::Identity();
    bool found = false;
    for (int attempt = 0; attempt < 100000 && !found; ++attempt) {
      const double x = x0 + (x1 - x0) * 0.5 * (u(rng) + 1.0);
      // y and z scaled with the distance: the view's half-width is ~0.8 x, half-height ~0.6 x.
      // One draw at a time, in the order GCC evaluated the former one-expression draws on
      // x86-64 (each call's arguments right to left), so that the seeded poses stay what they
      // were and are the same on aarch64, which evaluates arguments left to right: a call's
      // argument order is unspecified in C++ (docs/simd.md "What differs on aarch64").
      const double uz = u(rng), uy = u(rng);
      const Vec3 p(x, 0.6 * x * uy, 0.45 * x * uz);
      const double rp = c.roll_pitch_abs_deg * kDegToRad;
      const double uyaw = u(rng), upitch = u(rng), uroll = u(rng);
      T = geometry::MakeIsometry(
          geometry::RotationFromRollPitchYaw(rp * uroll, rp * upitch, c.yaw_abs_deg * kDegToRad * uyaw), p);
      // Inside the RM-GA's search box (y ±0.4, z ±0.2 m) with a margin, as docking starts.
      if (std::abs(p.y()) > 0.36 || std::abs(p.z()) > 0.17) continue;
      found = marker::AllSpheresInside(rig, marker, T, 4.0, 32) && SpheresUnobstructed(rig, world, T);
    }
    if (!found)
      throw InputError("sweep", "marker_distance_m",
                       "no pose at " + io::FormatDouble(x0) + ".." + io::FormatDouble(x1) +
                           " m has every sphere 4 px inside both images and in plain view (100000 tries)");
    out.push_back(T);
  }
  return out;
}

void ApplySaltPepper(cv::Mat* bgr, double fraction, std::uint64_t seed) {
  if (fraction <= 0.0 || bgr->empty()) return;
  std::mt19937_64 rng(seed);
  std::bernoulli_distribution hit(std::min(1.0, fraction)), white(0.5);
  for (int y = 0; y < bgr->rows; ++y) {
    auto* row = bgr->ptr<cv::Vec3b>(y);
    for (int x = 0; x < bgr->cols; ++x)
      if (hit(rng)) row[x] = white(rng) ? cv::Vec3b(255, 255, 255) : cv::Vec3b(0, 0, 0);
  }
}

void ApplyMotionBlur(cv::Mat* bgr, int length_px) {
  if (length_px <= 1 || bgr->empty()) return;
  const cv::Mat kernel = cv::Mat::ones(1, length_px, CV_32F) / static_cast<float>(length_px);
  cv::Mat out;
  cv::filter2D(*bgr, out, -1, kernel, cv::Point(-1, -1), 0.0, cv::BORDER_REPLICATE);
  *bgr = out;
}

double BubbleCoverage(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
                      const Isometry3& H_T_M, const std::vector<render::Bubble>& bubbles) {
  constexpr int kRings = 6, kPerRing = 16;
  long covered = 0, total = 0;
  for (const Vec3& e : EyesH(rig)) {
    for (const auto& sp : marker.spheres) {
      const Vec3 c = H_T_M * sp.center_M;
      const Vec3 u = (c - e).normalized();
      const Vec3 e1 = u.unitOrthogonal(), e2 = u.cross(e1);
      for (int i = 0; i < kRings; ++i) {
        // Rings of equal area on the cross-section disc.
        const double rho = sp.radius_m * std::sqrt((i + 0.5) / kRings);
        for (int j = 0; j < kPerRing; ++j) {
          const double phi = 2.0 * M_PI * (j + 0.5 * (i % 2)) / kPerRing;
          const Vec3 p = c + rho * (std::cos(phi) * e1 + std::sin(phi) * e2);
          const Vec3 d = (p - e).normalized();
          const double range = (p - e).norm();
          bool hit = false;
          for (const auto& b : bubbles) {
            const Vec3 w = b.center_H - e;
            const double t = w.dot(d);
            if (t <= 0.0 || t >= range) continue;
            hit |= (w - t * d).squaredNorm() < b.radius_m * b.radius_m;
          }
          covered += hit;
          ++total;
        }
      }
    }
  }
  return total ? static_cast<double>(covered) / static_cast<double>(total) : 0.0;
}

SweepEvaluator::SweepEvaluator(const SweepConfig& config, const geometry::StereoRig& rig,
                               const world::World& world)
    : config_(config), rig_(rig), world_(world) {
  renderer_ = std::make_unique<render::SceneRenderer>(rig_, world_, render::SceneRenderOptions{});
  poses_ = SweepPoses(config_, rig_, world_, false);
  far_poses_ = SweepPoses(config_, rig_, world_, true);
}

SweepEvaluator::~SweepEvaluator() = default;

namespace {

// One estimator's tally over the poses of a cell: each pose's outcome, the errors of the
// detected ones, and the estimator's time.
struct EstimatorTally {
  std::vector<double> pos_mm, rot_deg, depth_pct;
  std::vector<PoseOutcome> outcomes;
  int detected = 0, false_locks = 0;
  double time_s = 0.0;
  long frames = 0;

  // The last frame's estimate `est` of pose `pose` (true H_T_M). `has_truth`: false where the
  // cell has no pose to compare with (no_marker_away); `false_lock_mm` > 0 counts false locks.
  void Score(int pose, const Isometry3& H_T_M, const estimation::FrameEstimate& est, bool has_truth,
             double false_lock_mm) {
    PoseOutcome& po = outcomes.emplace_back();
    po.pose = pose;
    po.true_position_H = H_T_M.translation();
    po.detected = est.detected;
    if (!est.detected) return;
    ++detected;
    if (!has_truth) return;
    const Vec3 d_m = est.H_T_M.translation() - H_T_M.translation();
    po.error_mm = 1e3 * d_m.norm();
    po.along_mm = 1e3 * d_m.dot(H_T_M.translation().normalized());
    po.rotation_deg = geometry::RotationAngleBetween(est.H_T_M.rotation(), H_T_M.rotation()) / kDegToRad;
    pos_mm.push_back(po.error_mm);
    depth_pct.push_back(100.0 * d_m.x() / H_T_M.translation().x());
    rot_deg.push_back(po.rotation_deg);
    if (false_lock_mm > 0.0 && po.error_mm > false_lock_mm) ++false_locks;
  }

  // The cell's per-estimator figures from the tally (the outcomes are moved out).
  void Fill(bool present, int n, CellResult* r) {
    r->poses = n;
    r->detected = detected;
    r->false_locks = false_locks;
    r->detection_rate = present ? static_cast<double>(detected) / n : NAN;
    r->false_detection_rate = present ? static_cast<double>(false_locks) / n : static_cast<double>(detected) / n;
    r->pos_median_mm = Quantile(pos_mm, 0.5);
    r->pos_p95_mm = Quantile(pos_mm, 0.95);
    r->rot_median_deg = Quantile(rot_deg, 0.5);
    r->rot_p95_deg = Quantile(rot_deg, 0.95);
    r->time_ms = frames ? 1e3 * time_s / static_cast<double>(frames) : NAN;
    r->depth_rel_median_pct = Quantile(depth_pct, 0.5);
    r->pose_outcomes = std::move(outcomes);
  }
};

}  // namespace

namespace {

// The cell's own renderer where its disturbance is a renderer option (empty: the default one).
std::unique_ptr<render::SceneRenderer> OwnRenderer(DisturbanceKind kind, double severity,
                                                   const geometry::StereoRig& rig, const world::World& world) {
  if (kind == DisturbanceKind::kNoise || kind == DisturbanceKind::kLed) {
    render::SceneRenderOptions ro;
    if (kind == DisturbanceKind::kNoise) ro.sensor.noise_sigma = severity;
    if (kind == DisturbanceKind::kLed) {
      ro.light.leds_on = severity > 0.0;
      if (severity > 0.0) ro.light.led_power *= severity;
    }
    return std::make_unique<render::SceneRenderer>(rig, world, ro);
  }
  if (IsFidelityKind(kind) && kind != DisturbanceKind::kSpherePx)
    return std::make_unique<render::SceneRenderer>(rig, world, FidelityRenderOptions(kind, severity));
  return nullptr;
}

// The name of the cell's measured quantity (CellResult::measure_name), "" for none.
std::string MeasureName(DisturbanceKind kind) {
  switch (kind) {
    case DisturbanceKind::kBubbles: return "bubble_coverage";
    case DisturbanceKind::kOcclusion: return "hidden_fraction";
    case DisturbanceKind::kTurbidity: return "transmittance";
    case DisturbanceKind::kDistractors:
    case DisturbanceKind::kNoMarkerAway:
    case DisturbanceKind::kNoMarkerFar: return "distractors_placed";
    case DisturbanceKind::kSpherePx: return "sphere_radius_px";
    default: return "";
  }
}

// The RM-GA's options for a cell (defaults: 6-DoF, refinement on, 1 thread).
estimation::EstimatorOptions RmgaOptionsFor(const SweepConfig& config, const render::SceneRenderer& renderer) {
  estimation::EstimatorOptions o;
  if (config.rmga_unconfirmed_threshold >= 0.0) o.unconfirmed_detection_threshold = config.rmga_unconfirmed_threshold;
  o.refine.partial_pose = config.rmga_partial_pose;
  // The cameras' tone curves are calibration, as the rig is: the estimator decodes what rendered.
  for (int c = 0; c < 2; ++c)
    o.refine.camera_tone[c] = {renderer.options().response[c].curve, renderer.options().response[c].gamma};
  return o;
}

// The mean of a cell's measured quantity over what was added.
struct Measure {
  double sum = 0.0;
  long count = 0;
  void Add(double v) {
    sum += v;
    ++count;
  }
  double Mean() const { return count ? sum / static_cast<double>(count) : NAN; }
};

// What one cell's pose holds: the occluders, spheres of the marker's colours, water and
// light that stay for all its frames, and the measured quantity they contribute.
struct PoseScene {
  const DisturbanceSpec& spec;
  double severity;
  const geometry::StereoRig& rig;
  const world::World& world;
  const render::SceneRenderer& renderer;

  // The occluders that hide `severity` of the spheres `spec.sphere` names; adds the hidden
  // fraction seen from the two eyes.
  void AddOccluders(const Isometry3& W_T_H, render::FrameEffects* fx, Measure* m) const {
    const Isometry3 W_T_M = world.station.W_T_M;
    std::vector<Vec3> eyes_W;
    for (const Vec3& e : EyesH(rig)) eyes_W.push_back(W_T_H * e);
    double hidden = 0.0;
    int count = 0;
    for (const auto& sp : world.marker.spheres) {
      if (spec.sphere != "all" && spec.sphere != sp.name) continue;
      const Vec3 c_W = W_T_M * sp.center_M;
      // Sideways outward (away from the marker's centre), so the others stay clear.
      const Vec3 side = W_T_M.linear() * sp.center_M;
      render::Occluder occ = render::OccluderForFraction(c_W, sp.radius_m, eyes_W, severity, side);
      for (const Vec3& e : eyes_W) {
        hidden += render::HiddenFraction(e, c_W, sp.radius_m, occ.center_W, occ.radius_m);
        ++count;
      }
      if (severity > 0.0) fx->occluders.push_back(occ);
    }
    m->Add(count ? hidden / count : 0.0);
  }

  // The still scene's effects for the marker at H_T_M seen from W_T_H (rng: the pose's).
  render::FrameEffects Effects(const Isometry3& H_T_M, const Isometry3& W_T_H, std::mt19937_64& rng,
                               Measure* m) const {
    const DisturbanceKind kind = spec.kind;
    render::FrameEffects base;
    if (kind == DisturbanceKind::kTurbidity) {
      base.turbidity = severity;
      const cv::Vec3d c = renderer.options().water.Attenuation(severity);
      const double d = H_T_M.translation().norm();  // rig centre to the marker, m
      m->Add((std::exp(-c[0] * d) + std::exp(-c[1] * d) + std::exp(-c[2] * d)) / 3.0);
    }
    if (kind == DisturbanceKind::kLight) base.light_gain = severity;
    if (kind == DisturbanceKind::kSpherePx) m->Add(MeanSphereRadiusPx(rig, world.marker, H_T_M));
    if (kind == DisturbanceKind::kOcclusion) AddOccluders(W_T_H, &base, m);
    if (kind == DisturbanceKind::kDistractors || kind == DisturbanceKind::kNoMarkerAway ||
        kind == DisturbanceKind::kNoMarkerFar) {
      const Isometry3* in_view = kind == DisturbanceKind::kNoMarkerAway ? nullptr : &H_T_M;
      // In front of the block face (0.16 m before the marker), so none sits inside it.
      const double x_max = kind == DisturbanceKind::kDistractors ? std::max(0.3, H_T_M.translation().x() - 0.2) : 0.8;
      auto d = MakeDistractorsH(static_cast<int>(severity), rig, world.marker, renderer.options().look, in_view,
                                x_max, rng);
      for (auto& o : d) o.center_W = W_T_H * o.center_W;
      m->Add(static_cast<double>(d.size()));
      base.occluders = d;
    }
    return base;
  }

  // Renders frame `k` of the pose into *im (fresh noise and, for their kinds, bubbles, salt
  // and pepper, motion blur).
  void RenderFrame(const Isometry3& H_T_M, const Isometry3& W_T_H, const render::FrameEffects& base,
                   std::uint64_t noise_seed, std::mt19937_64& rng, Measure* m, render::StereoImages* im) const {
    render::FrameEffects fx = base;
    fx.noise_seed = noise_seed;
    if (spec.kind == DisturbanceKind::kBubbles) {
      fx.bubbles = MakeBubbles(static_cast<int>(severity), H_T_M, rng);
      m->Add(BubbleCoverage(rig, world.marker, H_T_M, fx.bubbles));
    }
    renderer.RenderInto(W_T_H, fx, im);
    for (int c = 0; c < 2; ++c) {
      if (spec.kind == DisturbanceKind::kSaltPepper)
        ApplySaltPepper(&im->image[c], severity, fx.noise_seed * 2 + static_cast<std::uint64_t>(c));
      if (spec.kind == DisturbanceKind::kMotionBlur) ApplyMotionBlur(&im->image[c], static_cast<int>(severity));
    }
  }
};

}  // namespace

std::vector<CellResult> SweepEvaluator::Evaluate(const DisturbanceSpec& spec, double severity) const {
  const DisturbanceKind kind = spec.kind;
  const std::unique_ptr<render::SceneRenderer> own = OwnRenderer(kind, severity, rig_, world_);
  const render::SceneRenderer& renderer = own ? *own : *renderer_;
  const marker::MarkerModel& marker = world_.marker;
  // Mismatch kinds: the frames are the truth's, the estimators get perturbed copies.
  const bool mismatch = IsMismatch(kind);
  const geometry::StereoRig est_rig = sim::EstimatorRig(rig_, MismatchFor(spec, severity).calibration);
  const bool present = !IsNoMarker(kind);
  std::vector<Isometry3> own_poses;
  if (kind == DisturbanceKind::kSpherePx) own_poses = SpherePxPoses(config_, rig_, world_, severity);
  const auto& poses = kind == DisturbanceKind::kSpherePx ? own_poses
                      : kind == DisturbanceKind::kNoMarkerFar ? far_poses_ : poses_;
  const int n = static_cast<int>(poses.size());

  std::vector<EstimatorTally> acc(config_.estimators.size());
  Measure measure;
  std::vector<double> pred_pos_mm, pred_depth_pct;
  const estimation::EstimatorOptions rmga_options = RmgaOptionsFor(config_, renderer);
  const estimation::BlobEstimatorOptions blob_options;
  const PoseScene scene{spec, severity, rig_, world_, renderer};
  render::StereoImages im;
  for (int i = 0; i < n; ++i) {
    const Isometry3& H_T_M = poses[static_cast<std::size_t>(i)];
    std::mt19937_64 rng(config_.seed * 1000003ull + static_cast<std::uint64_t>(i) * 7919ull +
                        static_cast<std::uint64_t>(kind) * 131ull);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Isometry3 W_T_H = renderer.VehiclePoseFor(H_T_M);
    if (kind == DisturbanceKind::kNoMarkerAway) {
      const double yaw = (60.0 + 60.0 * u(rng)) * kDegToRad * (u(rng) < 0.5 ? -1.0 : 1.0);
      W_T_H = W_T_H * geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, yaw), Vec3::Zero());
    }
    const render::FrameEffects base = scene.Effects(H_T_M, W_T_H, rng, &measure);

    const marker::MarkerModel est_marker =
        sim::EstimatorMarker(marker, MismatchFor(spec, severity, MarkerSeed(config_, i)).marker, config_.seed);
    if (mismatch) {
      const Isometry3 pred = PredictMismatchedPose(rig_, est_rig, marker, est_marker, H_T_M);
      pred_pos_mm.push_back(1e3 * (pred.translation() - H_T_M.translation()).norm());
      pred_depth_pct.push_back(100.0 * (pred.translation().x() - H_T_M.translation().x()) / H_T_M.translation().x());
    }
    std::vector<estimation::AnyEstimator> estimators;
    for (const auto k : config_.estimators)
      estimators.push_back(estimation::AnyEstimator::Make(k, est_rig, est_marker, rmga_options, blob_options,
                                                          config_.seed * 7919ull + static_cast<std::uint64_t>(i)));
    for (auto& e : estimators) e.Reset();
    bool any_rmga = false;
    for (const auto& e : estimators) any_rmga |= e.kind() == estimation::EstimatorKind::kRmga;
    std::vector<estimation::FrameEstimate> last(estimators.size());
    for (int k = 0; k < config_.frames; ++k) {
      const bool final_frame = k + 1 == config_.frames;
      const std::uint64_t noise_seed =
          config_.seed * 1000003ull + static_cast<std::uint64_t>(i) * 1009ull + static_cast<std::uint64_t>(k);
      // Bubbles are drawn for every frame (the pose's rng), rendered or not.
      if (!final_frame && !any_rmga) {
        if (kind == DisturbanceKind::kBubbles) {
          const auto bubbles = MakeBubbles(static_cast<int>(severity), H_T_M, rng);
          measure.Add(BubbleCoverage(rig_, marker, H_T_M, bubbles));
        }
        continue;
      }
      scene.RenderFrame(H_T_M, W_T_H, base, noise_seed, rng, &measure, &im);
      for (std::size_t e = 0; e < estimators.size(); ++e) {
        if (!final_frame && estimators[e].kind() != estimation::EstimatorKind::kRmga) continue;
        const auto t0 = std::chrono::steady_clock::now();
        last[e] = estimators[e].ProcessFrame(im.image[0], im.image[1],
                                             estimation::FrameBudget::Generations(config_.generations));
        acc[e].time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ++acc[e].frames;
      }
    }
    for (std::size_t e = 0; e < estimators.size(); ++e)
      acc[e].Score(i, H_T_M, last[e], kind != DisturbanceKind::kNoMarkerAway, present ? config_.false_lock_mm : 0.0);
  }

  std::vector<CellResult> out;
  for (std::size_t e = 0; e < config_.estimators.size(); ++e) {
    CellResult r;
    r.disturbance = spec.name;
    r.kind = kind;
    r.severity = severity;
    r.estimator = config_.estimators[e];
    r.marker_present = present;
    acc[e].Fill(present, n, &r);
    r.measure_name = MeasureName(kind);
    r.measure = measure.Mean();
    if (mismatch) {
      r.pred_pos_median_mm = Quantile(pred_pos_mm, 0.5);
      r.pred_depth_rel_median_pct = Quantile(pred_depth_pct, 0.5);
    }
    out.push_back(r);
  }
  return out;
}

namespace {
std::string Num(double v, int digits) { return FixedOrEmpty(v, digits); }
std::string Cell(double v, int digits) { return FixedOr(v, digits, "–"); }
}  // namespace

std::string SweepCsvHeader() {
  return "disturbance,kind,severity,estimator,marker_present,poses,detected,detection_rate,"
         "false_detection_rate,false_locks,pos_median_mm,pos_p95_mm,rot_median_deg,rot_p95_deg,"
         "time_ms,measure_name,measure,depth_rel_median_pct,pred_pos_median_mm,pred_depth_rel_median_pct";
}

std::string SweepCsvRow(const CellResult& r) {
  std::ostringstream os;
  os << r.disturbance << ',' << DisturbanceKindName(r.kind) << ',' << io::FormatDouble(r.severity) << ','
     << estimation::EstimatorKindName(r.estimator) << ',' << (r.marker_present ? 1 : 0) << ',' << r.poses
     << ',' << r.detected << ',' << Num(r.detection_rate, 4) << ',' << Num(r.false_detection_rate, 4) << ','
     << r.false_locks << ',' << Num(r.pos_median_mm, 3) << ',' << Num(r.pos_p95_mm, 3) << ','
     << Num(r.rot_median_deg, 3) << ',' << Num(r.rot_p95_deg, 3) << ',' << Num(r.time_ms, 3) << ','
     << r.measure_name << ',' << Num(r.measure, 4) << ',' << Num(r.depth_rel_median_pct, 4) << ','
     << Num(r.pred_pos_median_mm, 3) << ',' << Num(r.pred_depth_rel_median_pct, 4);
  return os.str();
}

std::string SweepPosesCsvHeader() {
  return "disturbance,kind,severity,estimator,pose,x_m,y_m,z_m,detected,error_mm,along_mm,rotation_error_deg";
}

std::string SweepPosesCsvRows(const CellResult& r) {
  std::ostringstream os;
  for (const PoseOutcome& p : r.pose_outcomes)
    os << r.disturbance << ',' << DisturbanceKindName(r.kind) << ',' << io::FormatDouble(r.severity) << ','
       << estimation::EstimatorKindName(r.estimator) << ',' << p.pose << ',' << Num(p.true_position_H.x(), 4)
       << ',' << Num(p.true_position_H.y(), 4) << ',' << Num(p.true_position_H.z(), 4) << ','
       << (p.detected ? 1 : 0) << ',' << Num(p.error_mm, 3) << ',' << Num(p.along_mm, 3) << ','
       << Num(p.rotation_deg, 3) << '\n';
  return os.str();
}

std::string SweepMarkdown(const SweepConfig& config, const std::vector<CellResult>& results) {
  std::ostringstream md;
  md << "N = " << config.poses << " poses per cell, RM-GA: " << config.frames << " frames × "
     << config.generations << " generations from a cold start (last frame counts), blob: the last frame. "
     << "Errors over detected poses; position mm, rotation deg; time = mean estimator time per frame.\n";
  std::vector<std::string> order;
  bool any_mismatch = false;
  for (const auto& r : results) {
    if (std::find(order.begin(), order.end(), r.disturbance) == order.end()) order.push_back(r.disturbance);
    any_mismatch |= IsMismatch(r.kind);
  }
  if (any_mismatch)
    md << "Mismatch cells: depth = signed median of 100 (x_est − x_true) / x_true over detected poses, against the "
          "true H; predicted = the geometric prediction (report/mismatch_prediction.h) over all poses.\n";
  for (const auto& name : order) {
    std::vector<const CellResult*> rows;
    for (const auto& r : results)
      if (r.disturbance == name) rows.push_back(&r);
    const bool present = rows.front()->marker_present;
    const std::string mname = rows.front()->measure_name;
    const bool depth = any_mismatch && present, predicted = IsMismatch(rows.front()->kind);
    md << "\n### " << name << "\n\n| severity |" << (mname.empty() ? "" : " " + mname + " |")
       << " estimator | " << (present ? "detected | false lock |" : "false detection |")
       << " pos median / p95 (mm) | rot median / p95 (°) |" << (depth ? " depth median (%) |" : "")
       << (predicted ? " predicted pos median (mm) / depth (%) |" : "") << " ms/frame |\n|---|"
       << (mname.empty() ? "" : "---|") << "---|---|" << (present ? "---|" : "") << "---|---|"
       << (depth ? "---|" : "") << (predicted ? "---|" : "") << "---|\n";
    for (const CellResult* r : rows) {
      md << "| " << io::FormatDouble(r->severity) << " |";
      if (!mname.empty()) md << " " << Cell(r->measure, 3) << " |";
      md << " " << estimation::EstimatorKindName(r->estimator) << " | ";
      if (present)
        md << r->detected << "/" << r->poses << " | " << r->false_locks << " |";
      else
        md << r->detected << "/" << r->poses << " (" << Cell(100.0 * r->false_detection_rate, 1) << " %) |";
      md << " " << Cell(r->pos_median_mm, 2) << " / " << Cell(r->pos_p95_mm, 2) << " | "
         << Cell(r->rot_median_deg, 2) << " / " << Cell(r->rot_p95_deg, 2) << " |";
      if (depth) md << " " << Cell(r->depth_rel_median_pct, 2) << " |";
      if (predicted) md << " " << Cell(r->pred_pos_median_mm, 2) << " / " << Cell(r->pred_depth_rel_median_pct, 2) << " |";
      md << " " << Cell(r->time_ms, 1) << " |\n";
    }
  }
  return md.str();
}

}  // namespace stereodock::report
