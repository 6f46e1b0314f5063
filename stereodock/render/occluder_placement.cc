// Occluder placement by hidden fraction (see occluder_placement.h).
#include "stereodock/render/occluder_placement.h"

#include <algorithm>
#include <cmath>

namespace stereodock::render {

using geometry::Vec3;

double EqualDiscOverlapDistance(double fraction) {
  auto overlap = [](double d) {  // d in units of r, 0..2
    return (2.0 * std::acos(d / 2.0) - 0.5 * d * std::sqrt(4.0 - d * d)) / M_PI;
  };
  if (fraction >= 1.0) return 0.0;
  if (fraction <= 0.0) return 2.0;
  double lo = 0.0, hi = 2.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (overlap(mid) > fraction ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double DiscCoveredFraction(double a, double b, double d) {
  if (a <= 0.0) return 0.0;
  if (d >= a + b) return 0.0;
  if (d <= std::abs(b - a)) return b >= a ? 1.0 : (b * b) / (a * a);
  // Lens area of two intersecting circles.
  const double ca = std::clamp((d * d + a * a - b * b) / (2.0 * d * a), -1.0, 1.0);
  const double cb = std::clamp((d * d + b * b - a * a) / (2.0 * d * b), -1.0, 1.0);
  const double area = a * a * std::acos(ca) + b * b * std::acos(cb) -
                      0.5 * std::sqrt(std::max(0.0, (-d + a + b) * (d + a - b) * (d - a + b) * (d + a + b)));
  return std::clamp(area / (M_PI * a * a), 0.0, 1.0);
}

double HiddenFraction(const Vec3& eye, const Vec3& sphere_center, double sphere_radius_m,
                      const Vec3& occluder_center, double occluder_radius_m) {
  const Vec3 s = sphere_center - eye, o = occluder_center - eye;
  const double ds = s.norm(), dob = o.norm();
  if (ds <= sphere_radius_m || dob <= occluder_radius_m) return 1.0;  // eye inside one of them
  if (dob >= ds) return 0.0;  // behind (or beside at the same range): does not hide it
  const double a = std::asin(sphere_radius_m / ds), b = std::asin(occluder_radius_m / dob);
  const double theta = std::acos(std::clamp(s.dot(o) / (ds * dob), -1.0, 1.0));
  return DiscCoveredFraction(a, b, theta);
}

Occluder OccluderForFraction(const Vec3& sphere_center, double sphere_radius_m,
                             const std::vector<Vec3>& eyes, double fraction, const Vec3& side,
                             double standoff_m) {
  Vec3 eye = Vec3::Zero();
  for (const Vec3& e : eyes) eye += e;
  if (!eyes.empty()) eye /= static_cast<double>(eyes.size());
  const Vec3 view = sphere_center - eye;
  const double D = view.norm();
  const Vec3 u = view / D;
  Vec3 perp = side - side.dot(u) * u;
  if (perp.norm() < 1e-9) perp = u.unitOrthogonal();
  perp.normalize();
  auto mean_hidden = [&](const Vec3& c, double r) {
    double sum = 0.0;
    for (const Vec3& e : eyes) sum += HiddenFraction(e, sphere_center, sphere_radius_m, c, r);
    return eyes.empty() ? 0.0 : sum / static_cast<double>(eyes.size());
  };
  fraction = std::clamp(fraction, 0.0, 1.0);
  // Occluder of `scale` times the sphere's angular size (seen from the eyes' mean), its
  // standoff raised when needed so that the two spheres stay 5 mm apart.
  auto make = [&](double scale, double offset) {
    const double r0 = scale * sphere_radius_m;
    const double s = std::max(standoff_m, sphere_radius_m + r0 + 0.005);
    Occluder o;
    o.radius_m = r0 * (D - s) / D;
    o.center_W = sphere_center - s * u + perp * offset;
    return o;
  };
  if (fraction <= 0.0) {
    Occluder o = make(1.0, 0.0);
    o.center_W += perp * (3.0 * (o.radius_m + sphere_radius_m));  // well clear
    return o;
  }
  // The eyes see the occluder shifted against the sphere by their parallax, so a disc of the
  // sphere's size cannot hide it all from both: grow it until the centred disc reaches the
  // fraction (at 1: in every eye, for a disc 10 % smaller than the one returned).
  double scale = 1.0;
  for (int i = 0; i < 200; ++i, scale *= 1.02) {
    const Occluder o = make(scale, 0.0);
    if (fraction >= 1.0) {
      bool all = true;
      for (const Vec3& e : eyes)
        all &= HiddenFraction(e, sphere_center, sphere_radius_m, o.center_W, o.radius_m / 1.1) >= 1.0;
      if (all) return o;
    } else if (mean_hidden(o.center_W, o.radius_m) >= fraction) {
      break;
    }
  }
  if (fraction >= 1.0) return make(scale, 0.0);
  // The hidden fraction falls monotonically with the sideways offset: bisect on it.
  const double reach = 2.5 * (scale + 1.0) * sphere_radius_m;
  double lo = 0.0, hi = reach;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    const Occluder o = make(scale, mid);
    (mean_hidden(o.center_W, o.radius_m) > fraction ? lo : hi) = mid;
  }
  return make(scale, 0.5 * (lo + hi));
}

}  // namespace stereodock::render
