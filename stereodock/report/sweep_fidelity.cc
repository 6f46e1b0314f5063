// Renderer options and poses of the sweep's fidelity kinds (sweep_fidelity.h).
#include "stereodock/report/sweep_fidelity.h"

#include <cmath>

#include "stereodock/common/check.h"
#include "stereodock/geometry/sphere_silhouette.h"
#include "stereodock/render/lighting_presets.h"

namespace stereodock::report {

using geometry::Isometry3;
using geometry::Vec3;

bool IsFidelityKind(DisturbanceKind kind) {
  switch (kind) {
    case DisturbanceKind::kKeyLight:
    case DisturbanceKind::kShadows:
    case DisturbanceKind::kHardShadows:
    case DisturbanceKind::kArmGrey:
    case DisturbanceKind::kWhitePlate:
    case DisturbanceKind::kPalePool:
    case DisturbanceKind::kSpherePx:
    case DisturbanceKind::kGamma:
    case DisturbanceKind::kGammaRight:
    case DisturbanceKind::kWhiteBalanceRight: return true;
    default: return false;
  }
}

render::SceneRenderOptions FidelityRenderOptions(DisturbanceKind kind, double s) {
  render::SceneRenderOptions o;
  const auto grey = [](double v) { return cv::Vec3d(v, v, v); };
  switch (kind) {
    case DisturbanceKind::kKeyLight: o.light = render::KeyLighting(s, o.light); break;
    case DisturbanceKind::kShadows:
    case DisturbanceKind::kHardShadows:
      o.look.backing_plate = true;
      o.light = render::KeyLighting(s, o.light);
      o.shadows.enabled = true;
      if (kind == DisturbanceKind::kShadows) {
        o.shadows.sky_angular_radius_deg = kSoftShadowSkyDeg;
        o.shadows.led_radius_m = kSoftShadowLedRadiusM;
      }
      break;
    case DisturbanceKind::kArmGrey: o.look.metal_bgr = grey(s); break;
    case DisturbanceKind::kWhitePlate:
      o.look.backing_plate = true;
      o.look.plate_bgr = grey(s);
      break;
    case DisturbanceKind::kPalePool:
      o.look.tile_bgr = (1.0 - s) * o.look.tile_bgr + s * grey(kPaleTileAlbedo);
      o.look.grout_bgr = (1.0 - s) * o.look.grout_bgr + s * grey(kPaleGroutAlbedo);
      break;
    case DisturbanceKind::kGamma:
      for (auto& r : o.response) {
        r.curve = render::ToneCurve::kGamma;
        r.gamma = s;
      }
      break;
    case DisturbanceKind::kGammaRight:
      o.response[1].curve = render::ToneCurve::kGamma;
      o.response[1].gamma = s;
      break;
    case DisturbanceKind::kWhiteBalanceRight: o.response[1].gain_bgr = render::WarmerGains(s); break;
    default: break;
  }
  std::string why;
  STEREODOCK_CHECK_MSG(o.IsValid(&why), "fidelity options of severity " << s << ": " << why);
  return o;
}

double DistanceForSphereRadius(double focal_px, double radius_m, double radius_px) {
  return radius_m * std::sqrt(1.0 + (focal_px / radius_px) * (focal_px / radius_px));
}

double MeanSphereRadiusPx(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
                          const Isometry3& H_T_M) {
  double sum = 0.0;
  int n = 0;
  for (geometry::Side side : geometry::kSides) {
    const auto& K = rig.camera(side).intrinsics();
    const double f = 0.5 * (K.fx + K.fy);
    for (const auto& sp : marker.spheres) {
      const auto e = geometry::SphereSilhouette(rig.C_T_H(side) * (H_T_M * sp.center_M), sp.radius_m);
      if (!e) continue;
      sum += f * std::sqrt(e->semi_major * e->semi_minor);
      ++n;
    }
  }
  return n ? sum / n : 0.0;
}

std::vector<Isometry3> SpherePxPoses(const SweepConfig& config, const geometry::StereoRig& rig,
                                     const world::World& world, double radius_px) {
  const auto& K = rig.camera(geometry::Side::kLeft).intrinsics();
  const double x = DistanceForSphereRadius(0.5 * (K.fx + K.fy), world.marker.spheres.front().radius_m, radius_px);
  SweepConfig c = config;
  c.marker_min_m = 0.95 * x;
  c.marker_max_m = 1.05 * x;
  return SweepPoses(c, rig, world, false);
}

}  // namespace stereodock::report
