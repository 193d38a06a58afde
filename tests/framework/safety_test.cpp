#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "../../framework/src/message_board.hpp"
#include "../../framework/src/verified_plans.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/loop/committed_plan.hpp"
#include "skein/framework/loop/dmpc_loop.hpp"
#include "skein/framework/loop/safety.hpp"
#include "skein/framework/random.hpp"
#include "test_model.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;
using testing::PlanarDoubleIntegrator;

constexpr double kBase = 0.1;

Eigen::VectorXd robot(double x, double y, double vx, double vy) {
  return Eigen::Vector4d(x, y, vx, vy);
}

TEST(CommittedPlan, FliesThePlanThenStopsAndRests) {
  const auto dynamics = std::make_shared<const PlanarDoubleIntegrator>(1.0, 10.0);
  // Two steps of five ticks (1 s) accelerating east at 1 m/s^2, then the stop.
  const Eigen::VectorXd plan = Eigen::Vector4d(1.0, 0.0, 1.0, 0.0);
  const auto p = CommittedPlan::build(dynamics, robot(0, 0, 2, 0), 7, plan, 5, kBase);
  EXPECT_EQ(p.start_tick(), 7);
  // 3 m/s after the plan; braking at 1 m/s^2 takes 30 ticks.
  EXPECT_EQ(p.settled_tick(), 7 + 10 + 30);
  EXPECT_EQ(*p.control_at(7), Eigen::Vector2d(1.0, 0.0));
  EXPECT_EQ(*p.control_at(16), Eigen::Vector2d(1.0, 0.0));
  EXPECT_NEAR((*p.control_at(17))[0], -1.0, 1e-12);
  EXPECT_FALSE(p.control_at(p.settled_tick()).has_value());
  EXPECT_EQ(p.position_at(p.settled_tick() + 1000), p.position_at(p.settled_tick()));
  // Flying control_at with the dynamics' own step gives the planned positions, bit for bit.
  Eigen::VectorXd state = robot(0, 0, 2, 0);
  Eigen::VectorXd next(4);
  for (int tick = 7; tick < p.settled_tick(); ++tick) {
    ASSERT_EQ(dynamics->position_m(state), p.position_at(tick)) << "tick " << tick;
    dynamics->step(state, *p.control_at(tick), kBase, next);
    state = next;
  }
  EXPECT_EQ(dynamics->position_m(state), p.position_at(p.settled_tick()));
  EXPECT_TRUE(dynamics->holding_pattern(state, kBase).has_value());
  // 2.5 m/s on average over the plan's 1 s, then 4.5 m to stop from 3 m/s: 7 m.
  EXPECT_NEAR(p.position_at(p.settled_tick()).x(), 2.5 + 4.5, 1e-9);
}

TEST(CommittedPlan, GivesTheKeptPlanAsAControllerSeesIt) {
  const auto dynamics = std::make_shared<const PlanarDoubleIntegrator>(1.0, 10.0);
  const Eigen::VectorXd plan = Eigen::Vector4d(1.0, 0.5, -1.0, 0.25);
  const auto p = CommittedPlan::build(dynamics, robot(0, 0, 0, 0), 0, plan, 5, kBase);
  // One step later: the plan's second control, then the stop's first.
  const Eigen::VectorXd kept = p.plan_from(5, 2, 5);
  EXPECT_EQ(kept.head<2>(), Eigen::Vector2d(-1.0, 0.25));
  EXPECT_EQ(kept.tail<2>(), *p.control_at(10));
}

// A model without a stop (the default): the scheme cannot verify its future.
class Drifter final : public Dynamics {
 public:
  int state_dim() const override { return 1; }
  int control_dim() const override { return 1; }
  std::vector<std::string> state_names() const override { return {"x_m"}; }
  std::vector<std::string> control_names() const override { return {"v_mps"}; }
  Eigen::VectorXd control_lower() const override { return Eigen::VectorXd::Constant(1, -1.0); }
  Eigen::VectorXd control_upper() const override { return Eigen::VectorXd::Constant(1, 1.0); }
  void step(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& u,
            double dt_s, Eigen::Ref<Eigen::VectorXd> next) const override {
    next[0] = x[0] + (1.0 + u[0]) * dt_s;
  }
  Eigen::Vector3d position_m(const Eigen::Ref<const Eigen::VectorXd>& x) const override {
    return {x[0], 0.0, 0.0};
  }
};

