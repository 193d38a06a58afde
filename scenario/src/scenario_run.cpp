#include "skein/scenario/scenario_run.hpp"

#include <algorithm>

#include "skein/framework/error.hpp"
#include "skein/framework/mpc/constraints/floor_constraint.hpp"
#include "skein/framework/mpc/constraints/separation_constraint.hpp"
#include "skein/framework/mpc/mpc_controller.hpp"

namespace skein {

namespace {

// Applies the scenario's `costs:` settings to every agent whose cost has the term
// (a leader may carry fewer terms than its wings); a term no agent carries is an error
// naming its line and listing every valid term.
void apply_cost_settings(const std::vector<CostSetting>& settings, const ProblemPlugin& plugin,
                         std::vector<AgentSetup>& agents) {
  for (const auto& setting : settings) {
    bool applied = false;
    for (AgentSetup& agent : agents) {
      if (!agent.cost || !agent.cost->contains(setting.term)) continue;
      if (setting.weight) agent.cost->set_weight(setting.term, *setting.weight);
      if (setting.enabled) agent.cost->set_enabled(setting.term, *setting.enabled);
      applied = true;
    }
    if (!applied) {
      std::vector<std::string> valid;
      for (const AgentSetup& agent : agents) {
        if (!agent.cost) continue;
        for (const auto& name : agent.cost->names()) {
          if (std::find(valid.begin(), valid.end(), name) == valid.end()) valid.push_back(name);
        }
      }
      const auto declared = plugin.cost_terms();
      const bool known = std::any_of(declared.begin(), declared.end(),
                                     [&](const CostTermInfo& t) { return t.name == setting.term; });
      if (known) {
        // A real term that this fleet happens not to use (a fleet of one has no wings).
        setting.node.fail("no agent of this problem carries cost term '" + setting.term + "' (" +
                          std::to_string(agents.size()) + " agent" +
                          (agents.size() == 1 ? "" : "s") +
                          "; their terms: " + (valid.empty() ? std::string("none") : join(valid)) +
                          "); remove the setting or add the agents that carry it");
      }
      setting.node.fail("unknown cost term '" + setting.term + "'; valid terms: " + join(valid));
    }
  }
}

// Solver errors come from the option map; point them at the scenario's solver key.
template <class Make>
auto with_solver_context(const Scenario& scenario, Make make) {
  try {
    return make();
  } catch (const InputError& error) {
    const auto node = scenario.root.find("solver");
    if (node) node->fail(error.what());
    throw;
  }
}

// A problem whose agents carry constraints needs a solver that takes them; say so
// before the run, at the scenario's solver key, naming the solvers that would do.
void check_constraint_support(const Scenario& scenario, const SolverRegistry& solvers,
                              const std::vector<AgentSetup>& agents) {
  std::vector<std::string> families;
  for (const AgentSetup& agent : agents) {
    for (const auto& family : agent.constraints) {
      if (std::find(families.begin(), families.end(), family->name()) == families.end())
        families.push_back(family->name());
    }
  }
  if (families.empty() || solvers.info(scenario.solver).capabilities.handles_constraints) return;
  std::vector<std::string> able;
  for (const SolverInfo& info : solvers.list()) {
    if (info.capabilities.handles_constraints && info.available) able.push_back(info.name);
  }
  const std::string message = "solver '" + scenario.solver +
                              "' cannot take constraints, and this problem's agents carry " +
                              join(families) + "; solvers that take constraints: " +
                              (able.empty() ? std::string("none in this build") : join(able)) +
                              " (or choose the problem's penalty form)";
  const auto node = scenario.root.find("solver");
  if (node) node->fail(message);
  scenario.root.fail(message);
}

// The scenario's `safety:` over the problem's defaults, with errors at the key.
SafetySettings resolve_safety(const Scenario& scenario, const SafetyDefaults& defaults) {
  SafetySettings out;
  const SafetySetting& setting = scenario.safety;
  if (setting.scheme == "none") return out;
  const ScenarioNode& node = *setting.node;
  out.scheme = SafetyScheme::verified;
  const auto separation = setting.separation_m ? setting.separation_m : defaults.separation_m;
  if (!separation) {
    node.fail("safety.separation_m is required: problem '" + scenario.plugin +
              "' declares no separation distance of its own");
  }
  out.separation_m = *separation;
  out.floor_m = setting.floor_m ? setting.floor_m : defaults.floor_m;
  out.margin_m = setting.margin_m.value_or(out.separation_m);
  out.revision_m = setting.revision_m;
  try {
    out.validate();
  } catch (const InputError& error) {
    node.fail(error.what());
  }
  return out;
}

// The scheme checks plans after the solve; these constraints steer the solvers toward
// plans that pass: separation_m + margin_m from the neighbours' committed plans,
// closest approach within each step. Without the problem's position components the
// check alone keeps the guarantee.
void add_safety_constraints(const SafetySettings& safety, const SafetyDefaults& defaults,
                            std::vector<AgentSetup>& agents) {
  if (!safety.on() || !defaults.position) return;
  const auto separation = std::make_shared<SeparationConstraint>(
      "safety.separation", *defaults.position,
      SeparationConstraint::Settings{.distance_m = safety.separation_m + safety.margin_m});
  // The floor on the position's up component, when the problem has one; without a
  // margin, which would make a plan from just above the floor infeasible at its first
  // step.
  std::shared_ptr<FloorConstraint> floor;
  if (safety.floor_m && defaults.position->size() == 3) {
    floor =
        std::make_shared<FloorConstraint>("safety.floor", PositionSelector{(*defaults.position)[2]},
                                          FloorConstraint::Settings{.floor_m = *safety.floor_m});
  }
  for (AgentSetup& agent : agents) {
    if (!agent.cost) continue;
    agent.constraints.push_back(separation);
    if (floor) agent.constraints.push_back(floor);
  }
}

}  // namespace

namespace {

// One agent from the plugin's set-up: its MPC controller, driven by the scenario's
// solver, where it has a cost; the plugin's own controller where it has one.
Agent make_agent(AgentSetup& setup, int id, const Scenario& scenario, const SolverRegistry& solvers,
                 const ScenarioRun::ObserverFactory& observers) {
  Agent agent;
  agent.id = id;
  agent.name = setup.name;
  agent.role = setup.role;
  agent.dynamics = setup.dynamics;
  agent.state = setup.initial_state;
  if (!agent.state.allFinite()) {
    scenario.problem->fail("agent '" + setup.name + "' starts in a state that is not finite");
  }
  std::unique_ptr<MpcController> mpc;
  if (setup.cost) {
    mpc = std::make_unique<MpcController>(setup.dynamics, scenario.horizon, setup.cost,
                                          solvers.make(scenario.solver, scenario.solver_options),
                                          setup.constraints);
    if (observers) mpc->observe_problems(observers(agent.id));
  }
  if (setup.controller) {
    agent.controller = setup.controller(std::move(mpc));
  } else if (mpc) {
    agent.controller = std::move(mpc);
  }
  if (!agent.controller) {
    scenario.problem->fail("agent '" + setup.name + "' has neither a cost nor a controller");
  }
  return agent;
}

// The scenario's faults over the run's agents; null when it injects none.
std::shared_ptr<const FaultModel> make_faults(const Scenario& scenario,
                                              const std::vector<Agent>& agents) {
  std::vector<std::string> names;
  std::vector<std::string> roles;
  for (const Agent& agent : agents) {
    names.push_back(agent.name);
    roles.push_back(agent.role);
  }
  auto faults = std::make_shared<const FaultModel>(scenario.faults, scenario.seed, names, roles);
  return faults->any() ? faults : nullptr;
}

}  // namespace

ScenarioRun::ScenarioRun(const Scenario& scenario, const PluginRegistry& plugins,
                         const SolverRegistry& solvers, int threads,
                         const ObserverFactory& observers, std::shared_ptr<Transport> transport) {
  const ProblemPlugin* plugin = nullptr;
  try {
    plugin = &plugins.get(scenario.plugin);
  } catch (const InputError& error) {
    scenario.root["plugin"].fail(error.what());
  }
  // Validate the solver and its options once, before the plugin does any work.
  with_solver_context(scenario,
                      [&] { return solvers.make(scenario.solver, scenario.solver_options); });

  const PluginContext context{scenario.horizon, scenario.duration_s, scenario.seed};
  if (!scenario.problem) scenario.root.fail("missing required key 'problem'");
  instance_ = plugin->build(*scenario.problem, context);

  std::vector<AgentSetup> setups = instance_->agents();
  if (setups.empty()) scenario.problem->fail("the problem defines no agents");
  apply_cost_settings(scenario.costs, *plugin, setups);
  const SafetyDefaults safety_defaults = instance_->safety_defaults();
  const SafetySettings safety = resolve_safety(scenario, safety_defaults);
  add_safety_constraints(safety, safety_defaults, setups);
  check_constraint_support(scenario, solvers, setups);
  std::vector<Agent> agents;
  for (AgentSetup& setup : setups) {
    agents.push_back(
        make_agent(setup, static_cast<int>(agents.size()), scenario, solvers, observers));
  }

  LoopSettings settings;
  settings.base_period_s = scenario.base_period_s;
  settings.duration_s = scenario.duration_s;
  settings.seed = scenario.seed;
  settings.threads = threads;
  outcome_.transport = transport ? transport->describe() : "in-process";
  settings.transport = std::move(transport);
  settings.repartition_every_s = scenario.processes.repartition_every_s;
  settings.safety = safety;
  settings.neighbour_culling = scenario.network.culling;
  // Nothing reads a controller after the run here; the record takes their room.
  settings.keep_controllers = false;
  settings.faults = make_faults(scenario, agents);
  if (settings.faults) outcome_.faults = describe(scenario.faults);
  auto network = make_network(scenario.network);
  outcome_.network = network->describe();
  outcome_.safety = safety.describe();
  try {
    loop_ = std::make_unique<DmpcLoop>(std::move(agents), std::move(network), settings);
  } catch (const InputError& error) {
    if (safety.on() && std::string_view(error.what()).starts_with("safety")) {
      scenario.safety.node->fail(error.what());
    }
    scenario.root.fail(error.what());
  }
  describe_scenario(scenario);
}

void ScenarioRun::describe_scenario(const Scenario& scenario) {
  outcome_.scenario_name = scenario.name;
  outcome_.scenario_yaml = scenario.root.dump();
  outcome_.plugin = scenario.plugin;
  outcome_.solver = scenario.solver;
  outcome_.solver_options = scenario.solver_options;
  outcome_.seed = scenario.seed;
  outcome_.base_period_s = scenario.base_period_s;
  outcome_.duration_s = scenario.duration_s;
  outcome_.horizon = scenario.horizon;
}

RunOutcome ScenarioRun::run(LoopObserver* observer) {
  RunOutcome outcome = outcome_;
  outcome.record = loop_->run(observer);
  // A process of a shared run other than 0 holds only its own agents' decisions and no
  // tracks, from which no metric would be the run's.
  if (!outcome.record.holds_whole_run) return outcome;
  outcome.metrics = instance_->metrics(outcome.record);
  outcome.step_metrics = instance_->step_metrics(outcome.record);
  outcome.warnings = instance_->warnings(outcome.record);
  return outcome;
}

}  // namespace skein
