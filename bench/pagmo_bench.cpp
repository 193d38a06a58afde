// skein's `de` against pagmo2's `de` on the same problems with the same budget.
// Run: build/bin/skein_pagmo_bench [--seeds S] [--repeats R] [--problem NAME]
//
// Both sides run DE/rand/1/bin (pagmo variant 7) with F = 0.6, CR = 0.6, 30 individuals
// and exactly 300 generations: skein with stopping.stall_generations = 0, pagmo with
// ftol = xtol = 0 (its stops test `< tol`, never true at 0). Out-of-box components are
// redrawn uniformly in the box on both sides (skein bounds "resample" is what pagmo's
// de does). Both call the very same objective through one counting wrapper, so the
// evaluation count and the cost of an evaluation are equal by construction. skein's
// de hands the wrapper a generation at a time (evaluate_batch), which a formation
// wing's MpcProblem evaluates in SIMD lanes; pagmo's de evaluates point by point, so on
// the formation wings the time difference is the algorithms' own work and the lanes. pagmo's
// algorithm is called directly in this thread (no island, no batch evaluator; pagmo 2.18's de has
// none), as is skein's solver.
//
// The two differ in what this harness cannot equalise: pagmo may draw r1, r2, r3 equal
// to the target i (skein never does), and the random streams differ, so costs are
// compared as distributions over seeds, not per seed.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <time.h>

#include <CLI/CLI.hpp>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>

#include "captured_problem.hpp"
#include "skein/framework/mpc/mpc_problem.hpp"
#include "skein/framework/optimization/function_problem.hpp"
#include "skein/framework/optimization/test_functions.hpp"
#include "skein/plugins/builtin_plugins.hpp"
#include "skein/scenario/scenario.hpp"
#include "skein/scenario/scenario_run.hpp"
#include "skein/solvers/builtin_solvers.hpp"
#include "skein/solvers/de.hpp"

namespace {

using namespace skein;
using Clock = std::chrono::steady_clock;

// This thread's CPU time, s: on a machine shared with other work it leaves out the time
// the thread waited for a core, which wall time counts.
double thread_cpu_s() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

// Wall and thread-CPU time since construction.
class Stopwatch {
 public:
  Stopwatch() : wall_start_(Clock::now()), cpu_start_s_(thread_cpu_s()) {}
  double wall_s() const {
    return std::chrono::duration<double>(Clock::now() - wall_start_).count();
  }
  double cpu_s() const { return thread_cpu_s() - cpu_start_s_; }

 private:
  Clock::time_point wall_start_;
  double cpu_start_s_;
};

constexpr int kPopulation = 30;
constexpr int kGenerations = 300;
constexpr double kDifferentialWeight = 0.6;  // F
constexpr double kCrossoverRate = 0.6;       // CR
constexpr unsigned kPagmoRandOneBin = 7;     // pagmo::de variant 7: DE/rand/1/bin
constexpr long long kBudget = kPopulation + static_cast<long long>(kPopulation) * kGenerations;

// Forwards to a problem and counts the evaluations: both libraries solve this object,
// so each side's count is read from the same place.
class CountedProblem final : public LocalProblem {
 public:
  explicit CountedProblem(std::shared_ptr<const LocalProblem> inner) : inner_(std::move(inner)) {}
  int dimension() const override { return inner_->dimension(); }
  const Eigen::VectorXd& lower_bounds() const override { return inner_->lower_bounds(); }
  const Eigen::VectorXd& upper_bounds() const override { return inner_->upper_bounds(); }
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& decision) const override {
    ++evaluations_;
    if (recorded_ != nullptr) recorded_->emplace_back(decision);
    return inner_->evaluate(decision);
  }
  // skein's population backends evaluate a generation as one batch, which the inner
  // problem runs in SIMD lanes where it can (an MpcProblem does); pagmo's de evaluates
  // point by point. Both count here, one per candidate.
  void evaluate_batch(const Eigen::Ref<const Eigen::MatrixXd>& decisions,
                      Eigen::Ref<Eigen::VectorXd> costs,
                      Eigen::Ref<Eigen::MatrixXd> constraint_values) const override {
    evaluations_ += decisions.cols();
    if (recorded_ != nullptr) {
      for (Eigen::Index k = 0; k < decisions.cols(); ++k) recorded_->emplace_back(decisions.col(k));
    }
    inner_->evaluate_batch(decisions, costs, constraint_values);
  }
  std::string label() const override { return inner_->label(); }
  long long evaluations() const { return evaluations_; }
  // While set, every evaluated point is appended to `points` (off while timing).
  void record_points(std::vector<Eigen::VectorXd>* points) const { recorded_ = points; }

