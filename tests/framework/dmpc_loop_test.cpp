#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "framework_support.hpp"
#include "same_run.hpp"

#include <limits>
#include <mutex>

#include "skein/framework/loop/dmpc_loop.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/mpc/mpc_controller.hpp"
#include "skein/framework/random.hpp"
#include "test_model.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;

// Broadcasts marker states (1000 * agent + 10 * step + q) and records what it heard,
// so tests can check exactly which prediction reached whom.
class MarkerController final : public Controller {
 public:
  MarkerController(int agent, double period_s, int steps, bool listens = true)
      : agent_(agent), period_s_(period_s), steps_(steps), listens_(listens) {}
  std::string name() const override { return "marker"; }
  double period_s() const override { return period_s_; }
  std::optional<Horizon> prediction_horizon() const override {
    if (!listens_) return std::nullopt;
    return Horizon{steps_, period_s_};
  }
  Prediction initial_broadcast(const Eigen::VectorXd&, double time_s) const override {
    return marker(-1, time_s);
  }
  ControlDecision decide(const ControlInput& input) override {
    heard.push_back(input.neighbours);
    seeds.push_back(input.seed);
    ControlDecision decision;
    decision.control = Eigen::Vector2d(0.1 * (input.step + 1), 0.0);
    decision.broadcast = marker(input.step, input.time_s);
    return decision;
  }

  std::vector<std::vector<NeighbourPrediction>> heard;
  std::vector<std::uint64_t> seeds;

 private:
  Prediction marker(int step, double time_s) const {
    Prediction p;
    p.start_time_s = time_s;
    p.dt_s = period_s_;
    p.states = Eigen::MatrixXd::Zero(4, steps_ + 2);  // N + 1 states plus the held step
    for (int q = 0; q < steps_ + 2; ++q) p.states(0, q) = 1000.0 * agent_ + 10.0 * step + q;
    p.controls = ControlSequence(2, steps_ + 1);
    return p;
  }
  int agent_;
  double period_s_;
  int steps_;
  bool listens_;
};

std::vector<Agent> marker_agents(int count, double period_s, std::vector<MarkerController*>& out) {
  auto dynamics = std::make_shared<testing::PlanarDoubleIntegrator>(1.0, 10.0);
  std::vector<Agent> agents;
  for (int i = 0; i < count; ++i) {
    auto controller = std::make_unique<MarkerController>(i, period_s, 3);
    out.push_back(controller.get());
    agents.push_back({i, "a" + std::to_string(i), "test", dynamics,
                      Eigen::Vector4d(10.0 * i, 0, 0, 0), std::move(controller)});
  }
  return agents;
}

TEST(DmpcLoop, EveryAgentHearsTheOthersPreviousPredictionsJacobiStyle) {
  std::vector<MarkerController*> controllers;
  DmpcLoop loop(marker_agents(3, 0.5, controllers), nullptr, testing::loop_settings(0.1, 2.0, 1, 1));
  loop.run();
  const auto& heard = controllers[0]->heard;
  ASSERT_EQ(heard.size(), 4u);  // t = 0, 0.5, 1.0, 1.5
  for (std::size_t k = 0; k < heard.size(); ++k) {
    ASSERT_EQ(heard[k].size(), 2u);
    EXPECT_EQ(heard[k][0].agent_id, 1);
    EXPECT_EQ(heard[k][1].agent_id, 2);
    ASSERT_EQ(heard[k][0].states.cols(), 4);  // N + 1
    for (int q = 0; q < 4; ++q) {
      // Step k sees agent 1's step k-1 broadcast from its second column on (k = 0: the
      // initial broadcast, step -1, from its first column).
      const double expected = k == 0 ? 1000.0 - 10.0 + q : 1000.0 + 10.0 * (k - 1) + 1 + q;
      EXPECT_DOUBLE_EQ(heard[k][0].states(0, q), expected) << "k=" << k << " q=" << q;
    }
  }
}

