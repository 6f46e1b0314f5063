// The passive 3D marker: coloured spheres at known positions in the marker frame M
// (docs/files.md). The colour gates (hue window, saturation and value minima) live here because
// they describe the physical marker; vision/ turns them into masks.
#pragma once

#include <string>
#include <vector>

#include "stereodock/geometry/pose.h"

namespace stereodock::marker {

/// One sphere of the marker.
struct SphereSpec {
  std::string name;          ///< unique
  double hue_deg = 0.0;      ///< hue centre, degrees in [0, 360)
  double hue_tol_deg = 20.0; ///< accepted |hue - hue_deg| (wrapping at 360), degrees
  geometry::Vec3 center_M = geometry::Vec3::Zero();  ///< centre in M, m
  double radius_m = 0.020;   ///< m
};

/// The marker model: up to kMaxSpheres spheres plus the colour gates shared by all.
struct MarkerModel {
  static constexpr int kMaxSpheres = 8;  ///< one bit per sphere in the colour-code masks

  std::vector<SphereSpec> spheres;
  double saturation_min = 0.35;  ///< 0..1; below it a pixel matches no sphere
  double value_min = 0.15;       ///< 0..1

  /// The default marker (docs/files.md): red, green, blue spheres of 40 mm diameter on arms at 120°.
  static MarkerModel Default();

  /// Checks counts, unique names, finite values, positive radii, hue in [0, 360],
  /// tolerance in (0, 180], gates in [0, 1]. On failure `why` names the field.
  bool IsValid(std::string* why) const;

  int size() const { return static_cast<int>(spheres.size()); }
};

}  // namespace stereodock::marker