TEST(CommittedPlan, RefusesDynamicsThatCannotStop) {
  try {
    CommittedPlan::build(std::make_shared<const Drifter>(), Eigen::VectorXd::Zero(1), 0, {}, 1, kBase);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("no tail to end a plan in"));
  }
}

TEST(SafetyCheck, CatchesACrossingBetweenTicks) {
  const auto dynamics = std::make_shared<const PlanarDoubleIntegrator>(1.0, 100.0);
  // Head on at 50 m/s each, 5 m apart along y, offset so that they pass within a tick:
  // at every tick they are farther than 5 m apart, between two ticks they meet.
  const auto a = CommittedPlan::build(dynamics, robot(-7.5, 0, 50, 0), 0, {}, 1, kBase);
  const auto b = CommittedPlan::build(dynamics, robot(7.5, 0.5, -50, 0), 0, {}, 1, kBase);
  const auto c = first_conflict(a, b, 0, 5.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_LT(c->distance_m, 1.0);
  // Parallel, 6 m apart: never closer than 6 m.
  const auto d = CommittedPlan::build(dynamics, robot(0, 6, 50, 0), 0, {}, 1, kBase);
  const auto e = CommittedPlan::build(dynamics, robot(0, 0, 50, 0), 0, {}, 1, kBase);
  EXPECT_FALSE(first_conflict(d, e, 0, 5.0).has_value());
  EXPECT_TRUE(first_conflict(d, e, 0, 6.5).has_value());
}

// A double integrator flies a parabola between ticks, up to A dt^2 / 8 off the chord
// (ReachBound::chord_deviation_m): the check widens D by both models' deviations there.
TEST(SafetyCheck, WidensDBetweenTicksByEachModelsDeviationFromTheChord) {
  const auto dynamics = std::make_shared<const PlanarDoubleIntegrator>(1.0, 100.0);
  const double off_m = dynamics->reach_bound()->chord_deviation_m(kBase);
  EXPECT_NEAR(off_m, std::sqrt(2.0) * kBase * kBase / 8.0, 1e-15);
  const auto still = CommittedPlan::build(dynamics, robot(0, 0, 0, 0), 0, {}, 1, kBase);
  EXPECT_EQ(still.chord_deviation_m(), off_m);
  // Braking along a line that passes the robot at rest 5.002 m and then 5.004 m away:
  // each chord is that far, each path within off_m of it.
  const auto near = CommittedPlan::build(dynamics, robot(-7.53, 5.002, 50, 0), 0, {}, 1, kBase);
  const auto c = first_conflict(still, near, 0, 5.0);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->distance_m, 5.002 - 2.0 * off_m, 1e-9);
  const auto far = CommittedPlan::build(dynamics, robot(-7.53, 5.004, 50, 0), 0, {}, 1, kBase);
  EXPECT_FALSE(first_conflict(still, far, 0, 5.0).has_value());
  // Paths between ticks meet their ends exactly: for a random step, the parabola's
  // farthest point from its chord is within the bound.
  Random random(3);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector4d from(0, 0, random.uniform(-50, 50), random.uniform(-50, 50));
    const Eigen::Vector2d accel(random.uniform(-1, 1), random.uniform(-1, 1));
    const Eigen::Vector2d end = from.tail<2>() * kBase + 0.5 * accel * kBase * kBase;
    for (int k = 1; k < 10; ++k) {
      const double t = kBase * k / 10.0;
      const Eigen::Vector2d on_path = from.tail<2>() * t + 0.5 * accel * t * t;
      ASSERT_LE((on_path - end * (t / kBase)).norm(), off_m + 1e-15);
    }
  }
  EXPECT_EQ((ReachBound{90.0, 66.0, /*steps_on_chords=*/true}).chord_deviation_m(kBase), 0.0);
}

