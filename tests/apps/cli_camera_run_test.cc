// `stereodock run` on recorded stereo images: `simulate --record` writes the simulator's
// camera images, `run` replays them through the same estimator, state machine and
// controller and decides as the simulator did; bad recordings fail with one line naming
// the stream (exit 2).
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/apps/cli_runner.h"
#include "stereodock_source_dir.h"

namespace stereodock::testing {
namespace {

namespace fs = std::filesystem;

std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(ReadText(path));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

std::string Column(const std::vector<std::vector<std::string>>& t, std::size_t row, const std::string& name) {
  for (std::size_t k = 0; k < t[0].size(); ++k)
    if (t[0][k] == name) return t[row].at(k);
  ADD_FAILURE() << "no column " << name;
  return "";
}

class CliCameraRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(MakeTempDir("camrun"));
    scenario_ = new std::string(*dir_ + "/short.yaml");
    std::ofstream(*scenario_) << "name: short\nmode: regulate\nduration_s: 1.5\nseed: 2\n"
                                 "start: {position_m: [0.63, 0.02, 0.43], yaw_deg: 2}\n"
                                 "estimator: {generations: 9, latency_ms: 33.3}\n";
    sim_ = new CliResult(RunCli({"simulate", *scenario_, "--out", *dir_ + "/sim", "--record", *dir_ + "/rec",
                                 "--no-plots", "--quiet"}));
    run_ = new CliResult(RunCli({"run", "--left", *dir_ + "/rec/left/%06d.png", "--right",
                                 *dir_ + "/rec/right/%06d.png", "--scenario", *scenario_, "--out", *dir_ + "/run",
                                 "--commands", "-", "--no-plots"}));
  }
  static std::string* dir_;
  static std::string* scenario_;
  static CliResult* sim_;
  static CliResult* run_;
};
std::string* CliCameraRun::dir_ = nullptr;
std::string* CliCameraRun::scenario_ = nullptr;
CliResult* CliCameraRun::sim_ = nullptr;
CliResult* CliCameraRun::run_ = nullptr;

TEST_F(CliCameraRun, ReplayWritesEveryOutputAndDecidesAsTheSimulatorDid) {
  ASSERT_EQ(sim_->exit_code, 0) << sim_->err;
  ASSERT_EQ(run_->exit_code, 0) << run_->err;
  EXPECT_TRUE(fs::exists(*dir_ + "/rec/README.txt"));
  for (const char* f : {"telemetry.csv", "events.log", "summary.json", "config.yaml"})
    EXPECT_TRUE(fs::exists(*dir_ + "/run/" + f)) << f;
  const auto sim = ReadCsv(*dir_ + "/sim/telemetry.csv");
  const auto run = ReadCsv(*dir_ + "/run/telemetry.csv");
  ASSERT_EQ(sim.size(), 46u) << "header + 45 periods";
  ASSERT_EQ(run.size(), sim.size());
  int used = 0, predicted = 0;
  for (std::size_t i = 1; i < run.size(); ++i) {
    // The same motion prediction too: a recording's frame times are the simulator's clock.
    for (const char* c : {"t_s", "state", "frame", "pose_used", "predicted", "fitness", "est_x_m", "est_y_m",
                          "est_yaw_rad", "ey_m", "v1_surge_v", "v2_sway_v", "v3_yaw_v", "v4_heave_v"})
      ASSERT_EQ(Column(run, i, c), Column(sim, i, c)) << "row " << i << " column " << c;
    used += Column(run, i, "pose_used") == "1";
    predicted += Column(run, i, "predicted") == "1";
  }
  EXPECT_GT(used, 30);
  EXPECT_GT(predicted, 30);
  const auto j = nlohmann::json::parse(ReadText(*dir_ + "/run/summary.json"));
  EXPECT_EQ(j["frames"], 45);
  EXPECT_EQ(j["thrust_on_stale_pose"], 0);
  EXPECT_TRUE(j["phases"].is_null()) << "no truth on camera images";
  EXPECT_TRUE(j["estimation_error"].is_null());
  const auto sj = nlohmann::json::parse(ReadText(*dir_ + "/sim/summary.json"));
  EXPECT_EQ(j["frames_estimated"], sj["frames_estimated"]);
  EXPECT_EQ(j["docking_attempts"], sj["docking_attempts"]);
  EXPECT_EQ(j["lost_marker_s"], sj["lost_marker_s"]);
  EXPECT_EQ(j["first_detection_s"], sj["first_detection_s"]);
  for (const auto& [key, value] : sj.items()) EXPECT_TRUE(j.contains(key)) << "the run's summary lacks " << key;
  EXPECT_EQ(j["frame_checks"]["fresh"], 45);
  EXPECT_EQ(j["final_state"], "servoing");
}