// A guidance law predicting every 0.1 s (18 states), heard by a planner that needs
// states every 0.5 s: it gets every fifth column of the latest broadcast.
TEST(DmpcLoop, AFinerPredictionIsSampledAtTheReceiversStep) {
  auto dynamics = std::make_shared<testing::PlanarDoubleIntegrator>(1.0, 10.0);
  auto planner = std::make_unique<MarkerController>(0, 0.5, 3);  // needs t .. t + 1.5 s
  auto guidance = std::make_unique<MarkerController>(1, 0.1, 16, /*listens=*/false);
  MarkerController* receiver = planner.get();
  std::vector<Agent> agents;
  agents.push_back({0, "planner", "test", dynamics, Eigen::Vector4d::Zero(), std::move(planner)});
  agents.push_back(
      {1, "guidance", "test", dynamics, Eigen::Vector4d(10, 0, 0, 0), std::move(guidance)});
  DmpcLoop loop(std::move(agents), nullptr, testing::loop_settings(0.1, 1.0, 1, 1));
  loop.run();
  ASSERT_EQ(receiver->heard.size(), 2u);  // t = 0, 0.5
  // At t = 0.5 the guidance's latest broadcast is its step 4's, made at 0.4 s: columns
  // 1, 6, 11, 16 are the states at 0.5, 1.0, 1.5 and 2.0 s.
  const NeighbourPrediction& heard = receiver->heard[1][0];
  ASSERT_EQ(heard.states.cols(), 4);
  ASSERT_EQ(heard.positions_m.cols(), 4);
  for (int q = 0; q < 4; ++q) {
    EXPECT_DOUBLE_EQ(heard.states(0, q), 1000.0 + 10.0 * 4 + 1 + 5 * q) << q;
    EXPECT_DOUBLE_EQ(heard.positions_m(0, q), heard.states(0, q)) << q;
  }
}

TEST(DmpcLoop, APredictionThatCannotBeSampledIsBadInput) {
  auto dynamics = std::make_shared<testing::PlanarDoubleIntegrator>(1.0, 10.0);
  std::vector<Agent> agents;
  agents.push_back({0, "planner", "test", dynamics, Eigen::Vector4d::Zero(),
                    std::make_unique<MarkerController>(0, 0.5, 3)});
  agents.push_back({1, "coarse", "test", dynamics, Eigen::Vector4d(10, 0, 0, 0),
                    std::make_unique<MarkerController>(1, 0.2, 10)});
  DmpcLoop loop(std::move(agents), nullptr, testing::loop_settings(0.1, 1.0, 1, 1));
  try {
    loop.run();
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("agent 'coarse' predicts every 0.2 s but agent "
                                        "'planner' needs predictions every 0.5 s, which is "
                                        "not a whole multiple of it"));
  }
}

// The record of N agents over T ticks is the raw doubles (states, controls, positions)
// and one entry per decision, not N * T small vectors or lists grown by doubling.
TEST(DmpcLoop, TheRecordHoldsLittleMoreThanItsRawDoubles) {
  constexpr int agents = 20;
  std::vector<MarkerController*> controllers;
  DmpcLoop loop(marker_agents(agents, 0.5, controllers), nullptr,
                testing::loop_settings(0.1, 30.0, 1, 1));
  const RunRecord record = loop.run();
  ASSERT_EQ(record.tick_count(), 301);
  std::size_t held = 0;
  for (int i = 0; i < agents; ++i) {
    ASSERT_EQ(record.states[i].size(), 301);
    held += record.states[i].heap_bytes() + record.controls[i].heap_bytes() +
            record.positions_m[i].heap_bytes();
  }
  const std::size_t raw = std::size_t{agents} * 301 * (4 + 2 + 3) * sizeof(double);
  EXPECT_GE(held, raw);
  EXPECT_LE(static_cast<double>(held), 1.01 * static_cast<double>(raw));
  // Every 0.5 s from t = 0 to 29.5 s (the last tick only records): 60 decisions per
  // agent; the list was reserved for those and a dropout each.
  EXPECT_EQ(record.decisions.size(), std::size_t{agents} * 60);
  EXPECT_LE(record.decisions.capacity(), record.decisions.size() + agents);
}

