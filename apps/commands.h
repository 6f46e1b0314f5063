// The `stereodock` subcommands. Each Add*Command registers its options on the CLI11 app and
// returns the function main() runs once parsing succeeded. Subcommands throw; main() alone
// maps exceptions to messages and exit codes (apps/main.cc).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace stereodock::apps {

/// A registered subcommand: its CLI11 app and what to run when it was selected.
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command AddEstimateCommand(CLI::App& app);
Command AddRenderCommand(CLI::App& app);
Command AddLandscapeCommand(CLI::App& app);
Command AddSimulateCommand(CLI::App& app);
Command AddReportCommand(CLI::App& app);
Command AddSweepCommand(CLI::App& app);
Command AddRunCommand(CLI::App& app);
Command AddCalibrateCommand(CLI::App& app);
Command AddValidateCommand(CLI::App& app);
Command AddParamsCommand(CLI::App& app);

}  // namespace stereodock::apps
