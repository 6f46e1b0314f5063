// `stereodock render --scene`: the pool scene with the fidelity options (backing plate,
// shadows, key light, the right camera gamma-encoded and warmer) writes a pair the estimator
// still finds the pose in; the right camera's white balance shows in its colours; scene
// options without --scene are a one-line error.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "stereodock/io/pose_io.h"
#include "tests/apps/cli_runner.h"

namespace stereodock::testing {
namespace {

const std::string kCalib = ConfigPath("stereo_calib.yaml");
const std::string kMarker = ConfigPath("marker.yaml");

TEST(CliRenderScene, FidelityOptionsWriteAPairTheEstimatorFindsThePoseIn) {
  const std::string dir = MakeTempDir("cli_render_scene");
  const std::string pose = "0.55,0.02,-0.06,0,0,4";
  const std::vector<std::string> common = {"render", "--calib", kCalib, "--marker", kMarker, "--pose", pose, "--scene",
                                           "--backing-plate", "--shadows", "soft", "--lighting", "key",
                                           "--key-fraction", "0.7", "--seed", "2"};
  std::vector<std::string> plain = common, warm = common;
  for (auto* v : {&plain, &warm}) {
    v->push_back("--left");
    v->push_back(dir + (v == &plain ? "/l0.png" : "/l1.png"));
    v->push_back("--right");
    v->push_back(dir + (v == &plain ? "/r0.png" : "/r1.png"));
  }
  for (const char* a : {"--tone-right", "srgb", "--warm-right", "0.2"}) warm.push_back(a);
  const CliResult r0 = RunCli(plain), r1 = RunCli(warm);
  ASSERT_EQ(r0.exit_code, 0) << r0.err;
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  const cv::Mat l0 = cv::imread(dir + "/l0.png"), l1 = cv::imread(dir + "/l1.png");
  const cv::Mat r0i = cv::imread(dir + "/r0.png"), r1i = cv::imread(dir + "/r1.png");
  ASSERT_EQ(l0.size(), cv::Size(640, 480));
  EXPECT_EQ(cv::norm(l0, l1, cv::NORM_INF), 0.0) << "the left camera is untouched";
  const cv::Scalar m0 = cv::mean(r0i), m1 = cv::mean(r1i);
  EXPECT_GT(m1[2] / m1[0], 1.2 * m0[2] / m0[0]) << "the right camera is warmer";
  EXPECT_GT(m1[1], m0[1] + 20) << "and brighter (sRGB encoding)";
  const CliResult e = RunCli({"estimate", "--calib", kCalib, "--marker", kMarker, "--left", dir + "/l0.png",
                              "--right", dir + "/r0.png", "--generations", "40", "--frames", "10", "--json",
                              "--seed", "5"});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const auto p = io::ParsePoseJson(nlohmann::json::parse(e.out), "stdout");
  EXPECT_LT(PositionError(p.H_T_M, io::ParsePoseString(pose)), 0.003);
}

TEST(CliRenderScene, SceneOptionsNeedScene) {
  const std::string dir = MakeTempDir("cli_render_scene_bad");
  ExpectOneLineError(RunCli({"render", "--calib", kCalib, "--marker", kMarker, "--pose", "0.5,0,0,0,0,0", "--left",
                             dir + "/l.png", "--right", dir + "/r.png", "--shadows", "soft"}),
                     {"--shadows", "--scene"});
}

}  // namespace
}  // namespace stereodock::testing
