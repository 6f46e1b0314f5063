// The fast fitness path (float, SIMD, footprint culling) against the obvious double
// implementation internal::EvaluateReference (docs/fitness.md §2): the same match counts except for
// points within float rounding (~1e-5 px) of a pixel boundary, so
// |F_fast - F_ref| <= 2 / inner_points always and F_fast == F_ref in >= 99 % of cases.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "stereodock/estimation/fitness.h"
#include "stereodock/estimation/search_space.h"
#include "stereodock/render/marker_renderer.h"
#include "tests/test_util.h"

namespace stereodock::estimation {
namespace {

using geometry::Isometry3;
using geometry::Vec3;

vision::StereoCodes Codes(const marker::MarkerModel& marker, const render::StereoImages& im) {
  vision::HueMasker masker(marker);
  vision::StereoCodes codes;
  for (int c = 0; c < 2; ++c) masker.Compute(im.image[c], &codes.code[c]);
  return codes;
}

// A candidate near `truth`: up to `pos_m` per axis and `eps` per ε component.
Isometry3 Near(const Isometry3& truth, double pos_m, double eps, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  geometry::PoseParams p = geometry::FromIsometry(truth);
  for (int d = 0; d < 3; ++d) p.position_m[d] += pos_m * u(rng);
  for (int d = 0; d < 3; ++d) p.epsilon[d] += eps * u(rng);
  return geometry::ToIsometry(p);
}

// A candidate uniform over the GA's search space (docs/fitness.md §3).
Isometry3 RandomInSpace(std::mt19937_64& rng) {
  const SearchSpace space;
  const optim::SearchBox box = space.Box();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double p[6];
  for (int d = 0; d < 6; ++d) p[d] = box.lower[d] + (box.upper[d] - box.lower[d]) * u(rng);
  return space.ToPose(p);
}

// SphereFitness from reference counts (same weights and order as the fast path).
double SphereFitnessReference(const FitnessFunction& fitness, const vision::StereoCodes& codes,
                              int index, const Vec3& center_H) {
  const FitnessOptions& o = fitness.options();
  const double wi = 1.0 / o.inner_points, wo = o.outer_weight / o.outer_points;
  double total = 0.0;
  for (int c = 0; c < 2; ++c) {
    int inner = 0, outer = 0;
    internal::CountMatchesReference(fitness, codes.code[c], geometry::kSides[c], index,
                                    fitness.rig().C_T_H(geometry::kSides[c]) * center_H,
                                    &inner, &outer);
    total += inner * wi - outer * wo;
  }
  return 0.5 * total;
}

// Tallies fast-vs-reference agreement over many candidates.
struct Agreement {
  int total = 0, equal = 0;
  double worst = 0.0;
  void Add(double fast, double ref) {
    ++total;
    equal += fast == ref;
    worst = std::max(worst, std::abs(fast - ref));
  }
  double equal_fraction() const { return total ? double(equal) / total : 1.0; }
};

class FitnessFastEquivalenceTest : public ::testing::Test {
 protected:
  geometry::StereoRig rig_ = geometry::StereoRig::Default();
  marker::MarkerModel marker_ = marker::MarkerModel::Default();
};

TEST_F(FitnessFastEquivalenceTest, RenderedImagesNearAndRandomCandidates) {
  std::mt19937_64 rng(20261214);
  render::RenderOptions ro;
  ro.noise_sigma = 2.0;
  const FitnessFunction fitness(rig_, marker_, FitnessOptions{});
  Agreement a;
  for (int scene = 0; scene < 25; ++scene) {
    ro.noise_seed = scene;
    const Isometry3 truth = testing::RandomVisiblePose(rig_, marker_, {}, rng);
    const auto codes = Codes(marker_, render::MarkerRenderer(rig_, ro).Render(marker_, truth));
    for (int k = 0; k < 400; ++k) {
      const Isometry3 T = k < 150   ? Near(truth, 0.003, 0.005, rng)
                          : k < 250 ? Near(truth, 0.03, 0.05, rng)
                                    : RandomInSpace(rng);
      a.Add(fitness.Evaluate(codes, T), internal::EvaluateReference(fitness, codes, T));
    }
  }
  EXPECT_LE(a.worst, 2.0 / fitness.options().inner_points);
  EXPECT_GE(a.equal_fraction(), 0.99) << a.equal << " of " << a.total;
}

TEST_F(FitnessFastEquivalenceTest, PerSphereTermsAndSphereFitnessMatch) {
  std::mt19937_64 rng(7);
  const FitnessFunction fitness(rig_, marker_, FitnessOptions{});
  const FitnessOptions& o = fitness.options();
  int pairs = 0, equal_pairs = 0;
  Agreement sphere;
  for (int scene = 0; scene < 10; ++scene) {
    const Isometry3 truth = testing::RandomVisiblePose(rig_, marker_, {}, rng);
    const auto codes = Codes(marker_, render::MarkerRenderer(rig_, {}).Render(marker_, truth));
    for (int k = 0; k < 100; ++k) {
      const Isometry3 T = k % 2 ? Near(truth, 0.01, 0.02, rng) : RandomInSpace(rng);
      const FitnessDetail d = fitness.EvaluateDetail(codes, T);
      EXPECT_NEAR(d.fitness, fitness.Evaluate(codes, T), 1e-12);
      for (int c = 0; c < 2; ++c) {
        for (int i = 0; i < marker_.size(); ++i) {
          int inner = 0, outer = 0;
          internal::CountMatchesReference(
              fitness, codes.code[c], geometry::kSides[c], i,
              rig_.C_T_H(geometry::kSides[c]) * (T * marker_.spheres[i].center_M), &inner, &outer);
          const double di = std::abs(d.inner_fraction[c][i] * o.inner_points - inner);
          const double dout = std::abs(d.outer_fraction[c][i] * o.outer_points - outer);
          EXPECT_LE(di, 2.5);
          EXPECT_LE(dout, 2.5);
          ++pairs;
          equal_pairs += di < 0.5 && dout < 0.5;
        }
      }
      for (int i = 0; i < marker_.size(); ++i) {
        const Vec3 center_H = T * marker_.spheres[i].center_M;
        sphere.Add(fitness.SphereFitness(codes, i, center_H),
                   SphereFitnessReference(fitness, codes, i, center_H));
      }
    }
  }
  EXPECT_GE(double(equal_pairs) / pairs, 0.99) << equal_pairs << " of " << pairs;
  EXPECT_GE(sphere.equal_fraction(), 0.99);
  EXPECT_LE(sphere.worst, 2.0 / o.inner_points);
}

// The marker straddling the image border: the clipped path, and footprints wholly off the
// image, must count exactly the on-raster points.
TEST_F(FitnessFastEquivalenceTest, MarkerAcrossTheImageBorder) {
  std::mt19937_64 rng(11);
  const FitnessFunction fitness(rig_, marker_, FitnessOptions{});
  Agreement b;
  const Vec3 positions[] = {{0.45, 0.25, 0.0},  {0.45, -0.25, 0.0}, {0.45, 0.0, 0.2},
                            {0.45, 0.0, -0.2},  {0.35, 0.2, 0.15},  {0.3, -0.2, -0.15}};
  for (const Vec3& p : positions) {
    const Isometry3 truth = geometry::MakeIsometry(geometry::Mat3::Identity(), p);
    const auto codes = Codes(marker_, render::MarkerRenderer(rig_, {}).Render(marker_, truth));
    for (int k = 0; k < 300; ++k) {
      const Isometry3 T = Near(truth, 0.02, 0.05, rng);
      b.Add(fitness.Evaluate(codes, T), internal::EvaluateReference(fitness, codes, T));
    }
  }
  EXPECT_LE(b.worst, 2.0 / fitness.options().inner_points);
  EXPECT_GE(b.equal_fraction(), 0.99) << b.equal << " of " << b.total;
}

// Section sizes that are not multiples of the SIMD width, and larger than one batch.
TEST_F(FitnessFastEquivalenceTest, PatternSizesOfAnyLength) {
  std::mt19937_64 rng(3);
  const Isometry3 truth = testing::RandomVisiblePose(rig_, marker_, {}, rng);
  const auto codes = Codes(marker_, render::MarkerRenderer(rig_, {}).Render(marker_, truth));
  for (const auto& [ni, no] : std::vector<std::pair<int, int>>{
           {1, 1}, {5, 7}, {48, 48}, {63, 65}, {100, 130}, {257, 31}}) {
    FitnessOptions o;
    o.inner_points = ni;
    o.outer_points = no;
    const FitnessFunction fitness(rig_, marker_, o);
    Agreement a;
    for (int k = 0; k < 300; ++k) {
      const Isometry3 T = k % 3 ? Near(truth, 0.01, 0.02, rng) : RandomInSpace(rng);
      a.Add(fitness.Evaluate(codes, T), internal::EvaluateReference(fitness, codes, T));
    }
    EXPECT_LE(a.worst, 2.0 / ni) << ni << "/" << no;
    EXPECT_GE(a.equal_fraction(), 0.98) << ni << "/" << no << ": " << a.equal << " of " << a.total;
  }
}

// Random bits everywhere: the worst case for boundary sensitivity (neighbouring pixels
// differ half of the time), on code images that are views into larger buffers (step >
// width), with footprints from tiny to larger than the image.
TEST_F(FitnessFastEquivalenceTest, RandomCodeImagesWithPaddedRows) {
  std::mt19937_64 rng(5);
  cv::Mat big[2];
  vision::StereoCodes codes;
  for (int c = 0; c < 2; ++c) {
    big[c].create(rig_.height() + 3, rig_.width() + 37, CV_8UC1);
    cv::randu(big[c], 0, 256);
    codes.code[c] = big[c](cv::Rect(5, 2, rig_.width(), rig_.height()));
  }
  const FitnessFunction fitness(rig_, marker_, FitnessOptions{});
  Agreement a;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 3000; ++k) {
    Isometry3 T = RandomInSpace(rng);
    if (k % 3 == 0) T.translation().x() = 0.03 + 0.2 * (u(rng) + 1.0);  // very close
    a.Add(fitness.Evaluate(codes, T), internal::EvaluateReference(fitness, codes, T));
  }
  EXPECT_LE(a.worst, 2.0 / fitness.options().inner_points);
  EXPECT_GE(a.equal_fraction(), 0.99) << a.equal << " of " << a.total;
}

// Spheres behind, touching or barely in front of the left camera: no silhouette, or a
// footprint far larger than the image (which the fast path hands to the reference).
TEST_F(FitnessFastEquivalenceTest, DegenerateDepths) {
  const FitnessFunction fitness(rig_, marker_, FitnessOptions{});
  const cv::Mat all(rig_.height(), rig_.width(), CV_8UC1, cv::Scalar(0x07));
  const vision::StereoCodes codes{{all, all}};
  const double r = marker_.spheres[0].radius_m;
  for (double z : {-1.0, 0.0, 0.5 * r, r, r * (1 + 1e-9), r * 1.0001, r * 1.01, 1.5 * r, 0.1}) {
    for (double x : {0.0, 0.01, 0.2, 3.0}) {
      const Vec3 center_H = rig_.H_T_C(geometry::Side::kLeft) * Vec3(x, -0.5 * x, z);
      const double f = fitness.SphereFitness(codes, 0, center_H);
      EXPECT_TRUE(std::isfinite(f));
      EXPECT_NEAR(f, SphereFitnessReference(fitness, codes, 0, center_H),
                  2.0 / fitness.options().inner_points)
          << "z " << z << " x " << x;
    }
  }
}

TEST_F(FitnessFastEquivalenceTest, DistortedRigTakesTheReferencePath) {
  geometry::CameraIntrinsics k;
  k.distortion = {-0.25, 0.08, 0.001, -0.0005, -0.01};
  const geometry::StereoRig rig(k, k, geometry::Mat3::Identity(), Vec3(-0.16, 0.0, 0.0));
  std::mt19937_64 rng(9);
  const FitnessFunction fitness(rig, marker_, FitnessOptions{});
  const Isometry3 truth = testing::RandomVisiblePose(rig, marker_, {}, rng);
  const auto codes = Codes(marker_, render::MarkerRenderer(rig, {}).Render(marker_, truth));
  for (int k2 = 0; k2 < 200; ++k2) {
    const Isometry3 T = k2 % 2 ? Near(truth, 0.01, 0.02, rng) : RandomInSpace(rng);
    EXPECT_EQ(fitness.Evaluate(codes, T), internal::EvaluateReference(fitness, codes, T));
  }
}

}  // namespace
}  // namespace stereodock::estimation
