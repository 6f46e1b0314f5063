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
#include "apps/commands.h"
#include "stereodock/common/errors.h"

namespace {

/// One printable line: newlines and tabs (e.g. from OpenCV messages) become spaces, other
/// control bytes (a parser quoting a binary file) become '?', trailing space is cut.
std::string OneLine(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

int Main(int argc, char** argv) {
  stereodock::apps::RecordCommandLine(argc, argv);  // for the documents commands write
  CLI::App app{"stereodock: stereo-vision docking of an underwater vehicle (3D-MoS + RM-GA)",
               "stereodock"};
  app.require_subcommand(1);
  std::vector<stereodock::apps::Command> commands = {
      stereodock::apps::AddEstimateCommand(app),
      stereodock::apps::AddRenderCommand(app),
      stereodock::apps::AddLandscapeCommand(app),
      stereodock::apps::AddSimulateCommand(app),
      stereodock::apps::AddReportCommand(app),
      stereodock::apps::AddSweepCommand(app),
      stereodock::apps::AddRunCommand(app),
      stereodock::apps::AddCalibrateCommand(app),
      stereodock::apps::AddValidateCommand(app),
      stereodock::apps::AddParamsCommand(app),
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "error: " << OneLine(e.what()) << " (see --help)\n";
    return 2;
  }
  for (const auto& c : commands)
    if (c.app->parsed()) return c.run();
  return 2;  // unreachable: require_subcommand(1)
}

}  // namespace

int main(int argc, char** argv) {
  // Every failure is reported below; OpenCV's own log lines would break the one-line rule.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  try {
    return Main(argc, argv);
  } catch (const stereodock::InputError& e) {
    std::cerr << "error: " << OneLine(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << OneLine(e.what()) << "\n";
    return 1;
  } catch (...) {
    std::cerr << "internal error: unknown exception\n";
    return 1;
  }
}
