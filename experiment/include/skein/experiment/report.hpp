#pragma once
// Report: report.html in a run or compare directory — the summary, the figures, the
// scenario that was run and the command that reproduces it — built from the directory's
// own files, so it can be rebuilt after plotting. One self-contained page: styles
// inline, figures referred to by relative path, nothing fetched from a network.
//
// A run directory (summary.json) shows its run settings, timing and the plugin's
// metrics; a compare directory (compare.csv) shows compare.md and links to each run's
// report. Figures appear when figures/figures.json lists them (skein plot writes it):
// each as its PNG, linked to its SVG, with its caption.
#include <filesystem>
#include <string>
#include <vector>

namespace skein {

enum class OutputKind { run, compare };

// What `directory` holds; InputError naming the directory and the files it lacks
// otherwise (not a directory, neither summary.json nor compare.csv, a run without
// trajectories.csv or scenario.yaml, a compare without compare.md or runs/).
OutputKind output_kind(const std::filesystem::path& directory);

// The run directories under a compare directory's runs/, in name order.
std::vector<std::filesystem::path> compare_runs(const std::filesystem::path& compare_directory);

// Writes (or replaces) `directory`/report.html atomically. InputError for a directory
// output_kind refuses, or for a summary.json or figures.json that does not parse,
// naming the file.
void write_report(const std::filesystem::path& directory);

}  // namespace skein
