#include "skein/solvers/de.hpp"

#include "skein/framework/random.hpp"
#include "skein/solvers/bounds_policy.hpp"
#include "skein/solvers/initial_population.hpp"

namespace skein::solvers {

void DeOptions::validate(const std::string& owner) const {
  check_population(owner, population, 4);
  if (!(differential_weight > 0.0 && differential_weight <= 2.0)) {
    reject_option(owner, "differential_weight", "in (0, 2]",
                  format_option_value(differential_weight));
  }
  if (!(crossover_rate >= 0.0 && crossover_rate <= 1.0)) {
    reject_option(owner, "crossover_rate", "in [0, 1]", format_option_value(crossover_rate));
  }
  validate_bounds_policy(bounds, owner);
  stopping.validate(owner);
}

DeSolver::DeSolver(DeOptions options, Start start) : options_(std::move(options)), start_(start) {
  options_.validate("solver '" + name() + "'");
}

SolverCapabilities DeSolver::capabilities() const {
  SolverCapabilities capabilities;
  capabilities.stochastic = true;
  capabilities.handles_constraints = true;  // feasibility first (feasibility_rule.hpp)
  capabilities.uses_previous_best = start_ == Start::warm;
  return capabilities;
}

SolveResult DeSolver::do_solve(const LocalProblem& problem, const WarmStart& warm_start,
                               std::uint64_t seed) {
  const int dim = problem.dimension();
  const int size = options_.population;
  const auto& lower = problem.lower_bounds();
  const auto& upper = problem.upper_bounds();
  const BoundsPolicy policy = parse_bounds_policy(options_.bounds, "solver '" + name() + "'");
  Random random(seed);
  FitnessEvaluator evaluate(problem);

  // eq. 3-11: the shifted previous best takes the place of the first random individual
  // (drawn all the same, so the random stream is the one `de` sees).
  InitialPopulation initial = random_population(
      problem, evaluate, size, random,
      start_ == Start::warm ? warm_start.previous_best : std::optional<Eigen::VectorXd>());
  Eigen::MatrixXd population = std::move(initial.members);  // individuals are columns
  PopulationFitness fitness = std::move(initial.fitness);
  Eigen::Index best = initial.best;
  long long evaluations = initial.evaluations;

  ConvergenceTracker tracker(options_.stopping, size, evaluate.tolerance());
  tracker.record(fitness[best], evaluations);

  Eigen::MatrixXd next = population;
  PopulationFitness next_fitness = fitness;
  Eigen::VectorXd trial(dim);
  std::optional<SolveStatus> stop;
  while (!(stop = tracker.stop_reason())) {
    for (int i = 0; i < size; ++i) {
      int r1, r2, r3;
      do r1 = static_cast<int>(random.index(size));
      while (r1 == i);
      do r2 = static_cast<int>(random.index(size));
      while (r2 == i || r2 == r1);
      do r3 = static_cast<int>(random.index(size));
      while (r3 == i || r3 == r1 || r3 == r2);
      const auto forced = static_cast<Eigen::Index>(random.index(dim));
      for (Eigen::Index d = 0; d < dim; ++d) {
        const bool from_mutant = d == forced || random.uniform() < options_.crossover_rate;
        trial[d] = from_mutant ? population(d, r1) + options_.differential_weight *
                                                         (population(d, r2) - population(d, r3))
                               : population(d, i);
      }
      repair(policy, trial, population.col(i), lower, upper, random);
      const Fitness candidate = evaluate(trial);
      ++evaluations;
      if (evaluate.no_worse(candidate, fitness[i])) {
        next.col(i) = trial;
        next_fitness.set(i, candidate);
      } else {
        next.col(i) = population.col(i);
        next_fitness.set(i, fitness[i]);
      }
    }
    population.swap(next);
    fitness.swap(next_fitness);
    best = best_member(fitness, evaluate);
    tracker.record(fitness[best], evaluations);
  }

  Eigen::VectorXd answer = population.col(best);  // before the population moves
  return tracker.result(*stop, std::move(answer), fitness.costs[best], std::move(population));
}

}  // namespace skein::solvers
