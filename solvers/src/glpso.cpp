#include "skein/solvers/glpso.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "skein/framework/random.hpp"
#include "skein/solvers/bounds_policy.hpp"
#include "skein/solvers/initial_population.hpp"

namespace skein::solvers {

void GlpsoOptions::validate() const {
  const std::string owner = "solver 'glpso'";
  check_population(owner, population, 2);
  if (!(inertia >= 0.0 && inertia <= 1.0)) {
    reject_option(owner, "inertia", "in [0, 1]", format_option_value(inertia));
  }
  if (!(acceleration > 0.0 && std::isfinite(acceleration))) {
    reject_option(owner, "acceleration", "finite and > 0", format_option_value(acceleration));
  }
  if (!(mutation_probability >= 0.0 && mutation_probability <= 1.0)) {
    reject_option(owner, "mutation_probability", "in [0, 1]",
                  format_option_value(mutation_probability));
  }
  if (stagnation_generations < 0) {
    reject_option(owner, "stagnation_generations", ">= 0", std::to_string(stagnation_generations));
  }
  if (!(tournament_fraction > 0.0 && tournament_fraction <= 1.0)) {
    reject_option(owner, "tournament_fraction", "in (0, 1]",
                  format_option_value(tournament_fraction));
  }
  if (!(max_velocity_fraction > 0.0 && max_velocity_fraction <= 1.0)) {
    reject_option(owner, "max_velocity_fraction", "in (0, 1]",
                  format_option_value(max_velocity_fraction));
  }
  validate_bounds_policy(bounds, owner);
  stopping.validate(owner);
}

GlpsoSolver::GlpsoSolver(GlpsoOptions options) : options_(std::move(options)) {
  options_.validate();
}

SolverCapabilities GlpsoSolver::capabilities() const {
  SolverCapabilities capabilities;
  capabilities.stochastic = true;
  capabilities.handles_constraints = true;  // feasibility first (feasibility_rule.hpp)
  return capabilities;
}

SolveResult GlpsoSolver::do_solve(const LocalProblem& problem, const WarmStart&,
                                  std::uint64_t seed) {
  const int dim = problem.dimension();
  const int size = options_.population;
  const auto& lower = problem.lower_bounds();
  const auto& upper = problem.upper_bounds();
  const BoundsPolicy policy = parse_bounds_policy(options_.bounds, "solver 'glpso'");
  const double w = options_.inertia;
  const double c = options_.acceleration;
  const double pm = options_.mutation_probability;
  const Eigen::VectorXd max_velocity = options_.max_velocity_fraction * (upper - lower);
  // A tournament of one would be no selection at all.
  const int tournament =
      std::clamp(static_cast<int>(std::lround(options_.tournament_fraction * size)), 2, size);
  Random random(seed);
  FitnessEvaluator evaluate(problem);

  InitialPopulation initial = random_population(problem, evaluate, size, random);
  Eigen::MatrixXd positions = std::move(initial.members);  // particles are columns
  Eigen::MatrixXd velocities = Eigen::MatrixXd::Zero(dim, size);
  PopulationFitness pbest_fitness = std::move(initial.fitness);
  long long evaluations = initial.evaluations;
  Eigen::MatrixXd pbest = positions;
  Eigen::Index best = initial.best;
  Eigen::VectorXd gbest = pbest.col(best);
  Fitness gbest_fitness = pbest_fitness[best];

  Eigen::MatrixXd exemplars = pbest;
  PopulationFitness exemplar_fitness = pbest_fitness;
  std::vector<int> stagnation(static_cast<std::size_t>(size), 0);
  // Kept across tournaments: a partial shuffle of any permutation draws distinct entrants.
  std::vector<int> entrants(static_cast<std::size_t>(size));
  std::iota(entrants.begin(), entrants.end(), 0);

  ConvergenceTracker tracker(options_.stopping, 2LL * size, evaluate.tolerance());
  tracker.record(gbest_fitness, evaluations);

  Eigen::VectorXd offspring(dim);
  Eigen::VectorXd previous(dim);
  std::optional<SolveStatus> stop;
  while (!(stop = tracker.stop_reason())) {
    for (int i = 0; i < size; ++i) {
      for (Eigen::Index d = 0; d < dim; ++d) {
        const auto k = static_cast<Eigen::Index>(random.index(size));
        if (evaluate.better(pbest_fitness[i], pbest_fitness[k])) {
          const double r = random.uniform();
          offspring[d] = r * pbest(d, i) + (1.0 - r) * gbest[d];
        } else {
          offspring[d] = pbest(d, k);
        }
        if (random.uniform() < pm) offspring[d] = random.uniform(lower[d], upper[d]);
      }
      const Fitness offspring_fitness = evaluate(offspring);
      ++evaluations;
      auto& stalled = stagnation[static_cast<std::size_t>(i)];
      if (evaluate.better(offspring_fitness, exemplar_fitness[i])) {
        exemplars.col(i) = offspring;
        exemplar_fitness.set(i, offspring_fitness);
        stalled = 0;
      } else if (++stalled > options_.stagnation_generations) {
        // A stuck exemplar would pin the particle to one basin; a good pbest moves it on.
        int winner = -1;
        for (int t = 0; t < tournament; ++t) {
          const auto pick = static_cast<std::size_t>(t) + random.index(size - t);
          std::swap(entrants[static_cast<std::size_t>(t)], entrants[pick]);
          const int entrant = entrants[static_cast<std::size_t>(t)];
          if (winner < 0 || evaluate.better(pbest_fitness[entrant], pbest_fitness[winner])) {
            winner = entrant;
          }
        }
        exemplars.col(i) = pbest.col(winner);
        exemplar_fitness.set(i, pbest_fitness[winner]);
        stalled = 0;
      }

      previous = positions.col(i);
      for (Eigen::Index d = 0; d < dim; ++d) {
        double v = w * velocities(d, i) + c * random.uniform() * (exemplars(d, i) - previous[d]);
        v = std::clamp(v, -max_velocity[d], max_velocity[d]);
        const double x = previous[d] + v;
        // Momentum that carried a particle out of the box would carry it out again.
        if (x < lower[d] || x > upper[d]) v = 0.0;
        velocities(d, i) = v;
        positions(d, i) = x;
      }
      repair(policy, positions.col(i), previous, lower, upper, random);
      const Fitness moved = evaluate(positions.col(i));
      ++evaluations;
      if (evaluate.better(moved, pbest_fitness[i])) {
        pbest.col(i) = positions.col(i);
        pbest_fitness.set(i, moved);
        // Shared at once, so particles later in this generation already breed from it.
        if (evaluate.better(moved, gbest_fitness)) {
          gbest = positions.col(i);
          gbest_fitness = moved;
        }
      }
    }
    tracker.record(gbest_fitness, evaluations);
  }

  return tracker.result(*stop, std::move(gbest), gbest_fitness.cost, std::move(pbest));
}

}  // namespace skein::solvers