 private:
  std::shared_ptr<const LocalProblem> inner_;
  mutable long long evaluations_ = 0;  // single-threaded by design of this program
  mutable std::vector<Eigen::VectorXd>* recorded_ = nullptr;
};

// A skein::LocalProblem as a pagmo user-defined problem: fitness = evaluate, bounds =
// the box. pagmo copies a UDP into its problem, so it holds a pointer; a UDP must be
// default-constructible.
struct PagmoLocalProblem {
  const CountedProblem* problem = nullptr;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    const Eigen::Map<const Eigen::VectorXd> decision(x.data(), static_cast<Eigen::Index>(x.size()));
    return {problem->evaluate(decision)};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    const auto& lower = problem->lower_bounds();
    const auto& upper = problem->upper_bounds();
    return {{lower.data(), lower.data() + lower.size()},
            {upper.data(), upper.data() + upper.size()}};
  }
  std::string get_name() const { return problem->label(); }
};

struct BenchProblem {
  std::string name;
  std::string origin;  // where it comes from, for the table's notes
  std::shared_ptr<const LocalProblem> problem;
};

std::shared_ptr<const LocalProblem> box_function(const std::string& label, int dim,
                                                 FunctionProblem::Objective objective) {
  return std::make_shared<FunctionProblem>(label, Eigen::VectorXd::Constant(dim, -5.0),
                                           Eigen::VectorXd::Constant(dim, 5.0),
                                           std::move(objective));
}

// A wing's problem as its run built it (captured_problem.hpp); pagmo's de takes no
// constraints, so a problem with some is refused.
std::shared_ptr<const MpcProblem> wing_problem(const std::string& scenario_file, int agent,
                                               double time_s) {
  auto problem = std::make_shared<const MpcProblem>(bench::captured_problem(
      std::string(SKEIN_SOURCE_DIR) + "/scenarios/" + scenario_file, agent, time_s));
  if (problem->constraint_count() != 0) {
    throw std::runtime_error(scenario_file +
                             ": the captured problem has constraints, which "
                             "pagmo's de cannot take");
  }
  return problem;
}

// "table7-40.yaml, agent 20 at t = 2 s, 3 neighbour predictions"
std::string wing_label(const std::string& scenario_file, const MpcProblem& problem) {
  std::ostringstream text;
  text << scenario_file << ", agent " << problem.agent_id() << " at t = " << problem.time_s()
       << " s, " << problem.neighbours().size() << " neighbour predictions (after culling)";
  return text.str();
}

std::vector<BenchProblem> all_problems() {
  std::vector<BenchProblem> problems;
  problems.push_back({"sphere-15", "sum x_i^2, box [-5, 5]^15",
                      box_function("sphere-15", 15, [](const Eigen::Ref<const Eigen::VectorXd>& x) {
                        return x.squaredNorm();
                      })});
  problems.push_back({"rosenbrock-15", "sum 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2, box [-5, 5]^15",
                      box_function("rosenbrock-15", 15, RosenbrockFunction{})});
  const auto sim2 = wing_problem("paper-sim2.yaml", 1, 5.0);
  problems.push_back({"paper-sim2 wing", wing_label("paper-sim2.yaml", *sim2), sim2});
  const auto table7 = wing_problem("table7-40.yaml", 20, 2.0);
  problems.push_back({"table7-40 wing", wing_label("table7-40.yaml", *table7), table7});
  return problems;
}

