// `stereodock estimate --estimator blob`: the classical baseline from the command line
// recovers a rendered pose (human and --json), and GA-only flags or an unknown estimator
// name are one-line errors with exit code 2.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "stereodock/io/pose_io.h"
#include "tests/apps/cli_runner.h"

namespace stereodock::testing {
namespace {

const std::string kCalib = ConfigPath("stereo_calib.yaml");
const std::string kMarker = ConfigPath("marker.yaml");
const std::string kPose = "0.55,-0.04,-0.06,-2,3,-6";  // x,y,z m, roll,pitch,yaw deg

class CliBlob : public RenderedPairTest {
 protected:
  static void SetUpTestSuite() { RenderPair("cli_blob", kPose); }
  static void TearDownTestSuite() { DeletePair(); }
  static std::vector<std::string> Args() {
    return {"estimate", "--calib", kCalib, "--marker", kMarker, "--left", Left(), "--right", Right(),
            "--estimator", "blob", "--frames", "3"};
  }
};

TEST_F(CliBlob, JsonRecoversTheRenderedPose) {
  auto args = Args();
  args.push_back("--json");
  const CliResult r = RunCli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(Lines(r.out).size(), 1u) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["estimator"], "blob");
  EXPECT_EQ(j["frames"].get<int>(), 3);
  EXPECT_FALSE(j.contains("ga_fitness"));
  const io::PoseRecord p = io::ParsePoseJson(j, "stdout");
  const geometry::Isometry3 truth = io::ParsePoseString(kPose);
  EXPECT_TRUE(p.detected);
  EXPECT_LT(PositionError(p.H_T_M, truth), 0.003);
  EXPECT_LT(RotationError(p.H_T_M, truth), M_PI / 180.0);
}

TEST_F(CliBlob, HumanOutputNamesTheEstimatorAndDetection) {
  const CliResult r = RunCli(Args());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("--estimator blob"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" detected"), std::string::npos) << r.out;
}

TEST_F(CliBlob, RmgaIsTheDefaultAndSaysSo) {
  const CliResult r = RunCli({"estimate", "--calib", kCalib, "--marker", kMarker, "--left", Left(),
                              "--right", Right(), "--generations", "30", "--frames", "5", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["estimator"], "rmga");
}

TEST_F(CliBlob, GaOnlyFlagsAreRejected) {
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--generations", "10"}, {"--budget-ms", "5"}, {"--no-refine"},
        {"--dof", "4"}, {"--threads", "2"}, {"--seed", "4"}}) {
    auto args = Args();
    args.insert(args.end(), extra.begin(), extra.end());
    ExpectOneLineError(RunCli(args), {extra[0], "RM-GA only"});
  }
}

TEST_F(CliBlob, UnknownEstimatorIsAnError) {
  auto args = Args();
  args[10] = "sift";
  ExpectOneLineError(RunCli(args), {"--estimator"});
}

}  // namespace
}  // namespace stereodock::testing
