// The pagmo backends (SKEIN_WITH_PAGMO): pagmo's evolve() one generation at a time, under
// skein's stopping rule.
#include "skein/solvers/pagmo_solver.hpp"

#include <algorithm>
#include <exception>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/bee_colony.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de1220.hpp>
#include <pagmo/algorithms/gaco.hpp>
#include <pagmo/algorithms/ihs.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>

#include "skein/framework/random.hpp"
#include "skein/solvers/bounds_policy.hpp"
#include "skein/solvers/feasibility_rule.hpp"
#include "skein/solvers/initial_population.hpp"

namespace skein::solvers {

bool pagmo_compiled_in() { return true; }

namespace {

// The local problem as pagmo sees it, every evaluation counted. pagmo's fitness is
// [cost, equalities..., inequalities...]; skein's constraints come inequalities first.
// The best cost after every `every` evaluations past the first `after`: a log for an
// algorithm that runs its whole budget in one call (pso_gen, unconstrained).
struct CostTrace {
  long long after = 0;
  long long every = 1;
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> log;
};

struct PagmoLocalProblem {
  const LocalProblem* problem = nullptr;
  long long* evaluations = nullptr;
  CostTrace* trace = nullptr;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    pagmo::vector_double f = evaluate(x);
    ++*evaluations;
    if (trace != nullptr) {
      trace->best = std::min(trace->best, f[0]);
      const long long past = *evaluations - trace->after;
      if (past > 0 && past % trace->every == 0) trace->log.push_back(trace->best);
    }
    return f;
  }

  pagmo::vector_double evaluate(const pagmo::vector_double& x) const {
    const Eigen::Map<const Eigen::VectorXd> decision(x.data(), static_cast<Eigen::Index>(x.size()));
    const int inequalities = problem->inequality_constraint_count();
    const int equalities = problem->equality_constraint_count();
    pagmo::vector_double f(static_cast<std::size_t>(1 + inequalities + equalities));
    f[0] = problem->evaluate(decision);
    if (inequalities + equalities > 0) {
      Eigen::VectorXd values(inequalities + equalities);
      problem->evaluate_constraints(decision, values);
      for (int j = 0; j < equalities; ++j)
        f[static_cast<std::size_t>(1 + j)] = values[inequalities + j];
      for (int i = 0; i < inequalities; ++i) {
        f[static_cast<std::size_t>(1 + equalities + i)] = values[i];
      }
    }
    return f;
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    const Eigen::VectorXd& lower = problem->lower_bounds();
    const Eigen::VectorXd& upper = problem->upper_bounds();
    return {{lower.data(), lower.data() + lower.size()},
            {upper.data(), upper.data() + upper.size()}};
  }
  pagmo::vector_double::size_type get_nec() const {
    return static_cast<pagmo::vector_double::size_type>(problem->equality_constraint_count());
  }
  pagmo::vector_double::size_type get_nic() const {
    return static_cast<pagmo::vector_double::size_type>(problem->inequality_constraint_count());
  }
  std::string get_name() const { return problem->label(); }
};

// A pagmo fitness vector under skein's feasibility rule.
Fitness fitness_of(const pagmo::vector_double& f, const LocalProblem& problem) {
  const int inequalities = problem.inequality_constraint_count();
  const int equalities = problem.equality_constraint_count();
  Eigen::VectorXd values(inequalities + equalities);  // skein's order
  for (int i = 0; i < inequalities; ++i)
    values[i] = f[static_cast<std::size_t>(1 + equalities + i)];
  for (int j = 0; j < equalities; ++j)
    values[inequalities + j] = f[static_cast<std::size_t>(1 + j)];
  return {f[0], total_violation(values, inequalities)};
}

// One generation's evolve() for each algorithm, seeded; `memory` keeps what the
// algorithm adapts from one call to the next, and no tolerance of pagmo's own stops it
// (skein's rule does). cmaes and xnes keep their samples inside the box.
pagmo::algorithm make_algorithm(const std::string& name, int population, unsigned seed) {
  const auto size = static_cast<unsigned>(population);
  if (name == "cmaes")
    return pagmo::algorithm{pagmo::cmaes(1, -1, -1, -1, -1, 0.5, 0.0, 0.0, true, true, seed)};
  if (name == "xnes")
    return pagmo::algorithm{pagmo::xnes(1, -1, -1, -1, -1, 0.0, 0.0, true, true, seed)};
  if (name == "sade") return pagmo::algorithm{pagmo::sade(1, 2, 1, 0.0, 0.0, true, seed)};
  if (name == "sade-ide") return pagmo::algorithm{pagmo::sade(1, 2, 2, 0.0, 0.0, true, seed)};
  if (name == "de1220") {
    return pagmo::algorithm{
        pagmo::de1220(1, pagmo::de1220_statics<void>::allowed_variants, 1, 0.0, 0.0, true, seed)};
  }
  if (name == "pso_gen") {
    return pagmo::algorithm{pagmo::pso_gen(1, 0.7298, 2.05, 2.05, 0.5, 5, 2, 4, true, seed)};
  }
  if (name == "sga") {
    return pagmo::algorithm{
        pagmo::sga(1, 0.9, 1.0, 0.02, 1.0, 2, "exponential", "polynomial", "tournament", seed)};
  }
  if (name == "gaco") {
    // Its solution archive (ker) holds at most the population.
    return pagmo::algorithm{
        pagmo::gaco(1, std::min(63u, size), 1.0, 0.0, 0.01, 1, 7, 100000, 100000, 0.0, true, seed)};
  }
  if (name == "bee_colony") return pagmo::algorithm{pagmo::bee_colony(1, 20, seed)};
  // ihs makes one harmony an iteration: a skein generation is `population` of them.
  return pagmo::algorithm{pagmo::ihs(size, 0.85, 0.35, 0.99, 1e-5, 1.0, seed)};
}

class PagmoSolver final : public Solver {
 public:
  PagmoSolver(PagmoAlgorithm algorithm, PagmoOptions options)
      : algorithm_(std::move(algorithm)), options_(std::move(options)) {
    const std::string owner = "solver '" + name() + "'";
    options_.validate(owner);
    check_population(owner, options_.population, algorithm_.least_population);
  }
  std::string name() const override { return "pagmo:" + algorithm_.name; }
  SolverCapabilities capabilities() const override { return pagmo_capabilities(algorithm_); }