struct Solve {
  double wall_s = 0.0;
  double cpu_s = 0.0;
  long long evaluations = 0;  // counted by the wrapper
  double cost = 0.0;
};

Solve solve_skein(const CountedProblem& problem, std::uint64_t seed) {
  solvers::DeOptions options;
  options.population = kPopulation;
  options.differential_weight = kDifferentialWeight;
  options.crossover_rate = kCrossoverRate;
  options.bounds = "resample";  // pagmo's de redraws out-of-box components in the box
  options.stopping.max_generations = kGenerations;
  options.stopping.stall_generations = 0;
  solvers::DeSolver de(options);
  const long long before = problem.evaluations();
  const Stopwatch watch;
  const SolveResult result = de.solve(problem, {}, seed);
  const double wall_s = watch.wall_s(), cpu_s = watch.cpu_s();
  const long long counted = problem.evaluations() - before;
  if (counted != result.evaluations || result.iterations != kGenerations) {
    throw std::runtime_error("skein de on " + problem.label() + ": " + std::to_string(counted) +
                             " evaluations counted, " + std::to_string(result.evaluations) +
                             " reported, " + std::to_string(result.iterations) + " generations");
  }
  return {wall_s, cpu_s, counted, result.cost};
}

Solve solve_pagmo(const pagmo::problem& udp_problem, const CountedProblem& problem,
                  std::uint64_t seed) {
  const auto pagmo_seed = static_cast<unsigned>(seed);
  const pagmo::algorithm algorithm{pagmo::de(kGenerations, kDifferentialWeight, kCrossoverRate,
                                             kPagmoRandOneBin, 0.0, 0.0, pagmo_seed)};
  const long long before = problem.evaluations();
  const Stopwatch watch;
  pagmo::population population{udp_problem, kPopulation, pagmo_seed};
  population = algorithm.evolve(population);
  const double wall_s = watch.wall_s(), cpu_s = watch.cpu_s();
  const long long counted = problem.evaluations() - before;
  const auto reported = static_cast<long long>(population.get_problem().get_fevals());
  if (counted != reported) {
    throw std::runtime_error("pagmo de on " + problem.label() + ": " + std::to_string(counted) +
                             " evaluations counted, " + std::to_string(reported) + " reported");
  }
  return {wall_s, cpu_s, counted, population.champion_f()[0]};
}

// One evaluation's median thread-CPU time, ns, over the points a skein solve with
// `seed` evaluates (the mix of points a solve really meets: an MPC cost is cheaper or
// dearer where the plan comes close to a neighbour or turns).
double evaluation_ns(const CountedProblem& problem, std::uint64_t seed) {
  std::vector<Eigen::VectorXd> points;
  problem.record_points(&points);
  solve_skein(problem, seed);
  problem.record_points(nullptr);
  std::vector<double> per_pass;
  double sink = 0.0;
  for (int pass = 0; pass < 5; ++pass) {
    const Stopwatch watch;
    for (const auto& point : points) sink += problem.evaluate(point);
    per_pass.push_back(1e9 * watch.cpu_s() / static_cast<double>(points.size()));
  }
  // Using the sum keeps the evaluations from being optimised away.
  if (!std::isfinite(sink)) throw std::runtime_error(problem.label() + ": non-finite cost");
  std::sort(per_pass.begin(), per_pass.end());
  return per_pass[per_pass.size() / 2];
}

