// Marker shadows (render/shadows.h): hard shadows agree with a plain ray test, the analytic
// penumbra agrees with an area light sampled by many jittered rays, casters behind a point
// light cast nothing, the band formula has its limits.
#include "stereodock/render/shadows.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/test_util.h"

namespace stereodock::render::internal {
namespace {

using geometry::Vec3;

// Does the ray p + s l, 0 < s < range, pass within r of the segment a-b (a capsule; a == b a
// sphere)? By dense sampling of the segment and the closest point of the ray to each sample:
// a check independent of shadows.cc's closed forms.
bool RayHitsCapsule(const Vec3& p, const Vec3& l, double range, const ShadowCaster& k) {
  for (int i = 0; i <= 400; ++i) {
    const Vec3 q = k.a_M + (k.b_M - k.a_M) * (i / 400.0);
    const double s = std::clamp((q - p).dot(l), 0.0, range);
    if ((p + s * l - q).norm() < k.radius_m) return true;
  }
  return false;
}

// Visible fraction of a disc light (angular radius alpha about l) by n rays through a
// jittered polar grid on the disc (equal-area rings), each tested with RayHitsCapsule.
double SampledVisibility(const std::vector<ShadowCaster>& casters, const Vec3& p, const Vec3& l, double alpha,
                         double range, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Vec3 e1 = l.unitOrthogonal(), e2 = l.cross(e1);
  constexpr int kRings = 24, kPerRing = 48;
  int lit = 0;
  for (int i = 0; i < kRings; ++i)
    for (int j = 0; j < kPerRing; ++j) {
      const double rho = alpha * std::sqrt((i + u(rng)) / kRings), phi = 2.0 * M_PI * (j + u(rng)) / kPerRing;
      const Vec3 d = (l + std::tan(rho) * (std::cos(phi) * e1 + std::sin(phi) * e2)).normalized();
      bool hit = false;
      for (const auto& k : casters) hit |= RayHitsCapsule(p, d, range, k);
      lit += !hit;
    }
  return static_cast<double>(lit) / (kRings * kPerRing);
}

TEST(ShadowsTest, HardShadowIsTheRayTestOfTheMarkersParts) {
  const world::World w = world::DefaultWorld();
  const MarkerShadows shadows(w);
  ASSERT_EQ(shadows.casters().size(), 2 * w.marker.spheres.size() + 2);
  // Receivers on the plate's front (x_M = back), lights from in front of it, random.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uy(-0.15, 0.15), uz(-0.15, 0.12), ul(-0.6, 0.6);
  int blocked = 0, n = testing::Scaled(3000, 600);
  for (int i = 0; i < n; ++i) {
    const Vec3 p(w.station.back_x_m - 1e-4, uy(rng), uz(rng));
    const Vec3 l = Vec3(-1.0, ul(rng), ul(rng)).normalized();
    const bool hit = [&] {
      for (const auto& k : shadows.casters())
        if (RayHitsCapsule(p, l, 1e3, k)) return true;
      return false;
    }();
    const double v = shadows.Visibility(p, l, 0.0, HUGE_VAL);
    ASSERT_TRUE(v == 0.0 || v == 1.0) << v;
    // The dense sampling misses only grazing rays (within ~0.1 mm of a surface).
    if (hit != (v == 0.0)) {
      double closest = 1e9;
      for (const auto& k : shadows.casters())
        for (int j = 0; j <= 400; ++j) {
          const Vec3 q = k.a_M + (k.b_M - k.a_M) * (j / 400.0);
          const double s = std::max(0.0, (q - p).dot(l));
          closest = std::min(closest, std::abs((p + s * l - q).norm() - k.radius_m));
        }
      EXPECT_LT(closest, 2e-4) << "p " << p.transpose() << " l " << l.transpose();
    }
    blocked += v == 0.0;
  }
  EXPECT_GT(blocked, n / 50);  // the test saw shadows at all
  EXPECT_LT(blocked, n / 2);
}

TEST(ShadowsTest, PenumbraAgreesWithASampledAreaLight) {
  // One caster at a time (a sphere, or a capsule whose middle the light's axis passes) and
  // receivers 5-15 cm behind it, lights of 1-6°, centred anywhere from the caster's middle
  // to beyond its edge.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0, sum = 0.0;
  const int n = testing::Scaled(120, 30);
  for (int i = 0; i < n; ++i) {
    const bool capsule = i % 2 == 1;
    const double r = 0.004 + 0.016 * u(rng);
    ShadowCaster k;
    k.radius_m = r;
    if (capsule) {
      const double phi = 2.0 * M_PI * u(rng);  // across the light's axis (within ±6°)
      const Vec3 axis = Vec3(0.2 * (u(rng) - 0.5), std::cos(phi), std::sin(phi)).normalized();
      k.a_M = -0.05 * axis;
      k.b_M = 0.05 * axis;
    }
    const double depth = 0.05 + 0.1 * u(rng);
    const double alpha = (1.0 + 5.0 * u(rng)) * M_PI / 180.0;
    const double beta = std::asin(r / depth);
    const double offset = (alpha + beta) * 1.2 * u(rng);  // light centre off the caster's middle
    const Vec3 p(depth, 0.0, 0.0);
    const Vec3 side = capsule ? k.b_M.cross(Vec3(1, 0, 0)).normalized() : Vec3(0, 1, 0);
    const Vec3 l = (Vec3(-1, 0, 0) + std::tan(offset) * side).normalized();
    const MarkerShadows one({k});
    const double a = one.Visibility(p, l, alpha, HUGE_VAL);
    const double m = SampledVisibility({k}, p, l, alpha, 1e3, rng);
    worst = std::max(worst, std::abs(a - m));
    sum += std::abs(a - m);
    EXPECT_NEAR(a, m, 0.05) << (capsule ? "capsule" : "sphere") << " r " << r << " depth " << depth << " alpha "
                            << alpha << " offset " << offset;
  }
  EXPECT_LT(sum / n, 0.015) << "worst " << worst;
}

TEST(ShadowsTest, SoftShadowFallsOffMonotonicallyAcrossThePenumbra) {
  const MarkerShadows one({{Vec3::Zero(), Vec3::Zero(), 0.02}});
  const Vec3 p(0.1, 0.0, 0.0);
  const double alpha = 3.0 * M_PI / 180.0, beta = std::asin(0.02 / 0.1);
  double last = -1.0;
  for (int i = 0; i <= 40; ++i) {
    const double off = (beta + 1.5 * alpha) * i / 40.0;
    const double v = one.Visibility(p, Vec3(-std::cos(off), std::sin(off), 0.0), alpha, HUGE_VAL);
    EXPECT_GE(v, last - 1e-12) << off;
    last = v;
    if (off < beta - alpha - 1e-3) {
      EXPECT_EQ(v, 0.0) << off;  // umbra
    }
    if (off > beta + alpha + 1e-3) {
      EXPECT_EQ(v, 1.0) << off;  // fully lit
    }
  }
  // On the caster's limb about half the light shows (a bit more: the limb is convex).
  const double limb = one.Visibility(p, Vec3(-std::cos(beta), std::sin(beta), 0.0), alpha, HUGE_VAL);
  EXPECT_GT(limb, 0.45);
  EXPECT_LT(limb, 0.6);
}

TEST(ShadowsTest, CastersBehindAPointLightCastNothing) {
  const MarkerShadows one({{Vec3::Zero(), Vec3::Zero(), 0.02}});
  const Vec3 p(0.1, 0.0, 0.0), l(-1.0, 0.0, 0.0);
  EXPECT_EQ(one.Visibility(p, l, 0.0, 0.05), 1.0);   // the light sits between p and the sphere
  EXPECT_EQ(one.Visibility(p, l, 0.0, 0.5), 0.0);    // the sphere between p and the light
  EXPECT_EQ(one.Visibility(p, -l, 0.0, HUGE_VAL), 1.0);  // light on the other side
}

TEST(ShadowsTest, DiscInBandFractionHasItsLimits) {
  EXPECT_DOUBLE_EQ(DiscInBandFraction(1.0, 2.0, 0.5), 1.0);   // band covers the disc
  EXPECT_DOUBLE_EQ(DiscInBandFraction(1.0, 0.5, 3.0), 0.0);   // band beside it
  // Centred band of half-width b: (2/π)(asin(b) + b sqrt(1 - b²)) for a unit disc.
  for (double b : {0.1, 0.3, 0.7}) {
    const double expect = 2.0 / M_PI * (std::asin(b) + b * std::sqrt(1.0 - b * b));
    EXPECT_NEAR(DiscInBandFraction(1.0, b, 0.0), expect, 1e-12) << b;
    EXPECT_NEAR(DiscInBandFraction(1.0, b, 0.2), DiscInBandFraction(1.0, b, -0.2), 1e-12);
  }
  EXPECT_EQ(DiscInBandFraction(0.0, 0.5, 0.3), 1.0);  // a point light inside the band
  EXPECT_EQ(DiscInBandFraction(0.0, 0.5, 0.7), 0.0);
}

TEST(ShadowsTest, InvalidOptionsAreRejected) {
  ShadowOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.sky_angular_radius_deg = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("sky_angular_radius_deg"), std::string::npos);
  o = ShadowOptions{};
  o.led_radius_m = NAN;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("led_radius_m"), std::string::npos);
}

}  // namespace
}  // namespace stereodock::render::internal
