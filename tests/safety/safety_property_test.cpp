// Properties of the safety scheme (safety.hpp; docs/reliability.md, "Safety by
// construction"), over many seeds: with `safety: verified`, no two vehicles closer than
// D at any recorded tick and no vehicle below the floor, for the paper's method and
// three other backends, on the hard scenarios (crossing wings, two groups swapping
// sides, a leader reversing course, densely packed random starts of 10 and 40); then
// again under each fault of the fault model; and with solvers written to collide.
//
// The scenario seed reseeds the stochastic solvers and moves the random starts, so each
// seed is a different run. The slow combinations are shortened with duration_s to the
// part of the run where the conflicts are (the crossing, the swap, the turn, the first
// seconds from a packed start); each test's name states its seed count. A failure
// prints the `skein run` command that reproduces it, whose run directory's events.csv
// lists every safety_fallback and its reason.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "skein/framework/mpc/mpc_problem.hpp"
#include "skein/framework/loop/run_record.hpp"
#include "skein/scenario/scenario.hpp"
#include "skein/scenario/scenario_run.hpp"
#include "skein/framework/optimization/solver.hpp"
#include "skein/framework/optimization/solver_registry.hpp"
#include "skein/plugins/builtin_plugins.hpp"
#include "skein/solvers/builtin_solvers.hpp"
#include "test_support.hpp"

