// Stereo calibration from chessboard views: synthetic views of a board, imaged through a
// known distorted rig (ray-traced per sub-pixel through geometry::PinholeCamera), must give
// back a rig that projects like the true one.
#include "stereodock/vision/stereo_calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "stereodock/geometry/pose.h"
#include "tests/vision/chessboard_views.h"

namespace stereodock::vision {
namespace {

using testing::MakeViews;
using testing::MaxProjectionDifference;
using testing::TrueRig;
using testing::Views;

TEST(StereoCalibrationTest, RecoversADistortedRigFromSyntheticBoardViews) {
  const geometry::StereoRig truth = TrueRig();
  StereoCalibrationOptions o;
  o.board = {cv::Size(9, 6), 0.03};
  for (const unsigned seed : {1u, 2u}) {
    const Views v = MakeViews(truth, o.board, 20, seed);
    const StereoCalibrationResult r = CalibrateStereo(v.left, v.right, o);
    EXPECT_GE(r.pairs_used.size(), 12u) << seed;
    EXPECT_EQ(r.pairs_used.size() + r.pairs_rejected.size(), 20u);
    std::printf("seed %u: %zu of 20 pairs used, RMS %.3f px, max projection difference %.3f px\n", seed,
                r.pairs_used.size(), r.rms_px, MaxProjectionDifference(truth, r.rig));
    EXPECT_LT(r.rms_px, 0.2) << seed;
    ASSERT_EQ(r.pair_rms_px.size(), r.pairs_used.size());
    for (const double e : r.pair_rms_px) EXPECT_LT(e, 0.3) << seed;
    const auto& kl = r.rig.camera(geometry::Side::kLeft).intrinsics();
    EXPECT_NEAR(kl.fx, 410.0, 4.0) << seed;
    EXPECT_NEAR(kl.fy, 408.0, 4.0) << seed;
    EXPECT_NEAR(kl.distortion[0], -0.12, 0.02) << seed;
    EXPECT_NEAR(r.rig.baseline_m(), truth.baseline_m(), 0.002) << seed;
    EXPECT_LT(MaxProjectionDifference(truth, r.rig), 0.6) << seed;  // 0.37, 0.42 px at this commit
  }
}

// The rational (cv::CALIB_RATIONAL_MODEL) and fisheye (cv::fisheye) fits on views rendered
// through a rig of that model: a rig of the model that projects like the true one.
TEST(StereoCalibrationTest, RecoversRationalAndFisheyeRigsFromSyntheticBoardViews) {
  for (const geometry::DistortionModel model : {geometry::DistortionModel::kRational, geometry::DistortionModel::kFisheye}) {
    const geometry::StereoRig truth = TrueRig(model);
    StereoCalibrationOptions o;
    o.board = {cv::Size(9, 6), 0.03};
    o.model = model;
    // The fisheye's image reaches 65° off the axis and its squares look smaller: the views
    // come nearer (0.45 m) and spread out to 36°.
    const bool fisheye = model == geometry::DistortionModel::kFisheye;
    const Views v = fisheye ? MakeViews(truth, o.board, 20, 1, 1.3, 0.45) : MakeViews(truth, o.board, 20, 1);
    const StereoCalibrationResult r = CalibrateStereo(v.left, v.right, o);
    const double diff = MaxProjectionDifference(truth, r.rig);
    std::printf("%s: %zu of 20 pairs used, RMS %.3f px, max projection difference %.3f px\n",
                geometry::DistortionModelName(model), r.pairs_used.size(), r.rms_px, diff);
    EXPECT_GE(r.pairs_used.size(), 12u);
    for (const geometry::Side s : geometry::kSides) EXPECT_EQ(r.rig.camera(s).model(), model);
    EXPECT_LT(r.rms_px, 0.2);
    ASSERT_EQ(r.pair_rms_px.size(), r.pairs_used.size());
    for (const double e : r.pair_rms_px) EXPECT_LT(e, 0.3);
    EXPECT_NEAR(r.rig.camera(geometry::Side::kLeft).intrinsics().fx, truth.camera(geometry::Side::kLeft).intrinsics().fx, 4.0);
    EXPECT_NEAR(r.rig.baseline_m(), truth.baseline_m(), 0.002);
    // rational 0.59 px, fisheye 0.49 px at this commit: 8 free coefficients extrapolate
    // beyond the views a little more than plumb_bob's 4 (0.37-0.42 px).
    EXPECT_LT(diff, fisheye ? 0.6 : 0.8);
  }
}

TEST(StereoCalibrationTest, TooFewBoardsIsAnErrorThatSaysHowMany) {
  const geometry::StereoRig truth = TrueRig();
  StereoCalibrationOptions o;
  o.board = {cv::Size(9, 6), 0.03};
  Views v = MakeViews(truth, o.board, 4, 3);
  v.left.push_back(cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)));  // no board
  v.right.push_back(cv::Mat(480, 640, CV_8UC1, cv::Scalar(128)));
  try {
    CalibrateStereo(v.left, v.right, o);
    FAIL() << "calibrated from 4 boards";
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("of 5 pairs; at least 8"), std::string::npos) << e.what();
  }
  // The wrong board size: found in none.
  o.board.inner_corners = cv::Size(8, 5);
  o.min_pairs = 3;
  try {
    CalibrateStereo(v.left, v.right, o);
    FAIL();
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("found in both images of 0 of 5"), std::string::npos) << e.what();
  }
}

