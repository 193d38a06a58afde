#include "command_line.hpp"

namespace skein::cli {

std::string shell_word(const std::string& word) {
  const bool plain = !word.empty() && word.find_first_not_of(
                                          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                          "0123456789_./=:,@%+-") == std::string::npos;
  if (plain) return word;
  std::string out = "'";
  for (const char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string plugin_flags(const std::vector<std::string>& plugins) {
  std::string flags;
  for (const auto& plugin : plugins) flags += " --plugin " + shell_word(plugin);
  return flags;
}

std::string run_command_line(const RunInvocation& run) {
  std::string command = "skein run " + shell_word(run.scenario.string()) + plugin_flags(run.plugins);
  if (!run.solver.empty()) command += " --solver " + shell_word(run.solver);
  if (run.seed) command += " --seed " + std::to_string(*run.seed);
  for (const auto& set : run.overrides) command += " --set " + shell_word(set);
  if (run.out) command += " --out " + shell_word(run.out->string());
  return command;
}

}  // namespace skein::cli
