// `stereodock calibrate`: synthetic chessboard views written as image sequences become a
// calibration file that --calib reads and that projects like the true rig; bad inputs are
// one-line errors naming the option.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "stereodock/io/calibration_io.h"
#include "tests/apps/cli_runner.h"
#include "tests/test_util.h"
#include "tests/vision/chessboard_views.h"

namespace stereodock::testing {
namespace {

namespace fs = std::filesystem;

class CliCalibrate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(MakeTempDir("calibrate"));
    const vision::ChessboardSpec board{cv::Size(9, 6), 0.03};
    const Views v = MakeViews(TrueRig(), board, 20, 1);
    for (const char* side : {"left", "right"}) fs::create_directories(*dir_ + "/" + side);
    for (std::size_t k = 0; k < v.left.size(); ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "/%02zu.png", k);
      cv::imwrite(*dir_ + "/left" + name, v.left[k]);
      cv::imwrite(*dir_ + "/right" + name, v.right[k]);
    }
  }
  static std::string Left() { return *dir_ + "/left/%02d.png"; }
  static std::string Right() { return *dir_ + "/right/%02d.png"; }
  inline static std::string* dir_ = nullptr;
};

TEST_F(CliCalibrate, WritesACalibrationThatProjectsLikeTheTrueRig) {
  const std::string out = *dir_ + "/out/calib.yaml";
  const CliResult r = RunCli({"calibrate", "--left", Left(), "--right", Right(), "--board", "9x6", "--square", "0.03",
                              "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("RMS reprojection error"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("of 20 pairs"), std::string::npos) << r.out;
  const geometry::StereoRig rig = io::LoadStereoCalibration(out);  // the file --calib reads
  EXPECT_LT(MaxProjectionDifference(TrueRig(), rig), 0.6);  // as the library test: 0.37 px
  EXPECT_NEAR(rig.baseline_m(), TrueRig().baseline_m(), 0.003);

  // End to end: the marker imaged through the true rig, estimated through the calibrated one.
  const std::string truth = *dir_ + "/truth.yaml", left = *dir_ + "/marker_l.png", right = *dir_ + "/marker_r.png";
  io::SaveStereoCalibration(truth, TrueRig());
  const CliResult rendered = RunCli({"render", "--calib", truth, "--marker", ConfigPath("marker.yaml"), "--pose",
                                     "0.6,0.03,-0.05,0,0,4", "--left", left, "--right", right});
  ASSERT_EQ(rendered.exit_code, 0) << rendered.err;
  const CliResult est = RunCli({"estimate", "--calib", out, "--marker", ConfigPath("marker.yaml"), "--left", left,
                                "--right", right, "--frames", "10", "--generations", "30", "--json"});
  ASSERT_EQ(est.exit_code, 0) << est.err;
  const auto j = nlohmann::json::parse(est.out);
  EXPECT_TRUE(j.at("detected").get<bool>());
  const auto p = j.at("position_m");
  const double err = std::hypot(p[0].get<double>() - 0.6, p[1].get<double>() - 0.03, p[2].get<double>() + 0.05);
  std::printf("marker at 0.6 m through the calibrated rig: %.2f mm from the truth\n", 1e3 * err);
  EXPECT_LT(err, 0.002);  // 0.47 mm at this commit
}

TEST_F(CliCalibrate, BadInputsAreOneLineErrorsNamingTheOption) {
  const std::string out = *dir_ + "/bad.yaml";
  // The board's squares given instead of its inner corners: found in no pair.
  ExpectOneLineError(RunCli({"calibrate", "--left", Left(), "--right", Right(), "--board", "10x7", "--square", "0.03",
                             "--out", out}),
                     {"found in both images of 0 of 20 pairs", "inner corners"});
  ExpectOneLineError(RunCli({"calibrate", "--left", Left(), "--right", Right(), "--board", "6x6", "--out", out}),
                     {"--board", "ambiguous"});
  ExpectOneLineError(RunCli({"calibrate", "--left", Left(), "--right", Right(), "--board", "nine", "--out", out}),
                     {"--board", "COLSxROWS"});
  ExpectOneLineError(RunCli({"calibrate", "--left", "camera:0", "--right", "camera:1", "--out", out}),
                     {"--left", "recordings"});
  ExpectOneLineError(RunCli({"calibrate", "--left", *dir_ + "/nope/%02d.png", "--right", Right(), "--out", out}),
                     {"--left"});
  ExpectOneLineError(RunCli({"calibrate", "--left", Left(), "--out", out}), {"--right", "required"});
  ExpectOneLineError(RunCli({"calibrate", "--left", Left(), "--right", Right(), "--model", "thin_prism", "--out", out}),
                     {"--model", "plumb_bob, rational_polynomial or fisheye"});
  ExpectOneLineError(RunCli({"calibrate", "--left", Left(), "--right", Right(), "--model", "fisheye", "--free-k3",
                             "--out", out}),
                     {"--free-k3", "plumb_bob"});
  EXPECT_FALSE(fs::exists(out));
}

// `--model fisheye` on views rendered through a fisheye rig: a file with distortion_model
// equidistant and k1..k4 that projects like the true rig.
TEST(CliCalibrateFisheye, WritesAFisheyeCalibrationThatProjectsLikeTheTrueRig) {
  const std::string dir = MakeTempDir("calibrate_fisheye");
  const vision::ChessboardSpec board{cv::Size(9, 6), 0.03};
  const geometry::StereoRig truth = TrueRig(geometry::DistortionModel::kFisheye);
  const Views v = MakeViews(truth, board, 20, 1, 1.3, 0.45);  // as StereoCalibrationTest
  for (const char* side : {"left", "right"}) fs::create_directories(dir + "/" + side);
  for (std::size_t k = 0; k < v.left.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "/%02zu.png", k);
    cv::imwrite(dir + "/left" + name, v.left[k]);
    cv::imwrite(dir + "/right" + name, v.right[k]);
  }
  const std::string out = dir + "/calib.yaml";
  const CliResult r = RunCli({"calibrate", "--left", dir + "/left/%02d.png", "--right", dir + "/right/%02d.png",
                              "--board", "9x6", "--square", "0.03", "--model", "fisheye", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("lens model equidistant"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" k4 "), std::string::npos) << r.out;
  const geometry::StereoRig rig = io::LoadStereoCalibration(out);
  for (const geometry::Side s : geometry::kSides) EXPECT_EQ(rig.camera(s).model(), geometry::DistortionModel::kFisheye);
  EXPECT_LT(MaxProjectionDifference(truth, rig), 0.6);  // 0.49 px in the library test
}

}  // namespace
}  // namespace stereodock::testing
