#pragma once
// The initial population every evolutionary backend starts from: points drawn
// uniformly in the problem's box, evaluated in one batch (cost and, when the problem
// has constraints, total violation; LocalProblem::evaluate_batch) and counted.
#include <optional>
#include <string_view>

#include <Eigen/Core>

#include "skein/framework/optimization/local_problem.hpp"
#include "skein/framework/random.hpp"
#include "skein/solvers/feasibility_rule.hpp"

namespace skein::solvers {

struct InitialPopulation {
  Eigen::MatrixXd members;    // one individual per column
  PopulationFitness fitness;  // fitness[i] of members.col(i)
  Eigen::Index best = 0;      // the best under the feasibility rule (the first of equals)
  long long evaluations = 0;
};

// The population sizes a population-based backend accepts: at least `least` (what its
// operators draw from), at most max_population. A larger one is never a useful local
// search, and its members alone would need gigabytes per agent and step.
inline constexpr int max_population = 100000;
// Throws InputError naming the option unless least <= population <= max_population
// (population 0 passes when `zero_means_default`: the backend then picks its own).
void check_population(std::string_view owner, int population, int least,
                      bool zero_means_default = false);

// `size` uniform draws from the box. A `seeded` individual (clipped into the box)
// takes the place of the first draw, which is drawn all the same, so the random stream
// after the population is the same with and without it.
InitialPopulation random_population(const LocalProblem& problem, FitnessEvaluator& evaluate,
                                    int size, Random& random,
                                    const std::optional<Eigen::VectorXd>& seeded = std::nullopt);

}  // namespace skein::solvers
