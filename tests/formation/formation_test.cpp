#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "skein/experiment/recorder.hpp"
#include "skein/formation/fixed_wing.hpp"
#include "skein/formation/formation_constraints.hpp"
#include "skein/formation/formation_costs.hpp"
#include "skein/formation/formation_geometry.hpp"
#include "skein/formation/random_start.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/mpc/constraints/floor_constraint.hpp"
#include "skein/framework/mpc/mpc_problem.hpp"
#include "skein/framework/random.hpp"
#include "skein/scenario/scenario_run.hpp"
#include "skein/plugins/builtin_plugins.hpp"
#include "skein/solvers/builtin_solvers.hpp"
#include "test_support.hpp"

namespace skein::formation {
namespace {

using ::testing::HasSubstr;
using testing::kDeg;

Eigen::VectorXd state(double x, double y, double h, double v, double chi, double gamma) {
  Eigen::VectorXd s(6);
  s << x, y, h, v, chi, gamma;
  return s;
}

Eigen::VectorXd step(const FixedWing& plane, const Eigen::VectorXd& s, const Eigen::Vector3d& u,
                     double dt) {
  Eigen::VectorXd next(6);
  plane.step(s, u, dt, next);
  return next;
}

VehicleLimits limits_with_max_speed(double max_speed_mps) {
  VehicleLimits limits;
  limits.max_speed_mps = max_speed_mps;
  return limits;
}

TEST(FixedWing, OneStepMatchesHandComputedValues) {
  const FixedWing plane(limits_with_max_speed(90.0));
  // V = 50, heading 0 (east), gamma = 0.1 rad; a = 2, chi_dot = 0.2, gamma_dot = 0.1; dt 0.5.
  const auto next = step(plane, state(0, 0, 100, 50, 0, 0.1), {2.0, 0.2, 0.1}, 0.5);
  EXPECT_NEAR(next[0], 24.875104131950646, 1e-12);  // 50 cos(0.1) cos(0) 0.5
  EXPECT_NEAR(next[1], 0.0, 1e-12);                 // 50 cos(0.1) sin(0) 0.5
  EXPECT_NEAR(next[2], 102.49583541617071, 1e-12);  // 100 + 50 sin(0.1) 0.5
  EXPECT_NEAR(next[3], 51.0, 1e-12);
  EXPECT_NEAR(next[4], 0.1, 1e-12);
  EXPECT_NEAR(next[5], 0.15, 1e-12);
  // Heading north: all the horizontal motion goes to y.
  const auto north = step(plane, state(0, 0, 0, 40, std::numbers::pi / 2, 0), {0, 0, 0}, 1.0);
  EXPECT_NEAR(north[0], 0.0, 1e-12);
  EXPECT_NEAR(north[1], 40.0, 1e-12);
}

TEST(FixedWing, EnforcesEveryLimit) {
  VehicleLimits limits = limits_with_max_speed(90.0);
  limits.min_speed_mps = 30.0;
  const FixedWing plane(limits);
  EXPECT_DOUBLE_EQ(step(plane, state(0, 0, 0, 89, 0, 0), {5, 0, 0}, 1.0)[3], 90.0);   // V_max
  EXPECT_DOUBLE_EQ(step(plane, state(0, 0, 0, 31, 0, 0), {-5, 0, 0}, 1.0)[3], 30.0);  // V_min
  const double gamma_max = 45 * kDeg;
  EXPECT_DOUBLE_EQ(step(plane, state(0, 0, 0, 50, 0, 0.7), {0, 0, 0.26}, 1.0)[5], gamma_max);
  EXPECT_DOUBLE_EQ(step(plane, state(0, 0, 0, 50, 0, -0.7), {0, 0, -0.26}, 1.0)[5], -gamma_max);
  // Heading wraps into [-pi, pi).
  const double wrapped = step(plane, state(0, 0, 0, 50, 3.0, 0), {0, 0.6, 0}, 1.0)[4];
  EXPECT_NEAR(wrapped, 3.6 - 2 * std::numbers::pi, 1e-12);
  // Control bounds: Table 1 in SI units.
  const Eigen::VectorXd upper = plane.control_upper();
  ASSERT_EQ(upper.size(), 3);
  EXPECT_DOUBLE_EQ(upper[0], 5.0);
  EXPECT_DOUBLE_EQ(upper[1], 36 * kDeg);
  EXPECT_DOUBLE_EQ(upper[2], 15 * kDeg);
  EXPECT_TRUE(plane.control_lower().isApprox(-plane.control_upper()));
}

TEST(FixedWing, RejectsInconsistentLimits) {
  VehicleLimits limits;
  limits.min_speed_mps = 100.0;  // above the 80 m/s default maximum
  EXPECT_THROW(FixedWing{limits}, InputError);
  limits = VehicleLimits{};
  limits.max_acceleration_mps2 = 0.0;
  EXPECT_THROW(FixedWing{limits}, InputError);
}

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  EXPECT_NEAR(wrap_angle(0.5), 0.5, 1e-15);
  EXPECT_NEAR(wrap_angle(std::numbers::pi), -std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_angle(-std::numbers::pi - 0.1), std::numbers::pi - 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(7 * std::numbers::pi / 2), -std::numbers::pi / 2, 1e-12);
}

TEST(FormationGeometry, SlotsRotateWithTheLeadersHeading) {
  const Eigen::Vector3d leader(100, 200, 60);
  const Eigen::Vector3d offset(-50, 50, 0);  // behind and to the left
  EXPECT_TRUE(slot_position(leader, 0.0, offset).isApprox(Eigen::Vector3d(50, 250, 60)));
  // Heading north: behind is south, left is west.
  EXPECT_TRUE(
      slot_position(leader, std::numbers::pi / 2, offset).isApprox(Eigen::Vector3d(50, 150, 60)));
  // Heading west: behind is east, left is south.
  EXPECT_TRUE(
      slot_position(leader, std::numbers::pi, offset).isApprox(Eigen::Vector3d(150, 150, 60)));
  EXPECT_NEAR(slot_position(leader, 0.3, Eigen::Vector3d(0, 0, 7)).z(), 67.0, 1e-12);
}

TEST(FormationGeometry, GableReproducesTable6) {
  const auto slots = make_slots(Shape::gable, 4, 50.0);
  ASSERT_EQ(slots.size(), 4u);
  EXPECT_EQ(slots[0], Eigen::Vector3d(-50, 50, 0));
  EXPECT_EQ(slots[1], Eigen::Vector3d(-50, -50, 0));
  EXPECT_EQ(slots[2], Eigen::Vector3d(-100, 100, 0));
  EXPECT_EQ(slots[3], Eigen::Vector3d(-100, -100, 0));
}

TEST(FormationGeometry, EveryShapeGivesDistinctSlotsSpacedApart) {
  for (const auto& name : shape_names()) {
    for (const int wings : {1, 4, 9, 39}) {
      const auto slots = make_slots(parse_shape(name), wings, 50.0);
      ASSERT_EQ(static_cast<int>(slots.size()), wings) << name;
      for (int a = 0; a < wings; ++a) {
        EXPECT_GE(slots[a].norm(), 49.9) << name << ": slot on the leader";
        for (int b = a + 1; b < wings; ++b) {
          EXPECT_GT((slots[a] - slots[b]).norm(), 1.0)
              << name << " " << wings << ": " << a << "," << b;
        }
      }
    }
  }
  EXPECT_EQ(make_slots(Shape::column, 2, 30.0)[1], Eigen::Vector3d(-60, 0, 0));
  EXPECT_EQ(make_slots(Shape::line_abreast, 2, 30.0)[1], Eigen::Vector3d(0, -30, 0));
  EXPECT_EQ(make_slots(Shape::diamond, 3, 50.0)[2], Eigen::Vector3d(-100, 0, 0));
  EXPECT_EQ(make_slots(Shape::wedge, 4, 50.0)[3], Eigen::Vector3d(-100, 0, 0));
  EXPECT_NEAR(make_slots(Shape::circle, 4, 50.0)[0].x(), -50.0, 1e-12);
  EXPECT_EQ(parse_shape("v"), Shape::gable);
  try {
    parse_shape("arrow");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(),
                HasSubstr("valid shapes: gable, wedge, diamond, line_abreast, column, circle, block"));
  }
}