TEST(RevisionTube, CountsEachRevisionSinceThePlanWasHeardOnce) {
  const ReachBound reach{10.0, 2.0};
  // Heard after tick 7, deciding every 5 ticks, checked through tick 20: revisions at
  // ticks 10, 15 and 20.
  const RevisionTube tube(reach, 3.0, kBase, 7, 20, 5);
  EXPECT_EQ(tube.revisions(), 3);
  EXPECT_DOUBLE_EQ(tube.widest_m(), 9.0);
  EXPECT_DOUBLE_EQ(tube.radius_m(9), 0.0) << "before the first revision";
  EXPECT_DOUBLE_EQ(tube.radius_m(10), 0.0) << "a revision leaves from where the plan is";
  // At tick 14 only the revision of tick 10 can have moved the plan: 2 * 0.4^2 m.
  EXPECT_NEAR(tube.radius_m(14), 2.0 * 0.4 * 0.4, 1e-12);
  // At tick 30: tick 10's is 2 s old (8 m, held to 3), tick 15's 1.5 s (4.5, held to 3),
  // tick 20's 1 s (2 m).
  EXPECT_NEAR(tube.radius_m(30), 3.0 + 3.0 + 2.0, 1e-12);
  // Widest once tick 20's revision may have moved 3 m: sqrt(3 / 2) s later, 13 ticks.
  EXPECT_EQ(tube.widest_from_tick(), 33);
  EXPECT_DOUBLE_EQ(tube.radius_m(33), 9.0);
  EXPECT_DOUBLE_EQ(tube.radius_m(1000), 9.0);
  // Never heard (the plan at the start) and checked through tick 0: the revision at 0.
  EXPECT_EQ(RevisionTube(reach, 3.0, kBase, -1, 0, 5).revisions(), 1);
  EXPECT_EQ(RevisionTube(reach, 3.0, kBase, -1, -1, 5).revisions(), 0);
  EXPECT_EQ(RevisionTube(reach, 3.0, kBase, 9, 9, 5).revisions(), 0);
}

// The lemma the scheme rests on (docs/reliability.md): an agent that adopts only
// bounded revisions flies, after any number of them, within the tube around any
// earlier plan of it, counted from that plan's time. Random revisions of a double
// integrator, many seeds.
TEST(RevisionTube, HoldsThePlanAfterAnyBoundedRevisions) {
  const auto dynamics = std::make_shared<const PlanarDoubleIntegrator>(2.0, 6.0);
  const ReachBound reach = *dynamics->reach_bound();
  constexpr int period = 5;  // ticks per decision
  constexpr double revision = 2.0;
  int adopted = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    Random random(seed);
    Eigen::VectorXd state = robot(0, 0, random.uniform(-3, 3), random.uniform(-3, 3));
    auto heard = CommittedPlan::build(dynamics, state, 0, {}, period, kBase);
    CommittedPlan committed = heard;
    int heard_after = -1;
    for (int tick = 0; tick <= 200; ++tick) {
      if (tick % period == 0) {
        // The committed plan's next four steps, each control moved at random (at times to
        // the box's corners); adopted only if a bounded revision.
        Eigen::VectorXd plan = committed.plan_from(tick, 4, period);
        const double spread = random.uniform() < 0.3 ? 4.0 : 0.5;
        for (Eigen::Index k = 0; k < 8; ++k) {
          plan[k] = std::clamp(plan[k] + random.uniform(-spread, spread), -2.0, 2.0);
        }
        auto proposal = CommittedPlan::build(dynamics, state, tick, plan, period, kBase);
        if (!first_revision_breach(proposal, committed, tick, revision)) {
          committed = std::move(proposal);
          ++adopted;
        }
        // What a receiver holds: now and then the newest, else older and older.
        const RevisionTube tube(reach, revision, kBase, heard_after, tick, period);
        for (int later = tick; later <= committed.settled_tick() + 50; ++later) {
          const double apart_m = (committed.position_at(later) - heard.position_at(later)).norm();
          ASSERT_LE(apart_m, tube.radius_m(later) + 1e-9)
              << "seed " << seed << ", tick " << tick << ", later " << later;
        }
        if (random.uniform() < 0.2) {
          heard = committed;
          heard_after = tick;
        }
      }
      // Fly the committed plan.
      Eigen::VectorXd next(4);
      const auto control = committed.control_at(tick);
      dynamics->step(state, control ? *control : *dynamics->holding_control(state, kBase), kBase,
                    next);
      state = next;
    }
  }
  EXPECT_GT(adopted, 1000) << "the revisions must not all have been refused";
}