namespace skein {
namespace {

// collision_radius_m of every scenario below, and the formation plugin's default
// min_altitude_m; the run's safety description is checked against both, so that a
// changed scenario cannot weaken the property unnoticed.
constexpr double kSeparationM = 5.0;
constexpr double kFloorM = 20.0;

struct Case {
  std::string name;      // the test's name: scenario, solver, what else, seed count
  std::string scenario;  // under scenarios/
  std::string solver;
  int seeds = 1;                  // seeds 1 .. seeds
  std::vector<std::string> sets;  // further overrides (duration, faults)
};

// For the test listing: the case's name, not its bytes.
void PrintTo(const Case& c, std::ostream* out) { *out << c.name; }

// SKEIN_SAFETY_SEED_SCALE=k runs k times each case's seeds (the names give the count CI
// runs, sized to keep `ctest -L safety` near five minutes on two cores).
int seed_scale() {
  const char* text = std::getenv("SKEIN_SAFETY_SEED_SCALE");
  const int scale = text ? std::atoi(text) : 1;
  return scale > 0 ? scale : 1;
}

std::string quoted(const std::string& text) { return "'" + text + "'"; }

// The command that reproduces one run of a case.
std::string reproducer(const Case& c, int seed) {
  std::string command = "skein run scenarios/" + c.scenario + ".yaml --solver " + c.solver +
                        " --seed " + std::to_string(seed) + " --set safety=verified";
  for (const std::string& set : c.sets) command += " --set " + quoted(set);
  return command;
}

// Every safety_fallback and fault event of the run, for a failure's message.
std::string events_of(const RunOutcome& outcome, std::size_t limit = 20) {
  std::ostringstream out;
  std::size_t shown = 0;
  for (const DecisionRecord& decision : outcome.record.decisions) {
    for (const std::string& event : decision.events) {
      if (shown++ == limit) {
        out << "  ...\n";
        return out.str();
      }
      out << "  t = " << decision.time_s << " s " << outcome.record.agents[decision.agent_id].name
          << ": " << event << "\n";
    }
  }
  return out.str();
}

// The lowest any vehicle flew, over every recorded tick. Every scenario here starts its
// vehicles in the air, so every vehicle is airborne at every tick.
struct Lowest {
  double altitude_m = std::numeric_limits<double>::infinity();
  int agent = -1;
  double time_s = 0.0;
};
Lowest lowest_of(const RunRecord& record) {
  Lowest lowest;
  for (int a = 0; a < record.agent_count(); ++a) {
    for (int t = 0; t < record.tick_count(); ++t) {
      const double h = record.positions_m[a][t].z();
      if (h < lowest.altitude_m) lowest = {h, a, record.times_s[t]};
    }
  }
  return lowest;
}

// The property itself, on one run: the scheme was on with D and the floor above, no
// tick had a pair closer than D, no vehicle went below the floor.
void expect_safe(const RunOutcome& outcome, const std::string& command) {
  const RunRecord& record = outcome.record;
  ASSERT_TRUE(outcome.safety.starts_with("verified: separation 5 m, floor 20 m"))
      << outcome.safety << "\n  " << command;
  ASSERT_GT(record.tick_count(), 1) << command;
  const int close = ticks_closer_than(record, kSeparationM);
  const SeparationSummary closest = min_separation(record);
  EXPECT_EQ(close, 0) << close << " ticks with a pair closer than " << kSeparationM
                      << " m; closest " << closest.min_distance_m << " m ("
                      << record.agents[closest.agent_a].name << " and "
                      << record.agents[closest.agent_b].name << " at t = " << closest.time_s
                      << " s)\n  reproduce: " << command << "\n  events:\n"
                      << events_of(outcome);
  const Lowest lowest = lowest_of(record);
  EXPECT_GE(lowest.altitude_m, kFloorM - safety_slack_m)
      << record.agents[lowest.agent].name << " at " << lowest.altitude_m
      << " m, t = " << lowest.time_s << " s\n  reproduce: " << command << "\n  events:\n"
      << events_of(outcome);
}

RunOutcome run_case(const Case& c, int seed, const SolverRegistry& solvers) {
  std::vector<std::string> sets{"seed=" + std::to_string(seed), solver_override(c.solver),
                                "safety=verified"};
  sets.insert(sets.end(), c.sets.begin(), c.sets.end());
  const Scenario scenario =
      load_scenario(testing::source_path("scenarios/" + c.scenario + ".yaml"), sets);
  ScenarioRun run(scenario, plugins::builtin_plugins(), solvers, 2);
  return run.run();
}

// Runs every seed of a case, checks the property on each, and hands each outcome to
// `also` for the case's own checks (that the fault did happen).
template <class Also>
void check_case(const Case& c, const SolverRegistry& solvers, Also also) {
  for (int seed = 1; seed <= c.seeds * seed_scale(); ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const RunOutcome outcome = run_case(c, seed, solvers);
    expect_safe(outcome, reproducer(c, seed));
    also(outcome, reproducer(c, seed));
  }
}
void check_case(const Case& c) {
  check_case(c, solvers::builtin_solvers(), [](const RunOutcome&, const std::string&) {});
}

std::string test_name(const ::testing::TestParamInfo<Case>& info) { return info.param.name; }

// --- Without faults -----------------------------------------------------------------

class SafeOverSeeds : public ::testing::TestWithParam<Case> {};

TEST_P(SafeOverSeeds, NoPairWithinDAndNoVehicleBelowTheFloor) { check_case(GetParam()); }

// Durations: crossing-wings crosses within 15 s; group-swap's blocks meet head on by
// 10 s; leader-reversal's turn is over by 10 s; packed-10's and packed-40's densest
// seconds are their first (packed-40 solves 40 agents against 39 committed plans each,
// over a second of wall time per decision round). ipopt is shortened further, with
// fewer seeds. SKEIN_SAFETY_SEED_SCALE multiplies every seed count.
INSTANTIATE_TEST_SUITE_P(
    Scenarios, SafeOverSeeds,
    ::testing::Values(
        Case{"crossing_wings_pre_dmpc_de_4_seeds",
             "crossing-wings",
             "pre-dmpc-de",
             4,
             {"duration_s=20"}},
        Case{"crossing_wings_de_2_seeds", "crossing-wings", "de", 2, {"duration_s=20"}},
        Case{"crossing_wings_slsqp_8_seeds", "crossing-wings", "nlopt:slsqp", 8, {"duration_s=20"}},
        Case{"crossing_wings_ipopt_1_seed", "crossing-wings", "ipopt", 1, {"duration_s=12"}},
        Case{"group_swap_pre_dmpc_de_3_seeds", "group-swap", "pre-dmpc-de", 3, {"duration_s=15"}},
        Case{"group_swap_de_1_seed", "group-swap", "de", 1, {"duration_s=15"}},
        Case{"group_swap_slsqp_4_seeds", "group-swap", "nlopt:slsqp", 4, {"duration_s=15"}},
        Case{"group_swap_ipopt_1_seed", "group-swap", "ipopt", 1, {"duration_s=8"}},
        Case{"leader_reversal_pre_dmpc_de_4_seeds",
             "leader-reversal",
             "pre-dmpc-de",
             4,
             {"duration_s=15"}},
        Case{"leader_reversal_de_2_seeds", "leader-reversal", "de", 2, {"duration_s=15"}},
        Case{"leader_reversal_slsqp_6_seeds",
             "leader-reversal",
             "nlopt:slsqp",
             6,
             {"duration_s=15"}},
        Case{"leader_reversal_ipopt_1_seed", "leader-reversal", "ipopt", 1, {"duration_s=10"}},
        Case{"packed_10_pre_dmpc_de_2_seeds", "packed-10", "pre-dmpc-de", 2, {"duration_s=10"}},
        Case{"packed_10_de_1_seed", "packed-10", "de", 1, {"duration_s=10"}},
        Case{"packed_10_slsqp_6_seeds", "packed-10", "nlopt:slsqp", 6, {"duration_s=10"}},
        Case{"packed_10_ipopt_1_seed", "packed-10", "ipopt", 1, {"duration_s=5"}},
        Case{"packed_40_pre_dmpc_de_1_seed", "packed-40", "pre-dmpc-de", 1, {"duration_s=2"}},
        Case{"packed_40_de_1_seed", "packed-40", "de", 1, {"duration_s=2"}},
        Case{"packed_40_slsqp_2_seeds", "packed-40", "nlopt:slsqp", 2, {"duration_s=2"}},
        Case{"packed_40_ipopt_1_seed", "packed-40", "ipopt", 1, {"duration_s=1"}}),
    test_name);

// --- With faults --------------------------------------------------------------------

const std::string kLoss = "faults={message_loss_probability: 0.3}";
const std::string kDelay = "faults={delay_steps: 1}";

class SafeUnderMessageLoss : public ::testing::TestWithParam<Case> {};

TEST_P(SafeUnderMessageLoss, NoPairWithinDAndNoVehicleBelowTheFloor) {
  check_case(GetParam(), solvers::builtin_solvers(),
             [](const RunOutcome& outcome, const std::string& command) {
               // About 30 % of the messages are lost (each agent hears n - 1 others a round).
               const double sent = static_cast<double>(outcome.record.messages_delivered +
                                                       outcome.record.messages_lost);
               EXPECT_NEAR(outcome.record.messages_lost / sent, 0.3, 0.05) << command;
             });
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, SafeUnderMessageLoss,
    ::testing::Values(
        Case{"crossing_wings_pre_dmpc_de_3_seeds",
             "crossing-wings",
             "pre-dmpc-de",
             3,
             {"duration_s=20", kLoss}},
        Case{"crossing_wings_de_1_seed", "crossing-wings", "de", 1, {"duration_s=20", kLoss}},
        Case{"crossing_wings_slsqp_4_seeds",
             "crossing-wings",
             "nlopt:slsqp",
             4,
             {"duration_s=20", kLoss}},
        Case{"crossing_wings_ipopt_1_seed", "crossing-wings", "ipopt", 1, {"duration_s=10", kLoss}},
        Case{"group_swap_slsqp_2_seeds", "group-swap", "nlopt:slsqp", 2, {"duration_s=15", kLoss}},
        Case{"leader_reversal_pre_dmpc_de_2_seeds",
             "leader-reversal",
             "pre-dmpc-de",
             2,
             {"duration_s=15", kLoss}},
        Case{"leader_reversal_slsqp_3_seeds",
             "leader-reversal",
             "nlopt:slsqp",
             3,
             {"duration_s=15", kLoss}},
        Case{"packed_10_pre_dmpc_de_1_seed",
             "packed-10",
             "pre-dmpc-de",
             1,
             {"duration_s=10", kLoss}},
        Case{"packed_10_slsqp_3_seeds", "packed-10", "nlopt:slsqp", 3, {"duration_s=10", kLoss}},
        Case{"packed_40_slsqp_1_seed", "packed-40", "nlopt:slsqp", 1, {"duration_s=2", kLoss}}),
    test_name);

class SafeUnderDelay : public ::testing::TestWithParam<Case> {};

TEST_P(SafeUnderDelay, NoPairWithinDAndNoVehicleBelowTheFloor) { check_case(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    Scenarios, SafeUnderDelay,
    ::testing::Values(
        Case{"crossing_wings_pre_dmpc_de_3_seeds",
             "crossing-wings",
             "pre-dmpc-de",
             3,
             {"duration_s=20", kDelay}},
        Case{"crossing_wings_de_1_seed", "crossing-wings", "de", 1, {"duration_s=20", kDelay}},
        Case{"crossing_wings_slsqp_4_seeds",
             "crossing-wings",
             "nlopt:slsqp",
             4,
             {"duration_s=20", kDelay}},
        Case{
            "crossing_wings_ipopt_1_seed", "crossing-wings", "ipopt", 1, {"duration_s=10", kDelay}},
        Case{"group_swap_slsqp_2_seeds", "group-swap", "nlopt:slsqp", 2, {"duration_s=15", kDelay}},
        Case{"leader_reversal_pre_dmpc_de_2_seeds",
             "leader-reversal",
             "pre-dmpc-de",
             2,
             {"duration_s=15", kDelay}},
        Case{"leader_reversal_slsqp_3_seeds",
             "leader-reversal",
             "nlopt:slsqp",
             3,
             {"duration_s=15", kDelay}},
        Case{"packed_10_pre_dmpc_de_1_seed",
             "packed-10",
             "pre-dmpc-de",
             1,
             {"duration_s=10", kDelay}},
        Case{"packed_10_slsqp_3_seeds", "packed-10", "nlopt:slsqp", 3, {"duration_s=10", kDelay}},
        Case{"packed_40_slsqp_1_seed", "packed-40", "nlopt:slsqp", 1, {"duration_s=2", kDelay}}),
    test_name);

// The other fault levels: 10 % and 50 % loss, a 3-round delay, and pso among the
// solvers.
class SafeAcrossFaultLevels : public ::testing::TestWithParam<Case> {};

TEST_P(SafeAcrossFaultLevels, NoPairWithinDAndNoVehicleBelowTheFloor) { check_case(GetParam()); }

const std::string kLightLoss = "faults={message_loss_probability: 0.1}";
const std::string kHeavyLoss = "faults={message_loss_probability: 0.5}";
const std::string kLongDelay = "faults={delay_steps: 3}";

INSTANTIATE_TEST_SUITE_P(
    Scenarios, SafeAcrossFaultLevels,
    ::testing::Values(
        Case{"crossing_wings_pso_loss_10_2_seeds",
             "crossing-wings",
             "pso",
             2,
             {"duration_s=20", kLightLoss}},
        Case{"packed_10_pso_loss_10_1_seed", "packed-10", "pso", 1, {"duration_s=10", kLightLoss}},
        Case{"group_swap_pre_dmpc_de_loss_50_1_seed",
             "group-swap",
             "pre-dmpc-de",
             1,
             {"duration_s=15", kHeavyLoss}},
        Case{"leader_reversal_slsqp_loss_50_2_seeds",
             "leader-reversal",
             "nlopt:slsqp",
             2,
             {"duration_s=15", kHeavyLoss}},
        Case{"crossing_wings_ipopt_loss_50_1_seed",
             "crossing-wings",
             "ipopt",
             1,
             {"duration_s=10", kHeavyLoss}},
        Case{"crossing_wings_slsqp_delay_3_2_seeds",
             "crossing-wings",
             "nlopt:slsqp",
             2,
             {"duration_s=20", kLongDelay}},
        Case{"packed_10_de_delay_3_1_seed", "packed-10", "de", 1, {"duration_s=10", kLongDelay}},
        Case{"leader_reversal_pso_delay_3_1_seed",
             "leader-reversal",
             "pso",
             1,
             {"duration_s=15", kLongDelay}}),
    test_name);

// A dropout and a leader loss at 10 s, while the wings still cross or turn: the others
// fly on with the lost vehicle's last committed plan, which ends at rest, and the fleet
// keeps every pair apart.
class SafeThroughADropout : public ::testing::TestWithParam<Case> {};

TEST_P(SafeThroughADropout, NoPairWithinDAndNoVehicleBelowTheFloor) {
  check_case(GetParam(), solvers::builtin_solvers(),
             [](const RunOutcome& outcome, const std::string& command) {
               int dropouts = 0;
               for (const DecisionRecord& decision : outcome.record.decisions) {
                 for (const std::string& event : decision.events) {
                   if (event == "dropout" || event == "leader_lost") ++dropouts;
                 }
               }
               EXPECT_EQ(dropouts, 1) << command;
             });
}

const std::string kDropout = "faults={dropouts: [{agent: uav3, time_s: 10}]}";
const std::string kLeaderLoss = "faults={leader_loss_s: 10}";

INSTANTIATE_TEST_SUITE_P(
    Scenarios, SafeThroughADropout,
    ::testing::Values(
        Case{"crossing_wings_uav3_pre_dmpc_de_2_seeds",
             "crossing-wings",
             "pre-dmpc-de",
             2,
             {"duration_s=20", kDropout}},
        Case{"crossing_wings_uav3_slsqp_3_seeds",
             "crossing-wings",
             "nlopt:slsqp",
             3,
             {"duration_s=20", kDropout}},
        Case{"group_swap_uav3_pre_dmpc_de_1_seed",
             "group-swap",
             "pre-dmpc-de",
             1,
             {"duration_s=15", kDropout}},
        Case{"packed_10_uav3_slsqp_2_seeds",
             "packed-10",
             "nlopt:slsqp",
             2,
             {"duration_s=15", kDropout}},
        Case{"crossing_wings_leader_pre_dmpc_de_2_seeds",
             "crossing-wings",
             "pre-dmpc-de",
             2,
             {"duration_s=20", kLeaderLoss}},
        Case{"crossing_wings_leader_slsqp_2_seeds",
             "crossing-wings",
             "nlopt:slsqp",
             2,
             {"duration_s=20", kLeaderLoss}},
        Case{"leader_reversal_leader_pre_dmpc_de_2_seeds",
             "leader-reversal",
             "pre-dmpc-de",
             2,
             {"duration_s=15", kLeaderLoss}},
        Case{"leader_reversal_leader_ipopt_1_seed",
             "leader-reversal",
             "ipopt",
             1,
             {"duration_s=12", kLeaderLoss}},
        Case{"packed_10_leader_de_1_seed", "packed-10", "de", 1, {"duration_s=12", kLeaderLoss}}),
    test_name);

// Injected solver failures: 30 % of the solves give no answer and the agent flies its
// committed plan.
class SafeUnderSolverFailures : public ::testing::TestWithParam<Case> {};

TEST_P(SafeUnderSolverFailures, NoPairWithinDAndNoVehicleBelowTheFloor) {
  check_case(GetParam(), solvers::builtin_solvers(),
             [](const RunOutcome& outcome, const std::string& command) {
               long long solves = 0;
               long long injected = 0;
               for (const DecisionRecord& decision : outcome.record.decisions) {
                 if (!decision.solve) continue;
                 ++solves;
                 if (decision.injected_failure) ++injected;
               }
               ASSERT_GT(solves, 0) << command;
               // Within four standard deviations of the binomial share, whatever the seed.
               const double spread = 4.0 * std::sqrt(0.3 * 0.7 / static_cast<double>(solves));
               EXPECT_NEAR(static_cast<double>(injected) / solves, 0.3, spread) << command;
             });
}

const std::string kFailures = "faults={solver_failure_probability: 0.3}";

INSTANTIATE_TEST_SUITE_P(
    Scenarios, SafeUnderSolverFailures,
    ::testing::Values(
        Case{"crossing_wings_pre_dmpc_de_2_seeds",
             "crossing-wings",
             "pre-dmpc-de",
             2,
             {"duration_s=20", kFailures}},
        Case{"crossing_wings_slsqp_3_seeds",
             "crossing-wings",
             "nlopt:slsqp",
             3,
             {"duration_s=20", kFailures}},
        Case{"group_swap_de_1_seed", "group-swap", "de", 1, {"duration_s=15", kFailures}},
        Case{"leader_reversal_ipopt_1_seed",
             "leader-reversal",
             "ipopt",
             1,
             {"duration_s=10", kFailures}},
        Case{"packed_10_pre_dmpc_de_2_seeds",
             "packed-10",
             "pre-dmpc-de",
             2,
             {"duration_s=10", kFailures}}),
    test_name);

// --- Fixed wings with a stall speed -------------------------------------------------

// Wings that cannot stop end their plans in a loiter (fixed_wing.hpp), whose circle the
// checks bound in closed form: the same property, with and without faults, and no
// vehicle ever slower than its stall speed. 30 m/s: docs/formation.md says why.
const std::string kStall = "problem.vehicle_defaults.min_speed_mps=30";

class SafeWithStallSpeedWings : public ::testing::TestWithParam<Case> {};

TEST_P(SafeWithStallSpeedWings, NoPairWithinDNoVehicleBelowTheFloorNoneBelowStall) {
  check_case(GetParam(), solvers::builtin_solvers(),
             [](const RunOutcome& outcome, const std::string& command) {
               const RunRecord& record = outcome.record;
               double slowest_mps = std::numeric_limits<double>::infinity();
               for (int a = 0; a < record.agent_count(); ++a) {
                 for (int t = 0; t < record.tick_count(); ++t) {
                   slowest_mps = std::min(slowest_mps, record.states[a][t][3]);
                 }
               }
               EXPECT_GE(slowest_mps, 30.0) << command;
             });
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, SafeWithStallSpeedWings,
    ::testing::Values(
        Case{"crossing_wings_pre_dmpc_de_2_seeds",
             "crossing-wings",
             "pre-dmpc-de",
             2,
             {"duration_s=20", kStall}},
        Case{"crossing_wings_pso_1_seed", "crossing-wings", "pso", 1, {"duration_s=20", kStall}},
        Case{"crossing_wings_slsqp_loss_2_seeds",
             "crossing-wings",
             "nlopt:slsqp",
             2,
             {"duration_s=20", kStall, kLoss}},
        Case{"group_swap_slsqp_delay_2_seeds",
             "group-swap",
             "nlopt:slsqp",
             2,
             {"duration_s=15", kStall, kDelay}},
        Case{"leader_reversal_de_loss_1_seed",
             "leader-reversal",
             "de",
             1,
             {"duration_s=15", kStall, kLoss}},
        Case{"leader_reversal_ipopt_1_seed",
             "leader-reversal",
             "ipopt",
             1,
             {"duration_s=10", kStall}},
        Case{"packed_10_pre_dmpc_de_leader_loss_1_seed",
             "packed-10",
             "pre-dmpc-de",
             1,
             {"duration_s=12", kStall, kLeaderLoss}},
        Case{"packed_10_slsqp_2_seeds", "packed-10", "nlopt:slsqp", 2, {"duration_s=10", kStall}}),
    test_name);

// --- Solvers written to collide -----------------------------------------------------

// Flies at the nearest neighbour: step by step over the horizon, of the box's corners,
// centres and faces for that step's control (held over the rest of the plan), it takes
// the one that keeps it closest, summed over the rest of the plan, to where that
// neighbour said it would be. `ram`
// ignores the problem's constraints, so Solver::solve finds its answers infeasible;
// `ram-within-constraints` takes the closest control that keeps its problem's
// constraints (the separation from the committed plans at the plan's samples, plus the
// margin), so its answers are proposals that only the loop's tick-by-tick check, against
// the committed plans and the other rams' proposals of the same round, can refuse.
class Rammer final : public Solver {
 public:
  explicit Rammer(bool within_constraints) : within_constraints_(within_constraints) {}

  std::string name() const override {
    return within_constraints_ ? "test:ram-within-constraints" : "test:ram";
  }
  SolverCapabilities capabilities() const override { return {.handles_constraints = true}; }

 protected:
  SolveResult do_solve(const LocalProblem& problem, const WarmStart&, std::uint64_t) override {
    const Eigen::VectorXd& lower = problem.lower_bounds();
    const Eigen::VectorXd& upper = problem.upper_bounds();
    Eigen::VectorXd plan = (lower + upper) / 2.0;
    const auto* mpc = dynamic_cast<const MpcProblem*>(&problem);
    if (mpc && !mpc->neighbours().empty()) {
      const Dynamics& dynamics = mpc->dynamics();
      const int m = dynamics.control_dim();
      const int steps = mpc->horizon().steps;
      const Eigen::Vector3d here = dynamics.position_m(mpc->state());
      const NeighbourPrediction* target = &mpc->neighbours().front();
      for (const NeighbourPrediction& neighbour : mpc->neighbours()) {
        if ((neighbour.positions_m.col(0) - here).norm() <
            (target->positions_m.col(0) - here).norm()) {
          target = &neighbour;
        }
      }
      int choices = 1;
      for (int j = 0; j < m; ++j) choices *= 3;
      for (int q = 0; q < steps; ++q) {
        Eigen::VectorXd best = plan;
        double best_score = std::numeric_limits<double>::infinity();
        for (int choice = 0; choice < choices; ++choice) {
          Eigen::VectorXd control(m);
          for (int j = 0, rest = choice; j < m; ++j, rest /= 3) {
            const int k = q * m + j;
            control[j] = rest % 3 == 0   ? lower[k]
                         : rest % 3 == 1 ? (lower[k] + upper[k]) / 2.0
                                         : upper[k];
          }
          Eigen::VectorXd candidate = plan;
          for (int later = q; later < steps; ++later) candidate.segment(later * m, m) = control;
          const Prediction predicted = mpc->predict(candidate);
          double score = 0.0;
          for (int later = q + 1; later <= steps; ++later) {
            const Eigen::Index column =
                std::min<Eigen::Index>(later, target->positions_m.cols() - 1);
            score +=
                (dynamics.position_m(predicted.states.col(later)) - target->positions_m.col(column))
                    .norm();
          }
          if (within_constraints_) {
            const double violation = problem.constraint_violation(candidate).amount;
            if (violation > problem.constraint_tolerance()) score = 1e12 + violation;
          }
          if (score < best_score) {
            best_score = score;
            best = candidate;
          }
        }
        plan = best;
      }
    }
    SolveResult result;
    result.status = SolveStatus::iteration_limit;
    result.best = plan;
    result.cost = problem.evaluate(plan);
    result.iterations = 1;
    return result;
  }

 private:
  bool within_constraints_;
};

SolverRegistry with_rammers() {
  SolverRegistry registry = solvers::builtin_solvers();
  for (const bool within : {false, true}) {
    SolverInfo info;
    info.name = Rammer(within).name();
    info.summary = "flies at its nearest neighbour (a test of the safety scheme)";
    info.capabilities = Rammer(within).capabilities();
    registry.add(info, [within](const OptionMap&) { return std::make_unique<Rammer>(within); });
  }
  return registry;
}

struct RunCounts {
  int refused = 0;   // proposals the loop's check refused
  int unusable = 0;  // solves without a usable answer (infeasible)
  int solves = 0;
};
RunCounts counts_of(const RunRecord& record) {
  RunCounts counts;
  for (const DecisionRecord& decision : record.decisions) {
    if (!decision.solve) continue;
    ++counts.solves;
    if (decision.refused) ++counts.refused;
    if (!decision.solve->usable()) ++counts.unusable;
  }
  return counts;
}

// Without the scheme the rams do collide: they are a real test of it.
TEST(Rammers, CollideWithoutTheSafetyScheme) {
  const SolverRegistry registry = with_rammers();
  for (const std::string solver : {"test:ram", "test:ram-within-constraints"}) {
    const Scenario scenario =
        load_scenario(testing::source_path("scenarios/crossing-wings.yaml"),
                      {"duration_s=10", solver_override(solver), "safety=none"});
    const RunOutcome outcome = ScenarioRun(scenario, plugins::builtin_plugins(), registry, 2).run();
    const SeparationSummary closest = min_separation(outcome.record);
    EXPECT_GT(ticks_closer_than(outcome.record, kSeparationM), 0)
        << solver << ": closest " << closest.min_distance_m << " m at t = " << closest.time_s
        << " s, agents " << closest.agent_a << " " << closest.agent_b;
  }
}

// With it, no pair comes within D, whichever ram runs, even with no margin in the
// constraints (`margin_m: 0`: the rams' plans keep only D from the committed plans at
// the plan's samples). Four seeds of packed-10 (the seed moves the starts) and
// crossing-wings.
TEST(Rammers, TheSafetySchemeKeepsEveryPairApart_4_seeds) {
  const SolverRegistry registry = with_rammers();
  for (const std::string solver : {"test:ram", "test:ram-within-constraints"}) {
    for (const std::string margin :
         {"safety={scheme: verified}", "safety={scheme: verified, margin_m: 0}"}) {
      RunCounts total;
      for (const std::string scenario : {"packed-10", "crossing-wings"}) {
        for (int seed = 1; seed <= (scenario == "packed-10" ? 4 : 1); ++seed) {
          Case c{"", scenario, solver, 1, {"duration_s=15", margin}};
          SCOPED_TRACE(scenario + " " + solver + " seed " + std::to_string(seed) + " " + margin);
          const RunOutcome outcome = run_case(c, seed, registry);
          // run_case sets safety=verified before the case's own `safety=` override.
          expect_safe(outcome, reproducer(c, seed) + " (with the test's " + solver + ")");
          const RunCounts counts = counts_of(outcome.record);
          total.refused += counts.refused;
          total.unusable += counts.unusable;
          total.solves += counts.solves;
        }
      }
      if (solver == "test:ram") {
        // Its answers break its own constraints: Solver::solve rejects most of them.
        EXPECT_GT(total.unusable, total.solves / 2) << solver << " " << margin;
      } else {
        // Its answers keep the constraints, so they reach the loop's check, which has to
        // refuse some: the rams' proposals of one round run into each other.
        EXPECT_GT(total.solves - total.unusable, total.solves / 2) << solver << " " << margin;
        EXPECT_GT(total.refused, 0) << solver << " " << margin;
      }
    }
  }
}

}  // namespace
}  // namespace skein
