#include "skein/solvers/ga.hpp"

#include <numeric>

#include "skein/framework/random.hpp"
#include "skein/solvers/bounds_policy.hpp"
#include "skein/solvers/initial_population.hpp"

namespace skein::solvers {

void GaOptions::validate() const {
  const std::string owner = "solver 'ga'";
  check_population(owner, population, 2);
  if (!(crossover_probability >= 0.0 && crossover_probability <= 1.0)) {
    reject_option(owner, "crossover_probability", "in [0, 1]",
                  format_option_value(crossover_probability));
  }
  if (!(mutation_probability >= 0.0 && mutation_probability <= 1.0)) {
    reject_option(owner, "mutation_probability", "in [0, 1]",
                  format_option_value(mutation_probability));
  }
  if (tournament_size < 1) {
    reject_option(owner, "tournament_size", ">= 1", std::to_string(tournament_size));
  }
  if (elites < 0 || elites >= population) {
    reject_option(owner, "elites", "in [0, population)", std::to_string(elites));
  }
  stopping.validate(owner);
}

GaSolver::GaSolver(GaOptions options) : options_(std::move(options)) { options_.validate(); }

SolverCapabilities GaSolver::capabilities() const {
  SolverCapabilities capabilities;
  capabilities.stochastic = true;
  capabilities.handles_constraints = true;  // feasibility first (feasibility_rule.hpp)
  return capabilities;
}

SolveResult GaSolver::do_solve(const LocalProblem& problem, const WarmStart&, std::uint64_t seed) {
  const int dim = problem.dimension();
  const int size = options_.population;
  const auto& lower = problem.lower_bounds();
  const auto& upper = problem.upper_bounds();
  Random random(seed);
  FitnessEvaluator evaluate(problem);

  InitialPopulation initial = random_population(problem, evaluate, size, random);
  Eigen::MatrixXd population = std::move(initial.members);  // individuals are columns
  PopulationFitness fitness = std::move(initial.fitness);
  long long evaluations = initial.evaluations;
  std::vector<int> order(size);
  const auto rank = [&] {
    std::iota(order.begin(), order.end(), 0);
    // Stable: ties keep index order, so the run does not depend on the sort's internals.
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return evaluate.better(fitness[a], fitness[b]); });
  };
  const auto tournament = [&] {
    int winner = static_cast<int>(random.index(size));
    for (int t = 1; t < options_.tournament_size; ++t) {
      const int challenger = static_cast<int>(random.index(size));
      if (evaluate.better(fitness[challenger], fitness[winner])) winner = challenger;
    }
    return winner;
  };
  const auto mutate = [&](Eigen::Ref<Eigen::VectorXd> child) {
    for (int d = 0; d < dim; ++d) {
      if (random.uniform() < options_.mutation_probability)
        child[d] = random.uniform(lower[d], upper[d]);
    }
  };

  rank();
  // The best ever seen: without elites a generation's best can be worse than an
  // earlier one.
  Eigen::VectorXd best = population.col(order[0]);
  Fitness best_fitness = fitness[order[0]];
  ConvergenceTracker tracker(options_.stopping, size - options_.elites, evaluate.tolerance());
  tracker.record(best_fitness, evaluations);
  Eigen::MatrixXd next(dim, size);
  PopulationFitness next_fitness;
  next_fitness.resize(size);
  std::optional<SolveStatus> stop;
  while (!(stop = tracker.stop_reason())) {
    for (int e = 0; e < options_.elites; ++e) {
      next.col(e) = population.col(order[e]);
      next_fitness.set(e, fitness[order[e]]);
    }
    for (int slot = options_.elites; slot < size; slot += 2) {
      const int p1 = tournament();
      const int p2 = tournament();
      const bool pair = slot + 1 < size;
      if (random.uniform() < options_.crossover_probability) {
        const double a = random.uniform();
        next.col(slot) = a * population.col(p1) + (1.0 - a) * population.col(p2);
        if (pair) next.col(slot + 1) = (1.0 - a) * population.col(p1) + a * population.col(p2);
      } else {
        next.col(slot) = population.col(p1);
        if (pair) next.col(slot + 1) = population.col(p2);
      }
      for (int child = slot; child < slot + (pair ? 2 : 1); ++child) mutate(next.col(child));
    }
    // The children, bred from this generation alone, in one batch.
    evaluate(next.rightCols(size - options_.elites), next_fitness, options_.elites);
    evaluations += size - options_.elites;
    population.swap(next);
    fitness.swap(next_fitness);
    rank();
    if (evaluate.better(fitness[order[0]], best_fitness)) {
      best_fitness = fitness[order[0]];
      best = population.col(order[0]);
    }
    tracker.record(best_fitness, evaluations);
  }

  return tracker.result(*stop, std::move(best), best_fitness.cost, std::move(population));
}

}  // namespace skein::solvers