TEST(SafetySettings, DescribesAndValidates) {
  SafetySettings s;
  EXPECT_EQ(s.describe(), "none");
  s.scheme = SafetyScheme::verified;
  s.separation_m = 5.0;
  s.floor_m = 20.0;
  s.margin_m = 5.0;
  EXPECT_EQ(s.describe(), "verified: separation 5 m, floor 20 m, margin 5 m");
  s.revision_m = 45.0;
  EXPECT_EQ(s.describe(), "verified: separation 5 m, floor 20 m, margin 5 m, revision 45 m");
  s.revision_m = 0.0;
  EXPECT_THROW(s.validate(), InputError);
  s.revision_m.reset();
  s.separation_m = 0.0;
  EXPECT_THROW(s.validate(), InputError);
}

// A planar robot's controller for these tests: every 0.5 s it proposes the plan of four
// 0.5 s steps that plan() chooses, and broadcasts a plan of no thrust.
class RobotPlanner : public Controller {
 public:
  explicit RobotPlanner(std::shared_ptr<const PlanarDoubleIntegrator> dynamics)
      : dynamics_(std::move(dynamics)) {}
  double period_s() const override { return 0.5; }
  std::optional<Horizon> prediction_horizon() const override { return Horizon{4, 0.5}; }
  Prediction initial_broadcast(const Eigen::VectorXd& state, double time_s) const override {
    return rollout(*dynamics_, state, ControlSequence(2, 4), 0.5, time_s);
  }
  bool proposes_plans() const override { return true; }
  ControlDecision decide(const ControlInput& input) override {
    ControlDecision decision;
    decision.proposal = plan(input);
    decision.control = decision.proposal->head<2>();
    decision.broadcast = initial_broadcast(input.state, input.time_s);
    return decision;
  }

 protected:
  // Four controls, flat.
  virtual Eigen::VectorXd plan(const ControlInput& input) const = 0;

 private:
  std::shared_ptr<const PlanarDoubleIntegrator> dynamics_;
};

// Proposes, every step, full thrust straight at the nearest neighbour it hears: the
// worst a solver could answer. The scheme must keep every pair apart anyway.
class RammingController final : public RobotPlanner {
 public:
  RammingController(std::shared_ptr<const PlanarDoubleIntegrator> dynamics, double accel)
      : RobotPlanner(std::move(dynamics)), accel_(accel) {}
  std::string name() const override { return "ramming"; }

 protected:
  Eigen::VectorXd plan(const ControlInput& input) const override {
    const Eigen::Vector2d here = input.state.head<2>();
    Eigen::Vector2d toward = Eigen::Vector2d::UnitX();
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& n : input.neighbours) {
      const Eigen::Vector2d offset = n.positions_m.col(0).head<2>() - here;
      if (offset.norm() < nearest && offset.norm() > 0.0) {
        nearest = offset.norm();
        toward = offset.normalized();
      }
    }
    Eigen::VectorXd plan(8);
    for (int q = 0; q < 4; ++q) plan.segment<2>(2 * q) = accel_ * toward;
    return plan;
  }

 private:
  double accel_;
};

