// Marker shadows: casters in M, analytic penumbra and exact hard-shadow tests (shadows.h).
#include "stereodock/render/shadows.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "stereodock/render/occluder_placement.h"

namespace stereodock::render {

using geometry::Vec3;

bool ShadowOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(sky_angular_radius_deg >= 0.0 && sky_angular_radius_deg <= 20.0))
    return fail("shadows.sky_angular_radius_deg must be in 0..20");
  if (!(led_radius_m >= 0.0 && led_radius_m <= 0.1)) return fail("shadows.led_radius_m must be in 0..0.1 m");
  return true;
}

namespace internal {

namespace {

// Closest points of the segments p + s d (s in [0, s_max]) and a + t u (t in [0, 1]):
// returns t; `s_out` the ray's parameter. (Ericson, Real-Time Collision Detection §5.1.9.)
double ClosestOnSegment(const Vec3& p, const Vec3& d, double s_max, const Vec3& a, const Vec3& u,
                        double* s_out) {
  const Vec3 w0 = p - a;
  const double A = d.dot(d), B = d.dot(u), C = u.dot(u), D = d.dot(w0), E = u.dot(w0);
  const double den = A * C - B * B;
  double s = den > 1e-15 * A * C ? std::clamp((B * E - C * D) / den, 0.0, s_max) : 0.0;
  double t = (B * s + E) / C;
  if (t < 0.0 || t > 1.0) {
    t = std::clamp(t, 0.0, 1.0);
    s = std::clamp((B * t - D) / A, 0.0, s_max);
  }
  *s_out = s;
  return t;
}

// Disc of radius a: area on the side x > x0 of a chord.
double AreaBeyond(double a, double x0) {
  if (x0 >= a) return 0.0;
  if (x0 <= -a) return M_PI * a * a;
  return a * a * std::acos(x0 / a) - x0 * std::sqrt(a * a - x0 * x0);
}

// Fraction of the light's disc (angular radius alpha, centre along l) hidden by a sphere.
double SphereOcclusion(const Vec3& p, const Vec3& l, double alpha, double range, const Vec3& c, double r) {
  const Vec3 v = c - p;
  const double dist = v.norm();
  if (dist <= r) return 1.0;
  if (dist - r > range) return 0.0;  // wholly behind the light
  const double beta = std::asin(r / dist);
  const double theta = std::acos(std::clamp(v.dot(l) / dist, -1.0, 1.0));
  if (theta >= alpha + beta) return 0.0;
  if (alpha <= 0.0) return 1.0;
  return DiscCoveredFraction(alpha, beta, theta);
}

}  // namespace

double DiscInBandFraction(double a, double b, double h) {
  if (a <= 0.0) return std::abs(h) < b ? 1.0 : 0.0;
  return std::clamp((AreaBeyond(a, h - b) - AreaBeyond(a, h + b)) / (M_PI * a * a), 0.0, 1.0);
}

MarkerShadows::MarkerShadows(const world::World& world) {
  std::vector<ShadowCaster> c;
  const auto& st = world.station;
  for (const auto& sp : world.marker.spheres) {
    c.push_back({sp.center_M, sp.center_M, sp.radius_m});
    c.push_back({Vec3::Zero(), sp.center_M, st.arm_radius_m});
  }
  c.push_back({Vec3::Zero(), Vec3::Zero(), st.post_radius_m});
  c.push_back({Vec3::Zero(), Vec3(st.back_x_m, 0.0, 0.0), st.post_radius_m});
  *this = MarkerShadows(std::move(c));
}

MarkerShadows::MarkerShadows(std::vector<ShadowCaster> casters) : casters_(std::move(casters)) {
  if (casters_.empty()) return;
  Vec3 sum = Vec3::Zero();
  for (const auto& k : casters_) sum += k.a_M + k.b_M;
  bound_center_M_ = sum / (2.0 * static_cast<double>(casters_.size()));
  bound_radius_m_ = 0.0;
  for (const auto& k : casters_)
    bound_radius_m_ = std::max({bound_radius_m_, (k.a_M - bound_center_M_).norm() + k.radius_m,
                                (k.b_M - bound_center_M_).norm() + k.radius_m});
}

double MarkerShadows::Visibility(const Vec3& p, const Vec3& l, double alpha, double range) const {
  if (casters_.empty()) return 1.0;
  const double s_max = std::isfinite(range) ? range : 1e3;
  {
    // Quick reject: the light's cone misses the casters' bounding sphere.
    const Vec3 v = bound_center_M_ - p;
    const double dist = v.norm();
    if (dist > bound_radius_m_) {
      if (dist - bound_radius_m_ > s_max) return 1.0;
      const double theta = std::acos(std::clamp(v.dot(l) / dist, -1.0, 1.0));
      if (theta >= alpha + std::asin(bound_radius_m_ / dist)) return 1.0;
    }
  }
  double vis = 1.0;
  for (const ShadowCaster& k : casters_) {
    const Vec3 u = k.b_M - k.a_M;
    const double r = k.radius_m;
    if (u.squaredNorm() < 1e-18) {
      vis *= 1.0 - SphereOcclusion(p, l, alpha, s_max, k.a_M, r);
    } else if (alpha <= 0.0) {
      // Hard: the ray segment passes within r of the axis segment (exact for a capsule).
      double s;
      const double t = ClosestOnSegment(p, l, s_max, k.a_M, u, &s);
      if ((p + s * l - (k.a_M + t * u)).squaredNorm() < r * r) return 0.0;
    } else {
      double s;
      const double t = ClosestOnSegment(p, l, s_max, k.a_M, u, &s);
      const Vec3 q = k.a_M + t * u;
      if (t <= 0.0 || t >= 1.0 || s <= 0.0 || s >= s_max) {
        vis *= 1.0 - SphereOcclusion(p, l, alpha, s_max, q, r);  // an end cap, or beside p
        continue;
      }
      const double dist = (q - p).norm();
      if (dist <= r) return 0.0;
      const Vec3 n = (k.a_M - p).cross(u);
      const double nn = n.norm();
      if (nn < 1e-15) {
        vis *= 1.0 - SphereOcclusion(p, l, alpha, s_max, q, r);
        continue;
      }
      // The caster is seen as a band about the great circle of the plane through p and its
      // axis; the light's centre is theta off that plane.
      const double theta = std::asin(std::min(1.0, std::abs(l.dot(n)) / nn));
      vis *= 1.0 - DiscInBandFraction(alpha, std::asin(r / dist), theta);
    }
    if (vis <= 0.0) return 0.0;
  }
  return std::clamp(vis, 0.0, 1.0);
}

}  // namespace internal
}  // namespace stereodock::render
