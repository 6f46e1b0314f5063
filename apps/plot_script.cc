// Running the plotting scripts.
#include "apps/plot_script.h"
#include "stereodock_source_dir.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>

extern char** environ;

namespace stereodock::apps {

std::string PythonInterpreter() {
  if (const char* env = std::getenv("STEREODOCK_PYTHON"); env && *env) return env;
  if (::access("/usr/bin/python3", X_OK) == 0) return "/usr/bin/python3";
  return "python3";
}

std::string ScriptsDir() {
  if (const char* env = std::getenv("STEREODOCK_SCRIPTS_DIR"); env && *env) return env;
  return STEREODOCK_SOURCE_DIR "/scripts";
}

std::string RunPlotScript(const std::string& script_name, const std::vector<std::string>& script_args) {
  const std::string python = PythonInterpreter();
  const std::string script = ScriptsDir() + "/" + script_name;
  if (!std::filesystem::exists(script)) return "script " + script + " not found";
  std::vector<std::string> args = {python, script};
  args.insert(args.end(), script_args.begin(), script_args.end());
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  std::cout.flush();
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ);
  if (rc != 0) return "cannot run " + python + ": " + std::strerror(rc);
  int status = 0;
  if (::waitpid(pid, &status, 0) < 0) return "cannot wait for " + python;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return "";
  if (WIFEXITED(status)) return python + " " + script + " exited with status " + std::to_string(WEXITSTATUS(status));
  return python + " " + script + " was killed by signal " + std::to_string(WTERMSIG(status));
}

}  // namespace stereodock::apps
