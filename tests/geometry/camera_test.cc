// Camera and lens models: analytic cases, then property tests of every DistortionModel against
// OpenCV itself (cv::projectPoints, cv::undistortPoints, cv::fisheye::projectPoints,
// cv::fisheye::undistortPoints) over seeded random plausible lenses and thousands of points,
// round trips, and the one-to-one field.
#include "stereodock/geometry/camera.h"

#include <cstdio>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "tests/geometry/lens_samples.h"

namespace stereodock::geometry {
namespace {

using testing::CvD;
using testing::CvK;
using testing::RandomLens;

constexpr DistortionModel kModels[] = {DistortionModel::kPlumbBob, DistortionModel::kRational,
                                       DistortionModel::kFisheye};
constexpr int kLensesPerModel = 12;

CameraIntrinsics Distorted() {
  CameraIntrinsics k;
  k.fx = 410.0;
  k.fy = 405.0;
  k.cx = 322.0;
  k.cy = 236.5;
  k.distortion = {-0.28, 0.09, 0.0012, -0.0008, -0.012};
  return k;
}

// Random ideal normalized points whose pixels lie on the image or up to 20 px beyond it.
std::vector<Vec2> PointsOverTheImage(const PinholeCamera& cam, int n, std::mt19937_64& rng) {
  const CameraIntrinsics& k = cam.intrinsics();
  std::uniform_real_distribution<double> ux(-20.0, k.width + 20.0), uy(-20.0, k.height + 20.0);
  std::vector<Vec2> out;
  while (static_cast<int>(out.size()) < n) {
    // Sampled in pixels, so that the whole image is covered evenly; the point is the exact
    // preimage only to the accuracy under test, which is why it is then projected afresh.
    const Vec2 xn = cam.PixelToNormalized(Vec2(ux(rng), uy(rng)));
    if (xn.norm() < 0.97 * cam.max_ideal_radius()) out.push_back(xn);
  }
  return out;
}

TEST(CameraTest, PointOnOpticalAxisProjectsToPrincipalPoint) {
  const PinholeCamera cam(CameraIntrinsics{});
  const auto px = cam.Project(Vec3(0, 0, 2.0));
  ASSERT_TRUE(px);
  EXPECT_DOUBLE_EQ(px->x(), 319.5);
  EXPECT_DOUBLE_EQ(px->y(), 239.5);
  for (const DistortionModel m : kModels) {
    std::mt19937_64 rng(1);
    const PinholeCamera lens(RandomLens(m, rng));
    const auto q = lens.Project(Vec3(0, 0, 1.3));
    ASSERT_TRUE(q);
    EXPECT_NEAR(q->x(), lens.intrinsics().cx, 1e-12) << DistortionModelName(m);
    EXPECT_NEAR(q->y(), lens.intrinsics().cy, 1e-12) << DistortionModelName(m);
    const Vec3 ray = lens.PixelRay(Vec2(lens.intrinsics().cx, lens.intrinsics().cy));
    EXPECT_NEAR(ray.z(), 1.0, 1e-12) << DistortionModelName(m);
  }
}

TEST(CameraTest, UndistortedProjectionIsFocalTimesRatio) {
  const PinholeCamera cam(CameraIntrinsics{});
  EXPECT_FALSE(cam.has_distortion());
  const auto px = cam.Project(Vec3(0.1, -0.05, 0.5));
  ASSERT_TRUE(px);
  EXPECT_NEAR(px->x(), 400.0 * 0.2 + 319.5, 1e-12);
  EXPECT_NEAR(px->y(), 400.0 * -0.1 + 239.5, 1e-12);
}

TEST(CameraTest, AFisheyeWithoutCoefficientsIsEquidistantNotPinhole) {
  CameraIntrinsics k;
  k.model = DistortionModel::kFisheye;
  const PinholeCamera cam(k);
  EXPECT_TRUE(cam.has_distortion());
  const double theta = 0.7;  // rad off the axis: r_d = θ, not tan θ
  const Vec2 px = *cam.Project(Vec3(std::sin(theta), 0.0, std::cos(theta)));
  EXPECT_NEAR(px.x(), 319.5 + 400.0 * theta, 1e-9);
  EXPECT_NEAR(px.y(), 239.5, 1e-12);
}

TEST(CameraTest, PointsBehindTheCameraDoNotProject) {
  for (const DistortionModel m : kModels) {
    std::mt19937_64 rng(2);
    const PinholeCamera cam(RandomLens(m, rng));
    EXPECT_FALSE(cam.Project(Vec3(0, 0, -1)));
    EXPECT_FALSE(cam.Project(Vec3(0.1, 0, 0)));
  }
}

// Projection of random points in front of random lenses of each model equals OpenCV's
// (cv::projectPoints with 5 or 8 coefficients, cv::fisheye::projectPoints with 4).
TEST(CameraTest, ProjectionMatchesOpenCvForEveryModel) {
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> z(0.3, 3.0);
  for (const DistortionModel m : kModels) {
    double worst = 0.0;
    int compared = 0;
    for (int lens = 0; lens < kLensesPerModel; ++lens) {
      const CameraIntrinsics k = RandomLens(m, rng);
      const PinholeCamera cam(k);
      std::vector<cv::Point3d> pts;
      for (const Vec2& xn : PointsOverTheImage(cam, 500, rng)) {
        const double d = z(rng);
        pts.emplace_back(xn.x() * d, xn.y() * d, d);
      }
      std::vector<cv::Point2d> ref;
      if (m == DistortionModel::kFisheye) {
        cv::fisheye::projectPoints(pts, ref, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), CvK(k), CvD(k));
      } else {
        cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), CvK(k), CvD(k), ref);
      }
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const auto px = cam.Project(Vec3(pts[i].x, pts[i].y, pts[i].z));
        ASSERT_TRUE(px);
        worst = std::max(worst, (*px - Vec2(ref[i].x, ref[i].y)).norm());
        ++compared;
      }
    }
    EXPECT_EQ(compared, kLensesPerModel * 500);
    std::printf("%-20s projection: %d points, worst %.2g px from OpenCV\n", DistortionModelName(m), compared, worst);
    EXPECT_LT(worst, 1e-9) << DistortionModelName(m) << ": worst difference " << worst << " px";
  }
}

