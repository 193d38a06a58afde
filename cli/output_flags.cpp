// --plot, --quiet and --progress, shared by the commands that run scenarios, and the
// check that no flag was given an empty value.
#include <unistd.h>

#include "commands.hpp"
#include "skein/framework/error.hpp"

namespace skein::cli {

bool OutputFlags::show_progress() const {
  return !quiet && (progress || ::isatty(STDERR_FILENO) != 0);
}

void add_output_flags(CLI::App& command, OutputFlags& flags) {
  command.add_flag("--plot", flags.plot,
                   "Draw the figures into <out>/figures and show them in report.html (needs "
                   "Debian's python3-matplotlib and python3-yaml)");
  auto* quiet = command.add_flag("--quiet", flags.quiet, "No progress on stderr");
  command
      .add_flag("--progress", flags.progress, "Progress on stderr even when it is not a terminal")
      ->excludes(quiet);
}

std::vector<std::string> empty_flags(
    const CLI::App& command, const std::vector<std::pair<std::string, std::string>>& values) {
  std::vector<std::string> out;
  for (const auto& [flag, value] : values) {
    if (value.empty() && command.count(flag) > 0) out.push_back(flag);
  }
  return out;
}

void reject_empty_flags(const std::vector<std::string>& flags) {
  if (flags.empty()) return;
  throw InputError(flags.front() + " was given an empty value; give one, or leave " +
                   flags.front() + " out for its default");
}

}  // namespace skein::cli