std::vector<Agent> rammers(int count, std::uint64_t seed, double spacing_m) {
  auto dynamics = std::make_shared<const PlanarDoubleIntegrator>(2.0, 15.0);
  std::mt19937_64 draw(seed);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  std::vector<Agent> agents;
  for (int i = 0; i < count; ++i) {
    Agent a;
    a.id = i;
    a.name = "robot" + std::to_string(i + 1);
    a.role = "robot";
    a.dynamics = dynamics;
    // A ring, at rest, spacing_m between neighbours on it.
    const double angle = 2.0 * 3.14159265358979 * i / count + jitter(draw);
    const double radius = spacing_m * count / (2.0 * 3.14159265358979);
    a.state = robot(radius * std::cos(angle), radius * std::sin(angle), 0, 0);
    a.controller = std::make_unique<RammingController>(dynamics, 2.0);
    agents.push_back(std::move(a));
  }
  return agents;
}

LoopSettings verified(double separation_m, double duration_s, std::uint64_t seed) {
  LoopSettings s;
  s.base_period_s = kBase;
  s.duration_s = duration_s;
  s.seed = seed;
  s.threads = 2;
  s.safety.scheme = SafetyScheme::verified;
  s.safety.separation_m = separation_m;
  return s;
}

LoopSettings with_faults(LoopSettings s, const FaultSettings& f, const std::vector<Agent>& agents) {
  std::vector<std::string> names;
  std::vector<std::string> roles;
  for (const auto& a : agents) names.push_back(a.name), roles.push_back(a.role);
  s.faults = std::make_shared<const FaultModel>(f, s.seed, names, roles);
  return s;
}

TEST(SafetyScheme, KeepsRammingAgentsApartOverSeeds) {
  // 20 seeds of 6 robots that each aim at its nearest neighbour at full thrust.
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    DmpcLoop loop(rammers(6, seed, 12.0), nullptr, verified(5.0, 20.0, seed));
    const RunRecord record = loop.run();
    EXPECT_GE(min_separation(record).min_distance_m, 5.0) << "seed " << seed;
    EXPECT_EQ(ticks_closer_than(record, 5.0), 0) << "seed " << seed;
    int refused = 0;
    for (const auto& d : record.decisions) refused += d.refused ? 1 : 0;
    EXPECT_GT(refused, 0) << "the rammers' plans must have been refused, seed " << seed;
  }
  // Without the scheme the same robots collide.
  LoopSettings none = verified(5.0, 20.0, 1);
  none.safety = {};
  DmpcLoop loop(rammers(6, 1, 12.0), nullptr, none);
  EXPECT_LT(min_separation(loop.run()).min_distance_m, 5.0);
}

TEST(SafetyScheme, KeepsApartUnderLossDelayAndDropout) {
  FaultSettings lossy;
  lossy.message_loss_probability = 0.3;
  FaultSettings late;
  late.delay_steps = 1;
  FaultSettings dropout;
  dropout.dropouts.push_back({"robot2", 3.0, ""});
  for (const FaultSettings& f : {lossy, late, dropout}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      auto agents = rammers(6, seed, 12.0);
      const LoopSettings s = with_faults(verified(5.0, 15.0, seed), f, agents);
      DmpcLoop loop(std::move(agents), nullptr, s);
      EXPECT_EQ(ticks_closer_than(loop.run(), 5.0), 0) << describe(f) << ", seed " << seed;
    }
  }
}

// Proposes to dash 20 m toward its neighbour and stop: alone, each plan stops 10 m
// short of where the other rests; both at once would meet. The one that goes second at
// that tick checks against what the other may adopt, and is refused.
class DashController final : public RobotPlanner {
 public:
  using RobotPlanner::RobotPlanner;
  std::string name() const override { return "dash"; }