// A wing with horizon N = 2, and the leader's prediction it heard.
struct TinyCase {
  Horizon horizon{2, 1.0};
  FixedWing plane{limits_with_max_speed(90.0)};
  // Own plan: (0,0,60) -> (10,0,60) -> (20,0,60), V 10 -> 12 -> 14, heading 0, 0, 0.5.
  Eigen::MatrixXd states = (Eigen::MatrixXd(6, 3) << 0, 10, 20,  //
                            0, 0, 0,                             //
                            60, 60, 60,                          //
                            10, 12, 14,                          //
                            0, 0, 0.5,                           //
                            0, 0, 0)
                               .finished();
  Eigen::MatrixXd controls = (Eigen::MatrixXd(3, 2) << 2, 2,  //
                              0, 0.5,                         //
                              0.1, 0)
                                 .finished();
  std::vector<NeighbourPrediction> neighbours;
  Eigen::Ref<const Eigen::MatrixXd> states_view{states};
  Eigen::Ref<const Eigen::MatrixXd> controls_view{controls};

  TinyCase() {
    // The leader (agent 0) predicted at (50, 0, 60), (60, 0, 60), (70, 0, 60) heading east.
    NeighbourPrediction leader;
    leader.agent_id = 0;
    leader.states = Eigen::MatrixXd::Zero(6, 3);
    leader.positions_m = (Eigen::Matrix3Xd(3, 3) << 50, 60, 70, 0, 0, 0, 60, 60, 60).finished();
    neighbours.push_back(leader);
  }
  CostContext context() const {
    return {1, 0.0, horizon, plane, states_view, controls_view, neighbours};
  }
};

TEST(FormationCosts, EachTermMatchesAHandComputedValue) {
  const TinyCase c;
  const Eigen::Vector3d slot(-40, 0, 0);  // 40 m behind the leader
  // Slots: (10,0,60), (20,0,60), (30,0,60). Terminal: (20,0,60) vs (30,0,60).
  EXPECT_DOUBLE_EQ(TerminalSlotTerm(0, slot).value(c.context()), 100.0);
  // Tracking, q = 0, 1: (0 - 10)^2 + (10 - 20)^2.
  EXPECT_DOUBLE_EQ(SlotTrackingTerm(0, slot).value(c.context()), 200.0);
  // A wing that hears no leader has no slot terms.
  EXPECT_DOUBLE_EQ(SlotTrackingTerm(7, slot).value(c.context()), 0.0);
  EXPECT_DOUBLE_EQ(EffortTerm().value(c.context()), 4 + 4 + 0.25 + 0.01);
  // Speed, q = 0, 1 against V_0 = 11: 1 + 1.
  EXPECT_DOUBLE_EQ(SpeedTerm(11.0).value(c.context()), 2.0);
  // Heading: the destination due north-east of both q = 0, 1 positions? (0,0) -> (100,100)
  // is 45 deg; (10,0) -> (100,100) is atan2(100, 90).
  const double e0 = std::numbers::pi / 4;
  const double e1 = std::atan2(100.0, 90.0);
  EXPECT_NEAR(HeadingTerm(Eigen::Vector2d(100, 100)).value(c.context()), e0 * e0 + e1 * e1, 1e-12);
}

// The slot turns with the leader's heading at each step of its prediction: here the
// leader heads north, then west, then south (heading row 4 of its states).
TEST(FormationCosts, SlotsFollowTheLeadersHeadingAtEveryHorizonStep) {
  TinyCase c;
  c.neighbours[0].states.row(FixedWing::heading) << std::numbers::pi / 2, std::numbers::pi,
      -std::numbers::pi / 2;
  const Eigen::Vector3d offset(-40, 10, 0);  // 40 m behind, 10 m to the left
  // Slots: q = 0 (50,0,60) + R(90 deg)(-40,10) = (40,-40,60);
  //        q = 1 (60,0,60) + R(180 deg)(-40,10) = (100,-10,60);
  //        q = 2 (70,0,60) + R(-90 deg)(-40,10) = (80,40,60).
  // Own positions (0,0,60), (10,0,60), (20,0,60).
  // Tracking: (40^2 + 40^2) + (90^2 + 10^2) = 3200 + 8200.
  EXPECT_NEAR(SlotTrackingTerm(0, offset).value(c.context()), 11400.0, 1e-9);
  // Terminal: (20 - 80)^2 + (0 - 40)^2.
  EXPECT_NEAR(TerminalSlotTerm(0, offset).value(c.context()), 5200.0, 1e-9);
  // Only the last step's heading moves the terminal slot: west puts it at (110,-10,60),
  // (20 - 110)^2 + 10^2, and leaves the tracking term alone.
  c.neighbours[0].states(FixedWing::heading, 2) = std::numbers::pi;
  EXPECT_NEAR(TerminalSlotTerm(0, offset).value(c.context()), 8200.0, 1e-9);
  EXPECT_NEAR(SlotTrackingTerm(0, offset).value(c.context()), 11400.0, 1e-9);  // q = 0, 1 only
}

// The slot terms prepare the slots once per local problem (CostTerm::prepare); with
// them the values are bit for bit those worked out from the leader's prediction, and a
// wing that hears no leader prepares nothing.
TEST(FormationCosts, PreparedSlotsGiveTheSameBitsAsSlotsWorkedOutEachTime) {
  TinyCase c;
  c.neighbours[0].states.row(FixedWing::heading) << 0.3, 1.9, -2.6;
  const Eigen::Vector3d offset(-40, 10, 5);
  const ProblemSetting setting{1, 0.0, c.horizon, c.plane, c.neighbours};
  const TerminalSlotTerm terminal(0, offset);
  const SlotTrackingTerm tracking(0, offset);
  for (const CostTerm* term : std::vector<const CostTerm*>{&terminal, &tracking}) {
    const auto prepared = term->prepare(setting);
    ASSERT_NE(prepared, nullptr) << term->name();
    CostContext with = c.context();
    with.prepared = prepared.get();
    EXPECT_EQ(term->value(with), term->value(c.context())) << term->name();
  }
  EXPECT_EQ(SlotTrackingTerm(7, offset).prepare(setting), nullptr);
}

