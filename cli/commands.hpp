#pragma once
// The `skein` subcommands. Each adds itself to the CLI11 app and returns the action
// to run once parsing succeeded; actions return the process exit status.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

namespace skein::cli {

// Exit statuses of the tool.
inline constexpr int exit_ok = 0;
inline constexpr int exit_failure = 1;    // a run failed for a reason other than input
inline constexpr int exit_bad_input = 2;  // bad scenario, option or command line

using Action = std::function<int()>;

// What a long command shows and draws: --plot (figures and report.html with them), and
// --quiet / --progress for the progress display on stderr (default: on a terminal only).
struct OutputFlags {
  bool plot = false;
  bool quiet = false;
  bool progress = false;
  // Progress wanted: not --quiet, and --progress or stderr a terminal.
  bool show_progress() const;
};
void add_output_flags(CLI::App& command, OutputFlags& flags);

// The flags of `command` that were given with an empty value (--out ''), which would
// otherwise silently mean their default; reject_empty_flags throws InputError naming
// the first.
std::vector<std::string> empty_flags(
    const CLI::App& command, const std::vector<std::pair<std::string, std::string>>& values);
void reject_empty_flags(const std::vector<std::string>& flags);

Action add_run_command(CLI::App& app);
Action add_compare_command(CLI::App& app);
Action add_compare_problems_command(CLI::App& app);
Action add_solvers_command(CLI::App& app);
Action add_plugins_command(CLI::App& app);
Action add_plot_command(CLI::App& app);

}  // namespace skein::cli
