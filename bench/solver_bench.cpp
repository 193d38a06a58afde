// Micro-benchmarks of the hot paths: one local-problem evaluation, one solve per
// backend on a rendezvous local problem, the evolutionary backends' own per-trial
// overhead on trivially cheap functions, and a short closed-loop run.
//
//   build/bin/skein_bench --benchmark_filter=Overhead --benchmark_repetitions=5
//   build/bin/skein_bench --benchmark_filter=DeOwnWork --benchmark_repetitions=3
//
// `ns_per_trial` is the solve's time divided by its objective evaluations (the initial
// population included); on the constant function it is all algorithm overhead.
#include <benchmark/benchmark.h>
#include <hwy/targets.h>

#include <algorithm>
#include <string>
#include <vector>

#include "skein/framework/lanes/lane_math.hpp"
#include "skein/framework/optimization/function_problem.hpp"
#include "skein/framework/mpc/mpc_problem.hpp"
#include "skein/framework/random.hpp"
#include "skein/scenario/scenario_run.hpp"
#include "skein/plugins/builtin_plugins.hpp"
#include "skein/rendezvous/double_integrator.hpp"
#include "skein/rendezvous/rendezvous_costs.hpp"
#include "skein/solvers/builtin_solvers.hpp"
#include "skein/solvers/de.hpp"
#include "skein/solvers/ga.hpp"
#include "skein/solvers/glpso.hpp"
#include "skein/solvers/pso.hpp"
#include "skein/solvers/shade.hpp"
#include "captured_problem.hpp"

