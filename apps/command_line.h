// The `stereodock` command line as a function: the CLI11 app with every subcommand, parsed
// from an argument list and run. main() calls it once; `report --all` calls it for the steps
// that are other subcommands (sweep, validate), so that each writes its documents as that
// command would, naming its own command line.
#pragma once

#include <string>
#include <vector>

namespace stereodock::apps {

/// Parses `args` (args[0] the program's name) and runs the selected subcommand; returns its
/// exit code, 2 for a command-line error (printed as one line on stderr, as main prints it)
/// and 0 after --help. Exceptions of the subcommand propagate. While it runs, CommandLine()
/// is `args` (restored after).
int RunCommandLine(const std::vector<std::string>& args);

}  // namespace stereodock::apps
