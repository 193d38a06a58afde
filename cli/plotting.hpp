#pragma once
// Plotting: the matplotlib script shipped with skein (skein_plot.py) draws a run's or a
// comparison's figures; skein then rebuilds the directory's report.html with them.
//
// The script runs under Debian's Python, /usr/bin/python3 (SKEIN_PYTHON overrides it),
// and is found beside the tool: <prefix>/share/skein/skein_plot.py for <prefix>/bin/skein,
// the same layout in the build tree (SKEIN_PLOT_SCRIPT overrides it). Only plotting
// needs Python; runs without --plot never start it.
#include <filesystem>
#include <string>
#include <vector>

namespace skein::cli {

struct PlotTool {
  std::string python;
  std::string script;
};

// The interpreter and script, checked: InputError naming what is missing, and for a
// Python without matplotlib, the Debian package to install.
PlotTool find_plot_tool();

// Draws the figures of each directory (run or compare; compare directories plotted
// together also get the fleet-size figure) and rewrites their report.html. InputError
// for a directory that is not a complete run or compare directory, before anything is
// drawn.
void plot_directories(const PlotTool& tool, const std::vector<std::filesystem::path>& directories);

}  // namespace skein::cli
