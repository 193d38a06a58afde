// The framework on inputs that once crashed, hung or passed as results: distances at
// zero on dual numbers, non-finite costs, tick counts past int, runs larger than the
// machine, numbers beyond any physical scale, output directories that cannot be
// written, and the messages that name them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <limits>

#include "skein/framework/loop/dmpc_loop.hpp"
#include "skein/framework/optimization/dual.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/optimization/function_problem.hpp"
#include "skein/framework/mpc/horizon.hpp"
#include "skein/experiment/recorder.hpp"
#include "skein/framework/loop/run_record.hpp"
#include "skein/scenario/scenario.hpp"
#include "skein/framework/optimization/solver.hpp"
#include "skein/rendezvous/double_integrator.hpp"
#include "test_support.hpp"

namespace skein {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// ---- distances on dual numbers ----

TEST(Hardening, DistanceAtZeroHasAFiniteSubgradientOnDualNumbers) {
  const Eigen::Vector3d x(2.0, -1.0, 4.0);
  const VectorX<Dual> a = dual_variables(x);
  const Dual d = distance(a, x);  // the same point: distance 0
  EXPECT_EQ(d.value(), 0.0);
  ASSERT_TRUE(d.derivatives().allFinite()) << d.derivatives().transpose();
  // A subgradient of |.| at 0 is any unit vector; skein takes the first axis.
  EXPECT_DOUBLE_EQ(d.derivatives()[0], 1.0);
  EXPECT_DOUBLE_EQ(d.derivatives().tail<2>().norm(), 0.0);

  const VectorX<Dual2> b = dual2_variables(x);
  const Dual2 d2 = distance(b, x);
  EXPECT_EQ(value_of(d2), 0.0);
  Eigen::VectorXd gradient(3);
  Eigen::MatrixXd hessian(3, 3);
  extract_hessian(d2, 3, gradient, hessian);
  EXPECT_TRUE(gradient.allFinite());
  EXPECT_TRUE(hessian.allFinite());
  EXPECT_DOUBLE_EQ(gradient[0], 1.0);
  EXPECT_DOUBLE_EQ(hessian.norm(), 0.0);

  // Below the coincidence threshold the chain rule through sqrt would underflow; the
  // value is still the distance.
  const Eigen::Vector3d tiny = x + Eigen::Vector3d(1e-200, 0, 0);
  const Dual near = distance(dual_variables(tiny), x);
  EXPECT_EQ(near.value(), 0.0);  // 1e-200 squared underflows; the distance is 0 to double
  const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  const Dual small = distance(dual_variables(Eigen::Vector3d(-1e-10, 0, 0)), origin);
  EXPECT_DOUBLE_EQ(small.value(), 1e-10);
  EXPECT_DOUBLE_EQ(small.derivatives()[0], -1.0) << "signed as the offset";
  EXPECT_TRUE(near.derivatives().allFinite());
}

TEST(Hardening, DistanceAwayFromZeroIsTheExactDerivative) {
  const Eigen::Vector3d x(3.0, 4.0, 0.0);
  const Dual d = distance(dual_variables(x), Eigen::Vector3d::Zero().eval());
  EXPECT_DOUBLE_EQ(d.value(), 5.0);
  EXPECT_NEAR(d.derivatives()[0], 0.6, 1e-15);
  EXPECT_NEAR(d.derivatives()[1], 0.8, 1e-15);
  const Dual n = norm_of(dual_variables(x));
  EXPECT_DOUBLE_EQ(n.value(), 5.0);
  EXPECT_NEAR(n.derivatives()[1], 0.8, 1e-15);
  const Dual zero = norm_of(dual_variables(Eigen::Vector2d::Zero()));
  EXPECT_TRUE(zero.derivatives().allFinite());
}

// ---- messages ----

TEST(Hardening, NumbersInMessagesAreShort) {
  EXPECT_EQ(number_text(1e300), "1e+300");
  EXPECT_EQ(number_text(0.1), "0.1");
  EXPECT_EQ(number_text(942.4777960769379), "942.478");
  EXPECT_EQ(number_text(std::numeric_limits<double>::infinity()), "inf");
}

TEST(Hardening, UserTextInMessagesIsEscapedAndCut) {
  EXPECT_EQ(quote_input("de"), "'de'");
  EXPECT_EQ(quote_input(std::string("a\x01\xff", 3)), "'a\\x01\\xFF'");
  const std::string blob(500, 'x');
  const std::string quoted = quote_input(blob);
  EXPECT_LT(quoted.size(), 120u);
  EXPECT_THAT(quoted, HasSubstr("(500 bytes)"));
}

// ---- solves ----

class InfiniteCostSolver final : public Solver {
 public:
  std::string name() const override { return "infinite"; }
  SolverCapabilities capabilities() const override { return {}; }

