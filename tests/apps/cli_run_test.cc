// Happy paths of the CLI: render a pair, estimate it (human, --json, --overlay), and the
// landscape with its CSVs, summary and plots. Each test runs the built binary in well
// under 10 s, with fixed --generations and --seed.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "stereodock/io/pose_io.h"
#include "tests/apps/cli_runner.h"

namespace stereodock::testing {
namespace {

namespace fs = std::filesystem;

const std::string kCalib = ConfigPath("stereo_calib.yaml");
const std::string kMarker = ConfigPath("marker.yaml");
const std::string kPose = "0.6,0.03,-0.05,2,-1,5";  // x,y,z m, roll,pitch,yaw deg

/// Renders the pair once for all tests of the suite.
class CliRun : public RenderedPairTest {
 protected:
  static void SetUpTestSuite() { RenderPair("cli_run", kPose); }
  static void TearDownTestSuite() { DeletePair(); }
  static std::vector<std::string> EstimateArgs() {
    return {"estimate", "--calib",       kCalib, "--marker", kMarker, "--left", Left(), "--right",
            Right(),    "--generations", "40",   "--frames", "10",    "--seed", "3"};
  }
};

TEST_F(CliRun, RenderWritesTwoColourImagesOfTheCalibrationSize) {
  for (const auto& path : {Left(), Right()}) {
    const cv::Mat im = cv::imread(path, cv::IMREAD_UNCHANGED);
    EXPECT_EQ(im.type(), CV_8UC3) << path;
    EXPECT_EQ(im.size(), cv::Size(640, 480)) << path;
  }
}

TEST_F(CliRun, EstimateJsonRecoversTheRenderedPose) {
  auto args = EstimateArgs();
  args.push_back("--json");
  const CliResult r = RunCli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::PoseRecord p = io::ParsePoseJson(nlohmann::json::parse(r.out), "stdout");
  const geometry::Isometry3 truth = io::ParsePoseString(kPose);
  EXPECT_LT(PositionError(p.H_T_M, truth), 0.002);
  EXPECT_LT(RotationError(p.H_T_M, truth), M_PI / 180.0);
  EXPECT_TRUE(p.detected);
  EXPECT_EQ(p.generations, 40);
}

TEST_F(CliRun, EstimateJsonStdoutIsExactlyOneObject) {
  auto args = EstimateArgs();
  args.push_back("--json");
  const CliResult r = RunCli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(Lines(r.out).size(), 1u) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);  // throws on anything but one value
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["position_m"].size(), 3u);
  EXPECT_EQ(j["quaternion_wxyz"].size(), 4u);
  EXPECT_GE(j["quaternion_wxyz"][0].get<double>(), 0.0);
  EXPECT_TRUE(j["yaw_deg"].is_number());
  EXPECT_TRUE(j["fitness"].is_number());
  EXPECT_TRUE(j["detected"].is_boolean());
  EXPECT_TRUE(j["generations"].is_number_integer());
  EXPECT_EQ(j["frames"].get<int>(), 10);
}

TEST_F(CliRun, EstimateOverlayWritesASideBySidePng) {
  const std::string overlay = *dir_ + "/overlay.png";
  auto args = EstimateArgs();
  args.insert(args.end(), {"--overlay", overlay});
  const CliResult r = RunCli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat im = cv::imread(overlay, cv::IMREAD_UNCHANGED);
  EXPECT_EQ(im.cols, 2 * 640);
  EXPECT_EQ(im.rows, 480);
  EXPECT_EQ(im.type(), CV_8UC3);
}

