// Shared helpers of the test suite: seeded random marker poses that keep every sphere
// wholly inside both images, rendering of still stereo pairs, and error metrics.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "stereodock/geometry/stereo_rig.h"
#include "stereodock/marker/marker_model.h"

namespace stereodock::testing {

/// Ranges of random poses (defaults sized to the search space of docs/fitness.md §3).
struct PoseRanges {
  double x_min_m = 0.3, x_max_m = 0.9;
  double y_abs_m = 0.4, z_abs_m = 0.2;
  double yaw_abs_deg = 15.0, roll_abs_deg = 5.0, pitch_abs_deg = 5.0;
  double margin_px = 2.0;  ///< every sphere's silhouette at least this far inside
};

/// A random pose in `ranges` with all spheres inside both images (rejection sampling).
geometry::Isometry3 RandomVisiblePose(const geometry::StereoRig& rig,
                                      const marker::MarkerModel& marker,
                                      const PoseRanges& ranges, std::mt19937_64& rng);

/// Position error, m, and rotation error, rad.
double PositionError(const geometry::Isometry3& a, const geometry::Isometry3& b);
double RotationError(const geometry::Isometry3& a, const geometry::Isometry3& b);

/// The q-quantile (0..1) of `v` (nearest rank).
double Quantile(std::vector<double> v, double q);

/// Size of statistical tests: n in a Release build, max(minimum, n / 5) under the
/// sanitizers (which run 5-10x slower; the Release run checks the full-size figures).
int Scaled(int n, int minimum = 5);

/// True in the sanitizer build, where repetitions of closed-loop runs that only vary the
/// start or the axis are skipped (the Release run covers them; the sanitizer run keeps one
/// of each kind, so every code path is still instrumented).
bool Sanitized();

/// A fresh temporary directory for one test.
std::string MakeTempDir(const std::string& tag);

}  // namespace stereodock::testing
