#pragma once
// The commands that reproduce what the tool wrote, as recorded in summary.json,
// compare.md and problems.md: every word shell-quoted, so a reader can paste them.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace skein::cli {

// `word` as one POSIX shell word: unchanged when it holds only characters no shell
// treats specially, single-quoted otherwise.
std::string shell_word(const std::string& word);

// What a `skein run` was asked for, beyond the scenario file.
struct RunInvocation {
  std::filesystem::path scenario;
  std::vector<std::string> plugins;  // --plugin, in order
  std::string solver;                // --solver; empty: the scenario's
  std::vector<std::string> overrides;
  std::optional<std::uint64_t> seed;
  std::optional<std::filesystem::path> out;
};

// "skein run SCENARIO --plugin P --solver S --seed N --set K=V --out DIR".
std::string run_command_line(const RunInvocation& run);

// " --plugin P" for each path: the flags every command that takes plugins records.
std::string plugin_flags(const std::vector<std::string>& plugins);

}  // namespace skein::cli