namespace {

using namespace skein;

// One rendezvous agent's local problem: N = 5, three neighbours, every term on.
MpcProblem rendezvous_problem() {
  auto dynamics = std::make_shared<rendezvous::DoubleIntegrator>(2.0, 4.0);
  auto cost = std::make_shared<Cost>();
  const Eigen::Vector2d goal(4.0, 4.0);
  cost->add(std::make_shared<rendezvous::TerminalTerm>(goal), 10.0);
  cost->add(std::make_shared<rendezvous::TerminalSpeedTerm>(), 10.0);
  cost->add(std::make_shared<rendezvous::TrackingTerm>(goal), 1.0);
  cost->add(std::make_shared<rendezvous::EffortTerm>(), 1.0);
  cost->add(std::make_shared<rendezvous::ConsistencyTerm>(), 5.0);
  cost->add(std::make_shared<rendezvous::CollisionTerm>(5.0), 1e4);
  const Horizon horizon{5, 0.5};
  std::vector<NeighbourPrediction> neighbours;
  for (int j = 1; j <= 3; ++j) {
    NeighbourPrediction n;
    n.agent_id = j;
    n.states = Eigen::MatrixXd::Zero(4, horizon.steps + 1);
    n.positions_m = Eigen::Matrix3Xd::Zero(3, horizon.steps + 1);
    n.positions_m.row(0).setConstant(3.0 * j);
    neighbours.push_back(n);
  }
  return MpcProblem(0, 0.0, dynamics, horizon, Eigen::Vector4d(0, 0, 1, 0), cost, neighbours,
                    Eigen::MatrixXd::Zero(4, horizon.steps + 1));
}

void BM_RendezvousLocalProblemEvaluate(benchmark::State& state) {
  const MpcProblem problem = rendezvous_problem();
  const Eigen::VectorXd plan = Eigen::VectorXd::Constant(problem.dimension(), 0.3);
  for (auto _ : state) benchmark::DoNotOptimize(problem.evaluate(plan));
}
BENCHMARK(BM_RendezvousLocalProblemEvaluate);

// One formation wing's local problem as a run built it: paper-sim2's uav2 at t = 5 s (4
// neighbours) and a table7-40 wing at t = 2 s (the neighbours culling leaves).
void BM_FormationLocalProblemEvaluate(benchmark::State& state, const std::string& scenario,
                                      int agent, double time_s) {
  const MpcProblem problem = bench::captured_problem(
      std::string(SKEIN_SOURCE_DIR) + "/scenarios/" + scenario, agent, time_s);
  const Eigen::VectorXd plan = 0.5 * (problem.lower_bounds() + problem.upper_bounds()) +
                               0.1 * (problem.upper_bounds() - problem.lower_bounds());
  for (auto _ : state) benchmark::DoNotOptimize(problem.evaluate(plan));
  state.counters["neighbours"] = static_cast<double>(problem.neighbours().size());
}
BENCHMARK_CAPTURE(BM_FormationLocalProblemEvaluate, paper_sim2_wing, "paper-sim2.yaml", 1, 5.0);
BENCHMARK_CAPTURE(BM_FormationLocalProblemEvaluate, table7_40_wing, "table7-40.yaml", 20, 2.0);

// One generation of 30 candidates (the paper's population) on a formation wing's local
// problem, side by side: one candidate at a time through evaluate() and
// evaluate_constraints(), as the population backends evaluated before, and in one
// evaluate_batch() call, as they do now. With `safety: verified` the problem carries the
// scheme's separation and floor constraints, which the scalar path rolls the plan out
// for again; the batch rolls each candidate out once for both. Without constraints the
// two paths do the same work.
//
//   build/bin/skein_bench --benchmark_filter=FormationGeneration --benchmark_repetitions=5
void BM_FormationGeneration(benchmark::State& state, const std::string& scenario, int agent,
                            double time_s, bool verified) {
  const MpcProblem problem = bench::captured_problem(
      std::string(SKEIN_SOURCE_DIR) + "/scenarios/" + scenario, agent, time_s,
      verified ? std::vector<std::string>{"safety=verified"} : std::vector<std::string>{});
  constexpr int population = 30;
  Random random(7);
  Eigen::MatrixXd candidates(problem.dimension(), population);
  for (int k = 0; k < population; ++k) {
    for (int i = 0; i < problem.dimension(); ++i) {
      candidates(i, k) = random.uniform(problem.lower_bounds()[i], problem.upper_bounds()[i]);
    }
  }
  // 0: the scalar path; 1: the batch in lanes on this machine's best target; 2 and 3:
  // the batch forced onto AVX2 and onto Highway's portable baseline (where MpcProblem
  // keeps to the scalar path), side by side.
  const bool batch = state.range(0) >= 1;
  if (state.range(0) == 2) hwy::SetSupportedTargetsForTest(HWY_AVX2);
  if (state.range(0) == 3) hwy::SetSupportedTargetsForTest(HWY_STATIC_TARGET);
  Eigen::VectorXd costs(population);
  Eigen::MatrixXd values(problem.constraint_count(), population);
  for (auto _ : state) {
    if (batch) {
      problem.evaluate_batch(candidates, costs, values);
    } else {
      for (int k = 0; k < population; ++k) {
        costs[k] = problem.evaluate(candidates.col(k));
        if (problem.constraint_count() > 0) {
          problem.evaluate_constraints(candidates.col(k), values.col(k));
        }
      }
    }
    benchmark::DoNotOptimize(costs.data());
    benchmark::DoNotOptimize(values.data());
  }
  state.SetItemsProcessed(state.iterations() * population);
  const std::string target = skein::lanes::lane_target();
  state.SetLabel(!batch ? "scalar"
                 : skein::lanes::lane_count() >= 4
                     ? "batch, lanes " + target
                     : "batch on the scalar path (" + target + " has no vectors)");
  hwy::SetSupportedTargetsForTest(0);
  state.counters["constraints"] = problem.constraint_count();
}
BENCHMARK_CAPTURE(BM_FormationGeneration, paper_sim2_wing, "paper-sim2.yaml", 1, 5.0, false)
    ->DenseRange(0, 3);
BENCHMARK_CAPTURE(BM_FormationGeneration, paper_sim2_wing_verified, "paper-sim2.yaml", 1, 5.0, true)
    ->DenseRange(0, 3);
BENCHMARK_CAPTURE(BM_FormationGeneration, table7_40_wing_verified, "table7-40.yaml", 20, 2.0, true)
    ->DenseRange(0, 3);

// The paper's DE budget (30 individuals, 300 generations, no early stop) on one local
// problem: the unit of work behind Table 7.
void BM_DeSolveRendezvousPaperBudget(benchmark::State& state) {
  const MpcProblem problem = rendezvous_problem();
  solvers::DeOptions options;
  options.stopping.stall_generations = 0;
  solvers::DeSolver de(options);
  std::uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(de.solve(problem, {}, ++seed).cost);
  state.SetItemsProcessed(state.iterations() * (30 + 30 * 300));
}
BENCHMARK(BM_DeSolveRendezvousPaperBudget)->Unit(benchmark::kMillisecond);

// Time per objective evaluation, as a counter in nanoseconds: the rate counter's
// inverse is seconds per unit, so counting units of 1e-9 trials gives ns per trial.
void count_trials(benchmark::State& state, long long evaluations) {
  state.counters["ns_per_trial"] =
      benchmark::Counter(static_cast<double>(evaluations) * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["evaluations"] =
      benchmark::Counter(static_cast<double>(evaluations), benchmark::Counter::kAvgIterations);
}

// The paper's budget for every evolutionary backend: 30 individuals, 300 generations,
// no early stop, so every solve does the same number of evaluations.
skein::OptionMap paper_budget() {
  return {{"population", "30"}, {"max_generations", "300"}, {"stall_generations", "0"}};
}

const std::vector<std::string>& evolutionary_backends() {
  static const std::vector<std::string> names = {"de",  "pre-dmpc-de", "shade",
                                                 "pso", "ga",          "glpso"};
  return names;
}

// 15-D test functions of negligible cost: a sphere (about 5 ns) and the constant 0,
// where the solve's time is the algorithm's alone.
FunctionProblem cheap_problem(bool constant) {
  FunctionProblem::Objective objective;
  if (constant) {
    objective = [](const Eigen::Ref<const Eigen::VectorXd>&) { return 0.0; };
  } else {
    objective = [](const Eigen::Ref<const Eigen::VectorXd>& x) { return x.squaredNorm(); };
  }
  return FunctionProblem(constant ? "zero-15" : "sphere-15", Eigen::VectorXd::Constant(15, -5.0),
                         Eigen::VectorXd::Constant(15, 5.0), std::move(objective));
}

// Solves `problem` once per iteration, a new seed each, and reports the time per trial.
void time_solves(benchmark::State& state, Solver& solver, const LocalProblem& problem,
                 const WarmStart& warm) {
  std::uint64_t seed = 0;
  long long evaluations = 0;
  for (auto _ : state) {
    const SolveResult result = solver.solve(problem, warm, ++seed);
    evaluations += result.evaluations;
    benchmark::DoNotOptimize(result.cost);
  }
  count_trials(state, evaluations);
}

void BM_Overhead(benchmark::State& state, const std::string& backend, bool constant) {
  const FunctionProblem problem = cheap_problem(constant);
  const auto solver = solvers::builtin_solvers().make(backend, paper_budget());
  WarmStart warm;  // pre-dmpc-de seeds one individual with it; the others ignore it
  warm.previous_best = Eigen::VectorXd::Constant(problem.dimension(), 1.0);
  time_solves(state, *solver, problem, warm);
}

// DE's own work a trial on each dispatch target, side by side in one run, for a bounds
// policy: the sphere's trials (its evaluation is a few ns of the figure). 0: this
// machine's best target; 1: AVX2; 2: Highway's portable baseline, where the trial is
// built component by component and the engine refills two words at a time.
void BM_DeOwnWork(benchmark::State& state, const std::string& bounds) {
  const FunctionProblem problem = cheap_problem(false);
  OptionMap options = paper_budget();
  options["bounds"] = bounds;
  const auto solver = solvers::builtin_solvers().make("de", options);
  if (state.range(0) == 1) hwy::SetSupportedTargetsForTest(HWY_AVX2);
  if (state.range(0) == 2) hwy::SetSupportedTargetsForTest(HWY_STATIC_TARGET);
  state.SetLabel(skein::lanes::lane_target());
  time_solves(state, *solver, problem, {});
  hwy::SetSupportedTargetsForTest(0);
}
BENCHMARK_CAPTURE(BM_DeOwnWork, midpoint, "midpoint")
    ->DenseRange(0, 2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DeOwnWork, resample, "resample")
    ->DenseRange(0, 2)
    ->Unit(benchmark::kMillisecond);

// One solve per backend on the rendezvous local problem: the evolutionary ones at the
// paper's budget, the gradient ones with their defaults.
void BM_SolveRendezvous(benchmark::State& state, const std::string& backend) {
  const MpcProblem problem = rendezvous_problem();
  const auto& registry = solvers::builtin_solvers();
  const auto& evolutionary_names = evolutionary_backends();
  const bool evolutionary = std::find(evolutionary_names.begin(), evolutionary_names.end(),
                                      backend) != evolutionary_names.end();
  const auto solver = registry.make(backend, evolutionary ? paper_budget() : OptionMap{});
  WarmStart warm;
  warm.previous_best = Eigen::VectorXd::Constant(problem.dimension(), 0.3);
  time_solves(state, *solver, problem, warm);
}

void register_solver_benchmarks() {
  for (const std::string& backend : evolutionary_backends()) {
    benchmark::RegisterBenchmark(("BM_Overhead/sphere15/" + backend).c_str(), BM_Overhead, backend,
                                 false)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_Overhead/zero15/" + backend).c_str(), BM_Overhead, backend,
                                 true)
        ->Unit(benchmark::kMillisecond);
  }
  for (const SolverInfo& info : solvers::builtin_solvers().list()) {
    if (!info.available) continue;
    benchmark::RegisterBenchmark(("BM_SolveRendezvous/" + info.name).c_str(), BM_SolveRendezvous,
                                 info.name)
        ->Unit(benchmark::kMillisecond);
  }
}

// rendezvous-4 for 5 simulated seconds (10 decision steps of 4 agents), threads = arg.
void BM_RendezvousClosedLoop(benchmark::State& state) {
  const Scenario scenario = load_scenario(
      std::string(SKEIN_SOURCE_DIR) + "/scenarios/rendezvous-4.yaml", {"duration_s=5"});
  for (auto _ : state) {
    ScenarioRun run(scenario, plugins::builtin_plugins(), solvers::builtin_solvers(),
                    static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(run.run().record.tick_count());
  }
}
BENCHMARK(BM_RendezvousClosedLoop)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  register_solver_benchmarks();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
