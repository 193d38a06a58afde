#include "plotting.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>

#include "skein/framework/error.hpp"
#include "skein/experiment/report.hpp"

extern char** environ;

namespace skein::cli {

namespace fs = std::filesystem;

namespace {

// Runs argv[0] (no shell) and returns its exit status; stdout goes to stderr so that
// nothing but skein's own results reach stdout, or nowhere when `silent`.
int run_program(const std::vector<std::string>& arguments, bool silent) {
  std::vector<char*> argv;
  for (const auto& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (silent) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  } else {
    posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  }
  pid_t pid = 0;
  // posix_spawnp: a bare name ("python3") is looked up on PATH.
  const int error = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string from_environment(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  return value && *value ? std::string(value) : fallback;
}

}  // namespace

PlotTool find_plot_tool() {
  PlotTool tool;
  tool.python = from_environment("SKEIN_PYTHON", "/usr/bin/python3");
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (error && !std::getenv("SKEIN_PLOT_SCRIPT")) {
    throw Error("cannot find the skein executable's directory (/proc/self/exe: " + error.message() +
                "); set SKEIN_PLOT_SCRIPT to skein_plot.py");
  }
  const fs::path beside = (exe.parent_path() / SKEIN_PLOT_SCRIPT_FROM_BIN).lexically_normal();
  tool.script = from_environment("SKEIN_PLOT_SCRIPT", beside.string());
  if (!fs::is_regular_file(tool.script)) {
    throw InputError("the plotting script " + tool.script +
                     " is missing (reinstall skein, or set SKEIN_PLOT_SCRIPT)");
  }
  const int probe = run_program({tool.python, "-c", "import matplotlib, yaml"}, true);
  if (probe < 0) {
    throw InputError("plotting needs Python, and " + tool.python +
                     " cannot be run; install Debian's python3-matplotlib (apt-get install "
                     "python3-matplotlib python3-yaml), or set SKEIN_PYTHON");
  }
  if (probe != 0) {
    throw InputError("plotting needs matplotlib and PyYAML, which " + tool.python +
                     " cannot import; install Debian's python3-matplotlib and python3-yaml "
                     "(apt-get install python3-matplotlib python3-yaml)");
  }
  return tool;
}

void plot_directories(const PlotTool& tool, const std::vector<fs::path>& directories) {
  std::vector<std::string> arguments{tool.python, tool.script};
  for (const auto& directory : directories) {
    output_kind(directory);  // refuses an incomplete directory before anything is drawn
    arguments.push_back(directory.string());
  }
  const int status = run_program(arguments, false);
  if (status == 2) throw InputError("plotting refused its input (the reason is above)");
  if (status == 3) {
    throw InputError("plotting needs matplotlib; install Debian's python3-matplotlib");
  }
  if (status != 0) {
    throw Error("the plotting script failed (exit status " + std::to_string(status) + ")");
  }
  for (const auto& directory : directories) write_report(directory);
}

}  // namespace skein::cli