// Agents of the same dynamics share one list of state names and one of control names.
TEST(DmpcLoop, TheRecordNamesEveryAgentsStatesOnce) {
  std::vector<MarkerController*> controllers;
  DmpcLoop loop(marker_agents(3, 0.5, controllers), nullptr,
                testing::loop_settings(0.1, 0.5, 1, 1));
  const RunRecord record = loop.run();
  ASSERT_EQ(record.agents.size(), 3u);
  EXPECT_EQ(*record.agents[0].state_names,
            testing::PlanarDoubleIntegrator(1.0, 10.0).state_names());
  for (const AgentRecordInfo& agent : record.agents) {
    EXPECT_EQ(agent.state_names.get(), record.agents[0].state_names.get());
    EXPECT_EQ(agent.control_names.get(), record.agents[0].control_names.get());
  }
}

// Without keep_controllers the loop lets the controllers go once the ticks are over, and
// records the same run.
TEST(DmpcLoop, ReleasesTheControllersAfterTheRunWhenAskedAndRecordsTheSame) {
  std::vector<MarkerController*> kept_controllers;
  std::vector<MarkerController*> released_controllers;
  DmpcLoop kept(marker_agents(3, 0.5, kept_controllers), nullptr,
                testing::loop_settings(0.1, 2.0, 1, 1));
  LoopSettings settings = testing::loop_settings(0.1, 2.0, 1, 1);
  settings.keep_controllers = false;
  DmpcLoop released(marker_agents(3, 0.5, released_controllers), nullptr, settings);
  const RunRecord a = kept.run();
  const RunRecord b = released.run();
  EXPECT_TRUE(testing::same_run(a, b));
  for (const Agent& agent : kept.agents()) EXPECT_NE(agent.controller, nullptr);
  for (const Agent& agent : released.agents()) EXPECT_EQ(agent.controller, nullptr);
  ASSERT_EQ(kept_controllers[0]->heard.size(), 4u);  // still there to read
}

TEST(DmpcLoop, ControlsAreHeldBetweenDecisions) {
  std::vector<MarkerController*> controllers;
  DmpcLoop loop(marker_agents(1, 0.5, controllers), nullptr, testing::loop_settings(0.1, 2.0, 1, 1));
  const RunRecord record = loop.run();
  ASSERT_EQ(record.tick_count(), 21);  // t = 0 .. 2.0 s
  for (int tick = 0; tick < 20; ++tick) {
    EXPECT_NEAR(record.controls[0][tick][0], 0.1 * (tick / 5 + 1), 1e-12) << tick;
  }
  // The simulation advanced with those controls at the base period: v = sum a dt.
  EXPECT_NEAR(record.states[0].back()[2], 0.5 * (0.1 + 0.2 + 0.3 + 0.4), 1e-12);
  EXPECT_EQ(record.decisions.size(), 4u);
  // No optimiser ran, so no tick counts as a decision step for timing.
  EXPECT_TRUE(record.step_wall_times_s.empty());
  EXPECT_THROW(loop.run(), Error);  // the agents are at their final states now
}

TEST(DmpcLoop, SeedsComeFromScenarioAgentAndStep) {
  std::vector<MarkerController*> controllers;
  DmpcLoop loop(marker_agents(2, 0.5, controllers), nullptr, testing::loop_settings(0.1, 1.0, 99, 1));
  loop.run();
  ASSERT_EQ(controllers[0]->seeds.size(), 2u);  // steps 0 and 1 (t = 0, 0.5 s)
  ASSERT_EQ(controllers[1]->seeds.size(), 2u);
  for (std::uint64_t agent = 0; agent < 2; ++agent) {
    for (std::uint64_t step = 0; step < 2; ++step) {
      EXPECT_EQ(controllers[agent]->seeds[step], derive_seed(99, agent, step))
          << "agent " << agent << " step " << step;
    }
  }
  // Agent 0 at step 1 and agent 1 at step 0: a seed taken as (step, agent) fails here.
  EXPECT_EQ(controllers[0]->seeds[1], 4366331385193625680ULL);
  EXPECT_EQ(controllers[1]->seeds[0], 17460244432007188681ULL);
}

