#include "stereodock/marker/marker_view.h"

#include "stereodock/geometry/sphere_silhouette.h"

namespace stereodock::marker {

std::optional<std::string> FirstSphereOutside(const geometry::StereoRig& rig, const MarkerModel& marker,
                                              const geometry::Isometry3& H_T_M, geometry::Side side,
                                              double margin_px, int points) {
  const auto& cam = rig.camera(side);
  for (const auto& s : marker.spheres) {
    const auto e = geometry::SphereSilhouette(rig.C_T_H(side) * (H_T_M * s.center_M), s.radius_m);
    if (!e) return s.name;
    for (const auto& p : geometry::SilhouettePolyline(cam, *e, 1.0, points))
      if (p.x() < margin_px || p.y() < margin_px || p.x() > cam.width() - 1 - margin_px ||
          p.y() > cam.height() - 1 - margin_px)
        return s.name;
  }
  return std::nullopt;
}

bool AllSpheresInside(const geometry::StereoRig& rig, const MarkerModel& marker, const geometry::Isometry3& H_T_M,
                      double margin_px, int points) {
  for (geometry::Side s : geometry::kSides)
    if (FirstSphereOutside(rig, marker, H_T_M, s, margin_px, points)) return false;
  return true;
}

}  // namespace stereodock::marker