// Undistortion of random pixels of the image equals OpenCV's where OpenCV has converged:
// cv::undistortPoints run with 1000 fixed-point steps to 1e-12 px, cv::fisheye::undistortPoints
// with 100 Newton steps to 1e-14 rad. (Points where OpenCV's own result does not reproject
// within 1e-9 px are not comparisons; at most 1 % of them.)
TEST(CameraTest, UndistortionMatchesOpenCvForEveryModel) {
  std::mt19937_64 rng(20261217);
  for (const DistortionModel m : kModels) {
    double worst = 0.0;
    int compared = 0, total = 0;
    for (int lens = 0; lens < kLensesPerModel; ++lens) {
      const CameraIntrinsics k = RandomLens(m, rng);
      const PinholeCamera cam(k);
      std::uniform_real_distribution<double> ux(-0.5, k.width - 0.5), uy(-0.5, k.height - 0.5);
      std::vector<cv::Point2d> px(500), out, back;
      for (auto& p : px) p = cv::Point2d(ux(rng), uy(rng));
      std::vector<cv::Point3d> rays;
      if (m == DistortionModel::kFisheye) {
        cv::fisheye::undistortPoints(px, out, CvK(k), CvD(k), cv::noArray(), cv::noArray(),
                                     cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
        for (const auto& o : out) rays.emplace_back(o.x, o.y, 1.0);
        cv::fisheye::projectPoints(rays, back, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), CvK(k), CvD(k));
      } else {
        cv::undistortPoints(px, out, CvK(k), CvD(k), cv::noArray(), cv::noArray(),
                            cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 1000, 1e-12));
        for (const auto& o : out) rays.emplace_back(o.x, o.y, 1.0);
        cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), CvK(k), CvD(k), back);
      }
      for (std::size_t i = 0; i < px.size(); ++i) {
        ++total;
        if (!(cv::norm(back[i] - px[i]) < 1e-9)) continue;
        const Vec2 n = cam.PixelToNormalized(Vec2(px[i].x, px[i].y));
        worst = std::max(worst, (n - Vec2(out[i].x, out[i].y)).norm());
        ++compared;
      }
    }
    std::printf("%-20s undistortion: %d of %d points compared, worst %.2g from OpenCV\n", DistortionModelName(m),
                compared, total, worst);
    EXPECT_GE(compared, 0.99 * total) << DistortionModelName(m);
    EXPECT_LT(worst, 1e-10) << DistortionModelName(m) << ": worst difference " << worst;
  }
}