 protected:
  SolveResult do_solve(const LocalProblem& problem, const WarmStart& warm_start,
                       std::uint64_t seed) override {
    try {
      return search(problem, warm_start, seed);
    } catch (const std::exception& e) {  // pagmo refuses or fails: a failed solve, not a crash
      SolveResult failed;
      failed.message = name() + ": " + e.what();
      return failed;
    }
  }

 private:
  SolveResult search(const LocalProblem& problem, const WarmStart& warm_start,
                     std::uint64_t seed) const {
    long long evaluations = 0;
    CostTrace trace;
    const bool one_call = algorithm_.name == "pso_gen";
    pagmo::problem pagmo_problem{
        PagmoLocalProblem{&problem, &evaluations, one_call ? &trace : nullptr}};
    const double tolerance = problem.constraint_count() > 0 ? problem.constraint_tolerance() : 0.0;
    if (problem.constraint_count() > 0) pagmo_problem.set_c_tol(tolerance);
    // pagmo's seeds are 32-bit: two, mixed from skein's, for the population and the
    // algorithm.
    const auto population_seed = static_cast<unsigned>(mix_seed(seed));
    const auto algorithm_seed = static_cast<unsigned>(mix_seed(seed + 1));
    pagmo::population population{pagmo_problem,
                                 static_cast<pagmo::population::size_type>(options_.population),
                                 population_seed};
    // The warm start's member: its ID and point (an algorithm that writes a new point
    // into its slot keeps the ID).
    unsigned long long inherited_id = 0;
    pagmo::vector_double inherited_x;
    if (warm_start.previous_best) {
      const Eigen::VectorXd start = clipped_into_box(
          *warm_start.previous_best, problem.lower_bounds(), problem.upper_bounds());
      inherited_x.assign(start.data(), start.data() + start.size());
      population.set_x(0, inherited_x);
      inherited_id = population.get_ID()[0];
    }
    pagmo::algorithm algorithm =
        make_algorithm(algorithm_.name, options_.population, algorithm_seed);
    ConvergenceTracker tracker(
        options_.stopping,
        static_cast<long long>(options_.population) * algorithm_.populations_per_generation,
        tolerance);
    // The best point found so far, and the best of those the search made itself (every
    // one but the warm start): cmaes, xnes and gaco replace their whole population each
    // generation, so the answer and the log are the best ever seen, as for the built-in
    // backends. While the warm start leads, the tracker is told the searched best.
    struct Seen {
      Fitness fitness;
      pagmo::vector_double x;
    };
    std::optional<Seen> best;
    std::optional<Seen> searched;
    const auto record = [&] {
      const auto& f = population.get_f();
      const auto& xs = population.get_x();
      const auto& ids = population.get_ID();
      for (std::size_t k = 0; k < f.size(); ++k) {
        const Fitness fitness = fitness_of(f[k], problem);
        if (!best || better(fitness, best->fitness, tolerance)) best = Seen{fitness, xs[k]};
        const bool from_warm_start =
            !inherited_x.empty() && ids[k] == inherited_id && xs[k] == inherited_x;
        if (!from_warm_start && (!searched || better(fitness, searched->fitness, tolerance))) {
          searched = Seen{fitness, xs[k]};
        }
      }
      const bool warm_start_leads =
          searched && best->x != searched->x && better(best->fitness, searched->fitness, tolerance);
      tracker.record(best->fitness, evaluations,
                     warm_start_leads ? std::optional<Fitness>(searched->fitness) : std::nullopt);
    };
    record();
    std::optional<SolveStatus> stop;
    if (one_call) {
      stop = whole_run(algorithm, population, tracker, best, evaluations, trace);
    } else {
      while (!(stop = tracker.stop_reason())) {
        population = algorithm.evolve(population);
        record();
      }
    }
    const auto& xs = population.get_x();
    Eigen::MatrixXd members(problem.dimension(), static_cast<Eigen::Index>(xs.size()));
    for (std::size_t k = 0; k < xs.size(); ++k) {
      members.col(static_cast<Eigen::Index>(k)) =
          Eigen::Map<const Eigen::VectorXd>(xs[k].data(), problem.dimension());
    }
    Eigen::VectorXd answer = Eigen::Map<const Eigen::VectorXd>(best->x.data(), problem.dimension());
    return tracker.result(*stop, std::move(answer), best->fitness.cost, std::move(members));
  }

