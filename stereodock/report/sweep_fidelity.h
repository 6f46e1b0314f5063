// The robustness sweep's renderer-fidelity kinds (issue 16 part 3): what an independent
// renderer showed the estimators and ours did not by default (lighting, shadows on a backing
// plate, the grey of the arms, pale backgrounds, sphere sizes, the cameras' tone curves and
// white balance). Per kind and severity: the renderer options, and for the sphere sizes the
// poses. report/sweep.cc runs the cells; docs/robustness.md "Renderer fidelity" has the results.
#pragma once

#include <vector>

#include "stereodock/geometry/pose.h"
#include "stereodock/geometry/stereo_rig.h"
#include "stereodock/render/scene_renderer.h"
#include "stereodock/report/sweep.h"
#include "stereodock/world/world.h"

namespace stereodock::report {

/// The soft shadows of kShadows: the key light's angular radius (deg) and the LEDs' radius (m).
inline constexpr double kSoftShadowSkyDeg = 2.0;
inline constexpr double kSoftShadowLedRadiusM = 0.02;
/// kPalePool at severity 1: tiles and grout of this albedo (a white pool).
inline constexpr double kPaleTileAlbedo = 0.92, kPaleGroutAlbedo = 0.85;

/// True for the kinds of this file (kKeyLight .. kWhiteBalanceRight).
bool IsFidelityKind(DisturbanceKind kind);

/// The renderer options of a fidelity kind at `severity` (the defaults for other kinds):
/// - kKeyLight: render::KeyLighting(severity) (0 = flat, ambient only);
/// - kShadows / kHardShadows: the backing plate (grey 0.5), KeyLighting(severity), shadows
///   from the key light and the LEDs, soft (kSoftShadow*) or hard;
/// - kArmGrey: look.metal_bgr = severity (grey);
/// - kWhitePlate: the backing plate with look.plate_bgr = severity (grey), default light;
/// - kPalePool: tiles and grout blended by `severity` towards kPale*Albedo;
/// - kSpherePx: the defaults (the poses change, SpherePxPoses);
/// - kGamma: both cameras ToneCurve::kGamma with gamma = severity;
/// - kGammaRight: the right camera only;
/// - kWhiteBalanceRight: the right camera render::WarmerGains(severity).
render::SceneRenderOptions FidelityRenderOptions(DisturbanceKind kind, double severity);

/// Distance (m) from a camera at which a sphere of `radius_m` on the optical axis images with
/// radius `radius_px` through focal length `focal_px`: r·sqrt(1 + (f/ρ)²) (tan of the
/// silhouette's half-angle r/sqrt(D² - r²) = ρ/f). Off the axis the silhouette is an ellipse
/// of about the same minor and a longer major axis: a depth D gives ρ or a little more.
double DistanceForSphereRadius(double focal_px, double radius_m, double radius_px);

/// Mean image radius (px) of the marker's spheres at H_T_M over both cameras: per sphere
/// f·sqrt(a·b) of its exact silhouette ellipse (semi-axes a, b on the normalized image
/// plane, f the mean of fx, fy; no distortion), the radius of a disc of the same area.
double MeanSphereRadiusPx(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
                          const geometry::Isometry3& H_T_M);

/// The poses of a kSpherePx cell: SweepPoses with the marker distance within ±5 % of
/// DistanceForSphereRadius (left camera's mean focal length, the first sphere's radius),
/// whatever the config's marker_distance_m (and beyond its 0.25..1.0 m limits); the y, z,
/// yaw, roll and pitch draws as in every cell (the config's seed).
std::vector<geometry::Isometry3> SpherePxPoses(const SweepConfig& config, const geometry::StereoRig& rig,
                                               const world::World& world, double radius_px);

}  // namespace stereodock::report
