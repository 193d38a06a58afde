#include "skein/solvers/initial_population.hpp"

#include <string>

#include "skein/framework/optimization/options.hpp"
#include "skein/solvers/bounds_policy.hpp"

namespace skein::solvers {

void check_population(std::string_view owner, int population, int least, bool zero_means_default) {
  if (zero_means_default && population == 0) return;
  if (population < least || population > max_population) {
    reject_option(owner, "population",
                  "in [" + std::to_string(least) + ", " + std::to_string(max_population) + "]" +
                      (zero_means_default ? " or 0 (the backend's default)" : ""),
                  std::to_string(population));
  }
}

InitialPopulation random_population(const LocalProblem& problem, FitnessEvaluator& evaluate,
                                    int size, Random& random,
                                    const std::optional<Eigen::VectorXd>& seeded) {
  const auto& lower = problem.lower_bounds();
  const auto& upper = problem.upper_bounds();
  InitialPopulation population;
  population.members.resize(problem.dimension(), size);
  population.fitness.resize(size);
  for (int i = 0; i < size; ++i) {
    sample_uniform(population.members.col(i), lower, upper, random);
    if (i == 0 && seeded) population.members.col(0) = clipped_into_box(*seeded, lower, upper);
  }
  evaluate(population.members, population.fitness);
  population.evaluations = size;
  population.best = best_member(population.fitness, evaluate);
  return population;
}

}  // namespace skein::solvers
