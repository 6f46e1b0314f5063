// Fitness (docs/fitness.md §2): maximal at the true pose of rendered images and falling off around
// it over many random poses; limiting cases of the inner/outer terms.
#include "stereodock/estimation/fitness.h"

#include <random>

#include <gtest/gtest.h>

#include "stereodock/render/marker_renderer.h"
#include "tests/test_util.h"

namespace stereodock::estimation {
namespace {

using geometry::Isometry3;
using geometry::Vec3;

vision::StereoCodes CodesOf(const render::StereoImages& im, const marker::MarkerModel& m) {
  vision::HueMasker masker(m);
  vision::StereoCodes codes;
  for (int c = 0; c < 2; ++c) masker.Compute(im.image[c], &codes.code[c]);
  return codes;
}

// T moved by d_H and turned by `angle` about the H axis `axis` through the marker origin.
Isometry3 Shift(const Isometry3& T, const Vec3& d_H, double angle = 0.0,
                const Vec3& axis = Vec3::UnitZ()) {
  Isometry3 out = T;
  out.translation() += d_H;
  out.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix() * T.linear();
  return out;
}

class FitnessTest : public ::testing::Test {
 protected:
  geometry::StereoRig rig_ = geometry::StereoRig::Default();
  marker::MarkerModel marker_ = marker::MarkerModel::Default();
  render::MarkerRenderer renderer_{rig_, render::RenderOptions{}};
  FitnessFunction fitness_{rig_, marker_, FitnessOptions{}};
};

TEST_F(FitnessTest, TruePoseScoresNearOneInBothCameras) {
  std::mt19937_64 rng(20);
  for (int k = 0; k < 20; ++k) {
    const Isometry3 T = testing::RandomVisiblePose(rig_, marker_, {}, rng);
    const auto codes = CodesOf(renderer_.Render(marker_, T), marker_);
    const FitnessDetail d = fitness_.EvaluateDetail(codes, T);
    EXPECT_GT(d.fitness, 0.9);
    EXPECT_GT(d.camera_fitness[0], 0.85);
    EXPECT_GT(d.camera_fitness[1], 0.85);
    EXPECT_NEAR(d.fitness, fitness_.Evaluate(codes, T), 1e-12);
  }
}

TEST_F(FitnessTest, FallsOffAroundTheTruePoseOverRandomPoses) {
  // Moves of one sphere radius across the line of sight, 60 mm along it, and 8° of roll
  // all lose fitness, for every random pose. Yaw moves the side spheres mostly along the
  // line of sight, where the fitness is weak (docs/fitness.md §4): 15° of yaw still loses some.
  std::mt19937_64 rng(21);
  for (int k = 0; k < 30; ++k) {
    const Isometry3 T = testing::RandomVisiblePose(rig_, marker_, {}, rng);
    const auto codes = CodesOf(renderer_.Render(marker_, T), marker_);
    const double f0 = fitness_.Evaluate(codes, T);
    for (const Vec3& d : {Vec3(0, 0.02, 0), Vec3(0, -0.02, 0), Vec3(0, 0, 0.02), Vec3(0, 0, -0.02),
                          Vec3(0.06, 0, 0), Vec3(-0.06, 0, 0)}) {
      EXPECT_LT(fitness_.Evaluate(codes, Shift(T, d)), f0 - 0.1) << d.transpose();
    }
    EXPECT_LT(fitness_.Evaluate(codes, Shift(T, Vec3::Zero(), 8 * M_PI / 180, Vec3::UnitX())), f0 - 0.05);
    EXPECT_LT(fitness_.Evaluate(codes, Shift(T, Vec3::Zero(), 15 * M_PI / 180)), f0);
    // and the fall-off is monotone along y over the first radius
    double prev = f0;
    for (double dy = 0.004; dy <= 0.02; dy += 0.004) {
      const double f = fitness_.Evaluate(codes, Shift(T, Vec3(0, dy, 0)));
      EXPECT_LE(f, prev + 0.02);
      prev = f;
    }
  }
}

TEST_F(FitnessTest, TruePoseIsTheMaximumOfALocalGrid) {
  std::mt19937_64 rng(22);
  const Isometry3 T = testing::RandomVisiblePose(rig_, marker_, {}, rng);
  const auto codes = CodesOf(renderer_.Render(marker_, T), marker_);
  const double f0 = fitness_.Evaluate(codes, T);
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j)
      if (std::abs(i) + std::abs(j) >= 2) {
        EXPECT_LE(fitness_.Evaluate(codes, Shift(T, Vec3(0, 0.004 * i, 0.004 * j))), f0);
      }
}

TEST_F(FitnessTest, EmptyMasksScoreZeroAndFullMasksCancel) {
  vision::StereoCodes empty, full;
  for (int c = 0; c < 2; ++c) {
    empty.code[c] = cv::Mat::zeros(480, 640, CV_8UC1);
    full.code[c] = cv::Mat(480, 640, CV_8UC1, cv::Scalar(0xFF));
  }
  const Isometry3 T = geometry::MakeIsometry(geometry::Mat3::Identity(), Vec3(0.6, 0, 0));
  EXPECT_DOUBLE_EQ(fitness_.Evaluate(empty, T), 0.0);
  // inner all match, outer all match: 1 - w_out * 1 = 0
  EXPECT_NEAR(fitness_.Evaluate(full, T), 0.0, 1e-12);
}

TEST_F(FitnessTest, PointsOffTheImageCountAsNoMatch) {
  vision::StereoCodes full;
  for (int c = 0; c < 2; ++c) full.code[c] = cv::Mat(480, 640, CV_8UC1, cv::Scalar(0xFF));
  // Marker far to starboard: partly outside both images; inner fraction < 1 there.
  const Isometry3 T = geometry::MakeIsometry(geometry::Mat3::Identity(), Vec3(0.3, 0.27, 0));
  const FitnessDetail d = fitness_.EvaluateDetail(full, T);
  double min_inner = 1.0;
  for (int c = 0; c < 2; ++c)
    for (int i = 0; i < 3; ++i) min_inner = std::min(min_inner, d.inner_fraction[c][i]);
  EXPECT_LT(min_inner, 1.0);
}

TEST_F(FitnessTest, SphereBehindTheCameraContributesNothing) {
  vision::StereoCodes full;
  for (int c = 0; c < 2; ++c) full.code[c] = cv::Mat(480, 640, CV_8UC1, cv::Scalar(0xFF));
  const Isometry3 T = geometry::MakeIsometry(geometry::Mat3::Identity(), Vec3(-0.5, 0, 0));
  const FitnessDetail d = fitness_.EvaluateDetail(full, T);
  EXPECT_DOUBLE_EQ(d.inner_fraction[0][0], 0.0);
  EXPECT_DOUBLE_EQ(d.fitness, 0.0);
}

TEST_F(FitnessTest, SphereFitnessIsThePerSphereTerm) {
  std::mt19937_64 rng(23);
  const Isometry3 T = testing::RandomVisiblePose(rig_, marker_, {}, rng);
  const auto codes = CodesOf(renderer_.Render(marker_, T), marker_);
  const FitnessDetail d = fitness_.EvaluateDetail(codes, T);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(fitness_.SphereFitness(codes, i, T * marker_.spheres[i].center_M),
                0.5 * (d.f[0][i] + d.f[1][i]), 1e-12);
}

TEST_F(FitnessTest, DistortedRigIsHonoured) {
  // Render and score through a lens with strong barrel distortion: the true pose still
  // scores near one, while the same images scored as if undistorted do not.
  geometry::CameraIntrinsics k;
  k.distortion = {-0.3, 0.1, 0.001, -0.001, 0.0};
  const geometry::StereoRig rig(k, k, geometry::Mat3::Identity(), Vec3(-0.16, 0, 0));
  const Isometry3 T = geometry::MakeIsometry(geometry::RotationFromRollPitchYaw(0, 0, 0.1),
                                             Vec3(0.45, 0.12, 0.08));
  const auto codes = CodesOf(render::MarkerRenderer(rig, {}).Render(marker_, T), marker_);
  EXPECT_GT(FitnessFunction(rig, marker_, {}).Evaluate(codes, T), 0.9);
  EXPECT_LT(fitness_.Evaluate(codes, T), 0.7);
}

TEST(FitnessOptionsTest, Validation) {
  FitnessOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.outer_scale = 1.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = FitnessOptions{};
  o.inner_points = 0;
  EXPECT_FALSE(o.IsValid(&why));
}

}  // namespace
}  // namespace stereodock::estimation