TEST(DmpcLoop, RangeLimitedNetworkFiltersWhatArrives) {
  std::vector<MarkerController*> controllers;
  // Agents start 10 m apart on a line: with 15 m range agent 0 hears only agent 1.
  DmpcLoop loop(marker_agents(3, 0.5, controllers), std::make_unique<RangeLimitedNetwork>(15.0),
                testing::loop_settings(0.1, 0.5, 1, 1));
  loop.run();
  ASSERT_EQ(controllers[0]->heard[0].size(), 1u);
  EXPECT_EQ(controllers[0]->heard[0][0].agent_id, 1);
  EXPECT_EQ(controllers[1]->heard[0].size(), 2u);
}

// Agent 1 starts 30 m east of agent 0 and closes at 10 m/s (both get the same
// accelerations, so the gap is 30 - 10 t exactly), passes it at t = 3 s and opens again.
// With a 12 m range they hear each other only while the gap is under 12 m: at the
// decisions of t = 2.0 .. 4.0 s, not before and not after.
TEST(DmpcLoop, RangeLimitedNetworkFollowsThePositionsAtEveryStep) {
  auto dynamics = std::make_shared<testing::PlanarDoubleIntegrator>(1.0, 10.0);
  std::vector<MarkerController*> controllers;
  std::vector<Agent> agents;
  const Eigen::Vector4d starts[] = {{0, 0, 0, 0}, {30, 0, -10, 0}, {0, 500, 0, 0}};
  for (int i = 0; i < 3; ++i) {
    auto controller = std::make_unique<MarkerController>(i, 0.5, 3);
    controllers.push_back(controller.get());
    agents.push_back(
        {i, "a" + std::to_string(i), "test", dynamics, starts[i], std::move(controller)});
  }
  DmpcLoop loop(std::move(agents), std::make_unique<RangeLimitedNetwork>(12.0), testing::loop_settings(0.1, 5.5, 1, 1));
  const RunRecord record = loop.run();
  const auto& heard = controllers[0]->heard;
  ASSERT_EQ(heard.size(), 11u);  // t = 0, 0.5, ..., 5.0
  for (std::size_t k = 0; k < heard.size(); ++k) {
    const double gap_m = std::abs(30.0 - 10.0 * 0.5 * static_cast<double>(k));
    const bool in_range = k >= 4 && k <= 8;  // gaps 10, 5, 0, 5, 10 m
    // Before the first contact agent 0 knows nothing of agent 1; after it, out of range,
    // it keeps the last broadcast it heard (step 7's, made at t = 4 s), growing older.
    ASSERT_EQ(heard[k].size(), k >= 4 ? 1u : 0u) << "t = " << 0.5 * k << " s, gap " << gap_m;
    if (k >= 4) {
      EXPECT_EQ(heard[k][0].agent_id, 1);
      const std::size_t step = in_range ? k - 1 : 7;
      EXPECT_DOUBLE_EQ(heard[k][0].states(0, 0),
                       1000.0 + 10.0 * static_cast<double>(step) + static_cast<double>(k - step));
      EXPECT_NEAR(heard[k][0].age_s, 0.5 * static_cast<double>(k - 1 - step), 1e-9);
    }
    // In range exactly where the run recorded the two agents within 12 m.
    const auto tick = static_cast<std::size_t>(5 * k);
    const double recorded_gap_m =
        (record.positions_m[1][tick] - record.positions_m[0][tick]).norm();
    EXPECT_NEAR(recorded_gap_m, gap_m, 1e-9) << "t = " << 0.5 * k << " s";
    EXPECT_EQ(in_range, recorded_gap_m <= 12.0) << "t = " << 0.5 * k << " s";
    // Agent 2, 500 m north, is never heard; agent 1 hears agent 0 exactly when 0 hears 1.
    EXPECT_EQ(controllers[1]->heard[k].size(), heard[k].size()) << "t = " << 0.5 * k << " s";
    EXPECT_TRUE(controllers[2]->heard[k].empty()) << "t = " << 0.5 * k << " s";
  }
}

