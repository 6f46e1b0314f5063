// `stereodock simulate`: a bad scenario fails before anything runs (one line, exit 2, no
// outputs); a short run writes every output; Ctrl-C (SIGINT) stops a run with its
// telemetry flushed and readable and summary.json saying "interrupted".
#include <signal.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>

#include "tests/apps/cli_runner.h"
#include "stereodock_source_dir.h"

namespace stereodock::testing {
namespace {

namespace fs = std::filesystem;

std::string Scenario(const std::string& name) {
  return std::string(STEREODOCK_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

std::string WriteScenario(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::size_t Columns(const std::string& line) { return static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1; }

TEST(CliSimulate, UnknownKeyFailsBeforeAnythingRuns) {
  const std::string dir = MakeTempDir("sim_bad");
  const std::string path = WriteScenario(dir, "bad.yaml",
                                         "name: bad\nduration_s: 5\nstart: {position_m: [0, 0, 0.4]}\n"
                                         "docking: {tolerance_mm: 20}\n");
  const std::string out = dir + "/out";
  const CliResult r = RunCli({"simulate", path, "--out", out, "--quiet"});
  ExpectOneLineError(r, {path, "docking.tolerance_mm"});
  EXPECT_FALSE(fs::exists(out)) << "outputs were written for a bad scenario";
}

TEST(CliSimulate, WrongTypeAndNegativeDurationAreNamed) {
  const std::string dir = MakeTempDir("sim_bad2");
  const std::string a = WriteScenario(dir, "a.yaml", "name: a\nduration_s: five\nstart: {position_m: [0, 0, 0.4]}\n");
  ExpectOneLineError(RunCli({"simulate", a, "--out", dir + "/oa", "--quiet"}), {a, "duration_s"});
  const std::string b = WriteScenario(dir, "b.yaml", "name: b\nduration_s: -3\nstart: {position_m: [0, 0, 0.4]}\n");
  ExpectOneLineError(RunCli({"simulate", b, "--out", dir + "/ob", "--quiet"}), {b, "duration_s"});
  const std::string c = WriteScenario(dir, "c.yaml", "name: c\nduration_s: 3\nstart: {position_m: [9, 0, 0.4]}\n");
  ExpectOneLineError(RunCli({"simulate", c, "--out", dir + "/oc", "--quiet"}), {c, "start.position_m", "outside the pool"});
}

TEST(CliSimulate, ShortRunWritesEveryOutput) {
  const std::string dir = MakeTempDir("sim_run");
  const std::string path = WriteScenario(dir, "short.yaml",
                                         "name: short\nmode: dock\nduration_s: 1.0\nseed: 3\n"
                                         "start: {position_m: [0.65, 0.0, 0.417], yaw_deg: 0}\n"
                                         "estimator: {generations: 9}\n");
  const std::string out = dir + "/out";
  const CliResult r = RunCli({"simulate", path, "--out", out, "--quiet", "--no-plots"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"scenario.yaml", "telemetry.csv", "events.log", "summary.json"})
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  const auto rows = Lines(ReadText(out + "/telemetry.csv"));
  ASSERT_EQ(rows.size(), 31u);  // header + 30 periods of 33.3 ms
  for (const auto& row : rows) EXPECT_EQ(Columns(row), Columns(rows[0]));
  const auto summary = nlohmann::json::parse(ReadText(out + "/summary.json"));
  EXPECT_EQ(summary.at("outcome"), "timeout");  // dock mode, 1 s is too short to dock
  EXPECT_EQ(summary.at("seed"), 3);
  EXPECT_EQ(summary.at("thrust_on_stale_pose"), 0);
  // The resolved scenario reproduces the run's settings.
  const std::string resolved = ReadText(out + "/scenario.yaml");
  EXPECT_NE(resolved.find("seed: 3"), std::string::npos);
  EXPECT_NE(ReadText(out + "/events.log").find("outcome: timeout"), std::string::npos);
}

TEST(CliSimulate, VideoHoldsBothCameraViewsOfEveryPeriod) {
  const std::string dir = MakeTempDir("sim_video");
  const std::string path = WriteScenario(dir, "short.yaml",
                                         "name: short\nmode: regulate\nduration_s: 1.0\n"
                                         "start: {position_m: [0.65, 0.0, 0.417], yaw_deg: 0}\n");
  const std::string out = dir + "/out";
  const CliResult r = RunCli({"simulate", path, "--out", out, "--quiet", "--no-plots", "--video"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  if (r.err.find("cannot open an MP4 writer") != std::string::npos) GTEST_SKIP() << "OpenCV without an MP4 codec";
  cv::VideoCapture cap(out + "/video.mp4");
  ASSERT_TRUE(cap.isOpened());
  EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_WIDTH), 1280);  // left | right
  EXPECT_EQ(cap.get(cv::CAP_PROP_FRAME_HEIGHT), 480);
  int frames = 0;
  for (cv::Mat f; cap.read(f);) ++frames;
  EXPECT_EQ(frames, 30);
}

TEST(CliSimulate, CtrlCKeepsTheTelemetryFlushedAndSaysInterrupted) {
  const std::string dir = MakeTempDir("sim_sigint");
  const std::string out = dir + "/out";
  // Interrupt once some periods are written.
  const auto rows = ExpectCleanInterrupt({"simulate", Scenario("dock-front"), "--out", out, "--quiet", "--no-plots"},
                                         out, 40, std::chrono::seconds(120));
  ASSERT_GE(rows.size(), 40u);
}

}  // namespace
}  // namespace stereodock::testing