 protected:
  Eigen::VectorXd plan(const ControlInput& input) const override {
    const double toward = input.neighbours.at(0).positions_m(0, 0) > input.state[0] ? 1.0 : -1.0;
    Eigen::VectorXd plan = Eigen::VectorXd::Zero(8);
    if (input.step == 0) plan[0] = 20.0 * toward;  // 10 m/s after 0.5 s, coast, then stop
    return plan;
  }
};

TEST(SafetyScheme, TwoPlansSafeAloneButNotTogetherAreNotBothAdopted) {
  auto dynamics = std::make_shared<const PlanarDoubleIntegrator>(20.0, 50.0);
  std::vector<Agent> agents;
  for (int i = 0; i < 2; ++i) {
    Agent a;
    a.id = i;
    a.name = "robot" + std::to_string(i + 1);
    a.dynamics = dynamics;
    a.state = robot(30.0 * i, 0, 0, 0);
    a.controller = std::make_unique<DashController>(dynamics);
    agents.push_back(std::move(a));
  }
  DmpcLoop loop(std::move(agents), nullptr, verified(5.0, 5.0, 1));
  const RunRecord record = loop.run();
  EXPECT_GE(min_separation(record).min_distance_m, 5.0);
  // One dashes; the other's dash is refused against the first's proposal (it may still
  // adopt a part of it that keeps clear).
  ASSERT_GE(record.decisions.size(), 2u);
  const auto safety_events = [](const auto& decision) {
    return std::count_if(decision.events.begin(), decision.events.end(),
                         [](const std::string& e) { return e.starts_with("safety_"); });
  };
  EXPECT_NE(safety_events(record.decisions[0]), safety_events(record.decisions[1]));
  const bool first_kept = safety_events(record.decisions[0]) > 0;
  const auto& second = record.decisions[first_kept ? 0 : 1];
  const std::string first_name = first_kept ? "robot2" : "robot1";
  EXPECT_THAT(second.events.at(0), HasSubstr("of " + first_name + "'s proposal"));
}

// Flies east, speeding up gently to 2.5 m/s: robots side by side never conflict, so
// every refusal is the scheme's price, not a conflict's.
class CruiseController final : public RobotPlanner {
 public:
  using RobotPlanner::RobotPlanner;
  std::string name() const override { return "cruise"; }

 protected:
  Eigen::VectorXd plan(const ControlInput& input) const override {
    Eigen::VectorXd plan = Eigen::VectorXd::Zero(8);
    for (int q = 0; q < 4; ++q) plan[2 * q] = input.state[2] < 2.5 ? 0.25 : 0.0;
    return plan;
  }
};

std::vector<Agent> cruisers(int count) {
  auto dynamics = std::make_shared<const PlanarDoubleIntegrator>(1.0, 4.0);
  std::vector<Agent> agents;
  for (int i = 0; i < count; ++i) {
    Agent a;
    a.id = i;
    a.name = "robot" + std::to_string(i + 1);
    a.role = "robot";
    a.dynamics = dynamics;
    a.state = robot(0, 30.0 * i, 0, 0);  // side by side, 30 m apart
    a.controller = std::make_unique<CruiseController>(dynamics);
    agents.push_back(std::move(a));
  }
  return agents;
}

// Silence widens a tube instead of vetoing: ten robots side by side keep adopting under
// 30 % and 50 % loss and a 3-round delay, where a rule that needs current word from
// every other agent adopts almost nothing (0.7^9, 4 % of rounds, at 30 %).
TEST(SafetyScheme, KeepsAdoptingUnderLossAndDelay) {
  FaultSettings lossy;
  lossy.message_loss_probability = 0.3;
  FaultSettings very_lossy;
  very_lossy.message_loss_probability = 0.5;
  FaultSettings late;
  late.delay_steps = 3;
  for (const FaultSettings& f : {FaultSettings{}, lossy, very_lossy, late}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      auto agents = cruisers(10);
      const LoopSettings s = with_faults(verified(5.0, 20.0, seed), f, agents);
      DmpcLoop loop(std::move(agents), nullptr, s);
      const RunRecord record = loop.run();
      int refused = 0;
      for (const auto& d : record.decisions) refused += d.refused ? 1 : 0;
      const auto decisions = static_cast<int>(record.decisions.size());
      EXPECT_LT(refused, decisions / 10) << describe(f) << ", seed " << seed;
      EXPECT_EQ(ticks_closer_than(record, 5.0), 0) << describe(f) << ", seed " << seed;
    }
  }
}