TEST_F(CliRun, EstimatePrintsThePoseInMillimetresAndDegrees) {
  const CliResult r = RunCli(EstimateArgs());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("position   x "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" mm "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" deg"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("detected (threshold"), std::string::npos) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST_F(CliRun, NotDetectingTheMarkerExitsWith0AndDetectedFalse) {
  const std::string plain = DataPath("plain_640x480.png");
  const CliResult r = RunCli({"estimate", "--calib", kCalib, "--marker", kMarker, "--left", plain,
                              "--right", plain, "--generations", "3", "--frames", "2", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(r.out)["detected"].get<bool>());
}

// The budget is wall-clock: it covers the masks and the refinement too, so it must leave room
// for a generation on a loaded machine under the sanitizers (100 ms once ran none there).
TEST_F(CliRun, EstimateWithATimeBudgetRunsGenerations) {
  const CliResult r = RunCli({"estimate", "--calib", kCalib, "--marker", kMarker, "--left", Left(),
                              "--right", Right(), "--budget-ms", "500", "--frames", "2", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["generations"].get<int>(), 0);
  EXPECT_EQ(j["frames"].get<int>(), 2);
}

TEST_F(CliRun, RenderWarnsWhenASphereLeavesTheImage) {
  const std::string dir = MakeTempDir("cli_render_out");
  const CliResult r =
      RunCli({"render", "--calib", kCalib, "--marker", kMarker, "--pose", "0.3,0.25,0,0,0,0",
              "--left", dir + "/l.png", "--right", dir + "/r.png"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: sphere"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir + "/l.png"));
}

TEST_F(CliRun, FourDofEstimateRecoversPositionOfALevelMarker) {
  const std::string dir = MakeTempDir("cli_dof4");
  ASSERT_EQ(RunCli({"render", "--calib", kCalib, "--marker", kMarker, "--pose",
                    "0.55,-0.04,0.02,0,0,-6", "--left", dir + "/l.png", "--right", dir + "/r.png"})
                .exit_code,
            0);
  const CliResult r = RunCli({"estimate", "--calib", kCalib, "--marker", kMarker, "--left",
                              dir + "/l.png", "--right", dir + "/r.png", "--generations", "40",
                              "--frames", "10", "--dof", "4", "--json", "--seed", "5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto p = io::ParsePoseJson(nlohmann::json::parse(r.out), "stdout");
  EXPECT_LT(PositionError(p.H_T_M, io::ParsePoseString("0.55,-0.04,0.02,0,0,-6")), 0.002);
}

// --- landscape -------------------------------------------------------------------------

/// Runs `landscape --step-mm 10` once for the tests below.
class CliLandscape : public CliRun {
 protected:
  static void SetUpTestSuite() {
    CliRun::SetUpTestSuite();
    out_ = new std::string(*dir_ + "/landscape");
    result_ = new CliResult(RunCli({"landscape", "--calib", kCalib, "--marker", kMarker, "--left",
                                    Left(), "--right", Right(), "--generations", "40", "--frames",
                                    "10", "--seed", "3", "--step-mm", "10", "--out", *out_}));
  }
  static void TearDownTestSuite() {
    delete out_;
    delete result_;
    CliRun::TearDownTestSuite();
  }
  static std::vector<std::string> CsvLines(const std::string& name) {
    return Lines(ReadText(*out_ + "/" + name));
  }
  static nlohmann::json Summary() {
    return nlohmann::json::parse(ReadText(*out_ + "/summary.json"));
  }
  static std::string* out_;
  static CliResult* result_;
};
std::string* CliLandscape::out_ = nullptr;
CliResult* CliLandscape::result_ = nullptr;

TEST_F(CliLandscape, ExitsWith0) { EXPECT_EQ(result_->exit_code, 0) << result_->err; }

TEST_F(CliLandscape, YzCsvCoversTheSearchRangeAtTheStep) {
  const auto lines = CsvLines("landscape_yz.csv");
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "y_m,z_m,fitness");
  EXPECT_EQ(lines.size(), 1u + 81u * 41u);  // y -0.4..0.4, z -0.2..0.2, 10 mm
  EXPECT_EQ(lines[1], "-0.400000,-0.200000," + lines[1].substr(lines[1].rfind(',') + 1));
}

TEST_F(CliLandscape, XyCsvCoversTheSearchRangeAtTheStep) {
  const auto lines = CsvLines("landscape_xy.csv");
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "x_m,y_m,fitness");
  EXPECT_EQ(lines.size(), 1u + 81u * 81u);  // x 0.2..1.0, y -0.4..0.4, 10 mm
}

TEST_F(CliLandscape, PopulationCsvHoldsTheWholeRankedPopulation) {
  const auto lines = CsvLines("population.csv");
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "x_m,y_m,z_m,eps1,eps2,eps3,fitness,rank");
  EXPECT_EQ(lines.size(), 1u + 60u);
  EXPECT_EQ(lines[1].substr(lines[1].rfind(',') + 1), "1");
  EXPECT_EQ(lines[60].substr(lines[60].rfind(',') + 1), "60");
}

TEST_F(CliLandscape, FullSearchBestAgreesWithTheEstimatorWithin5mm) {
  const nlohmann::json s = Summary();
  EXPECT_LT(s["yz"]["estimator_minus_full_search_mm"]["norm"].get<double>(), 5.0) << s.dump(2);
  EXPECT_LT(s["xy"]["estimator_minus_full_search_mm"]["norm"].get<double>(), 5.0) << s.dump(2);
  EXPECT_GT(s["yz"]["full_search_best"]["fitness"].get<double>(), 0.5);
}

TEST_F(CliLandscape, CsvMaximumLiesAtTheRenderedPosition) {
  // Independent of the summary: the grid's best row is within one step of the truth.
  const auto lines = CsvLines("landscape_yz.csv");
  double best = -1e9, y = 0, z = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    double a, b, f;
    ASSERT_EQ(std::sscanf(lines[i].c_str(), "%lf,%lf,%lf", &a, &b, &f), 3) << lines[i];
    if (f > best) best = f, y = a, z = b;
  }
  EXPECT_NEAR(y, 0.03, 0.0101);
  EXPECT_NEAR(z, -0.05, 0.0101);
}

TEST_F(CliLandscape, PlotsAreWrittenWhenMatplotlibIsAvailable) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0 &&
      std::getenv("STEREODOCK_PYTHON") == nullptr)
    GTEST_SKIP() << "no Python with matplotlib";
  EXPECT_TRUE(fs::exists(*out_ + "/landscape_yz.png")) << result_->err;
  EXPECT_TRUE(fs::exists(*out_ + "/landscape_xy.png")) << result_->err;
  EXPECT_EQ(result_->err.find("warning"), std::string::npos) << result_->err;
}

TEST_F(CliLandscape, FailingPlotScriptWarnsKeepsTheCsvsAndExitsWith0) {
  const std::string out = *dir_ + "/landscape_noplot";
  const CliResult r =
      RunCli({"landscape", "--calib", kCalib, "--marker", kMarker, "--left", Left(), "--right",
              Right(), "--generations", "5", "--frames", "2", "--step-mm", "40", "--out", out},
             {"STEREODOCK_PYTHON=/bin/false"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: plotting failed"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out + "/landscape_yz.csv"));
  EXPECT_TRUE(fs::exists(out + "/summary.json"));
}

}  // namespace
}  // namespace stereodock::testing
