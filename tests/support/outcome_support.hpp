#pragma once
// Helpers for tests of whole runs: a run's metrics and a small outcome for the files
// written from a run (RunOutcome, scenario_run.hpp).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "framework_support.hpp"
#include "skein/scenario/scenario_run.hpp"

namespace skein::testing {

// The value of a plugin metric of a run, by name (a test failure if there is none).
inline double metric(const RunOutcome& outcome, const std::string& name) {
  for (const auto& m : outcome.metrics) {
    if (m.name == name) return m.value;
  }
  ADD_FAILURE() << "no metric " << name;
  return std::nan("");
}

// A two-agent run of two ticks with one solve, for the files written from a run: numbers
// chosen to test round trips (1/3, -1e-17, 1e300), a name with a comma, a metric not
// reached.
inline RunOutcome small_outcome() {
  RunOutcome outcome;
  outcome.scenario_name = "tiny";
  outcome.scenario_yaml = "name: tiny\n";
  outcome.plugin = "test";
  outcome.solver = "de";
  outcome.solver_options = {{"population", "8"}};
  outcome.seed = 5;
  outcome.base_period_s = 0.1;
  outcome.duration_s = 0.1;
  outcome.horizon = {2, 0.1};
  outcome.network = "all-to-all";
  RunRecord& r = outcome.record;
  r.agents = {{0, "a", "leader", name_list({"x_m", "v_mps"}), name_list({"a_mps2"})},
              {1, "b, the second", "wing", name_list({"x_m", "v_mps"}), name_list({"a_mps2"})}};
  r.times_s = {0.0, 0.1};
  r.states = {{Eigen::Vector2d(0.1, 1.0 / 3.0), Eigen::Vector2d(0.2, 2.0 / 3.0)},
              {Eigen::Vector2d(5.0, -1e-17), Eigen::Vector2d(5.5, 1e300)}};
  r.controls = {{Eigen::VectorXd::Constant(1, 0.7), Eigen::VectorXd::Constant(1, 0.7)},
                {Eigen::VectorXd::Constant(1, -0.2), Eigen::VectorXd::Constant(1, -0.2)}};
  r.positions_m = {{Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0.2, 0, 0)},
                   {Eigen::Vector3d(5.0, 0, 0), Eigen::Vector3d(5.5, 0, 0)}};
  DecisionRecord d;
  d.step = 0;
  d.agent_id = 1;
  d.controller = "mpc";
  SolveResult solve;
  solve.status = SolveStatus::stalled;
  solve.cost = 12.25;
  solve.iterations = 40;
  solve.iterations_to_best = 31;
  solve.evaluations = 328;
  solve.wall_time_s = 0.002;
  d.solve = solve;
  d.events = {"phase: reconfiguration", "orbit_left"};
  r.decisions = {d};
  r.step_wall_times_s = {0.003};
  outcome.metrics = {{"score_m", 1.5, "a score"}, {"never_s", std::nan(""), "not reached"}};
  return outcome;
}

}  // namespace skein::testing
