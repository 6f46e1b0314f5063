// The `stereodock` command line: one CLI11 app with one subcommand per file (apps/cmd_*.cc).
// This is the one place that maps exceptions to messages and exit codes:
//   0  success (also "marker not detected", which is a result)
//   1  internal error (a bug): "internal error: ..." on stderr
//   2  bad input: "error: <file>: <field>: <reason>" or a command-line error, one line
#include <exception>
#include <iostream>
#include <opencv2/core/utils/logger.hpp>
#include <string>
#include <vector>

#include "apps/cli_common.h"
#include "apps/command_line.h"
#include "stereodock/common/errors.h"

int main(int argc, char** argv) {
  // Every failure is reported below; OpenCV's own log lines would break the one-line rule.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  try {
    return stereodock::apps::RunCommandLine(std::vector<std::string>(argv, argv + argc));
  } catch (const stereodock::InputError& e) {
    std::cerr << "error: " << stereodock::apps::OneLineMessage(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << stereodock::apps::OneLineMessage(e.what()) << "\n";
    return 1;
  } catch (...) {
    std::cerr << "internal error: unknown exception\n";
    return 1;
  }
}
