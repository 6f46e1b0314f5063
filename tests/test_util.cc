// Shared helpers of the test suite.
#include "tests/test_util.h"

#include "stereodock/marker/marker_view.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "stereodock/geometry/sphere_silhouette.h"

namespace stereodock::testing {

using geometry::Isometry3;
using geometry::Vec3;

Isometry3 RandomVisiblePose(const geometry::StereoRig& rig, const marker::MarkerModel& marker,
                            const PoseRanges& r, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double d2r = M_PI / 180.0;
  for (int attempt = 0; attempt < 100000; ++attempt) {
    const double x = r.x_min_m + (r.x_max_m - r.x_min_m) * 0.5 * (u(rng) + 1.0);
    // One draw at a time, z first: as GCC evaluated the former one-expression draw on x86-64,
    // and the same on aarch64 (a call's argument order is unspecified; docs/simd.md).
    const double uz = u(rng), uy = u(rng);
    const Vec3 p(x, r.y_abs_m * uy, r.z_abs_m * uz);
    const double roll = r.roll_abs_deg * d2r * u(rng), pitch = r.pitch_abs_deg * d2r * u(rng),
                 yaw = r.yaw_abs_deg * d2r * u(rng);
    const Isometry3 T = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(roll, pitch, yaw), p);
    if (marker::AllSpheresInside(rig, marker, T, r.margin_px)) return T;
  }
  return Isometry3::Identity();
}

double PositionError(const Isometry3& a, const Isometry3& b) {
  return (a.translation() - b.translation()).norm();
}

double RotationError(const Isometry3& a, const Isometry3& b) {
  return geometry::RotationAngleBetween(a.rotation(), b.rotation());
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::ceil(q * v.size())) - (q > 0 ? 1 : 0);
  return v[std::min(k, v.size() - 1)];
}

int Scaled(int n, int minimum) {
#ifdef STEREODOCK_TEST_SANITIZED
  return std::max(minimum, n / 5);
#else
  (void)minimum;
  return n;
#endif
}

bool Sanitized() {
#ifdef STEREODOCK_TEST_SANITIZED
  return true;
#else
  return false;
#endif
}

std::string MakeTempDir(const std::string& tag) {
  namespace fs = std::filesystem;
  const fs::path base = fs::temp_directory_path() / "stereodock_tests";
  fs::create_directories(base);
  std::random_device rd;
  for (int i = 0; i < 1000; ++i) {
    const fs::path p = base / (tag + "_" + std::to_string(rd()));
    if (fs::create_directory(p)) return p.string();
  }
  return (base / tag).string();
}

}  // namespace stereodock::testing