 protected:
  SolveResult do_solve(const LocalProblem& problem, const WarmStart&, std::uint64_t) override {
    SolveResult result;
    result.status = SolveStatus::converged;
    result.best = Eigen::VectorXd::Zero(problem.dimension());
    result.cost = std::numeric_limits<double>::infinity();
    return result;
  }
};

TEST(Hardening, AnInfiniteCostIsAFailedSolve) {
  const auto problem = testing::sphere(2);
  InfiniteCostSolver solver;
  const SolveResult result = solver.solve(problem);
  EXPECT_EQ(result.status, SolveStatus::failed);
  EXPECT_FALSE(result.usable());
  EXPECT_THAT(result.message, HasSubstr("not finite"));
}

TEST(Hardening, FailureShareAboveHalfIsTooMany) {
  SolveFailures failures;
  EXPECT_FALSE(failures.too_many());  // no solves at all: guidance-only runs
  failures.solves = 10;
  failures.failed = 5;
  EXPECT_FALSE(failures.too_many());
  failures.failed = 6;
  EXPECT_TRUE(failures.too_many());
  EXPECT_THAT(failures.describe(), HasSubstr("6 of 10 solves failed"));
}

// ---- the loop's size checks ----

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
  auto dynamics = std::make_shared<rendezvous::DoubleIntegrator>(1.0, max_speed);
  std::vector<Agent> agents;
  for (int i = 0; i < count; ++i) {
    agents.push_back({i, "a" + std::to_string(i), "test", dynamics,
                      Eigen::Vector4d(10.0 * i, 0, 0, 0),
                      std::make_unique<HoldController>(period_s, steps)});
  }
  return agents;
}