TEST(DmpcLoop, RejectsAPeriodThatIsNotAMultipleOfTheBasePeriod) {
  std::vector<MarkerController*> controllers;
  try {
    DmpcLoop loop(marker_agents(1, 0.25, controllers), nullptr, testing::loop_settings(0.1, 1.0, 1, 1));
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("controller period of agent 'a0'"));
    EXPECT_THAT(error.what(), HasSubstr("whole multiple of the base period"));
  }
}

// Fails on chosen calls, otherwise returns a fixed plan.
class FlakySolver final : public Solver {
 public:
  explicit FlakySolver(std::vector<bool> fail) : fail_(std::move(fail)) {}
  std::string name() const override { return "flaky"; }
  SolverCapabilities capabilities() const override { return {}; }

 protected:
  SolveResult do_solve(const LocalProblem& problem, const WarmStart&, std::uint64_t) override {
    const bool fail = call_ < fail_.size() && fail_[call_];
    ++call_;
    if (fail) throw std::runtime_error("no convergence");
    SolveResult result;
    result.status = SolveStatus::stalled;
    result.best = Eigen::VectorXd::LinSpaced(problem.dimension(), 0.1, 0.6);
    result.cost = problem.evaluate(result.best);
    return result;
  }

 private:
  std::vector<bool> fail_;
  std::size_t call_ = 0;
};

class ZeroTerm final : public CostTerm {
 public:
  std::string name() const override { return "test.zero"; }
  std::string description() const override { return "zero"; }
  double value(const CostContext&) const override { return 0.0; }
};

TEST(DmpcLoop, AFailedSolveFallsBackToTheShiftedPreviousPlanAndTheRunGoesOn) {
  auto dynamics = std::make_shared<testing::PlanarDoubleIntegrator>(1.0, 10.0);
  auto cost = std::make_shared<Cost>();
  cost->add(std::make_shared<ZeroTerm>());
  std::vector<Agent> agents;
  agents.push_back({0, "a0", "test", dynamics, Eigen::Vector4d::Zero(),
                    std::make_unique<MpcController>(dynamics, Horizon{3, 0.5}, cost,
                                                    std::make_unique<FlakySolver>(std::vector<bool>{
                                                        true, false, true, true}))});
  DmpcLoop loop(std::move(agents), nullptr, testing::loop_settings(0.1, 2.0, 1, 1));
  const RunRecord record = loop.run();
  ASSERT_EQ(record.decisions.size(), 4u);
  // Step 0 fails with no plan yet: neutral control.
  EXPECT_TRUE(record.decisions[0].fell_back);
  ASSERT_TRUE(record.decisions[0].solve.has_value());
  EXPECT_EQ(record.decisions[0].solve->status, SolveStatus::failed);
  EXPECT_EQ(record.decisions[0].solve->message, "no convergence");
  EXPECT_EQ(record.controls[0][0], Eigen::Vector2d::Zero());
  // Step 1 succeeds: plan (0.1, 0.2), (0.3, 0.4), (0.5, 0.6).
  EXPECT_FALSE(record.decisions[1].fell_back);
  EXPECT_NEAR(record.controls[0][5][0], 0.1, 1e-12);
  // Steps 2 and 3 fail: the plan shifts by one step each time, holding the last.
  EXPECT_TRUE(record.decisions[2].fell_back);
  EXPECT_NEAR(record.controls[0][10][0], 0.3, 1e-12);
  EXPECT_NEAR(record.controls[0][10][1], 0.4, 1e-12);
  EXPECT_NEAR(record.controls[0][15][0], 0.5, 1e-12);
  EXPECT_NEAR(record.controls[0][15][1], 0.6, 1e-12);
}

// The plan's first control entry is to be at most 0.05.
class FirstControlAtMost final : public PlanConstraint {
 public:
  std::string name() const override { return "test.first_control"; }
  std::string description() const override { return "u(k)[0] <= 0.05"; }
  int count(const Horizon&, std::span<const NeighbourPrediction>) const override { return 1; }
  void values(const CostContext& c, Eigen::Ref<Eigen::VectorXd> out) const override {
    out[0] = c.controls(0, 0) - 0.05;
  }
};

