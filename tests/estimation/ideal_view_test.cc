// The ideal pinhole views of distorted rigs (estimation/ideal_view.h, docs/fitness.md §2a): the
// ideal cameras cover their image's footprint; the remap table is OpenCV's
// cv::initUndistortRectifyMap / cv::fisheye::initUndistortRectifyMap; the remap copies the
// nearest camera pixel; and the fitness scored through the ideal view agrees with the exact
// reference fitness (docs/fitness.md §2 through the lens model, internal::EvaluateReference) on frames
// rendered through each lens model.
#include "stereodock/estimation/ideal_view.h"

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "stereodock/estimation/fitness.h"
#include "stereodock/estimation/search_space.h"
#include "stereodock/render/marker_renderer.h"
#include "tests/geometry/lens_samples.h"
#include "tests/test_util.h"

namespace stereodock::estimation {
namespace {

using geometry::DistortionModel;
using geometry::Isometry3;
using geometry::Side;
using geometry::StereoRig;
using geometry::Vec2;
using geometry::Vec3;

constexpr DistortionModel kModels[] = {DistortionModel::kPlumbBob, DistortionModel::kRational,
                                       DistortionModel::kFisheye};

TEST(IdealViewTest, AnUndistortedRigHasNoIdealView) {
  const StereoRig rig = StereoRig::Default();
  const IdealView view(rig, {});
  EXPECT_FALSE(view.active());
  for (const Side s : geometry::kSides) {
    EXPECT_EQ(view.rig().camera(s).intrinsics().cx, rig.camera(s).intrinsics().cx);
    EXPECT_EQ(view.rig().camera(s).intrinsics().width, rig.camera(s).intrinsics().width);
  }
}

// The ideal cameras keep the focal lengths, have no distortion, the rig's extrinsics (so the
// same vehicle frame H), one size for both, and hold the whole image: every pixel's ray
// meets the ideal raster.
TEST(IdealViewTest, TheIdealCamerasHoldTheirImagesFootprint) {
  for (const DistortionModel m : kModels) {
    const StereoRig rig = testing::DistortedRig(m);
    const IdealView view(rig, {});
    ASSERT_TRUE(view.active());
    EXPECT_EQ(view.rig().camera(Side::kLeft).width(), view.rig().camera(Side::kRight).width());
    EXPECT_EQ(view.rig().camera(Side::kLeft).height(), view.rig().camera(Side::kRight).height());
    EXPECT_LE(view.rig().width(), 2 * rig.width());
    EXPECT_LE(view.rig().height(), 2 * rig.height());
    for (const Side s : geometry::kSides) {
      const auto& cam = rig.camera(s);
      const auto& ideal = view.rig().camera(s);
      EXPECT_FALSE(ideal.has_distortion());
      EXPECT_EQ(ideal.intrinsics().fx, cam.intrinsics().fx);
      EXPECT_EQ(ideal.intrinsics().fy, cam.intrinsics().fy);
      EXPECT_TRUE(view.rig().C_T_H(s).isApprox(rig.C_T_H(s), 1e-15));
      int outside = 0;
      for (int v = 0; v < cam.height(); v += 3)
        for (int u = 0; u < cam.width(); u += 3) {
          const auto q = ideal.Project(cam.PixelRay(Vec2(u, v)));
          outside += !q || !ideal.InImage(*q);
        }
      EXPECT_EQ(outside, 0) << geometry::DistortionModelName(m) << " " << geometry::SideName(s);
    }
    std::printf("%-20s ideal view %d x %d px for %d x %d\n", geometry::DistortionModelName(m), view.rig().width(),
                view.rig().height(), rig.width(), rig.height());
  }
}

// The table is OpenCV's undistortion map with R = I and the ideal camera as the new camera
// matrix (cv::initUndistortRectifyMap; cv::fisheye::initUndistortRectifyMap): the same source
// position at every ideal pixel whose position lies on the image, to OpenCV's float precision.
TEST(IdealViewTest, TheTableIsOpenCvsUndistortRectifyMap) {
  std::mt19937_64 rng(16);
  for (const DistortionModel m : kModels) {
    for (int lens = 0; lens < 3; ++lens) {
      const geometry::CameraIntrinsics k = testing::RandomLens(m, rng);
      const StereoRig rig(k, k, geometry::Mat3::Identity(), Vec3(-0.16, 0, 0));
      const IdealView view(rig, {});
      const geometry::CameraIntrinsics& ideal = view.rig().camera(Side::kLeft).intrinsics();
      const cv::Size size(ideal.width, ideal.height);
      cv::Mat map_x, map_y;
      if (m == DistortionModel::kFisheye)
        cv::fisheye::initUndistortRectifyMap(testing::CvK(k), testing::CvD(k), cv::Matx33d::eye(), testing::CvK(ideal),
                                             size, CV_32FC1, map_x, map_y);
      else
        cv::initUndistortRectifyMap(testing::CvK(k), testing::CvD(k), cv::Matx33d::eye(), testing::CvK(ideal), size,
                                    CV_32FC1, map_x, map_y);
      double worst = 0.0;
      int compared = 0;
      for (int v = 0; v < size.height; v += 2)
        for (int u = 0; u < size.width; u += 2) {
          const auto p = view.SourcePixel(Side::kLeft, Vec2(u, v));
          if (!p || !rig.camera(Side::kLeft).InImage(*p)) continue;
          worst = std::max(worst, (*p - Vec2(map_x.at<float>(v, u), map_y.at<float>(v, u))).norm());
          ++compared;
        }
      EXPECT_GT(compared, rig.width() * rig.height() / 5) << geometry::DistortionModelName(m);
      EXPECT_LT(worst, 2e-3) << geometry::DistortionModelName(m);
    }
  }
}

// Remap copies, at every ideal pixel, the camera pixel nearest to its ray's point on the
// image, and 0 where that point is off the image: for codes non-zero everywhere (each camera
// pixel pushed), then, into the same buffers as the next frame does, for sparse codes (1 %
// non-zero, as a frame's colour codes: the rest must have been cleared).
TEST(IdealViewTest, RemapCopiesTheNearestCameraPixel) {
  for (const DistortionModel m : kModels) {
    const StereoRig rig = testing::DistortedRig(m);
    const IdealView view(rig, {});
    vision::StereoCodes ideal;
    for (const double fill : {1.0, 0.01}) {
      std::mt19937_64 rng(3);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      std::uniform_int_distribution<int> byte(1, 255);
      vision::StereoCodes codes;
      for (int c = 0; c < 2; ++c) {
        codes.code[c].create(rig.height(), rig.width(), CV_8UC1);
        for (int v = 0; v < rig.height(); ++v)
          for (int x = 0; x < rig.width(); ++x)
            codes.code[c].at<std::uint8_t>(v, x) = u(rng) < fill ? static_cast<std::uint8_t>(byte(rng)) : 0;
      }
      view.Remap(codes, &ideal);
      for (int c = 0; c < 2; ++c) {
        const Side s = geometry::kSides[c];
        ASSERT_EQ(ideal.code[c].cols, view.rig().width());
        ASSERT_EQ(ideal.code[c].rows, view.rig().height());
        int wrong = 0, on = 0;
        for (int v = 0; v < ideal.code[c].rows; ++v)
          for (int x = 0; x < ideal.code[c].cols; ++x) {
            const auto p = view.SourcePixel(s, Vec2(x, v));
            int expected = 0;
            if (p && rig.camera(s).InImage(*p)) {
              expected = codes.code[c].at<std::uint8_t>(static_cast<int>(std::floor(p->y() + 0.5)),
                                                        static_cast<int>(std::floor(p->x() + 0.5)));
              ++on;
            }
            wrong += ideal.code[c].at<std::uint8_t>(v, x) != expected;
          }
        EXPECT_EQ(wrong, 0) << geometry::DistortionModelName(m) << " fill " << fill;
        EXPECT_GT(on, rig.width() * rig.height() * 9 / 10) << geometry::DistortionModelName(m);
      }
    }
  }
}

vision::StereoCodes Codes(const marker::MarkerModel& marker, const render::StereoImages& im) {
  vision::HueMasker masker(marker);
  vision::StereoCodes codes;
  for (int c = 0; c < 2; ++c) masker.Compute(im.image[c], &codes.code[c]);
  return codes;
}

Isometry3 Near(const Isometry3& truth, double pos_m, double eps, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  geometry::PoseParams p = geometry::FromIsometry(truth);
  for (int d = 0; d < 3; ++d) p.position_m[d] += pos_m * u(rng);
  for (int d = 0; d < 3; ++d) p.epsilon[d] += eps * u(rng);
  return geometry::ToIsometry(p);
}

// On frames rendered through each lens model (noise sigma 2), F scored through the ideal view
// (the fast path, as the RM-GA scores) against the exact F (every sample point through the lens
// model onto the camera's own codes) over 20 scenes x 300 candidates: 150 within 3 mm and
// 0.005 of the truth, 150 within 30 mm and 0.05 (where the GA's population lives). The
// ideal view reads each point at most 0.5 ideal px (mapped through the lens) from where the
// exact F reads it, so only points near a colour edge can differ: stated as the mean and the
// 99th percentile of |F_ideal - F_exact| and the error of the best candidate's F.
TEST(IdealViewTest, TheFitnessThroughTheIdealViewAgreesWithTheExactOne) {
  const marker::MarkerModel marker = marker::MarkerModel::Default();
  for (const DistortionModel m : kModels) {
    const StereoRig rig = testing::DistortedRig(m);
    const IdealView view(rig, {});
    const FitnessFunction exact(rig, marker, FitnessOptions{});
    const FitnessFunction ideal(view.rig(), marker, FitnessOptions{});
    std::mt19937_64 rng(2026);
    render::RenderOptions ro;
    ro.noise_sigma = 2.0;
    std::vector<double> diff;
    double sum = 0.0, signed_sum = 0.0;
    for (int scene = 0; scene < testing::Scaled(20, 4); ++scene) {
      ro.noise_seed = scene;
      const Isometry3 truth = testing::RandomVisiblePose(rig, marker, {}, rng);
      const vision::StereoCodes codes = Codes(marker, render::MarkerRenderer(rig, ro).Render(marker, truth));
      vision::StereoCodes ideal_codes;
      view.Remap(codes, &ideal_codes);
      for (int k = 0; k < 300; ++k) {
        const Isometry3 T = k < 150 ? Near(truth, 0.003, 0.005, rng) : Near(truth, 0.03, 0.05, rng);
        const double e = ideal.Evaluate(ideal_codes, T) - internal::EvaluateReference(exact, codes, T);
        diff.push_back(std::abs(e));
        sum += std::abs(e);
        signed_sum += e;
      }
      // At the truth itself.
      const double at_truth = ideal.Evaluate(ideal_codes, truth) - internal::EvaluateReference(exact, codes, truth);
      EXPECT_LT(std::abs(at_truth), 0.06) << geometry::DistortionModelName(m) << " scene " << scene;
    }
    const double mean = sum / diff.size(), p99 = testing::Quantile(diff, 0.99), worst = testing::Quantile(diff, 1.0);
    std::printf("%-20s |F_ideal - F_exact| over %zu candidates: mean %.4f, p99 %.4f, max %.4f (signed mean %.4f)\n",
                geometry::DistortionModelName(m), diff.size(), mean, p99, worst, signed_sum / diff.size());
    EXPECT_LT(mean, 0.01) << geometry::DistortionModelName(m);
    EXPECT_LT(p99, 0.04) << geometry::DistortionModelName(m);
    EXPECT_LT(worst, 0.08) << geometry::DistortionModelName(m);
  }
}

// A lens wider than the bounds (a fisheye of 260 px focal length reaches 88° in its corners):
// the ideal view is max_scale times the image, centred on the axis; the image's centre is all
// in it, its corners are not (their rays are not scored; docs/fitness.md §2a).
TEST(IdealViewTest, AWiderLensIsCutAtTheBounds) {
  geometry::CameraIntrinsics k = testing::FisheyeLens(false);
  k.fx = k.fy = 260.0;
  const StereoRig rig(k, k, geometry::Mat3::Identity(), Vec3(-0.16, 0, 0));
  const IdealView view(rig, {});
  EXPECT_EQ(view.rig().width(), 2 * rig.width());
  EXPECT_EQ(view.rig().height(), 2 * rig.height());
  const auto& cam = rig.camera(Side::kLeft);
  const auto& ideal = view.rig().camera(Side::kLeft);
  int centre_out = 0, corners_out = 0;
  for (int v = 0; v < cam.height(); v += 4)
    for (int u = 0; u < cam.width(); u += 4) {
      const auto q = ideal.Project(cam.PixelRay(Vec2(u, v)));
      const bool out = !q || !ideal.InImage(*q);
      const double r = std::hypot(u - k.cx, v - k.cy);
      if (r < 200.0) centre_out += out;
      if (r > 380.0) corners_out += out;
    }
  EXPECT_EQ(centre_out, 0);
  EXPECT_GT(corners_out, 0);
}

TEST(IdealViewTest, BadOptionsAreRefused) {
  IdealViewOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.max_scale = 0.5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("max_scale"), std::string::npos);
  o = IdealViewOptions{};
  o.max_half_angle_deg = 90.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THROW(IdealView(testing::DistortedRig(DistortionModel::kFisheye), o), std::invalid_argument);
}

}  // namespace
}  // namespace stereodock::estimation