TEST(Hardening, LoopRefusesMoreTicksThanItCanCount) {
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

TEST(Hardening, StepsPerPeriodRefusesRatiosPastInt) {
  EXPECT_EQ(steps_per_period(1e300, 0.1), std::nullopt);
  EXPECT_EQ(steps_per_period(std::numeric_limits<double>::infinity(), 1.0), std::nullopt);
  EXPECT_EQ(steps_per_period(0.5, 0.1), 5);
}

TEST(Hardening, LoopRefusesARunLargerThanTheMachineBeforeAllocating) {
  // 1000 agents hearing each other over a 1000-step horizon: the inboxes alone are
  // about 70 GiB.
  try {
    DmpcLoop loop(hold_agents(1000, 0.5, 1000), nullptr, testing::loop_settings(0.1, 1.0, 1, 1));
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("in memory"));
    EXPECT_THAT(error.what(), HasSubstr("1000 agents"));
  }
  // A long run of a few agents: the record of 1e8 ticks.
  EXPECT_THROW(DmpcLoop(hold_agents(100, 0.1, 3), nullptr, testing::loop_settings(0.1, 1e7, 1, 1)), InputError);
  // Small runs pass.
  EXPECT_NO_THROW(DmpcLoop(hold_agents(10, 0.5, 10), nullptr, testing::loop_settings(0.1, 10.0, 1, 1)));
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

TEST(Hardening, LoopStopsWhenAStateStopsBeingFinite) {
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

// ---- scenario scale ----

Scenario rendezvous_with(const std::vector<std::string>& overrides) {
  return load_scenario(testing::source_path("scenarios/rendezvous-4.yaml"), overrides);
}

std::string input_error_of(const std::vector<std::string>& overrides) {
  try {
    rendezvous_with(overrides);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(Hardening, ScenarioRefusesNumbersBeyondThePhysicalScale) {
  const std::string far = input_error_of({"problem.goal.center_m=[1e308, 0]"});
  EXPECT_THAT(far, HasSubstr("key 'problem.goal.center_m[0]'"));
  EXPECT_THAT(far, HasSubstr("<= 1e+07 for a key in m)"));
  const std::string listed = input_error_of(
      {"problem.agents=[{name: r1, position_m: [-1e300, 0]}, {name: r2, position_m: [1, 1]}]"});
  EXPECT_THAT(listed, HasSubstr("key 'problem.agents[0].position_m[0]'"));
  EXPECT_THAT(input_error_of({"problem.arrival_tolerance_m=-1e300"}), HasSubstr("-1e+300"));
  const std::string huge_length = input_error_of({"problem.max_speed_mps=1e300"});
  EXPECT_THAT(huge_length, HasSubstr("key 'problem.max_speed_mps'"));
  EXPECT_THAT(huge_length, HasSubstr("1e+300 is beyond skein's physical scale"));
  EXPECT_THAT(huge_length, HasSubstr("<= 100000 for a key in m/s"));
  EXPECT_THAT(huge_length, Not(HasSubstr("000000000000")));
  EXPECT_THAT(input_error_of({"duration_s=1e300"}), HasSubstr("for a key in s"));
  EXPECT_THAT(input_error_of({"horizon.dt_s=1e300"}), HasSubstr("key 'horizon.dt_s'"));
  // At the limits themselves, accepted.
  EXPECT_EQ(input_error_of({"problem.max_speed_mps=100000"}), "");
}

TEST(Hardening, ScenarioRefusesAbsurdWeightsAndTickCounts) {
  const std::string weight = input_error_of({"costs.rendezvous.effort=1e308"});
  EXPECT_THAT(weight, HasSubstr("key 'costs.rendezvous.effort'"));
  EXPECT_THAT(weight, HasSubstr("a weight must be in [0, 1e12]"));
  const std::string ticks = input_error_of({"duration_s=1e8", "base_period_s=0.5"});
  EXPECT_THAT(ticks, HasSubstr("key 'duration_s'"));
  EXPECT_THAT(ticks, HasSubstr("at most 100000000 ticks"));
  EXPECT_THAT(input_error_of({"horizon.steps=1001"}), HasSubstr("must be in [1, 1000]"));
}

TEST(Hardening, SolverOverridesQuoteTheName) {
  EXPECT_EQ(solver_override("de"), "solver={name: 'de'}");
  EXPECT_EQ(solver_override("a'}, x: {"), "solver={name: 'a''}, x: {'}");
  const Scenario scenario = rendezvous_with({solver_override("it's}")});
  EXPECT_EQ(scenario.solver, "it's}");
}

// ---- output directories ----

TEST(Hardening, OutputDirectoryIsCheckedBeforeAnyWork) {
  testing::TempDir dir;
  EXPECT_NO_THROW(check_run_directory_target(dir / "new" / "run"));
  EXPECT_FALSE(std::filesystem::exists(dir / "new")) << "the check writes nothing";
  try {
    check_run_directory_target("/proc/skein-cannot-write-here");
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("cannot be written"));
  }
  // A name that fits alone but not with the staging directory's ".NAME.tmp-PID-N".
  try {
    check_run_directory_target(dir / std::string(240, 'r'));
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("staging directory"));
  }
  EXPECT_THROW(check_run_directory_target(dir / std::string(300, 'r')), InputError);
  testing::write_text(dir / "file", "x");
  EXPECT_THROW(check_run_directory_target(dir / "file" / "run"), InputError);
  EXPECT_NO_THROW(check_run_directory_target((dir / "run").string() + "/"));  // runs/x/
  const auto leftovers = std::distance(std::filesystem::directory_iterator(dir.path()),
                                       std::filesystem::directory_iterator());
  EXPECT_EQ(leftovers, 1) << "no probe directory is left behind";
}

TEST(Hardening, StaleStagingDirectoriesOfDeadProcessesAreRemoved) {
  testing::TempDir dir;
  // pid 2^22 + 1 is above Linux's largest pid, so no process has it; pid 1 always runs.
  const auto dead = dir / ".run.tmp-4194305-1";
  const auto alive = dir / ".run.tmp-1-1";
  const auto retired = dir / ".other.old-4194305-3";
  // Named like staging, without skein's marker: a user's directory, never touched.
  const auto unmarked = dir / ".run.tmp-4194305-2";
  const auto lookalike = dir / ".run.tmp-4194305-2x";
  for (const auto& path : {dead, alive, retired, unmarked, lookalike}) {
    std::filesystem::create_directories(path);
  }
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  testing::write_text(dead / ".skein-staging", "4194305 " + std::string(host) + "\n");
  testing::write_text(alive / ".skein-staging", "1 " + std::string(host) + "\n");
  testing::write_text(lookalike / ".skein-staging", "4194305 " + std::string(host) + "\n");
  testing::write_text(retired / "summary.json", "{}");
  write_directory_atomically(dir / "run", "summary.json", [](const std::filesystem::path& staging) {
    testing::write_text(staging / "summary.json", "{}");
  });
  EXPECT_FALSE(std::filesystem::exists(dead));
  EXPECT_TRUE(std::filesystem::exists(alive)) << "another skein may still be writing it";
  EXPECT_TRUE(std::filesystem::exists(unmarked));
  EXPECT_TRUE(std::filesystem::exists(lookalike));
  EXPECT_TRUE(std::filesystem::exists(dir / "run" / "summary.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "run" / ".skein-staging"));
  // A retired directory of another name is that name's business.
  EXPECT_TRUE(std::filesystem::exists(retired));
  write_directory_atomically(dir / "other", "summary.json", [](const std::filesystem::path& s) {
    testing::write_text(s / "summary.json", "{\"new\": 1}");
  });
  EXPECT_FALSE(std::filesystem::exists(retired));
  EXPECT_EQ(testing::read_text(dir / "other" / "summary.json"), "{\"new\": 1}");
}

TEST(Hardening, AFailedWriteLeavesNothingUnderTheFinalName) {
  testing::TempDir dir;
  EXPECT_THROW(write_directory_atomically(dir / "run", "summary.json",
                                          [](const std::filesystem::path& staging) {
                                            testing::write_text(staging / "half.csv", "1,2");
                                            throw Error("disk full");
                                          }),
               Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "run"));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace skein
