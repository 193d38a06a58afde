// The take-off-to-formation mission (mission.hpp): the orbit geometry it decides on, the
// exit condition, and the paper's simulations 1 and 3 run whole — every phase in order,
// the fleet leaving the orbit together, the formation stable, no airborne pair within D.
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "skein/formation/mission.hpp"
#include "skein/framework/error.hpp"
#include "skein/scenario/scenario_run.hpp"
#include "skein/plugins/builtin_plugins.hpp"
#include "skein/solvers/builtin_solvers.hpp"
#include "test_support.hpp"

namespace skein::formation {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr double kPi = std::numbers::pi;

Orbit orbit_100() {
  Orbit orbit;
  orbit.centre_m = {300.0, 100.0};
  orbit.radius_m = 100.0;
  orbit.altitude_m = 100.0;
  return orbit;
}

// A vehicle on `orbit` at polar angle `theta`, flying along it (ccw: heading theta + 90 deg).
Eigen::VectorXd on_circle(const Orbit& orbit, double theta, double speed = 60.0) {
  Eigen::VectorXd state(6);
  const double direction = orbit.counter_clockwise ? 1.0 : -1.0;
  state << orbit.centre_m.x() + orbit.radius_m * std::cos(theta),
      orbit.centre_m.y() + orbit.radius_m * std::sin(theta), orbit.altitude_m, speed,
      wrap_angle(theta + direction * kPi / 2.0), 0.0;
  return state;
}

TEST(Mission, ArcGapRunsForwardAlongTheOrbit) {
  Orbit orbit = orbit_100();
  const auto at = [&](double theta) { return Eigen::Vector3d(on_circle(orbit, theta).head<3>()); };
  // Counter-clockwise: 0.6 rad ahead is 60 m on, 0.6 rad behind is the rest of the turn.
  EXPECT_NEAR(arc_gap_m(at(-0.3), at(0.3), orbit), 60.0, 1e-9);
  EXPECT_NEAR(arc_gap_m(at(0.3), at(-0.3), orbit), 2.0 * kPi * 100.0 - 60.0, 1e-9);
  // Across the -pi / pi seam.
  EXPECT_NEAR(arc_gap_m(at(kPi - 0.1), at(-kPi + 0.2), orbit), 30.0, 1e-9);
  orbit.counter_clockwise = false;
  EXPECT_NEAR(arc_gap_m(at(0.3), at(-0.3), orbit), 60.0, 1e-9);
  // Only the horizontal projection counts.
  EXPECT_NEAR(arc_gap_m(at(-0.3) + Eigen::Vector3d(0, 0, 50), at(0.3), orbit_100()), 60.0, 1e-9);
}

TEST(Mission, PredecessorIsTheVehicleDepartedJustBefore) {
  std::vector<FleetMember> fleet(4);
  const double departures[] = {1.0, 3.0, 2.0, 2.0};
  for (int i = 0; i < 4; ++i) fleet[i] = {i, departures[i], std::nullopt};
  EXPECT_THAT(departure_order(fleet), ElementsAre(0, 2, 3, 1));
  EXPECT_EQ(predecessor(fleet, 0), std::nullopt);
  EXPECT_EQ(predecessor(fleet, 2), 0);  // ties: the lower id departs first
  EXPECT_EQ(predecessor(fleet, 3), 2);
  EXPECT_EQ(predecessor(fleet, 1), 3);
}

MissionSettings three_on_the_orbit(FleetStates& states) {
  MissionSettings mission;
  mission.guidance.orbit = orbit_100();
  mission.destination_m = {5000.0, 0.0};
  mission.spacing_m = 60.0;
  for (int i = 0; i < 3; ++i) {
    mission.fleet.push_back({i, 1.0 + i, std::nullopt});
    if (i > 0) mission.fleet.back().slot_m = Eigen::Vector3d(-50.0 * i, 0.0, 0.0);
  }
  // The leader at the bottom heading east, the others 60 m apart behind it.
  states.clear();
  for (int i = 0; i < 3; ++i) states.push_back(on_circle(orbit_100(), -kPi / 2 - 0.6 * i));
  return mission;
}

TEST(Mission, LeavesTheOrbitOnlyWhenEveryVehicleIsOnItAndSpaced) {
  FleetStates states;
  MissionSettings mission = three_on_the_orbit(states);
  EXPECT_TRUE(ready_to_leave_orbit(states, mission));

  FleetStates off = states;
  off[2] = on_circle(orbit_100(), -kPi / 2 - 1.2);
  // 1.5 % of R off the orbit, outward along the radius.
  off[2]->head<2>() += 1.5 * (off[2]->head<2>() - orbit_100().centre_m).normalized();
  EXPECT_FALSE(ready_to_leave_orbit(off, mission));
  off = states;
  (*off[1])[FixedWing::h] += 1.5;  // on the circle, but 1.5 m above it
  EXPECT_FALSE(ready_to_leave_orbit(off, mission));
  off = states;
  off[1] = on_circle(orbit_100(), -kPi / 2 - 0.66);  // 6 m too far behind
  EXPECT_FALSE(ready_to_leave_orbit(off, mission));
  off[1] = on_circle(orbit_100(), -kPi / 2 - 0.64);  // within the 5 m tolerance
  off[2] = on_circle(orbit_100(), -kPi / 2 - 1.24);
  EXPECT_TRUE(ready_to_leave_orbit(off, mission));
  off = states;
  off[2].reset();  // not heard
  EXPECT_FALSE(ready_to_leave_orbit(off, mission));

  // With an exit window round the bearing, the leader must head for the destination.
  mission.exit_rule = ExitRule::window;
  mission.exit_window = {-10.0 * kPi / 180.0, 10.0 * kPi / 180.0};
  EXPECT_TRUE(ready_to_leave_orbit(states, mission));
  FleetStates north;  // the leader heading north
  for (int i = 0; i < 3; ++i) north.push_back(on_circle(orbit_100(), -0.6 * i));
  EXPECT_FALSE(ready_to_leave_orbit(north, mission));
  // A window through +-180: heading west, 180 deg off a destination in the east.
  mission.exit_window = {170.0 * kPi / 180.0, -170.0 * kPi / 180.0};
  FleetStates west;
  for (int i = 0; i < 3; ++i) west.push_back(on_circle(orbit_100(), kPi / 2 - 0.6 * i));
  EXPECT_TRUE(ready_to_leave_orbit(west, mission));
  EXPECT_FALSE(ready_to_leave_orbit(states, mission));
}

TEST(Mission, SlotErrorsAreMeasuredAroundTheLeader) {
  FleetStates states;
  MissionSettings mission = three_on_the_orbit(states);
  Eigen::VectorXd leader(6);
  leader << 1000.0, 0.0, 100.0, 60.0, kPi / 2, 0.0;  // heading north
  states[0] = leader;
  states[1] = leader;
  states[2] = leader;
  (*states[1])[FixedWing::y] -= 50.0;  // exactly in its slot 50 m behind
  (*states[2])[FixedWing::y] -= 97.0;  // 3 m ahead of its slot 100 m behind
  EXPECT_NEAR(*largest_slot_error_m(states, mission.fleet), 3.0, 1e-9);
  states[2].reset();
  EXPECT_EQ(largest_slot_error_m(states, mission.fleet), std::nullopt);
}

RunOutcome run_mission(const std::string& file, const std::vector<std::string>& sets = {}) {
  return testing::run_shipped(file, sets);
}

// Each agent's events, in order, with their times.
std::map<int, std::vector<std::pair<double, std::string>>> events_of(const RunOutcome& outcome) {
  std::map<int, std::vector<std::pair<double, std::string>>> out;
  for (const auto& d : outcome.record.decisions) {
    for (const auto& e : d.events) out[d.agent_id].emplace_back(d.time_s, e);
  }
  return out;
}

std::vector<std::string> phases_only(const std::vector<std::pair<double, std::string>>& events) {
  std::vector<std::string> out;
  for (const auto& [time, name] : events) {
    if (name.rfind("phase_", 0) == 0) out.push_back(name);
  }
  return out;
}

double time_of(const std::vector<std::pair<double, std::string>>& events, const std::string& name) {
  for (const auto& [time, event] : events) {
    if (event == name) return time;
  }
  return std::nan("");
}

// Measured with pre-dmpc-de, seeds 1-5: the fleet leaves the orbit at 19.5 s, is stable
// from 30.6-30.7 s (1026 m out), the closest airborne pair 22 m; once stable every wing
// stays within 5 m of its slot to the end (at most 4.35-4.93 m, at the window's start),
// and ends within 0.28-0.87 m (docs/results.md).
TEST(PaperSim3, TakesOffAssemblesAndEndsInFormationWithoutAnAirbornePairWithinD) {
  for (const std::string seed : {"1", "2", "3", "4", "5"}) {
    const RunOutcome outcome = run_mission("scenarios/paper-sim3.yaml", {"seed=" + seed});
    const auto events = events_of(outcome);
    ASSERT_EQ(events.size(), 5u);
    const double left_orbit = time_of(events.at(0), "phase_reconfigure");
    for (const auto& [agent, list] : events) {
      EXPECT_THAT(phases_only(list),
                  ElementsAre("phase_takeoff", "phase_circle", "phase_reconfigure", "phase_cruise"))
          << "agent " << agent << " seed " << seed;
      // Table 9: departures at 1, 2, 3, 4, 5 s; the orbit left together, at a DMPC step.
      EXPECT_NEAR(time_of(list, "phase_takeoff"), 1.0 + agent, 1e-9);
      EXPECT_NEAR(time_of(list, "phase_reconfigure"), left_orbit, 1e-9) << "agent " << agent;
      EXPECT_LT(time_of(list, "orbit_reached"), left_orbit);
    }
    EXPECT_NEAR(std::fmod(left_orbit, 0.5), 0.0, 1e-9);
    // Solves happen only in the DMPC phases, on the 0.5 s grid, and only they are timed.
    ASSERT_FALSE(outcome.record.step_times_s.empty());
    EXPECT_DOUBLE_EQ(outcome.record.step_times_s.front(), left_orbit);
    for (const double t : outcome.record.step_times_s) {
      EXPECT_NEAR(std::remainder(t, 0.5), 0.0, 1e-9) << t;
    }
    EXPECT_DOUBLE_EQ(testing::metric(outcome, "assembly_end_time_s"), left_orbit);

    const double stable = testing::metric(outcome, "stable_time_s");
    EXPECT_LT(stable, 40.0) << "seed " << seed;
    EXPECT_GT(stable, left_orbit);
    // The fleet begins to cruise when it has seen the formation stable for 5 s.
    EXPECT_GE(testing::metric(outcome, "cruise_time_s"), stable + 5.0 - 1e-9);
    EXPECT_LE(testing::metric(outcome, "cruise_time_s"), stable + 5.0 + 0.5);
    EXPECT_EQ(testing::metric(outcome, "ticks_below_D"), 0.0) << "seed " << seed;
    EXPECT_GE(testing::metric(outcome, "min_separation_m"), 5.0) << "seed " << seed;
    for (const std::string v : {"uav1", "uav2", "uav3", "uav4", "uav5"}) {
      EXPECT_LT(testing::metric(outcome, "tracking_error_at_exit." + v), 0.01) << v;
      EXPECT_LT(testing::metric(outcome, "circle_converged_time_s." + v), left_orbit) << v;
    }
    // On a 150 m orbit no wing is farther from the leader than its diameter.
    EXPECT_LE(testing::metric(outcome, "max_wing_to_leader_assembly_m"), 300.0 + 1e-9);
    EXPECT_LT(testing::metric(outcome, "final_max_wing_error_m"), 5.0) << "seed " << seed;
    // The formation holds once stable: pre-dmpc-de refines its inherited plan instead of
    // stopping with it (the stopping rule's inherited best), so the leader's heading does
    // not drift and then swing every slot with a late correction.
    EXPECT_LT(testing::metric(outcome, "max_wing_error_after_stable_m"), 5.0) << "seed " << seed;
    EXPECT_EQ(testing::metric(outcome, "ticks_out_of_tolerance_after_stable"), 0.0)
        << "seed " << seed;
    EXPECT_LT(testing::metric(outcome, "leader_heading_error_deg"), 1.0) << "seed " << seed;
  }
}

// Measured, seeds 1-5: circular stable at 40.4-40.5 s, 1323-1329 m out, 200.3 m the
// farthest wing on the orbit; linear stable at 34.9 s, 1648 m out, 240 m the farthest
// wing (Table 3 and docs/results.md).
TEST(PaperSim1, CircularAndLinearAssemblyBothReachAStableFormation) {
  const RunOutcome circular = run_mission("scenarios/paper-sim1-circular.yaml");
  const RunOutcome linear = run_mission("scenarios/paper-sim1-linear.yaml");
  for (const RunOutcome* outcome : {&circular, &linear}) {
    EXPECT_LT(testing::metric(*outcome, "stable_time_s"), 50.0) << outcome->scenario_name;
    EXPECT_EQ(testing::metric(*outcome, "ticks_below_D"), 0.0) << outcome->scenario_name;
    EXPECT_LT(testing::metric(*outcome, "final_max_wing_error_m"), 5.0) << outcome->scenario_name;
  }
  // On the 100 m orbit the farthest wing is across it: the diameter, within the tolerance.
  EXPECT_NEAR(testing::metric(circular, "max_wing_to_leader_assembly_m"), 200.0, 2.0);
  // In the line every vehicle climbs out on its own and hands over at the altitude.
  for (const auto& [agent, list] : events_of(linear)) {
    EXPECT_THAT(phases_only(list),
                ElementsAre("phase_takeoff", "phase_climb", "phase_reconfigure", "phase_cruise"))
        << "agent " << agent;
  }
  // The line's vehicles trail at their 1 s departure intervals until DMPC closes them up.
  EXPECT_NEAR(testing::metric(linear, "max_wing_to_leader_assembly_m"), 240.0, 5.0);
  // The circle keeps the formation nearer the airfield (Table 3's distance).
  EXPECT_LT(testing::metric(circular, "stable_distance_m"),
            testing::metric(linear, "stable_distance_m"));
}

// Departures 1.5 s apart leave 90 m gaps where 60 are asked for, on a 100 m orbit where
// no vehicle may fly faster than V_0: the vehicles ahead slow down. Measured: the fleet
// leaves the orbit spaced at 31.5 s and is stable at 52.8 s.
TEST(PaperSim1, GapsTooWideCloseOnAnOrbitThatAllowsNoSpeedAboveV0) {
  const RunOutcome outcome =
      run_mission("scenarios/paper-sim1-circular.yaml",
                  {"problem.vehicles=[{start_m: [0, 0, 0], departure_s: 1}, {start_m: [0, 0, 0], "
                   "departure_s: 2.5}, {start_m: [0, 0, 0], departure_s: 4}, {start_m: [0, 0, 0], "
                   "departure_s: 5.5}, {start_m: [0, 0, 0], departure_s: 7}]",
                   "duration_s=70"});
  EXPECT_LT(testing::metric(outcome, "assembly_end_time_s"), 40.0);
  EXPECT_LT(testing::metric(outcome, "stable_time_s"), 60.0);
  EXPECT_EQ(testing::metric(outcome, "ticks_below_D"), 0.0);
}

// Where not everyone hears everyone, the vehicles that see the whole fleet on the orbit
// leave first and the rest follow at the next DMPC step: nobody is left circling.
TEST(PaperSim3, TheFleetLeavesTheOrbitTogetherOnARangeLimitedNetwork) {
  const RunOutcome outcome =
      run_mission("scenarios/paper-sim3.yaml", {"network={type: range, range_m: 200}"});
  const auto events = events_of(outcome);
  ASSERT_EQ(events.size(), 5u);
  double first = 1e9;
  double last = -1e9;
  for (const auto& [agent, list] : events) {
    const double left = time_of(list, "phase_reconfigure");
    ASSERT_FALSE(std::isnan(left)) << "agent " << agent << " never left the orbit";
    first = std::min(first, left);
    last = std::max(last, left);
  }
  EXPECT_LE(last - first, 0.5 + 1e-9);
}

// The same input gives the same run: the mission's guidance and its DMPC are seeded.
TEST(PaperSim1, TheSameSeedGivesTheSameMission) {
  const RunOutcome a = run_mission("scenarios/paper-sim1-linear.yaml", {"duration_s=25"});
  const RunOutcome b = run_mission("scenarios/paper-sim1-linear.yaml", {"duration_s=25"});
  ASSERT_EQ(a.record.tick_count(), b.record.tick_count());
  for (int agent = 0; agent < a.record.agent_count(); ++agent) {
    EXPECT_EQ(a.record.states[agent].back(), b.record.states[agent].back());
  }
}

std::string mission_error(const std::vector<std::string>& sets) {
  return testing::error_of([&] { run_mission("scenarios/paper-sim3.yaml", sets); });
}

TEST(MissionScenario, ErrorsNameTheKeyAndWhatWouldBeValid) {
  EXPECT_THAT(mission_error({"problem.mission.assembly=spiral"}),
              HasSubstr("key 'problem.mission.assembly': unknown assembly 'spiral'; valid: "
                        "circle, line"));
  EXPECT_THAT(mission_error({"problem.mission.assembly=line"}),
              HasSubstr("key 'problem.mission.orbit': 'orbit' applies to circle assembly only"));
  EXPECT_THAT(mission_error({"problem.mission.guidance_period_s=0.3"}),
              HasSubstr("key 'problem.mission.guidance_period_s': the DMPC period "
                        "(horizon.dt_s = 0.5 s) must be a whole multiple of the guidance "
                        "period (0.3 s)"));
  EXPECT_THAT(mission_error({"problem.mission.orbit.altitude_m=50"}),
              HasSubstr("problem.mission.orbit.altitude_m"));
  EXPECT_THAT(mission_error({"problem.vehicles=[{start_m: [0, 0, 0]}, {start_m: [0, 0, 0], "
                             "speed_mps: 30}]"}),
              HasSubstr("a mission's vehicles start at rest on the runway"));
  EXPECT_THAT(mission_error({"problem.vehicle_defaults.min_speed_mps=15"}),
              HasSubstr("has a stall speed, but a mission's vehicles start at rest"));
  EXPECT_THAT(mission_error({"problem.mission.rotation_speed_mps=65"}),
              HasSubstr("vehicle 'uav1' cannot reach the rotation speed"));
  EXPECT_THAT(mission_error({"problem.mission.exit_heading_tolerance_deg=200"}),
              HasSubstr("key 'problem.mission.exit_heading_tolerance_deg': must be in (0, 180]"));
  EXPECT_THAT(mission_error({"problem.assembly={orbit: {radius_m: 100}}"}),
              HasSubstr("give either 'assembly'"));
  EXPECT_THAT(mission_error({"problem.vehicles=[{start_m: [0, 0, 0], departure_s: -1}]"}),
              HasSubstr("key 'problem.vehicles[0].departure_s'"));
  EXPECT_THAT(mission_error({"problem.mission.spacing_m=300"}),
              HasSubstr("5 vehicles spaced 300 m apart do not fit on an orbit of "
                        "942.478 m"));
  EXPECT_THAT(mission_error({"problem.mission.climb_tolerance_m=3"}),
              HasSubstr("'climb_tolerance_m' applies to line assembly only"));
  EXPECT_THAT(mission_error({"problem.vehicle_defaults.expected_speed_mps=75"}),
              HasSubstr("key 'problem.vehicles[0]': vehicle 'uav1' expects 75 m/s, above its "
                        "max_speed_mps 60"));
  EXPECT_THAT(mission_error({"problem.mission.altitude_m=-50"}),
              HasSubstr("key 'problem.mission.altitude_m': must be > 0"));
  EXPECT_EQ(mission_error({"duration_s=3"}), "no error");
}

TEST(MissionScenario, DepartureTimesBelongToMissions) {
  const Scenario scenario = load_scenario(testing::source_path("scenarios/paper-sim2.yaml"),
                                          {"problem.vehicles=[{start_m: [0, 0, 60]}, "
                                           "{start_m: [-100, 100, 60], departure_s: 2}]"});
  try {
    ScenarioRun run(scenario, plugins::builtin_plugins(), solvers::builtin_solvers(), 1);
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("key 'problem.vehicles[1].departure_s': applies only to "
                                        "a mission (problem.mission)"));
  }
}

}  // namespace
}  // namespace skein::formation