TEST(FormationCosts, HeadingErrorWrapsTheShortWayRound) {
  TinyCase c;
  c.states.row(4).setConstant(std::numbers::pi - 0.1);  // heading nearly west
  // Destination due west-south-west: bearing -pi + 0.1, so the error is 0.2, not 2 pi - 0.2.
  const Eigen::Vector2d destination(-1000.0, -1000.0 * std::tan(0.1));
  const double q0 =
      wrap_angle(std::numbers::pi - 0.1 - std::atan2(destination.y(), destination.x()));
  EXPECT_NEAR(std::abs(q0), 0.2, 1e-9);
  EXPECT_LT(HeadingTerm(destination).value(c.context()), 2 * 0.21 * 0.21);
}

TEST(FormationCosts, CollisionIsZeroBeyondTwoDAndLinearInside) {
  const CollisionTerm term(5.0);  // D = 5: acts inside 10 m
  EXPECT_DOUBLE_EQ(term.intrusion_m(10.0), 0.0);
  EXPECT_DOUBLE_EQ(term.intrusion_m(25.0), 0.0);
  EXPECT_DOUBLE_EQ(term.intrusion_m(9.0), 1.0);
  EXPECT_DOUBLE_EQ(term.intrusion_m(4.0), 6.0);
  EXPECT_DOUBLE_EQ(term.intrusion_m(0.0), 10.0);
  // Linear: equal steps in distance give equal steps in cost.
  EXPECT_DOUBLE_EQ(term.intrusion_m(2.0) - term.intrusion_m(3.0),
                   term.intrusion_m(7.0) - term.intrusion_m(8.0));
}

TEST(FormationCosts, CollisionSumsTheCurrentAndPredictedStepsOfEq38) {
  const Horizon horizon{4, 1.0};
  const FixedWing plane(limits_with_max_speed(90.0));
  const Eigen::MatrixXd states = Eigen::MatrixXd::Zero(6, 5);  // own positions: the origin
  const Eigen::MatrixXd controls = Eigen::MatrixXd::Zero(3, 4);
  const Eigen::Ref<const Eigen::MatrixXd> states_view(states);
  const Eigen::Ref<const Eigen::MatrixXd> controls_view(controls);
  NeighbourPrediction other;
  other.agent_id = 2;
  other.states = Eigen::MatrixXd::Zero(6, 5);
  other.positions_m = Eigen::Matrix3Xd::Zero(3, 5);
  other.positions_m.row(0) << 4, 6, 8, 3, 1;  // along x
  const std::vector<NeighbourPrediction> neighbours{other};
  const CostContext context{1, 0.0, horizon, plane, states_view, controls_view, neighbours};
  // m = 0 (current) and m = 1 .. N-2 = 2: intrusions 6, 4, 2; m = 3, 4 are not counted.
  EXPECT_DOUBLE_EQ(CollisionTerm(5.0).value(context), 12.0);
}

TEST(SlotAssignment, IsOptimalAgainstBruteForce) {
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    Random random(seed);
    std::vector<Eigen::Vector3d> wings, slots;
    for (int i = 0; i < 6; ++i) {
      wings.emplace_back(random.uniform(-300, 0), random.uniform(-300, 300), 0);
      slots.emplace_back(random.uniform(-300, 0), random.uniform(-300, 300), 0);
    }
    const auto total = [&](const std::vector<int>& slot_of) {
      double sum = 0.0;
      for (int w = 0; w < 6; ++w) sum += (wings[w] - slots[slot_of[w]]).squaredNorm();
      return sum;
    };
    const auto assigned = assign_slots(wings, slots);
    std::vector<int> check = assigned;
    std::sort(check.begin(), check.end());
    EXPECT_EQ(check, (std::vector<int>{0, 1, 2, 3, 4, 5})) << "not a permutation";
    std::vector<int> permutation{0, 1, 2, 3, 4, 5};
    double best = std::numeric_limits<double>::infinity();
    do best = std::min(best, total(permutation));
    while (std::next_permutation(permutation.begin(), permutation.end()));
    EXPECT_NEAR(total(assigned), best, 1e-6 * best) << "seed " << seed;
  }
}

std::vector<AgentSetup> build_agents(const std::string& scenario_file,
                                     const std::vector<std::string>& sets) {
  const Scenario scenario = load_scenario(testing::source_path(scenario_file), sets);
  const auto& plugin = plugins::builtin_plugins().get("formation");
  return plugin.build(*scenario.problem, {scenario.horizon, scenario.duration_s, scenario.seed})
      ->agents();
}

TEST(Table7, StartsAreCollisionFreeAndTheSameForTheSameSeed) {
  for (const std::string n : {"5", "10", "20", "40"}) {
    const auto agents = build_agents("scenarios/table7-" + n + ".yaml", {});
    ASSERT_EQ(std::to_string(agents.size()), n);
    for (std::size_t a = 0; a < agents.size(); ++a) {
      for (std::size_t b = a + 1; b < agents.size(); ++b) {
        EXPECT_GE((agents[a].initial_state.head<3>() - agents[b].initial_state.head<3>()).norm(),
                  30.0)
            << n << ": " << a << ", " << b;
      }
    }
    const auto again = build_agents("scenarios/table7-" + n + ".yaml", {});
    const auto other = build_agents("scenarios/table7-" + n + ".yaml", {"seed=2"});
    bool differs = false;
    for (std::size_t a = 0; a < agents.size(); ++a) {
      EXPECT_EQ(agents[a].initial_state, again[a].initial_state);
      differs = differs || agents[a].initial_state != other[a].initial_state;
    }
    EXPECT_TRUE(differs) << "seed 2 gave the same starts as seed 1";
  }
}

