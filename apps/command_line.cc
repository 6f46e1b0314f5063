// RunCommandLine: the app of every subcommand, parsed and run (command_line.h).
#include "apps/command_line.h"

#include <CLI/CLI.hpp>
#include <iostream>

#include "apps/cli_common.h"
#include "apps/commands.h"

namespace stereodock::apps {

int RunCommandLine(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  std::vector<std::string> copy = args;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int argc = static_cast<int>(copy.size());
  const std::string outer = CommandLine();
  RecordCommandLine(argc, argv.data());  // for the documents the command writes
  struct Restore {
    std::string line;
    ~Restore() { RestoreCommandLine(line); }
  } restore{outer};
  CLI::App app{"stereodock: stereo-vision docking of an underwater vehicle (3D-MoS + RM-GA)", "stereodock"};
  app.require_subcommand(1);
  std::vector<Command> commands = {
      AddEstimateCommand(app), AddRenderCommand(app),   AddLandscapeCommand(app), AddSimulateCommand(app),
      AddReportCommand(app),   AddSweepCommand(app),    AddRunCommand(app),       AddCalibrateCommand(app),
      AddValidateCommand(app), AddParamsCommand(app),
  };
  try {
    app.parse(argc, argv.data());
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "error: " << OneLineMessage(e.what()) << " (see --help)\n";
    return 2;
  }
  for (const auto& c : commands)
    if (c.app->parsed()) return c.run();
  return 2;  // unreachable: require_subcommand(1)
}

}  // namespace stereodock::apps
