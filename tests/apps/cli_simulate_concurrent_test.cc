// `stereodock simulate` started three times at once with the same seed on a bubble scenario:
// the processes write the same telemetry, row for row and field for field, except the
// estimator's wall time (estimator_ms), and the same events. A run depends on its scenario
// and seed only, not on what else runs beside it or on what happened to be in memory.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "tests/apps/cli_runner.h"
#include "stereodock_source_dir.h"

extern char** environ;

namespace stereodock::testing {
namespace {

// Starts the CLI with `args`, stdout and stderr into `log`, stdin from /dev/null, without
// waiting for it. Returns the process id, or -1 if it could not be started.
pid_t StartCli(const std::vector<std::string>& args, const std::string& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> argv{const_cast<char*>(STEREODOCK_CLI_PATH)};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, STEREODOCK_CLI_PATH, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

// The exit code of `pid` once it ends (128 + signal when a signal killed it).
int WaitFor(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// scenarios/dock-front-bubbles.yaml cut to `duration_s`, started 0.6 m in front of the marker
// (scenarios/regulate.yaml's start) instead of 1.4 m, and its bubbles released from 0.3 s on
// instead of 10 s: the short run detects the marker and servoes through the bubbles. Fails if
// the file no longer has the lines changed here.
std::string ShortBubbleScenario(double duration_s) {
  const std::string path = std::string(STEREODOCK_SOURCE_DIR) + "/scenarios/dock-front-bubbles.yaml";
  std::string out;
  int duration_lines = 0, start_lines = 0, bubble_lines = 0;
  for (std::string line : Lines(ReadText(path))) {
    if (line.rfind("duration_s:", 0) == 0) {
      line = "duration_s: " + std::to_string(duration_s);
      ++duration_lines;
    }
    if (line.rfind("  position_m:", 0) == 0) {
      line = "  position_m: [0.63, 0.02, 0.43]";
      ++start_lines;
    }
    if (const auto k = line.find("{start_s: 10,"); k != std::string::npos) {
      line.replace(k, 13, "{start_s: 0.3,");
      ++bubble_lines;
    }
    out += line + "\n";
  }
  EXPECT_EQ(duration_lines, 1) << path;
  EXPECT_EQ(start_lines, 1) << path;
  EXPECT_EQ(bubble_lines, 1) << path;
  return out;
}

TEST(CliSimulateConcurrent, SameSeedRunsStartedAtOnceWriteTheSameTelemetry) {
  constexpr int kRuns = 3;
  // 90 periods in Release (about a second per run); 45 under the sanitizers (5-10x slower).
  const double duration_s = Sanitized() ? 1.5 : 3.0;
  const std::string dir = MakeTempDir("sim_concurrent");
  const std::string scenario = dir + "/bubbles.yaml";
  {
    std::ofstream f(scenario);
    f << ShortBubbleScenario(duration_s);
  }
  std::vector<pid_t> pids;
  for (int k = 0; k < kRuns; ++k) {
    const std::string out = dir + "/out" + std::to_string(k);
    pids.push_back(StartCli({"simulate", scenario, "--out", out, "--generations", "9", "--quiet", "--no-plots"},
                            out + ".log"));
    ASSERT_GT(pids.back(), 0) << "could not start run " << k;
  }
  for (int k = 0; k < kRuns; ++k) {
    EXPECT_EQ(WaitFor(pids[k]), 0) << ReadText(dir + "/out" + std::to_string(k) + ".log");
  }
  std::vector<std::vector<std::string>> csv(kRuns);
  std::vector<std::string> events(kRuns);
  for (int k = 0; k < kRuns; ++k) {
    csv[k] = Lines(ReadText(dir + "/out" + std::to_string(k) + "/telemetry.csv"));
    events[k] = ReadText(dir + "/out" + std::to_string(k) + "/events.log");
  }
  ASSERT_EQ(csv[0].size(), static_cast<std::size_t>(std::lround(duration_s * 30)) + 1);  // header + periods
  const std::vector<std::string> header = CsvFields(csv[0][0]);
  const auto wall = std::find(header.begin(), header.end(), "estimator_ms");
  ASSERT_NE(wall, header.end()) << csv[0][0];
  const std::size_t wall_column = static_cast<std::size_t>(wall - header.begin());
  // The run went through the bubbles and servoed on its poses: not a comparison of idle rows.
  EXPECT_NE(events[0].find("bubbles begins"), std::string::npos) << events[0];
  EXPECT_NE(events[0].find("approach -> servoing"), std::string::npos) << events[0];
  const auto pose_used = std::find(header.begin(), header.end(), "pose_used");
  ASSERT_NE(pose_used, header.end());
  int used = 0;
  for (std::size_t i = 1; i < csv[0].size(); ++i)
    used += CsvFields(csv[0][i])[static_cast<std::size_t>(pose_used - header.begin())] == "1";
  EXPECT_GT(used, 15);
  for (int k = 1; k < kRuns; ++k) {
    ASSERT_EQ(csv[k].size(), csv[0].size()) << "run " << k;
    for (std::size_t i = 0; i < csv[0].size(); ++i) {
      std::vector<std::string> a = CsvFields(csv[0][i]), b = CsvFields(csv[k][i]);
      ASSERT_EQ(a.size(), header.size()) << "run 0, line " << i;
      ASSERT_EQ(b.size(), header.size()) << "run " << k << ", line " << i;
      if (i > 0) a[wall_column] = b[wall_column] = "";
      for (std::size_t c = 0; c < header.size(); ++c)
        ASSERT_EQ(a[c], b[c]) << "run " << k << ", line " << i << ", column " << header[c];
    }
    EXPECT_EQ(events[k], events[0]) << "run " << k;
  }
}

}  // namespace
}  // namespace stereodock::testing