TEST(FormationScenario, ErrorsNameTheKey) {
  const auto message = [](const std::vector<std::string>& sets) {
    try {
      build_agents("scenarios/paper-sim2.yaml", sets);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(message({"problem.formation.slots=[[-50, 50, 0]]"}),
              HasSubstr("has 1 slots for 4 wings"));
  EXPECT_THAT(message({"problem.formation={shape: arrow, spacing_m: 50}"}),
              HasSubstr("key 'problem.formation.shape': unknown formation shape 'arrow'"));
  EXPECT_THAT(message({"problem.random_start={count: 3, x_m: [-100, 0], y_m: [-100, 100]}"}),
              HasSubstr("give exactly one of 'vehicles' (a list) and 'random_start'"));
  EXPECT_THAT(message({"problem.vehicle_defaults.max_speed_mps=70"}),
              HasSubstr("starts at 80 m/s, outside its speed range"));
  EXPECT_THAT(message({"problem.vehicle_defaults.max_heading_rate_dps=-1"}),
              HasSubstr("key 'problem.vehicle_defaults.max_heading_rate_dps': must be > 0"));
  EXPECT_THAT(message({"problem.vehicles=[{start_m: [0, 0]}]"}),
              HasSubstr("key 'problem.vehicles[0].start_m': expected a list of 3 numbers, got 2"));
  EXPECT_THAT(message({"problem.vehicles[2].max_speed_mps=0"}),
              HasSubstr("key 'problem.vehicles[2].max_speed_mps': must be > 0 (got 0)"));
  EXPECT_THAT(message({"problem.vehicles[1].speed=3"}),
              HasSubstr("key 'problem.vehicles[1].speed': unknown key; valid keys here: name, "
                        "start_m, heading_deg, departure_s, expected_speed_mps, speed_mps"));
  EXPECT_THAT(message({"problem.collision_radius=5"}),
              HasSubstr("key 'problem.collision_radius': unknown key; valid keys here: "
                        "destination_m, collision_radius_m, collision, formation_threshold_m"));
  EXPECT_THAT(message({"problem.formation={shape: gable}"}),
              HasSubstr("key 'problem.formation': missing required key 'spacing_m'"));
  EXPECT_THAT(message({"problem.collision=hard"}),
              HasSubstr("key 'problem.collision': unknown collision handling 'hard'; valid: "
                        "penalty, constraint"));
  EXPECT_EQ(message({"problem.formation={shape: gable, spacing_m: 50}"}), "no error");
  const auto random_message = [](const std::string& set) {
    try {
      build_agents("scenarios/table7-5.yaml", {set});
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(random_message("problem.random_start.count=0"),
              HasSubstr("key 'problem.random_start.count': must be in [1, 100000] (got 0)"));
  EXPECT_THAT(random_message("problem.random_start.x_m=[0, -10]"),
              HasSubstr("key 'problem.random_start.x_m': expected [min, max] with min <= max"));
}

// Every key is declared once, nested and per-entry ones included, with its default.
TEST(FormationScenario, PluginListsEveryKeyOnceWithDefaultAndRange) {
  const auto keys = plugins::builtin_plugins().get("formation").keys();
  std::vector<std::string> names;
  for (const auto& key : keys) names.push_back(key.key);
  auto sorted = names;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end());
  const auto find = [&](const std::string& name) {
    for (const auto& key : keys) {
      if (key.key == name) return key;
    }
    ADD_FAILURE() << "no key " << name;
    return ScenarioKey{};
  };
  EXPECT_EQ(find("collision_radius_m").default_value, "5");
  EXPECT_EQ(find("collision_radius_m").valid, "> 0");
  EXPECT_EQ(find("vehicles[].max_speed_mps").default_value, "80");
  EXPECT_EQ(find("vehicle_defaults.max_heading_rate_dps").default_value, "36");
  EXPECT_EQ(find("vehicles[].start_m").default_value, "required");
  EXPECT_EQ(find("mission.exit_heading_tolerance_deg").valid, "in (0, 180]");
  EXPECT_EQ(find("mission.assembly").valid, "circle, line");
  EXPECT_EQ(find("assembly.orbit.altitude_m").default_value, "100");
  EXPECT_EQ(find("random_start.count").valid, "in [1, 100000]");
  EXPECT_EQ(find("random_start.h_m").default_value, "[60, 60]");
  EXPECT_EQ(find("assembly.lambda").valid, "adaptive, or a real in (0, pi)");
  // A mission's orbit takes its altitude from mission.altitude_m.
  EXPECT_EQ(std::find(names.begin(), names.end(), "mission.orbit.altitude_m"), names.end());
}

TEST(FormationScenario, GableShapeGivesTheSameSlotsAsTable6) {
  const auto listed = build_agents("scenarios/paper-sim2.yaml", {});
  const auto shaped = build_agents("scenarios/paper-sim2.yaml",
                                   {"problem.formation={shape: gable, spacing_m: 50}"});
  ASSERT_EQ(listed.size(), shaped.size());
  EXPECT_EQ(listed[0].role, "leader");
  EXPECT_EQ(listed[1].role, "wing");
  EXPECT_FALSE(listed[0].cost->contains("formation.slot_tracking"));
  EXPECT_DOUBLE_EQ(listed[1].cost->weight("formation.slot_tracking"), 100.0);  // alpha
  EXPECT_DOUBLE_EQ(listed[1].cost->weight("formation.collision"), 1e4);        // eta
}

RunOutcome run_sim2(const std::vector<std::string>& sets) {
  const Scenario scenario = load_scenario(testing::source_path("scenarios/paper-sim2.yaml"), sets);
  ScenarioRun run(scenario, plugins::builtin_plugins(), solvers::builtin_solvers(), 2);
  return run.run();
}

// The whole record, tick by tick and decision by decision, is the same on one thread
// as on two, for the paper's warm-started DE (population and plan carried over).
TEST(PaperSim2, TheSameSeedRecordsTheSameRunOnOneThreadAndOnTwo) {
  const std::vector<std::string> sets{"duration_s=3", "solver={name: pre-dmpc-de}", "seed=4"};
  const Scenario scenario = load_scenario(testing::source_path("scenarios/paper-sim2.yaml"), sets);
  const RunOutcome one =
      ScenarioRun(scenario, plugins::builtin_plugins(), solvers::builtin_solvers(), 1).run();
  const RunOutcome two =
      ScenarioRun(scenario, plugins::builtin_plugins(), solvers::builtin_solvers(), 2).run();
  ASSERT_EQ(one.record.tick_count(), 31);
  ASSERT_EQ(one.record.decisions.size(), 5u * 6u);
  EXPECT_TRUE(testing::same_run(one.record, two.record));
}

// Measured with DE, seeds 1-5: formed (summed wing error below 30 m and staying) at
// 10.9 s, closest pair about 69 m; the test allows up to 25 s and asserts D.
TEST(PaperSim2, DeBuildsTheFormationBefore25SecondsWithoutASeparationBelowD) {
  for (const std::string seed : {"1", "2", "3"}) {
    const RunOutcome outcome = run_sim2({"seed=" + seed});
    const double formed = testing::metric(outcome, "formation_time_s");
    EXPECT_FALSE(std::isnan(formed)) << "seed " << seed;
    EXPECT_LT(formed, 25.0) << "seed " << seed;
    EXPECT_EQ(testing::metric(outcome, "ticks_below_D"), 0.0) << "seed " << seed;
    EXPECT_GE(min_separation(outcome.record).min_distance_m, 5.0) << "seed " << seed;
    EXPECT_LT(testing::metric(outcome, "final_summed_error_m"), 30.0) << "seed " << seed;
    EXPECT_LT(testing::metric(outcome, "leader_heading_error_deg"), 2.0) << "seed " << seed;
  }
}

// Measured: nlopt:slsqp forms at 11.9 s, nlopt:lbfgs at 10.9 s, final errors ~1e-5 m,
// every solve converged; the closest pair stays at the 70.7 m of the start.
TEST(PaperSim2, NloptBackendsBuildTheFormationWithoutASeparationBelowD) {
  for (const std::string solver : {"nlopt:slsqp", "nlopt:lbfgs"}) {
    const RunOutcome outcome = run_sim2({"solver={name: " + solver + "}"});
    const double formed = testing::metric(outcome, "formation_time_s");
    EXPECT_FALSE(std::isnan(formed)) << solver;
    EXPECT_LT(formed, 15.0) << solver;
    EXPECT_EQ(testing::metric(outcome, "ticks_below_D"), 0.0) << solver;
    EXPECT_LT(testing::metric(outcome, "final_summed_error_m"), 1e-3) << solver;
    for (const auto& d : outcome.record.decisions) {
      ASSERT_TRUE(d.solve.has_value());
      EXPECT_EQ(d.solve->status, SolveStatus::converged) << solver << " at step " << d.step;
    }
  }
}

// Measured: ipopt forms at 10.9 s with a final error of 9e-6 m; 442 of 500 solves
// converge, 58 stop at the iteration cap with a usable plan (their optimum sits on the
// wings' speed limit, where the cost has a kink).
TEST(PaperSim2, IpoptBuildsTheFormationWithoutASeparationBelowD) {
  const RunOutcome outcome = run_sim2({"solver={name: ipopt, options: {max_iterations: 30}}"});
  EXPECT_LT(testing::metric(outcome, "formation_time_s"), 12.0);
  EXPECT_EQ(testing::metric(outcome, "ticks_below_D"), 0.0);
  EXPECT_LT(testing::metric(outcome, "final_summed_error_m"), 1e-3);
  int failed = 0;
  for (const auto& d : outcome.record.decisions) failed += d.fell_back ? 1 : 0;
  EXPECT_EQ(failed, 0);
}

// collision: constraint replaces the penalty with d >= 2D at every horizon step. On
// paper-sim2 the wings never come near each other (closest pair 70.7 m, as with the
// penalty), so these runs check that the constrained solves work and keep every plan
// feasible; measured: both form at 10.9 s (nlopt:slsqp 12.7 s), no solve infeasible.
// The constraints include the floor (formation.floor, 20 m; the fleet flies at 55-60 m).
// With it, ipopt's default warm start of the multipliers let 2 of 500 solves (uav4 and
// uav5 at step 14) end in Infeasible_Problem_Detected although no constraint is near;
// without the multiplier warm start none does, so that is what this test runs.
// One test a solver, so that ctest can run the two runs side by side (under the
// sanitizers each takes minutes).
class ConstrainedCollisionHandling : public ::testing::TestWithParam<const char*> {};

TEST_P(ConstrainedCollisionHandling, BuildsTheFormationWithoutASeparationBelowD) {
  const std::string solver = GetParam();
  const RunOutcome outcome = run_sim2({"solver=" + solver, "problem.collision=constraint"});
  EXPECT_LT(testing::metric(outcome, "formation_time_s"), 15.0);
  EXPECT_EQ(testing::metric(outcome, "ticks_below_D"), 0.0);
  EXPECT_LT(testing::metric(outcome, "final_summed_error_m"), 1e-3);
  for (const auto& d : outcome.record.decisions) {
    ASSERT_TRUE(d.solve.has_value());
    EXPECT_TRUE(d.solve->usable()) << "step " << d.step << ": " << d.solve->message;
    EXPECT_LE(d.solve->constraint_violation, 1e-3) << "step " << d.step;
  }
}

INSTANTIATE_TEST_SUITE_P(PaperSim2, ConstrainedCollisionHandling,
                         ::testing::Values("{name: nlopt:slsqp}",
                                           "{name: ipopt, options: {warm_start_multipliers: false}}"),
                         [](const ::testing::TestParamInfo<const char*>& param) {
                           return std::string(param.index == 0 ? "slsqp" : "ipopt");
                         });

// problem.leader_holds_altitude: on by default, off in the scenarios that reproduce the
// paper; the term sits on the leader only and holds its start altitude (or
// leader_altitude_m, or a mission's altitude_m).
TEST(FormationFloor, TheLeaderHoldsItsAltitudeUnlessTheScenarioReproducesThePaper) {
  Horizon horizon;
  for (const char* file : {"scenarios/paper-sim2.yaml", "scenarios/table7-5.yaml",
                           "scenarios/paper-sim3.yaml", "scenarios/crossing-wings.yaml"}) {
    for (const auto& agent : testing::agents_of(file, &horizon)) {
      EXPECT_FALSE(agent.cost->contains("formation.altitude_hold")) << file << " " << agent.name;
    }
  }
  // What a new scenario gets: the shipped one without its `false`.
  const auto held = testing::agents_of("scenarios/paper-sim2.yaml", &horizon,
                                       {"problem.leader_holds_altitude=true"});
  ASSERT_TRUE(held[0].cost->contains("formation.altitude_hold"));
  EXPECT_EQ(held[0].cost->weight("formation.altitude_hold"), 1.0);
  for (std::size_t w = 1; w < held.size(); ++w) {
    EXPECT_FALSE(held[w].cost->contains("formation.altitude_hold")) << held[w].name;
  }
  // The term alone on a level leader at 60 m: zero; 3 m higher at every step: 9 per step.
  const auto value_at = [&](const std::vector<AgentSetup>& agents, double climb_m) {
    auto single = std::make_shared<Cost>(*agents[0].cost);
    for (const auto& name : single->names())
      single->set_enabled(name, name == "formation.altitude_hold");
    Eigen::VectorXd start = agents[0].initial_state;
    start[FixedWing::h] += climb_m;
    const MpcProblem problem(0, 0.0, agents[0].dynamics, horizon, start, single, {});
    return problem.evaluate(Eigen::VectorXd::Zero(problem.dimension()));
  };
  EXPECT_NEAR(value_at(held, 0.0), 0.0, 1e-9);
  EXPECT_NEAR(value_at(held, 3.0), 9.0 * horizon.steps, 1e-9);
  const auto at_80 =
      testing::agents_of("scenarios/paper-sim2.yaml", &horizon,
                         {"problem.leader_holds_altitude=true", "problem.leader_altitude_m=80"});
  EXPECT_NEAR(value_at(at_80, 0.0), 400.0 * horizon.steps, 1e-9);
  // A mission holds the altitude it hands over at: its orbit's 100 m.
  const auto mission = testing::agents_of("scenarios/paper-sim3.yaml", &horizon,
                                          {"problem.leader_holds_altitude=true"});
  EXPECT_NEAR(value_at(mission, 100.0), 0.0, 1e-9);
}

std::string floor_error(const std::string& file, const std::vector<std::string>& sets) {
  Horizon horizon;
  try {
    testing::agents_of(file, &horizon, sets);
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

TEST(FormationFloor, ErrorsNameTheKeyAndTheFloor) {
  EXPECT_THAT(
      floor_error("scenarios/paper-sim2.yaml", {"problem.min_altitude_m=70"}),
      HasSubstr("key 'problem.vehicles[0].start_m': vehicle 'uav1' starts airborne at h = 60 m, "
                "below the floor; lower problem.min_altitude_m (70 m) or fly higher"));
  EXPECT_THAT(floor_error("scenarios/table7-5.yaml", {"problem.min_altitude_m=58"}),
              HasSubstr("key 'problem.random_start.h_m': wings may start at h = 55 m"));
  EXPECT_THAT(floor_error("scenarios/paper-sim3.yaml", {"problem.min_altitude_m=120"}),
              HasSubstr("key 'problem.mission.altitude_m': the mission hands over to DMPC at "
                        "100 m altitude, below the floor once airborne"));
  EXPECT_THAT(floor_error("scenarios/paper-sim2.yaml", {"problem.leader_altitude_m=80"}),
              HasSubstr("key 'problem.leader_altitude_m': applies only when the leader holds its "
                        "altitude (leader_holds_altitude: true)"));
  EXPECT_THAT(floor_error("scenarios/paper-sim2.yaml",
                          {"problem.leader_holds_altitude=true", "problem.leader_altitude_m=10"}),
              HasSubstr("the leader would hold 10 m, below problem.min_altitude_m (20 m)"));
  EXPECT_THAT(floor_error("scenarios/paper-sim2.yaml", {"problem.min_altitude_m=-1"}),
              HasSubstr("min_altitude_m"));
  EXPECT_THAT(
      floor_error("scenarios/fig2-fixed-vs-adaptive.yaml", {"problem.leader_holds_altitude=false"}),
      HasSubstr("'leader_holds_altitude' does not apply with 'assembly'"));
}

// lowest_airborne_*: a vehicle counts from its first tick at or above min_altitude_m. A
// synthetic record of three vehicles: the leader level at 60 m; uav2 sinks to 12 m at
// t = 2 s (below the 20 m floor at t = 2 and 3 s); uav3 starts on the ground and climbs
// through 20 m at t = 3 s, so its 0 to 10 m before that never count.
TEST(FormationFloor, TheLowestAirborneAltitudeCountsEachVehicleOnceItIsAboveTheFloor) {
  const Scenario scenario = load_scenario(testing::source_path("scenarios/paper-sim2.yaml"),
                                          {"problem.vehicles=[{start_m: [0, 0, 60]}, {start_m: "
                                           "[-100, 100, 60]}, {start_m: [-100, -100, 60]}]",
                                           "problem.formation={shape: gable, spacing_m: 50}"});
  const PluginContext context{scenario.horizon, scenario.duration_s, scenario.seed};
  const auto instance =
      plugins::builtin_plugins().get("formation").build(*scenario.problem, context);
  const std::vector<std::vector<double>> heights{
      {60, 60, 60, 60, 60}, {60, 30, 12, 18, 25}, {0, 5, 10, 22, 21}};
  RunRecord record;
  for (int a = 0; a < 3; ++a) {
    record.agents.push_back({a, "uav" + std::to_string(a + 1), a ? "wing" : "leader", {}, {}});
    record.states.emplace_back();
    record.positions_m.emplace_back();
    for (int t = 0; t < 5; ++t) {
      const Eigen::Vector3d p(80.0 * t, 100.0 * a, heights[a][t]);
      record.positions_m.back().push_back(p);
      record.states.back().push_back(state(p.x(), p.y(), p.z(), 80.0, 0.0, 0.0));
    }
  }
  for (int t = 0; t < 5; ++t) record.times_s.push_back(t);
  const auto metrics = instance->metrics(record);
  const auto value = [&](const std::string& name) {
    for (const auto& m : metrics)
      if (m.name == name) return m.value;
    ADD_FAILURE() << "no metric " << name;
    return std::nan("");
  };
  EXPECT_EQ(value("lowest_airborne_altitude_m"), 12.0);
  EXPECT_EQ(value("lowest_airborne_time_s"), 2.0);
  EXPECT_EQ(value("lowest_airborne_agent"), 1.0);
  EXPECT_EQ(value("ticks_below_floor"), 2.0);  // t = 2, 3 s; uav3's early ticks do not count
  // With the floor at 50 m uav3 never becomes airborne; uav2 is below from t = 1 s.
  const Scenario high = load_scenario(
      testing::source_path("scenarios/paper-sim2.yaml"),
      {"problem.vehicles=[{start_m: [0, 0, 60]}, {start_m: "
       "[-100, 100, 60]}, {start_m: [-100, -100, 60]}]",
       "problem.formation={shape: gable, spacing_m: 50}", "problem.min_altitude_m=50"});
  const auto at_50 = plugins::builtin_plugins().get("formation").build(*high.problem, context);
  for (const auto& m : at_50->metrics(record)) {
    if (m.name == "ticks_below_floor") {
      EXPECT_EQ(m.value, 4.0);
    }
    if (m.name == "lowest_airborne_altitude_m") {
      EXPECT_EQ(m.value, 12.0);
    }
  }
}

// On a known run: paper-sim2 (de, seed 1) flies at 55 to 60 m; measured, its lowest
// airborne altitude is 55.21 m, uav4 at t = 42.9 s, and no tick below the 20 m floor.
TEST(FormationFloor, PaperSim2ReportsItsLowestAirborneAltitude) {
  const RunOutcome outcome = run_sim2({});
  EXPECT_NEAR(testing::metric(outcome, "lowest_airborne_altitude_m"), 55.2083, 1e-3);
  EXPECT_NEAR(testing::metric(outcome, "lowest_airborne_time_s"), 42.9, 1e-9);
  EXPECT_EQ(testing::metric(outcome, "lowest_airborne_agent"), 3.0);
  EXPECT_EQ(testing::metric(outcome, "ticks_below_floor"), 0.0);
}

TEST(FormationPlugin, CollisionHandlingIsPenaltyOrConstraint) {
  Horizon horizon;
  const auto penalty = testing::agents_of("scenarios/paper-sim2.yaml", &horizon);
  EXPECT_TRUE(penalty[1].cost->contains("formation.collision"));
  EXPECT_TRUE(penalty[1].constraints.empty());
  const auto constrained =
      testing::agents_of("scenarios/paper-sim2.yaml", &horizon, {"problem.collision=constraint"});
  for (const auto& agent : constrained) {
    EXPECT_FALSE(agent.cost->contains("formation.collision")) << agent.name;
    ASSERT_EQ(agent.constraints.size(), 2u) << agent.name;
    EXPECT_EQ(agent.constraints[0]->name(), "formation.separation");
    // The ground is an obstacle too: h >= min_altitude_m (20 m by default) at q = 1 .. N.
    const auto* floor = dynamic_cast<const FloorConstraint*>(agent.constraints[1].get());
    ASSERT_NE(floor, nullptr) << agent.name;
    EXPECT_EQ(floor->name(), "formation.floor");
    EXPECT_EQ(floor->floor_m(), 20.0);
    EXPECT_EQ(floor->vertical(), FixedWing::h);
    EXPECT_EQ(floor->count(horizon, {}), horizon.steps);
  }
  const auto higher =
      testing::agents_of("scenarios/paper-sim2.yaml", &horizon,
                         {"problem.collision=constraint", "problem.min_altitude_m=45"});
  EXPECT_EQ(dynamic_cast<const FloorConstraint&>(*higher[3].constraints[1]).floor_m(), 45.0);
  try {
    testing::agents_of("scenarios/paper-sim2.yaml", &horizon, {"problem.collision=hard"});
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("paper-sim2.yaml"));
    EXPECT_THAT(error.what(), HasSubstr("collision"));
    EXPECT_THAT(error.what(), HasSubstr("unknown collision handling 'hard'; valid: penalty, "
                                        "constraint"));
  }
}

// Every wing's slot terms as paper-sim2 builds them, against a leader prediction that
// turns 20 degrees a step: each step's slot is the leader's position there plus its
// offset (Table 6) turned by the leader's heading there, computed here by hand.
TEST(FormationPlugin, WingSlotTermsTurnWithTheLeaderAcrossTheHorizon) {
  Horizon horizon;
  const auto agents = testing::agents_of("scenarios/paper-sim2.yaml", &horizon);
  ASSERT_EQ(agents.size(), 5u);
  const int n = horizon.steps;
  ASSERT_GE(n, 2);
  const Eigen::Vector2d table6[] = {{-50, 50}, {-50, -50}, {-100, 100}, {-100, -100}};
  for (int w = 1; w <= 4; ++w) {
    SCOPED_TRACE("wing " + std::to_string(w));
    auto neighbours = testing::neighbours_of(agents, w, horizon);
    ASSERT_EQ(neighbours[0].agent_id, 0);
    NeighbourPrediction& leader = neighbours[0];
    for (int q = 0; q <= n; ++q) leader.states(FixedWing::heading, q) = 0.3 + 20.0 * kDeg * q;
    const Eigen::MatrixXd controls = agents[w].dynamics->neutral_control().replicate(1, n);
    const Prediction own = rollout(*agents[w].dynamics, agents[w].initial_state,
                                   ControlSequence(controls), horizon.dt_s, 0.0);
    const auto slot = [&](int q) {
      const double chi = leader.states(FixedWing::heading, q);
      const Eigen::Vector2d l = table6[w - 1];
      return Eigen::Vector3d(
          leader.positions_m(0, q) + std::cos(chi) * l.x() - std::sin(chi) * l.y(),
          leader.positions_m(1, q) + std::sin(chi) * l.x() + std::cos(chi) * l.y(),
          leader.positions_m(2, q));
    };
    double tracking = 0.0;
    for (int q = 0; q < n; ++q) tracking += (own.states.col(q).head<3>() - slot(q)).squaredNorm();
    const double terminal = (own.states.col(n).head<3>() - slot(n)).squaredNorm();

    const Eigen::Ref<const Eigen::MatrixXd> states_view(own.states);
    const Eigen::Ref<const Eigen::MatrixXd> controls_view(controls);
    const CostContext context{w,           0.0,           horizon,   *agents[w].dynamics,
                              states_view, controls_view, neighbours};
    const auto& cost = *agents[w].cost;
    int checked = 0;
    for (const auto& [name, value] : cost.breakdown(context)) {
      const double weight = cost.weight(name);
      if (name == "formation.slot_tracking") {
        EXPECT_NEAR(value, weight * tracking, 1e-9 * weight * tracking);
        ++checked;
      } else if (name == "formation.terminal") {
        EXPECT_NEAR(value, weight * terminal, 1e-9 * weight * terminal);
        ++checked;
      }
    }
    EXPECT_EQ(checked, 2);
    EXPECT_GT(cost.weight("formation.slot_tracking"), 0.0);
    EXPECT_GT(cost.weight("formation.terminal"), 0.0);
  }
}

// crossing-wings is paper-sim2 with the wings' slots mirrored: the same vehicles and
// starts, every slot on the other side of the leader.
TEST(FormationPlugin, CrossingWingsStartsAsPaperSim2AndTakesBothCollisionForms) {
  Horizon horizon;
  const auto sim2 = testing::agents_of("scenarios/paper-sim2.yaml", &horizon);
  const auto crossing = testing::agents_of("scenarios/crossing-wings.yaml", &horizon);
  ASSERT_EQ(crossing.size(), sim2.size());
  for (std::size_t i = 0; i < sim2.size(); ++i) {
    EXPECT_EQ(crossing[i].initial_state, sim2[i].initial_state) << crossing[i].name;
  }
  const auto constrained = testing::agents_of("scenarios/crossing-wings.yaml", &horizon,
                                              {"problem.collision=constraint"});
  EXPECT_EQ(constrained[1].constraints.size(), 2u);
}

TEST(FormationPlugin, ASolverThatCannotTakeConstraintsIsRefusedBeforeTheRun) {
  try {
    run_sim2({"problem.collision=constraint", "solver={name: nlopt:lbfgs}"});
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("paper-sim2.yaml"));
    EXPECT_THAT(error.what(), HasSubstr("key 'solver'"));
    EXPECT_THAT(error.what(), HasSubstr("solver 'nlopt:lbfgs' cannot take constraints"));
    EXPECT_THAT(error.what(), HasSubstr("formation.separation"));
    EXPECT_THAT(error.what(), HasSubstr("nlopt:slsqp"));
    EXPECT_THAT(error.what(), HasSubstr("ipopt"));
  }
}

TEST(PaperSim2, RunDirectoryHoldsTheFormationMetrics) {
  const RunOutcome outcome = run_sim2({"duration_s=5"});
  testing::TempDir dir;
  write_run_directory(dir / "run", outcome, "test");
  const auto table = testing::read_csv(dir / "run" / "metrics.csv");
  ASSERT_EQ(table.header.size(), 8u);
  EXPECT_EQ(table.header[1], "summed_error_m");
  EXPECT_EQ(table.header[4], "error_m.uav2");
  ASSERT_EQ(table.rows.size(), 51u);
  EXPECT_NEAR(std::stod(table.rows[0][1]), 2 * std::sqrt(5000.0) + 2 * std::sqrt(20000.0), 1e-9);
  const std::string summary = testing::read_text(dir / "run" / "summary.json");
  EXPECT_THAT(summary, HasSubstr("\"path_length_m.uav5\""));
  EXPECT_THAT(summary, HasSubstr("\"formation_time_s\""));
}

// --- Losing the leader (docs/formation.md) ---

// The events a run recorded for `agent`, in order.
std::vector<std::string> events_of(const RunRecord& record, int agent) {
  std::vector<std::string> out;
  for (const DecisionRecord& d : record.decisions) {
    if (d.agent_id != agent) continue;
    out.insert(out.end(), d.events.begin(), d.events.end());
  }
  return out;
}

// Every vehicle of a paper-sim2 fleet in its controller as the plugin builds it.
std::vector<std::unique_ptr<Controller>> sim2_controllers(std::vector<AgentSetup>& agents,
                                                          Horizon& horizon) {
  agents = testing::agents_of("scenarios/paper-sim2.yaml", &horizon);
  std::vector<std::unique_ptr<Controller>> out;
  for (AgentSetup& agent : agents) {
    auto mpc = std::make_unique<MpcController>(agent.dynamics, horizon, agent.cost,
                                               solvers::builtin_solvers().make("de"));
    EXPECT_TRUE(agent.controller) << agent.name << " flies inside a takeover controller";
    out.push_back(agent.controller(std::move(mpc)));
  }
  return out;
}

// The rule, decision by decision, from uav4's seat (agent 3) at step 20 (t = 10 s, dt
// 0.5 s): the heartbeat is the largest mode heard; uav1 is lost once it is more than
// 4 rounds (2 s) old, and then the lowest-id wing heard within 2 s leads.
TEST(LeaderTakeover, FollowsTheLowestIdWingStillHeardOnceTheLeadersHeartbeatIsOld) {
  std::vector<AgentSetup> agents;
  Horizon horizon;
  auto controllers = sim2_controllers(agents, horizon);
  ASSERT_EQ(controllers.size(), 5u);
  EXPECT_EQ(controllers[3]->name(), "mpc");
  EXPECT_TRUE(controllers[3]->proposes_plans());
  EXPECT_EQ(controllers[0]->initial_broadcast(agents[0].initial_state, 0.0).mode, 1);
  EXPECT_EQ(controllers[3]->initial_broadcast(agents[3].initial_state, 0.0).mode, 0);

  const auto decide = [&](long long heartbeat, const std::vector<double>& ages_s) {
    ControlInput input;
    input.agent_id = 3;
    input.step = 20;
    input.time_s = 10.0;
    input.state = agents[3].initial_state;
    input.neighbours = testing::neighbours_of(agents, 3, horizon);
    for (std::size_t k = 0; k < input.neighbours.size(); ++k) {
      NeighbourPrediction& n = input.neighbours[k];
      n.age_s = ages_s[k];
      n.mode = n.agent_id == 0 ? static_cast<int>(heartbeat) : 0;
    }
    input.heard = testing::words_of(input.neighbours);
    return controllers[3]->decide(input);
  };
  // Heard fresh (stamp = step + 1): no change, and the wing relays the heartbeat.
  ControlDecision d = decide(21, {0.4, 0.4, 0.4, 0.4});
  EXPECT_TRUE(d.events.empty());
  EXPECT_EQ(d.broadcast.mode, 21);
  // 4 rounds old is the timeout itself: not lost yet.
  d = decide(17, {2.4, 0.4, 0.4, 0.4});
  EXPECT_TRUE(d.events.empty()) << ::testing::PrintToString(d.events);
  // 5 rounds: lost; uav2 (heard 0.4 s ago) leads.
  d = decide(16, {2.9, 0.4, 0.4, 0.4});
  EXPECT_THAT(d.events, ::testing::ElementsAre("leader_takeover: uav2 leads"));
  // uav2 silent for 5 rounds too: uav3 leads, then uav2 is heard again and leads again.
  d = decide(16, {2.9, 2.9, 0.4, 0.4});
  EXPECT_THAT(d.events, ::testing::ElementsAre("leader_takeover: uav3 leads"));
  d = decide(16, {2.9, 0.4, 0.4, 0.4});
  EXPECT_THAT(d.events, ::testing::ElementsAre("leader_takeover: uav2 leads"));
  // Every lower-id vehicle silent: uav4 leads itself; uav5 (higher) does not count.
  d = decide(16, {2.9, 2.9, 2.9, 0.4});
  EXPECT_THAT(d.events, ::testing::ElementsAre("leader_takeover: uav4 leads"));
  // A fresh heartbeat, relayed or direct, gives the lead back to uav1; its own
  // broadcast is then 3 rounds old, within the timeout: no unheard event.
  d = decide(21, {1.9, 0.4, 0.4, 0.4});
  EXPECT_THAT(d.events, ::testing::ElementsAre("leader_takeover: uav1 leads"));
  // uav1 itself 5 rounds silent while others relay its heartbeat: no takeover; the wing
  // flies on its last prediction and says so, once.
  d = decide(21, {2.9, 0.4, 0.4, 0.4});
  EXPECT_THAT(d.events, ::testing::ElementsAre("leader_unheard: uav1"));
  d = decide(21, {3.4, 0.4, 0.4, 0.4});
  EXPECT_TRUE(d.events.empty());
  d = decide(21, {0.4, 0.4, 0.4, 0.4});
  EXPECT_THAT(d.events, ::testing::ElementsAre("leader_heard: uav1"));
  // uav5 never heard of uav1 (no broadcast of it, no heartbeat relayed): no takeover and
  // no unheard event however old the rest is; it keeps uav1 as its leader, with no slot.
  ControlInput input;
  input.agent_id = 4;
  input.step = 20;
  input.time_s = 10.0;
  input.state = agents[4].initial_state;
  for (NeighbourPrediction& n : testing::neighbours_of(agents, 4, horizon)) {
    n.age_s = 2.9;
    if (n.agent_id != 0) input.neighbours.push_back(std::move(n));
  }
  input.heard = testing::words_of(input.neighbours);
  d = controllers[4]->decide(input);
  EXPECT_TRUE(d.events.empty()) << ::testing::PrintToString(d.events);
  EXPECT_EQ(d.broadcast.mode, 0);
}

// paper-sim2 with the leader lost at 10 s: every vehicle names uav2 once, 2.5 s later
// (2 s = 4 rounds after its last broadcast at 9.5 s; 2 s with safety: verified, whose
// committed plans carry the word a round later), and the wings form around it with their
// slots moved to it (s_w - s_uav2). Measured (de, seed 1): summed error around uav2 at
// 50 s 1.55 m (none), formed by 11.1 s. With safety: verified the wings keep clear of
// the tube around the lost leader's last heard plan (one revision wide, 414 m far out:
// it may have adopted a plan it never broadcast) and do not form again in the run
// (268.7 m summed error at 50 s); docs/formation.md has the figures.
TEST(LeaderTakeover, PaperSim2FormsAgainAroundUav2AfterTheLeaderIsLost) {
  for (const std::string safety : {"none", "verified"}) {
    SCOPED_TRACE("safety " + safety);
    const RunOutcome outcome = run_sim2({"faults={leader_loss_s: 10}", "safety=" + safety});
    EXPECT_EQ(testing::metric(outcome, "takeover_leader"), 1.0);
    EXPECT_NEAR(testing::metric(outcome, "takeover_time_s"), safety == "none" ? 12.5 : 12.0, 1e-9);
    if (safety == "none") {
      EXPECT_LT(testing::metric(outcome, "final_summed_error_after_takeover_m"), 10.0);
      EXPECT_LT(testing::metric(outcome, "final_max_wing_error_after_takeover_m"), 5.0);
      EXPECT_LT(testing::metric(outcome, "formation_time_after_takeover_s"), 25.0);
    }
    EXPECT_EQ(testing::metric(outcome, "ticks_below_D"), 0.0);
    for (int a = 1; a < 5; ++a) {
      const auto events = events_of(outcome.record, a);
      EXPECT_EQ(std::count(events.begin(), events.end(), "leader_takeover: uav2 leads"), 1)
          << outcome.record.agents[a].name;
    }
    EXPECT_TRUE(outcome.warnings.empty()) << ::testing::PrintToString(outcome.warnings);
  }
}

// Without faults nothing changes hands and nothing is warned of.
TEST(LeaderTakeover, AFaultFreeRunHasNoTakeoverAndNoWarning) {
  const RunOutcome outcome = run_sim2({"duration_s=15"});
  for (int a = 0; a < 5; ++a) EXPECT_TRUE(events_of(outcome.record, a).empty());
  EXPECT_TRUE(outcome.warnings.empty());
  for (const Metric& m : outcome.metrics) EXPECT_NE(m.name, "takeover_leader");
}

// The silent failure: with a 120 m range uav4 and uav5 never hear uav1 (141 m
// and more from their neighbours, 283 m from it at the start) and fly for the
// destination at V_0; measured (de, seed 1) they end 116.1 m and 146.8 m from their
// slots, and the summary says so. uav2 and uav3 close in on uav1 and hear it.
TEST(LeaderTakeover, WarnsOfWingsThatNeverHeardTheLeader) {
  const RunOutcome outcome = run_sim2({"network={type: range, range_m: 120}"});
  ASSERT_EQ(outcome.warnings.size(), 2u) << ::testing::PrintToString(outcome.warnings);
  EXPECT_THAT(outcome.warnings[0],
              HasSubstr("wing 'uav4' never heard the leader 'uav1' (no broadcast of it reached "
                        "uav4: out of range, or lost): it had no slot to fly to, flew for the "
                        "destination at its expected speed, and ended 116."));
  EXPECT_THAT(outcome.warnings[1], HasSubstr("wing 'uav5' never heard the leader 'uav1'"));
  EXPECT_FALSE(outcome.record.heard(3, 0));
  EXPECT_TRUE(outcome.record.heard(1, 0));
}

TEST(LeaderTakeover, ATimeoutShorterThanADmpcPeriodIsRefused) {
  try {
    run_sim2({"problem.leader_timeout_s=0.2"});
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("paper-sim2.yaml"));
    EXPECT_THAT(error.what(), HasSubstr("leader_timeout_s"));
    EXPECT_THAT(error.what(), HasSubstr("is 0.2 s, shorter than one DMPC period (horizon.dt_s = "
                                        "0.5 s)"));
  }
}

}  // namespace
}  // namespace skein::formation