// Every rule of the check reads only what the receiver heard, with its time: whether the
// sender published a broadcast that was lost to it, published a different one, or
// published nothing, the receiver's verdict is the same.
TEST(SafetyScheme, ReadsOnlyWhatTheReceiverHeard) {
  auto agents = rammers(2, 1, 12.0);
  const LoopSettings s = verified(5.0, 5.0, 1);
  const std::vector<int> every_five = {5, 5};
  FaultSettings f;
  f.message_loss_probability = 1.0;
  const FaultModel all_lost(f, 1, {"robot1", "robot2"}, {"robot", "robot"});
  const auto verdict = [&](int published) {
    VerifiedPlans plans(agents, s.safety, kBase, every_five, 1, {});
    MessageBoard board(2, &all_lost);
    plans.publish(board, {0, 0}, {0, 0}, 0);
    // robot2 publishes `published` more broadcasts, each a different plan; all are lost.
    for (int k = 1; k <= published; ++k) {
      auto box = std::make_shared<Mailbox>();
      box->published_after_tick = k - 1;
      box->plan = std::make_shared<const CommittedPlan>(CommittedPlan::build(
          agents[1].dynamics, robot(-3.0 * k, 0, -1, 0), k - 1, {}, 5, kBase));
      board.publish(1, std::move(box));
    }
    board.hear(0, 1, 5, 5, true);
    // robot1 proposes to head for where robot2 started.
    Eigen::VectorXd plan(8);
    plan << 1, 0, 1, 0, 0, 0, 0, 0;
    plans.roll_out(0, agents[0], plan, 5);
    plans.check(0, board, 5, agents, [](int) { return false; });
    return plans.refusal(0);
  };
  const std::string silent = verdict(0);
  EXPECT_FALSE(silent.empty()) << "the proposal must be refused, for the test to mean anything";
  EXPECT_EQ(verdict(1), silent);
  EXPECT_EQ(verdict(3), silent);
}

// A sender that adopts a plan and drops out before it broadcasts it: on a network that
// loses nothing its silence says it stopped, but it flies the plan it adopted last,
// which no one heard. The receiver's check counts that one revision. Before, it held the
// sender to the plan last heard and passed this proposal; crossing-wings, seed 11, with
// uav3 dropping out at 10 s, then brought uav3 and uav5 within 3.0 m.
TEST(SafetyScheme, CountsTheRevisionOfASenderThatDroppedOutBeforeBroadcastingIt) {
  auto agents = rammers(2, 1, 12.0);
  agents[0].state = robot(12, 4, 0, 0);
  agents[1].state = robot(20, 0, 0, 0);
  const LoopSettings s = verified(5.0, 5.0, 1);
  // robot1 decides every 10 ticks, robot2 every 5.
  VerifiedPlans plans(agents, s.safety, kBase, {10, 5}, 1, {0, /*silence_means_stopped=*/true});
  MessageBoard board(2, nullptr);
  // Tick 5: robot2 hears robot1's start plan and adopts a plan north, to (20, 8).
  plans.publish(board, {0, 0}, {0, 0}, 5);
  board.hear(1, 0, 5, 5, true);
  Eigen::VectorXd north(8);
  north << 0, 2, 0, 2, 0, 2, 0, 2;
  plans.roll_out(1, agents[1], north, 5);
  plans.check(1, board, 5, agents, [](int) { return false; });
  ASSERT_EQ(plans.refusal(1), "");
  ASSERT_EQ(plans.adopt(1, agents[1], 5), VerifiedPlans::Adoption::whole);
  // Tick 10: robot2 has dropped out before publishing it; robot1 proposes to go where
  // robot2 now goes, clear of where robot2 was heard to rest.
  plans.publish(board, {0, 1}, {0, 0}, 10);
  board.hear(0, 1, 10, 10, true);
  Eigen::VectorXd toward(8);
  toward << 1.5, 1.2, 1.5, 1.2, 1.5, 1.2, 1.5, 1.2;
  const CommittedPlan mine = CommittedPlan::build(agents[0].dynamics, agents[0].state, 10, toward,
                                                  5, kBase);
  ASSERT_FALSE(first_conflict(mine, *plans.committed(1).get(), 10, 5.0) == std::nullopt)
      << "the proposal must meet what robot2 flies, for the test to mean anything";
  const auto start_of_robot2 =
      CommittedPlan::build(agents[1].dynamics, agents[1].state, 0, {}, 1, kBase);
  ASSERT_EQ(first_conflict(mine, start_of_robot2, 10, 5.0), std::nullopt)
      << "and keep clear of what robot1 heard of it";
  plans.roll_out(0, agents[0], toward, 10);
  plans.check(0, board, 10, agents, [](int) { return false; });
  EXPECT_THAT(plans.refusal(0), HasSubstr("robot2's plan as last heard"));
}

