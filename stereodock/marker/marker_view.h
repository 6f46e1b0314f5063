// Whether the marker's spheres are wholly in view of a stereo rig at a given pose: the exact
// perspective silhouette of each sphere (geometry/sphere_silhouette.h) sampled as a
// polyline and tested against the image rectangle.
#pragma once

#include <optional>
#include <string>

#include "stereodock/geometry/pose.h"
#include "stereodock/geometry/stereo_rig.h"
#include "stereodock/marker/marker_model.h"

namespace stereodock::marker {

/// The name of the first sphere whose silhouette in the image of `side` is not wholly at
/// least `margin_px` inside it (or that is behind the camera), or nullopt when every sphere
/// is. `H_T_M`: the marker in the vehicle frame H; the silhouette is sampled at `points`.
std::optional<std::string> FirstSphereOutside(const geometry::StereoRig& rig, const MarkerModel& marker,
                                              const geometry::Isometry3& H_T_M, geometry::Side side,
                                              double margin_px = 0.0, int points = 48);

/// True when every sphere's silhouette lies at least `margin_px` inside both images.
bool AllSpheresInside(const geometry::StereoRig& rig, const MarkerModel& marker, const geometry::Isometry3& H_T_M,
                      double margin_px = 0.0, int points = 48);

}  // namespace stereodock::marker
