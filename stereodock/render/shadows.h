// Shadows of the marker (spheres, arms, hub, post) on the docking station's boxes (block and
// mounting/backing plate), cast by the directional sky/key light and the vehicle's LEDs: the
// visible fraction of a light seen from a receiver point. Soft shadows come from an analytic
// penumbra (a light of angular radius α, partly covered by each caster's angular shape),
// hard ones from an exact ray test (α = 0). Used by render::SceneRenderer when
// SceneRenderOptions::shadows.enabled (docs/rendering.md "Shadows").
#pragma once

#include <string>
#include <vector>

#include "stereodock/geometry/pose.h"
#include "stereodock/world/world.h"

namespace stereodock::render {

/// Shadows of the marker on the station's block and plate (off by default: the default
/// scene has no shadows except in the docking hole).
struct ShadowOptions {
  bool enabled = false;
  /// Angular radius of the sky/key light (the sun's is 0.27°; a diffuse overhead lamp
  /// several degrees), deg. 0: hard shadows (a point at infinity); > 0: penumbra.
  double sky_angular_radius_deg = 0.0;
  /// Radius of each LED's emitting disc, m. 0: a point (hard shadows).
  double led_radius_m = 0.0;
  bool IsValid(std::string* why) const;
};

namespace internal {

/// One caster in M: a sphere (a_M = b_M) or a capsule (segment a_M-b_M, rounded ends).
struct ShadowCaster {
  geometry::Vec3 a_M = geometry::Vec3::Zero(), b_M = geometry::Vec3::Zero();
  double radius_m = 0.0;
};

/// The marker's casters: world.marker's spheres, the arms (origin of M to each sphere,
/// station.arm_radius_m), the hub (a sphere of the post radius at the origin) and the post
/// (origin to x_M = station.back_x_m), with a bounding sphere for a quick reject.
class MarkerShadows {
 public:
  MarkerShadows() = default;
  explicit MarkerShadows(const world::World& world);
  explicit MarkerShadows(std::vector<ShadowCaster> casters);

  /// Visible fraction (0..1) of a light seen from p_M: its centre in the unit direction
  /// l_M, of angular radius alpha_rad (0: a point), `range_m` away (casters farther along
  /// l_M are behind the light; use infinity for a directional light). Soft: each caster
  /// hides the part of the light's disc its angular shape covers (a sphere: a disc of
  /// half-angle asin(r/d), planar circle-circle overlap; a capsule: a band of half-width
  /// asin(r/d) about the plane through p_M and its axis where the light's axis passes the
  /// segment's inside, else a sphere at the nearer end); casters combine as a product of
  /// their visible fractions (overlaps between casters, e.g. where an arm meets its sphere,
  /// count twice). Hard (alpha_rad = 0): 0 if the ray from p_M along l_M hits a caster
  /// within range_m, else 1.
  double Visibility(const geometry::Vec3& p_M, const geometry::Vec3& l_M, double alpha_rad,
                    double range_m) const;

  const std::vector<ShadowCaster>& casters() const { return casters_; }

 private:
  std::vector<ShadowCaster> casters_;
  geometry::Vec3 bound_center_M_ = geometry::Vec3::Zero();
  double bound_radius_m_ = 0.0;
};

/// Fraction (0..1) of a disc of radius `a` (centred at 0) inside the band |x - h| < b (a
/// planar strip of half-width b whose centre line is h from the disc's centre).
double DiscInBandFraction(double a, double b, double h);

}  // namespace internal
}  // namespace stereodock::render
