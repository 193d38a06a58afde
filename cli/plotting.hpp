#pragma once
// Plotting: the matplotlib script shipped with skein (skein_plot.py) draws a run's or a
// comparison's figures; skein then rebuilds the directory's report.html with them.
//
// The script runs under Debian's Python, /usr/bin/python3, with python3-matplotlib and
// python3-yaml (SKEIN_PYTHON overrides it: a path, or a name looked up on PATH). It is
// found where it is installed relative to the tool (<prefix>/share/skein/skein_plot.py
// for <prefix>/bin/skein with the default directories), mirrored in the build tree;
// SKEIN_PLOT_SCRIPT overrides it. Only plotting needs Python; runs without --plot never
// start it.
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
