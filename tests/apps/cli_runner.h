// Runs the built `stereodock` binary (STEREODOCK_CLI_PATH) from tests with its stdout and
// stderr captured, and checks the one-line error contract of apps/main.cc. Header-only:
// tests/CMakeLists.txt compiles only *_test.cc files and test_util.cc.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/test_util.h"
#include "stereodock_source_dir.h"

namespace stereodock::testing {

struct CliResult {
  int exit_code = -1;  ///< the process's exit code (128 + signal when a signal killed it)
  std::string out, err;
};

/// Single-quotes `s` for /bin/sh.
inline std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// Runs the CLI with `args`; `env` entries ("NAME=value") are set for this run only.
inline CliResult RunCli(const std::vector<std::string>& args,
                        const std::vector<std::string>& env = {}) {
  static const std::string dir = MakeTempDir("cli_runner");
  static int counter = 0;
  const std::string base = dir + "/run" + std::to_string(counter++);
  // Appended piece by piece: `"literal" + std::string&&` trips GCC 12's -Wrestrict (PR105329).
  std::string cmd;
  for (const auto& e : env) {
    cmd += e.substr(0, e.find('=') + 1);
    cmd += ShellQuote(e.substr(e.find('=') + 1));
    cmd += " ";
  }
  cmd += ShellQuote(STEREODOCK_CLI_PATH);
  for (const auto& a : args) {
    cmd += " ";
    cmd += ShellQuote(a);
  }
  cmd += " >";
  cmd += ShellQuote(base + ".out");
  cmd += " 2>";
  cmd += ShellQuote(base + ".err");
  cmd += " </dev/null";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = ReadText(base + ".out");
  r.err = ReadText(base + ".err");
  return r;
}

inline std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const auto nl = text.find('\n', start);
    lines.push_back(text.substr(start, nl == std::string::npos ? std::string::npos : nl - start));
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  return lines;
}

/// The fields of one CSV line: split at commas outside double quotes, the quotes dropped
/// (a doubled quote inside a quoted field reads as nothing; the tests' fields hold none).
inline std::vector<std::string> CsvFields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) out.emplace_back();
    else out.back() += c;
  }
  return out;
}

/// Ctrl-C contract of a run writing `out`/telemetry.csv and `out`/summary.json: starts the
/// CLI with `args` (stdout and stderr to /dev/null), waits until the CSV has `min_lines`
/// lines (at most `timeout`), sends SIGINT, and checks that the run stopped by itself with
/// exit 0, its CSV whole (every row as wide as the header, the last one ended) and
/// summary.json saying "interrupted" with as many frames as CSV rows. Returns the CSV's
/// lines (header first) for further checks; empty when a check failed fatally.
inline std::vector<std::string> ExpectCleanInterrupt(const std::vector<std::string>& args, const std::string& out,
                                                     std::size_t min_lines, std::chrono::seconds timeout) {
  const pid_t pid = fork();
  EXPECT_GE(pid, 0);
  if (pid < 0) return {};
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    std::vector<char*> argv{const_cast<char*>(STEREODOCK_CLI_PATH)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(STEREODOCK_CLI_PATH, argv.data());
    _exit(127);
  }
  const std::string csv = out + "/telemetry.csv";
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline && Lines(ReadText(csv)).size() < min_lines)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  EXPECT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status)) << "killed by a signal instead of stopping cleanly";
  if (!WIFEXITED(status)) return {};
  EXPECT_EQ(WEXITSTATUS(status), 0);
  const std::string text = ReadText(csv);
  EXPECT_FALSE(text.empty());
  if (text.empty()) return {};
  EXPECT_EQ(text.back(), '\n') << "last row cut";
  const auto rows = Lines(text);
  auto commas = [](const std::string& r) { return std::count(r.begin(), r.end(), ','); };
  for (const auto& row : rows) EXPECT_EQ(commas(row), commas(rows[0]));
  const auto summary = nlohmann::json::parse(ReadText(out + "/summary.json"));
  EXPECT_EQ(summary.at("outcome"), "interrupted");
  EXPECT_EQ(summary.at("frames").get<std::size_t>(), rows.size() - 1);  // summary and CSV agree
  return rows;
}

/// The bad-input contract: exit code exactly 2, no crash, exactly one line on stderr
/// starting "error: " and containing every string in `must_contain` (file, field, ...).
inline void ExpectOneLineError(const CliResult& r, const std::vector<std::string>& must_contain) {
  EXPECT_EQ(r.exit_code, 2) << "stderr: " << r.err;
  EXPECT_EQ(r.err.find("terminate called"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("Abort"), std::string::npos) << r.err;
  const auto lines = Lines(r.err);
  ASSERT_EQ(lines.size(), 1u) << "stderr: " << r.err;
  EXPECT_EQ(lines[0].rfind("error: ", 0), 0u) << lines[0];
  for (const auto& s : must_contain)
    EXPECT_NE(lines[0].find(s), std::string::npos) << "'" << s << "' not in: " << lines[0];
}

inline std::string DataPath(const std::string& name) {
  return std::string(STEREODOCK_TEST_DATA_DIR) + "/" + name;
}
inline std::string ConfigPath(const std::string& name) {
  return std::string(STEREODOCK_SOURCE_DIR) + "/config/" + name;
}

/// A suite that renders one stereo pair of the shipped calibration and marker once, with
/// `stereodock render`, for all its tests. Derive, and call RenderPair(tag, pose) from
/// SetUpTestSuite and DeletePair() from TearDownTestSuite.
class RenderedPairTest : public ::testing::Test {
 protected:
  static void RenderPair(const std::string& tag, const std::string& pose) {
    dir_ = new std::string(MakeTempDir(tag));
    const CliResult r = RunCli({"render", "--calib", Calib(), "--marker", Marker(), "--pose", pose,
                                "--left", Left(), "--right", Right()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void DeletePair() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string Calib() { return ConfigPath("stereo_calib.yaml"); }
  static std::string Marker() { return ConfigPath("marker.yaml"); }
  static std::string Left() { return *dir_ + "/left.png"; }
  static std::string Right() { return *dir_ + "/right.png"; }
  inline static std::string* dir_ = nullptr;
};

}  // namespace stereodock::testing