// The same points' median thread-CPU time a candidate through evaluate_batch, a
// generation (30) at a time: what skein's de pays for an evaluation.
double batch_evaluation_ns(const CountedProblem& problem, std::uint64_t seed) {
  std::vector<Eigen::VectorXd> points;
  problem.record_points(&points);
  solve_skein(problem, seed);
  problem.record_points(nullptr);
  const auto count = static_cast<Eigen::Index>(points.size()) / kPopulation * kPopulation;
  Eigen::MatrixXd block(problem.dimension(), kPopulation);
  Eigen::VectorXd costs(kPopulation);
  Eigen::MatrixXd no_constraints(0, kPopulation);
  std::vector<double> per_pass;
  double sink = 0.0;
  for (int pass = 0; pass < 5; ++pass) {
    const Stopwatch watch;
    for (Eigen::Index first = 0; first < count; first += kPopulation) {
      for (int k = 0; k < kPopulation; ++k) block.col(k) = points[first + k];
      problem.evaluate_batch(block, costs, no_constraints);
      sink += costs.sum();
    }
    per_pass.push_back(1e9 * watch.cpu_s() / static_cast<double>(count));
  }
  if (!std::isfinite(sink)) throw std::runtime_error(problem.label() + ": non-finite cost");
  std::sort(per_pass.begin(), per_pass.end());
  return per_pass[per_pass.size() / 2];
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}
double mean(const std::vector<double>& values) {
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

struct Side {
  std::vector<double> wall_s;  // every timed solve
  std::vector<double> cpu_s;
  std::vector<double> costs;   // one per seed
  long long evaluations = -1;  // per solve; -1 until the first, then checked equal
};

void add(Side& side, const Solve& solve, bool first_of_seed, const std::string& what) {
  side.wall_s.push_back(solve.wall_s);
  side.cpu_s.push_back(solve.cpu_s);
  if (side.evaluations < 0) side.evaluations = solve.evaluations;
  if (solve.evaluations != side.evaluations) {
    throw std::runtime_error(what + ": evaluation count changed between solves");
  }
  if (first_of_seed) {
    side.costs.push_back(solve.cost);
  } else if (solve.cost != side.costs.back()) {
    throw std::runtime_error(what + ": the same seed gave a different cost");
  }
}

std::string fixed(double value, int digits) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << value;
  return out.str();
}
std::string general(double value) {
  std::ostringstream out;
  out << std::setprecision(3) << value;
  return out.str();
}