// Round trips both ways, over the image, for every model: ideal -> pixel -> ideal to 1e-12
// (normalized) and pixel -> ideal -> pixel to 1e-9 px; the fisheye's PixelRay projects back
// onto its pixel.
TEST(CameraTest, RoundTripsForEveryModel) {
  std::mt19937_64 rng(20261218);
  for (const DistortionModel m : kModels) {
    double worst_n = 0.0, worst_px = 0.0, worst_ray = 0.0;
    for (int lens = 0; lens < kLensesPerModel; ++lens) {
      const PinholeCamera cam(RandomLens(m, rng));
      for (const Vec2& xn : PointsOverTheImage(cam, 400, rng)) {
        const Vec2 px = cam.NormalizedToPixel(xn);
        worst_n = std::max(worst_n, (cam.PixelToNormalized(px) - xn).norm());
        worst_px = std::max(worst_px, (cam.NormalizedToPixel(cam.PixelToNormalized(px)) - px).norm());
        const auto back = cam.Project(cam.PixelRay(px));
        ASSERT_TRUE(back);
        worst_ray = std::max(worst_ray, (*back - px).norm());
      }
    }
    std::printf("%-20s round trips: ideal %.2g, pixel %.2g px, ray %.2g px\n", DistortionModelName(m), worst_n, worst_px,
                worst_ray);
    EXPECT_LT(worst_n, 1e-12) << DistortionModelName(m);
    EXPECT_LT(worst_px, 1e-9) << DistortionModelName(m);
    EXPECT_LT(worst_ray, 1e-9) << DistortionModelName(m);
  }
}

TEST(CameraTest, ClassicDistortedCameraMatchesOpenCvUndistortPoints) {
  const CameraIntrinsics k = Distorted();
  const PinholeCamera cam(k);
  std::vector<cv::Point2d> px = {{10, 10}, {320, 240}, {600, 50}, {100, 470}}, out;
  cv::undistortPoints(px, out, CvK(k), CvD(k), cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-14));
  for (std::size_t i = 0; i < px.size(); ++i) {
    const Vec2 n = cam.PixelToNormalized(Vec2(px[i].x, px[i].y));
    EXPECT_NEAR(n.x(), out[i].x, 1e-7);
    EXPECT_NEAR(n.y(), out[i].y, 1e-7);
  }
}