TEST(SafetyScheme, RefusesAStartThatIsNotSafeAlready) {
  auto agents = rammers(2, 1, 12.0);
  agents[0].state = robot(0, 0, 10, 0);  // 25 m to stop, into the other
  agents[1].state = robot(20, 0, 0, 0);
  try {
    DmpcLoop loop(std::move(agents), nullptr, verified(5.0, 5.0, 1));
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("safety: verified cannot start: agents 'robot1' and "
                                        "'robot2', each flying its tail from its start, come within"));
  }
}

TEST(MessageBoard, KeepsTheLastBroadcastHeardWhenANewerOneIsLost) {
  FaultSettings f;
  f.message_loss_probability = 1.0;
  const FaultModel all_lost(f, 1, {"a", "b"}, {"x", "x"});
  MessageBoard board(2, &all_lost);
  auto first = std::make_shared<Mailbox>();
  first->published_after_tick = -1;
  board.publish(0, first);
  EXPECT_EQ(board.hear(1, 0, 0, 5, true), nullptr) << "lost before anything was heard";
  MessageBoard clear(2, nullptr);
  clear.publish(0, first);
  EXPECT_EQ(clear.hear(1, 0, 0, 5, true), first.get());
  EXPECT_EQ(clear.heard(1, 0), first.get());
  auto second = std::make_shared<Mailbox>();
  second->published_after_tick = 4;
  clear.publish(0, second);
  EXPECT_EQ(clear.heard(1, 0), first.get()) << "a newer broadcast has arrived but is not heard yet";
  EXPECT_EQ(clear.hear(1, 0, 5, 5, false), first.get()) << "out of range: the old one stays";
  EXPECT_EQ(clear.heard(1, 0), first.get());
  EXPECT_EQ(clear.hear(1, 0, 5, 5, true), second.get());
  EXPECT_EQ(clear.heard(1, 0), second.get());
  EXPECT_EQ(clear.heard(0, 1), nullptr) << "never heard";
}

TEST(MessageBoard, DeliversLateByTheDelay) {
  FaultSettings f;
  f.delay_steps = 2;
  const FaultModel late(f, 1, {"a", "b"}, {"x", "x"});
  MessageBoard board(2, &late);
  for (int t : {-1, 4, 9, 14}) {
    auto box = std::make_shared<Mailbox>();
    box->published_after_tick = t;
    board.publish(0, box);
  }
  // At tick 15, with two periods of five ticks of delay, the newest arrived is the one
  // published after tick 4.
  EXPECT_EQ(board.hear(1, 0, 15, 5, true)->published_after_tick, 4);
}

}  // namespace
}  // namespace skein
