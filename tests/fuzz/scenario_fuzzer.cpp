// Fuzzes what a user hands `skein run`: a scenario file and --set assignments, up to
// the point where a run would start. The input is the scenario text; each line that
// starts with "#set " (a YAML comment, so the file stays a scenario) also gives one
// --set assignment, the rest of the line. The target reads the scenario, applies the
// assignments, validates the common keys, then builds the run with the built-in
// plugins and solvers without running it, so every plugin's key checks and set-up
// are fuzzed too.
//
// Bad input must end in skein::InputError. Anything else is a finding: a sanitizer
// report, another exception (libFuzzer reports it as a crash through std::terminate)
// or a hang (-timeout).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "skein/framework/error.hpp"
#include "skein/scenario/scenario.hpp"
#include "skein/scenario/scenario_node.hpp"
#include "skein/scenario/scenario_run.hpp"
#include "skein/plugins/builtin_plugins.hpp"
#include "skein/solvers/builtin_solvers.hpp"

namespace {

constexpr std::size_t kMaxInputBytes = 64 * 1024;  // scenarios are a few hundred bytes
constexpr std::size_t kMaxAssignments = 4;
constexpr std::string_view kSetPrefix = "#set ";

std::vector<std::string> assignments_in(std::string_view text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < text.size() && out.size() < kMaxAssignments) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(start, end - start);
    if (line.substr(0, kSetPrefix.size()) == kSetPrefix) {
      out.emplace_back(line.substr(kSetPrefix.size()));
    }
    start = end + 1;
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxInputBytes) return -1;  // not added to the corpus
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    skein::ScenarioNode root = skein::ScenarioNode::parse_text(text, "fuzz.yaml");
    for (const auto& assignment : assignments_in(text)) root.apply_override(assignment);
    const skein::Scenario scenario = skein::read_scenario(root);
    const skein::ScenarioRun run(scenario, skein::plugins::builtin_plugins(),
                                 skein::solvers::builtin_solvers(), /*threads=*/1);
    (void)run.agent_count();
  } catch (const skein::InputError&) {
    // The expected answer to bad input.
  }
  return 0;
}
