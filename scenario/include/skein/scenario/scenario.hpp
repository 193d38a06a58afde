#pragma once
// Scenario: a YAML document describing one run. The keys common to every plugin are
// read and validated here; the `problem:` map belongs to the plugin named by `plugin:`.
//
//   name: rendezvous-4
//   plugin: rendezvous
//   plugins: [build/libmine.so]   # run-time plugins to load first, relative to this file
//   seed: 7
//   duration_s: 30
//   base_period_s: 0.1            # simulation period (default 0.1)
//   horizon: {steps: 8, dt_s: 0.5}
//   solver: {name: de, options: {population: 30}}
//   network: {type: all-to-all}   # or {type: range, range_m: 50}
//   processes: {repartition_every_s: 5}  # a run shared by mpirun's ranks
//   costs:                        # reweight or switch off terms by name
//     rendezvous.effort: 0.5
//     rendezvous.tracking: {enabled: false}
//   problem: {...}                # the plugin's keys (skein plugins)
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "skein/framework/loop/fault_model.hpp"
#include "skein/framework/mpc/horizon.hpp"
#include "skein/framework/loop/network.hpp"
#include "skein/framework/optimization/options.hpp"
#include "skein/scenario/scenario_node.hpp"

namespace skein {

struct CostSetting {
  std::string term;
  std::optional<double> weight;
  std::optional<bool> enabled;
  ScenarioNode node;  // for errors (e.g. an unknown term name)
};

struct NetworkSetting {
  std::string type = "all-to-all";  // all-to-all | range
  double range_m = 0.0;
  // Neighbour culling (LoopSettings::neighbour_culling): exact, so off only to check it.
  bool culling = true;
};

// `processes:`: how a run shared by several processes (mpirun) divides its agents.
struct ProcessesSetting {
  // LoopSettings::repartition_every_s: the partition redone from the positions this
  // often (0: never); a whole multiple of base_period_s.
  double repartition_every_s = 5.0;
};

// `safety:` as written: a scheme name, or a map of the scheme and its distances; unset
// distances come from the problem (ProblemInstance::safety_defaults).
struct SafetySetting {
  std::string scheme = "none";  // none | verified
  std::optional<double> separation_m;
  std::optional<double> floor_m;
  std::optional<double> margin_m;
  std::optional<double> revision_m;
  std::optional<ScenarioNode> node;  // for errors
};

// A run-time plugin the scenario needs (plugin_export.hpp), resolved against the
// scenario file's directory; its node names the entry in errors.
struct ScenarioPlugin {
  std::filesystem::path path;
  ScenarioNode node;
};

struct Scenario {
  explicit Scenario(ScenarioNode document) : root(std::move(document)) {}

  ScenarioNode root;
  std::string name;
  std::string description;
  std::string plugin;
  std::vector<ScenarioPlugin> plugins;
  std::uint64_t seed = 0;
  double duration_s = 0.0;
  double base_period_s = 0.1;
  Horizon horizon;
  std::string solver = "de";
  OptionMap solver_options;
  // compare.solvers: what `skein compare` runs without --solvers, each written as
  // --solvers takes it ("de", "de{crossover_rate: 0.9}"; solver_choice.hpp).
  std::vector<std::string> compare_solvers;
  NetworkSetting network;
  SafetySetting safety;
  ProcessesSetting processes;
  FaultSettings faults;  // faults: (fault_model.hpp); none by default
  std::vector<CostSetting> costs;
  std::optional<ScenarioNode> problem;

  // The keys above, for `skein plugins` and error messages.
  static const std::vector<std::string>& top_level_keys();
};

// Reads and validates a scenario file, after applying `overrides` ("key.path=value",
// as given to --set). Throws InputError naming file, line and key.
Scenario load_scenario(const std::filesystem::path& file,
                       const std::vector<std::string>& overrides = {});
Scenario read_scenario(ScenarioNode root);

// The override that replaces a scenario's solver by `name`, options and all
// ("solver={name: 'de'}"); the name is quoted, so no name can inject YAML.
std::string solver_override(const std::string& name);

std::unique_ptr<Network> make_network(const NetworkSetting& setting);

}  // namespace skein