  // pso_gen forgets its particles' own bests between calls of evolve(), which leaves a
  // swarm that moves a generation at a time far behind (8-14 against 3e-6 on 15-D
  // sphere at 30 x 300). It runs the whole budget in one call, and its log is the best
  // cost after each generation's evaluations (`trace`; pagmo's own log would print to
  // stdout): the stall rule and target_cost do not apply to it.
  template <class Best>
  SolveStatus whole_run(pagmo::algorithm& algorithm, pagmo::population& population,
                        ConvergenceTracker& tracker, Best& best, const long long& evaluations,
                        CostTrace& trace) const {
    long long generations = options_.stopping.max_generations;
    SolveStatus status = SolveStatus::iteration_limit;
    if (options_.stopping.max_evaluations > 0) {
      const long long affordable =
          (options_.stopping.max_evaluations - evaluations) / options_.population;
      if (affordable < generations) {
        generations = std::max(0LL, affordable);
        status = SolveStatus::evaluation_limit;
      }
    }
    if (generations == 0) return status;
    const long long before = evaluations;
    trace.log.clear();  // what the initial population's evaluations logged
    trace.after = before;
    trace.every = options_.population;
    trace.best = best->fitness.cost;
    algorithm = pagmo::algorithm{pagmo::pso_gen(static_cast<unsigned>(generations), 0.7298, 2.05,
                                                2.05, 0.5, 5, 2, 4, false,
                                                algorithm.extract<pagmo::pso_gen>()->get_seed())};
    population = algorithm.evolve(population);
    long long spent = before;
    for (const double cost : trace.log) {
      spent += options_.population;
      tracker.record(cost, spent);
    }
    const auto champion = population.champion_x();
    best->x = champion;
    best->fitness = Fitness{population.champion_f()[0], 0.0};
    return status;
  }

  PagmoAlgorithm algorithm_;
  PagmoOptions options_;
};

}  // namespace

std::unique_ptr<Solver> make_pagmo_solver(const PagmoAlgorithm& algorithm, PagmoOptions options) {
  return std::make_unique<PagmoSolver>(algorithm, std::move(options));
}

}  // namespace skein::solvers
