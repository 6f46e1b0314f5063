// Where to put an occluder so that it hides a given fraction of one marker sphere, as seen
// by the stereo cameras, and how much of a sphere a disc-shaped object hides. Pure
// geometry on angular discs (a sphere seen from an eye is a cone of half-angle asin(r/d));
// used by the robustness sweep (report/sweep.h) and, every frame, by the closed loop's
// occluder disturbance (sim/closed_loop.cc).
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "stereodock/geometry/pose.h"
#include "stereodock/render/scene_renderer.h"

namespace stereodock::render {

/// Centre distance, in radii, of two equal discs that overlap by `fraction` (0..1) of their
/// area.
double EqualDiscOverlapDistance(double fraction);

/// Fraction (0..1) of a disc of radius `a` covered by a disc of radius `b` whose centre is
/// `d` away (any common unit; planar circle-circle intersection).
double DiscCoveredFraction(double a, double b, double d);

/// Fraction (0..1) of the silhouette of the sphere (centre `sphere_center`, radius
/// `sphere_radius_m`) hidden by the sphere `occluder` (centre, radius) as seen from `eye`,
/// all in one frame, m. The silhouettes are taken as angular discs (exact for the cones,
/// small-angle planar overlap). 0 when the occluder is behind the sphere.
double HiddenFraction(const geometry::Vec3& eye, const geometry::Vec3& sphere_center,
                      double sphere_radius_m, const geometry::Vec3& occluder_center,
                      double occluder_radius_m);

/// Where and how large: an occluder that hides on average `fraction` (0..1) of the sphere
/// as seen from the `eyes` (e.g. both camera centres), all points in one frame (m).
/// It sits on the line from the eyes' mean to the sphere centre, `standoff_m` nearer than
/// the sphere centre, moved sideways along `side` (any vector, its part perpendicular to
/// the line of sight is used) until the mean hidden fraction is `fraction`.
/// Partial fractions use an occluder of the sphere's angular size; fraction >= 1 (and 0)
/// centre it, and at 1 its radius is grown until every eye sees the sphere fully hidden
/// (with a 10 % margin). The standoff is raised if needed so that the two spheres do not
/// intersect. Returns the centre and radius (albedo untouched, the default grey).
Occluder OccluderForFraction(const geometry::Vec3& sphere_center, double sphere_radius_m,
                             const std::vector<geometry::Vec3>& eyes, double fraction,
                             const geometry::Vec3& side, double standoff_m = 0.045);

}  // namespace stereodock::render