// A lens whose polynomial folds back (strong barrel, no k2 to stop it): the one-to-one field
// ends where r (1 + k1 r²) stops increasing, r = 1/sqrt(3 |k1|); pixels beyond the fold's
// image undistort onto the field's rim, never past it.
TEST(CameraTest, TheOneToOneFieldEndsWhereTheRadialMapFolds) {
  CameraIntrinsics k;
  k.distortion = {-0.3, 0.0, 0.0, 0.0, 0.0};
  const PinholeCamera cam(k);
  const double fold = 1.0 / std::sqrt(0.9);
  EXPECT_NEAR(cam.max_ideal_radius(), fold, 0.003 * fold);
  EXPECT_LE(cam.max_ideal_radius(), fold);
  for (const Vec2& px : {Vec2(0.0, 0.0), Vec2(-300.0, 239.5), Vec2(900.0, 900.0)}) {
    const Vec2 xn = cam.PixelToNormalized(px);
    EXPECT_LE(xn.norm(), cam.max_ideal_radius() * (1.0 + 1e-12)) << px.transpose();
    EXPECT_TRUE(xn.allFinite());
  }
  EXPECT_TRUE(std::isinf(PinholeCamera(CameraIntrinsics{}).max_ideal_radius()));
  CameraIntrinsics f;
  f.model = DistortionModel::kFisheye;
  EXPECT_NEAR(PinholeCamera(f).max_ideal_radius(), std::tan(89.9 * M_PI / 180.0), 1e-6);
}

// The fixed lenses the other tests use are one to one over their images.
TEST(CameraTest, TheTestLensesCoverTheirImages) {
  for (const bool right : {false, true}) {
    EXPECT_TRUE(testing::CoversItsImage(testing::RadTan5Lens(right)));
    EXPECT_TRUE(testing::CoversItsImage(testing::Rational8Lens(right)));
    EXPECT_TRUE(testing::CoversItsImage(testing::FisheyeLens(right)));
  }
}

TEST(CameraTest, InImageUsesPixelCentreConvention) {
  const PinholeCamera cam(CameraIntrinsics{});
  EXPECT_TRUE(cam.InImage(Vec2(-0.49, -0.49)));
  EXPECT_FALSE(cam.InImage(Vec2(-0.51, 0.0)));
  EXPECT_TRUE(cam.InImage(Vec2(639.49, 479.49)));
  EXPECT_FALSE(cam.InImage(Vec2(639.5, 0.0)));
}

TEST(CameraTest, IntrinsicsValidationNamesTheProblem) {
  CameraIntrinsics k;
  std::string why;
  EXPECT_TRUE(k.IsValid(&why));
  k.fx = std::nan("");
  EXPECT_FALSE(k.IsValid(&why));
  EXPECT_NE(why.find("finite"), std::string::npos);
  k = CameraIntrinsics{};
  k.fy = -1.0;
  EXPECT_FALSE(k.IsValid(&why));
  k = CameraIntrinsics{};
  k.distortion[2] = INFINITY;
  EXPECT_FALSE(k.IsValid(&why));
  // Coefficients the model does not have must be 0.
  k = CameraIntrinsics{};
  k.distortion[5] = 0.1;  // k4 on a plumb_bob camera
  EXPECT_FALSE(k.IsValid(&why));
  EXPECT_NE(why.find("plumb_bob"), std::string::npos) << why;
  k.model = DistortionModel::kRational;
  EXPECT_TRUE(k.IsValid(&why)) << why;
  k = CameraIntrinsics{};
  k.model = DistortionModel::kFisheye;
  k.distortion = {0.01, 0.0, 0.0, 0.0, 0.002};  // a fifth coefficient on a fisheye
  EXPECT_FALSE(k.IsValid(&why));
  EXPECT_NE(why.find("equidistant"), std::string::npos) << why;
}

TEST(CameraTest, DistortionModelNamesAreRosNames) {
  for (const DistortionModel m : kModels) EXPECT_EQ(ParseDistortionModel(DistortionModelName(m)), m);
  EXPECT_EQ(ParseDistortionModel("fisheye"), DistortionModel::kFisheye);
  EXPECT_FALSE(ParseDistortionModel("Plumb_Bob"));
  EXPECT_FALSE(ParseDistortionModel("thin_prism"));
  EXPECT_EQ(DistortionCoefficientCount(DistortionModel::kPlumbBob), 5);
  EXPECT_EQ(DistortionCoefficientCount(DistortionModel::kRational), 8);
  EXPECT_EQ(DistortionCoefficientCount(DistortionModel::kFisheye), 4);
}

}  // namespace
}  // namespace stereodock::geometry