TEST_F(CliCameraRun, CommandsStreamHasOneLinePerFrame) {
  ASSERT_EQ(run_->exit_code, 0) << run_->err;
  std::istringstream in(run_->out);
  std::string line;
  int n = 0;
  std::getline(in, line);
  EXPECT_EQ(line, "t_s,state,pose_used,v_hl_v,v_hr_v,v_vert_v,v_lat_v");
  while (std::getline(in, line)) {
    ++n;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 6) << line;
  }
  EXPECT_EQ(n, 45);
}

// Ctrl-C during a replay paced at the recorded rate (--realtime, 10 frames/s: 4.5 s for the
// 45 frames): the telemetry written so far is whole and summary.json says "interrupted".
TEST_F(CliCameraRun, CtrlCKeepsTheTelemetryFlushedAndSaysInterrupted) {
  ASSERT_EQ(sim_->exit_code, 0) << sim_->err;
  const std::string out = *dir_ + "/run_sigint";
  const auto rows = ExpectCleanInterrupt({"run", "--left", *dir_ + "/rec/left/%06d.png", "--right",
                                          *dir_ + "/rec/right/%06d.png", "--fps", "10", "--realtime", "--out", out,
                                          "--quiet", "--no-plots"},
                                         out, 6, std::chrono::seconds(60));
  ASSERT_GE(rows.size(), 6u);
  EXPECT_LT(rows.size(), 46u) << "the replay ran to its end: not interrupted";
}

// A recording without the marker: the approach's timeout (here 0.3 s, from --scenario) aborts
// the run, the commands are neutral from then on, and summary.json says "aborted".
TEST(CliCameraRunAbort, AnApproachThatNeverDetectsTheMarkerAbortsWithNeutralCommands) {
  const std::string dir = MakeTempDir("camrun_abort");
  for (const char* side : {"left", "right"}) {
    fs::create_directories(dir + "/" + side);
    for (int k = 0; k < 20; ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "/%06d.png", k);
      cv::imwrite(dir + "/" + side + name, cv::Mat(480, 640, CV_8UC3, cv::Scalar(150, 140, 60)));
    }
  }
  const std::string scenario = dir + "/timeout.yaml";
  std::ofstream(scenario) << "name: timeout\nduration_s: 10\nstart: {position_m: [0.0, 0.0, 0.4]}\n"
                             "estimator: {generations: 2, latency_ms: 33.3}\ndocking: {approach_timeout_s: 0.3}\n";
  const CliResult r = RunCli({"run", "--left", dir + "/left/%06d.png", "--right", dir + "/right/%06d.png",
                              "--scenario", scenario, "--out", dir + "/out", "--no-plots", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(ReadText(dir + "/out/summary.json"));
  EXPECT_EQ(j["outcome"], "aborted");
  EXPECT_EQ(j["final_state"], "aborted");
  const auto t = ReadCsv(dir + "/out/telemetry.csv");
  ASSERT_EQ(t.size(), 21u);
  int aborted = 0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double ts = std::stod(Column(t, i, "t_s"));
    if (ts < 0.3 - 1e-9) {
      EXPECT_EQ(Column(t, i, "state"), "approach") << i;
    } else {
      ++aborted;
      EXPECT_EQ(Column(t, i, "state"), "aborted") << i;
      for (const char* c : {"v1_surge_v", "v2_sway_v", "v3_yaw_v", "v4_heave_v"})
        EXPECT_DOUBLE_EQ(std::stod(Column(t, i, c)), 2.5) << "row " << i << " " << c;
    }
  }
  EXPECT_GT(aborted, 5);
  EXPECT_NE(ReadText(dir + "/out/events.log").find("no detection in 0.3 s of approach"), std::string::npos);
}

TEST(CliCameraRunBad, MissingStreamWrongSizeAndBudgetRecordAreOneLineErrors) {
  const std::string dir = MakeTempDir("camrun_bad");
  ExpectOneLineError(RunCli({"run", "--left", dir + "/nope.mp4", "--right", dir + "/nope2.mp4", "--out", dir + "/o"}),
                     {dir + "/nope.mp4", "--left", "file not found"});
  fs::create_directories(dir + "/small");
  for (int k = 0; k < 3; ++k)
    cv::imwrite(dir + "/small/" + std::to_string(k) + ".png", cv::Mat(240, 320, CV_8UC3, cv::Scalar(50, 60, 70)));
  ExpectOneLineError(RunCli({"run", "--left", dir + "/small/%d.png", "--right", dir + "/small/%d.png", "--out",
                             dir + "/o2", "--quiet", "--no-plots"}),
                     {dir + "/small/%d.png", "--left", "320 x 240", "640 x 480"});
  ExpectOneLineError(RunCli({"simulate", std::string(STEREODOCK_SOURCE_DIR) + "/scenarios/regulate.yaml", "--out",
                             dir + "/o3", "--budget-ms", "33", "--record", dir + "/rec", "--quiet", "--no-plots"}),
                     {"--record", "fixed generation count"});
}

}  // namespace
}  // namespace stereodock::testing