// Answers (0.1, ..., 0.6) whatever the problem, declaring that it takes constraints.
class OverconfidentSolver final : public Solver {
 public:
  std::string name() const override { return "overconfident"; }
  SolverCapabilities capabilities() const override {
    SolverCapabilities c;
    c.handles_constraints = true;
    return c;
  }

 protected:
  SolveResult do_solve(const LocalProblem& problem, const WarmStart&, std::uint64_t) override {
    SolveResult result;
    result.status = SolveStatus::converged;
    result.best = Eigen::VectorXd::LinSpaced(problem.dimension(), 0.1, 0.6);
    result.cost = problem.evaluate(result.best);
    return result;
  }
};

TEST(DmpcLoop, AnAnswerOutsideTheConstraintsIsRecordedAsInfeasibleAndNotApplied) {
  auto dynamics = std::make_shared<testing::PlanarDoubleIntegrator>(1.0, 10.0);
  auto cost = std::make_shared<Cost>();
  cost->add(std::make_shared<ZeroTerm>());
  std::vector<Agent> agents;
  agents.push_back({0, "a0", "test", dynamics, Eigen::Vector4d::Zero(),
                    std::make_unique<MpcController>(
                        dynamics, Horizon{3, 0.5}, cost, std::make_unique<OverconfidentSolver>(),
                        std::vector<std::shared_ptr<const PlanConstraint>>{
                            std::make_shared<FirstControlAtMost>()})});
  DmpcLoop loop(std::move(agents), nullptr, testing::loop_settings(0.1, 1.0, 1, 1));
  const RunRecord record = loop.run();
  ASSERT_EQ(record.decisions.size(), 2u);
  for (const auto& d : record.decisions) {
    ASSERT_TRUE(d.solve.has_value());
    EXPECT_EQ(d.solve->status, SolveStatus::infeasible);
    EXPECT_NEAR(d.solve->constraint_violation, 0.05, 1e-12);
    EXPECT_THAT(d.solve->message, HasSubstr("test.first_control [0] of agent 0 at t = "));
    EXPECT_THAT(d.solve->message, HasSubstr("violated by 0.05"));
    EXPECT_TRUE(d.fell_back);
  }
  // No plan was ever usable: the neutral control throughout.
  EXPECT_EQ(record.controls[0][0], Eigen::Vector2d::Zero());
  EXPECT_EQ(record.controls[0][5], Eigen::Vector2d::Zero());
}

// Holds a zero control (of `control_dim` entries) and listens over a horizon of `steps`.
class HoldController final : public Controller {
 public:
  HoldController(double period_s, int steps, int control_dim = 2)
      : period_s_(period_s), steps_(steps), control_dim_(control_dim) {}
  std::string name() const override { return "hold"; }
  double period_s() const override { return period_s_; }
  std::optional<Horizon> prediction_horizon() const override { return Horizon{steps_, period_s_}; }
  Prediction initial_broadcast(const Eigen::VectorXd& state, double time_s) const override {
    Prediction p;
    p.start_time_s = time_s;
    p.dt_s = period_s_;
    p.states = state.replicate(1, steps_ + 2);
    p.controls = ControlSequence(control_dim_, steps_ + 1);
    return p;
  }
  ControlDecision decide(const ControlInput& input) override {
    ControlDecision decision;
    decision.control = Eigen::VectorXd::Zero(control_dim_);
    decision.broadcast = initial_broadcast(input.state, input.time_s);
    return decision;
  }

 private:
  double period_s_;
  int steps_;
  int control_dim_;
};

std::vector<Agent> hold_agents(int count, double period_s, int steps) {
  const double max_speed = 10.0;
  auto dynamics = std::make_shared<testing::PlanarDoubleIntegrator>(1.0, max_speed);
  std::vector<Agent> agents;
  for (int i = 0; i < count; ++i) {
    agents.push_back({i, "a" + std::to_string(i), "test", dynamics,
                      Eigen::Vector4d(10.0 * i, 0, 0, 0),
                      std::make_unique<HoldController>(period_s, steps)});
  }
  return agents;
}