int process_threads() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("Threads:", 0) == 0) return std::stoi(line.substr(8));
  }
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"skein de against pagmo2 de (rand/1/bin, F 0.6, CR 0.6, 30 x 300, no early stop)"};
  int seeds = 10;
  int repeats = 3;
  std::string only;
  app.add_option("--seeds", seeds, "seeds 1..S; costs are over seeds")->check(CLI::Range(1, 1000));
  app.add_option("--repeats", repeats, "timed solves per seed and library")
      ->check(CLI::Range(1, 1000));
  app.add_option("--problem", only, "run only the problems whose name contains this");
  CLI11_PARSE(app, argc, argv);

  try {
    std::vector<BenchProblem> problems = all_problems();
    std::erase_if(problems,
                  [&](const BenchProblem& p) { return p.name.find(only) == std::string::npos; });
    if (problems.empty()) throw std::runtime_error("no problem name contains '" + only + "'");

    std::cout << "# skein de vs pagmo2 de: DE/rand/1/bin, F " << kDifferentialWeight << ", CR "
              << kCrossoverRate << ", " << kPopulation << " x " << kGenerations
              << " (no early stop), bounds resampled; " << seeds << " seeds x " << repeats
              << " repeats per library, interleaved; one thread\n\n"
              << "| problem | evaluations skein / pagmo | one evaluation (ns), scalar / batch | "
                 "skein solve, ms "
                 "CPU / wall | pagmo solve, ms CPU / wall | pagmo / skein, CPU / wall | "
                 "overhead per trial (ns) skein / pagmo | skein cost mean / median | pagmo cost "
                 "mean / median |\n"
              << "|---|---|---|---|---|---|---|---|---|\n"
              << std::flush;
    for (const auto& entry : problems) {
      CountedProblem problem(entry.problem);
      const pagmo::problem udp_problem{PagmoLocalProblem{&problem}};
      const double eval_ns = evaluation_ns(problem, 1);
      const double batch_ns = batch_evaluation_ns(problem, 1);
      Side skein_side, pagmo_side;
      for (int seed = 1; seed <= seeds; ++seed) {
        for (int r = 0; r < repeats; ++r) {
          // Alternate which library goes first, so drift in the machine's speed hits both.
          const bool skein_first = (seed + r) % 2 == 0;
          for (int turn = 0; turn < 2; ++turn) {
            if ((turn == 0) == skein_first) {
              add(skein_side, solve_skein(problem, seed), r == 0, "skein on " + entry.name);
            } else {
              add(pagmo_side, solve_pagmo(udp_problem, problem, seed), r == 0,
                  "pagmo on " + entry.name);
            }
          }
        }
      }
      const double skein_cpu_ms = 1e3 * median(skein_side.cpu_s);
      const double pagmo_cpu_ms = 1e3 * median(pagmo_side.cpu_s);
      const double skein_wall_ms = 1e3 * median(skein_side.wall_s);
      const double pagmo_wall_ms = 1e3 * median(pagmo_side.wall_s);
      // Each library's time a trial less what its evaluation costs it: skein's de
      // evaluates in batches, pagmo's point by point.
      const auto overhead_ns = [&](double cpu_ms, long long evaluations, double evaluation) {
        return 1e6 * cpu_ms / static_cast<double>(evaluations) - evaluation;
      };
      std::cout << "| " << entry.name << " | " << skein_side.evaluations << " / "
                << pagmo_side.evaluations << " | " << fixed(eval_ns, 0) << " / "
                << fixed(batch_ns, 0) << " | " << fixed(skein_cpu_ms, 2) << " / "
                << fixed(skein_wall_ms, 2) << " | " << fixed(pagmo_cpu_ms, 2) << " / "
                << fixed(pagmo_wall_ms, 2) << " | " << fixed(pagmo_cpu_ms / skein_cpu_ms, 2)
                << " / " << fixed(pagmo_wall_ms / skein_wall_ms, 2) << " | "
                << fixed(overhead_ns(skein_cpu_ms, skein_side.evaluations, batch_ns), 0) << " / "
                << fixed(overhead_ns(pagmo_cpu_ms, pagmo_side.evaluations, eval_ns), 0) << " | "
                << general(mean(skein_side.costs)) << " / " << general(median(skein_side.costs))
                << " | " << general(mean(pagmo_side.costs)) << " / "
                << general(median(pagmo_side.costs)) << " |\n"
                << std::flush;
      if (skein_side.evaluations != kBudget || pagmo_side.evaluations != kBudget) {
        throw std::runtime_error(entry.name + ": a library did not spend exactly " +
                                 std::to_string(kBudget) + " evaluations");
      }
    }
    std::cout << "\nProblems:\n";
    for (const auto& entry : problems)
      std::cout << "- " << entry.name << " (" << entry.problem->dimension()
                << " variables): " << entry.origin << "\n";
    std::cout << "\nSolve times are medians over every timed solve (" << seeds * repeats
              << " per library and problem), as this thread's CPU time and as wall time; costs "
                 "are over the "
              << seeds
              << " seeds (each seed's cost is reproduced by its repeats). One evaluation: the "
                 "median CPU time over the points a skein solve evaluates, one at a time (pagmo's "
                 "way) and a generation of 30 at a time (skein's: in SIMD lanes where the "
                 "problem has them). Overhead per trial = CPU solve time / evaluations - that "
                 "library's evaluation. Threads in this process at the end: "
              << process_threads() << ".\n";
  } catch (const std::exception& error) {
    std::cerr << "skein_pagmo_bench: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
