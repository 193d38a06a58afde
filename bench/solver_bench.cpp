// Micro-benchmarks of the hot paths: one local-problem evaluation, one DE solve at
// the paper's budget, and a short closed-loop run.
#include <benchmark/benchmark.h>

#include "skein/framework/function_problem.hpp"
#include "skein/framework/mpc_problem.hpp"
#include "skein/framework/scenario_run.hpp"
#include "skein/plugins/builtin_plugins.hpp"
#include "skein/rendezvous/double_integrator.hpp"
#include "skein/rendezvous/rendezvous_costs.hpp"
#include "skein/solvers/builtin_solvers.hpp"
#include "skein/solvers/de.hpp"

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

void BM_DeSphere15(benchmark::State& state) {
  const FunctionProblem sphere(
      "sphere-15", Eigen::VectorXd::Constant(15, -5.0), Eigen::VectorXd::Constant(15, 5.0),
      [](const Eigen::Ref<const Eigen::VectorXd>& x) { return x.squaredNorm(); });
  solvers::DeOptions options;
  options.stopping.stall_generations = 0;
  solvers::DeSolver de(options);
  std::uint64_t seed = 0;
  for (auto _ : state) benchmark::DoNotOptimize(de.solve(sphere, {}, ++seed).cost);
}
BENCHMARK(BM_DeSphere15)->Unit(benchmark::kMillisecond);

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

BENCHMARK_MAIN();