TEST(DmpcLoop, RefusesMoreTicksThanItCanCount) {
  try {
    DmpcLoop loop(hold_agents(1, 0.1, 1), nullptr, testing::loop_settings(0.1, 1e12, 1, 1));
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("1e+13 ticks"));
    EXPECT_THAT(error.what(), HasSubstr("at most 100000000 ticks"));
  }
  // Just past int: the old code wrapped to -1 ticks and ran nothing.
  EXPECT_THROW(DmpcLoop(hold_agents(1, 0.1, 1), nullptr, testing::loop_settings(1.0, 2147483648.0, 1, 1)), InputError);
}

TEST(DmpcLoop, RefusesARunLargerThanTheMachineBeforeAllocating) {
  // 60 000 agents hearing each other: what every pair keeps of the last broadcast heard
  // is about 150 GiB.
  try {
    DmpcLoop loop(hold_agents(60000, 0.5, 1), nullptr, testing::loop_settings(0.1, 1.0, 1, 1));
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("in memory"));
    EXPECT_THAT(error.what(), HasSubstr("60000 agents"));
    // The inboxes are the bound, and the network is the lever.
    EXPECT_THAT(error.what(), HasSubstr("of it is what each agent keeps of those it hears, which "
                                        "on an all-to-all network is every other agent: a network "
                                        "with a reach (the range-limited network) keeps it to "
                                        "those near each agent"));
  }
  // A long run of a few agents: the record of 1e8 ticks.
  EXPECT_THROW(DmpcLoop(hold_agents(100, 0.1, 3), nullptr, testing::loop_settings(0.1, 1e7, 1, 1)), InputError);
  // Small runs pass, and so do long horizons: a broadcast is kept once, not once a
  // receiver (1000 agents over 1000 steps were refused for about 70 GiB of windows).
  EXPECT_NO_THROW(DmpcLoop(hold_agents(10, 0.5, 10), nullptr, testing::loop_settings(0.1, 10.0, 1, 1)));
  EXPECT_NO_THROW(
      DmpcLoop(hold_agents(1000, 0.5, 1000), nullptr, testing::loop_settings(0.1, 1.0, 1, 1)));
}

// A state that overflows stops the run with an Error (the tool's exit 1), instead of
// finishing with infinite trajectories and metrics.
class ExplodingDynamics final : public Dynamics {
 public:
  int state_dim() const override { return 1; }
  int control_dim() const override { return 1; }
  std::vector<std::string> state_names() const override { return {"x"}; }
  std::vector<std::string> control_names() const override { return {"u"}; }
  Eigen::VectorXd control_lower() const override { return Eigen::VectorXd::Constant(1, -1); }
  Eigen::VectorXd control_upper() const override { return Eigen::VectorXd::Constant(1, 1); }
  void step(const Eigen::Ref<const Eigen::VectorXd>& state,
            const Eigen::Ref<const Eigen::VectorXd>&, double,
            Eigen::Ref<Eigen::VectorXd> next) const override {
    next = state * 1e100;
  }
  Eigen::Vector3d position_m(const Eigen::Ref<const Eigen::VectorXd>& state) const override {
    return {state[0], 0, 0};
  }
};

TEST(DmpcLoop, StopsWhenAStateStopsBeingFinite) {
  std::vector<Agent> agents;
  agents.push_back({0, "boom", "test", std::make_shared<ExplodingDynamics>(),
                    Eigen::VectorXd::Constant(1, 1.0), nullptr});
  agents[0].controller = std::make_unique<HoldController>(0.1, 1, /*control_dim=*/1);
  DmpcLoop loop(std::move(agents), nullptr, testing::loop_settings(0.1, 1.0, 1, 1));
  try {
    loop.run();
    FAIL() << "expected an Error";
  } catch (const InputError&) {
    FAIL() << "an overflow in the run is not an input error";
  } catch (const Error& error) {
    EXPECT_THAT(error.what(), HasSubstr("agent 'boom' reached a state that is not finite"));
  }
}

}  // namespace
}  // namespace skein
