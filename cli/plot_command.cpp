// skein plot DIR [DIR ...]: figures and report.html for run and compare directories.
#include <iostream>

#include "commands.hpp"
#include "plotting.hpp"

namespace skein::cli {

namespace {

struct PlotArguments {
  std::vector<std::string> directories;
};

int plot(const PlotArguments& a) {
  std::vector<std::filesystem::path> directories(a.directories.begin(), a.directories.end());
  plot_directories(find_plot_tool(), directories);
  for (const auto& directory : directories) {
    std::cout << (directory / "report.html").string() << "\n";
  }
  return exit_ok;
}

}  // namespace

Action add_plot_command(CLI::App& app) {
  auto arguments = std::make_shared<PlotArguments>();
  CLI::App* command = app.add_subcommand(
      "plot",
      "Draw the figures of run or compare directories (PNG and SVG in DIR/figures) and "
      "rebuild their report.html; compare directories given together also get step time "
      "against fleet size. Needs Debian's python3-matplotlib");
  command->add_option("directories", arguments->directories, "Run or compare directories")
      ->required();
  return [arguments] { return plot(*arguments); };
}

}  // namespace skein::cli