TEST(StereoCalibrationTest, TheCalibratorCountsPairsAsTheyAreAdded) {
  StereoCalibrationOptions o;
  o.board = {cv::Size(9, 6), 0.03};
  o.min_pairs = 3;
  const Views v = MakeViews(TrueRig(), o.board, 6, 1);
  StereoCalibrator c(o);
  std::vector<int> found;
  for (std::size_t i = 0; i < v.left.size(); ++i) {
    if (i == 2) {
      EXPECT_FALSE(c.Add(v.left[i], cv::Mat()));  // a missing right image
    }
    if (c.Add(v.left[i], v.right[i])) found.push_back(c.pairs_seen() - 1);
  }
  EXPECT_EQ(c.pairs_seen(), 7);
  EXPECT_EQ(c.pairs_found(), static_cast<int>(found.size()));
  ASSERT_GE(c.pairs_found(), 3);
  const StereoCalibrationResult r = c.Calibrate();
  EXPECT_EQ(r.pairs_used, found);
  EXPECT_EQ(r.pairs_used.size() + r.pairs_rejected.size(), 7u);
  EXPECT_NE(std::find(r.pairs_rejected.begin(), r.pairs_rejected.end(), 2), r.pairs_rejected.end());
}

TEST(StereoCalibrationTest, BadInputsAreErrors) {
  StereoCalibrationOptions o;
  o.board.inner_corners = cv::Size(7, 7);  // square: orientation ambiguous
  EXPECT_THROW(CalibrateStereo({}, {}, o), CalibrationError);
  o = StereoCalibrationOptions{};
  o.board.square_m = 0.0;
  EXPECT_THROW(CalibrateStereo({}, {}, o), CalibrationError);
  o = StereoCalibrationOptions{};
  const cv::Mat a(480, 640, CV_8UC1, cv::Scalar(0)), b(240, 320, CV_8UC1, cv::Scalar(0));
  try {
    CalibrateStereo({a}, {b}, o);
    FAIL();
  } catch (const CalibrationError& e) {
    EXPECT_NE(std::string(e.what()).find("640x480"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CalibrateStereo({a, a}, {a}, o), CalibrationError);
  EXPECT_FALSE(FindChessboard(cv::Mat(), o.board));
  EXPECT_FALSE(FindChessboard(a, o.board));
}

}  // namespace
}  // namespace stereodock::vision
