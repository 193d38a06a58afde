// --plot, --quiet and --progress, shared by the commands that run scenarios.
#include <unistd.h>

#include "commands.hpp"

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

}  // namespace skein::cli
