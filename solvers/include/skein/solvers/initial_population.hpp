#pragma once
// The initial population every evolutionary backend starts from: points drawn
// uniformly in the problem's box, each evaluated once and counted.
#include <optional>

#include <Eigen/Core>

#include "skein/framework/local_problem.hpp"
#include "skein/framework/random.hpp"

namespace skein::solvers {

struct InitialPopulation {
  Eigen::MatrixXd members;  // one individual per column
  Eigen::VectorXd costs;    // costs[i] of members.col(i)
  Eigen::Index best = 0;    // index of the lowest cost (the first of equals)
  long long evaluations = 0;
};

// `size` uniform draws from the box. A `seeded` individual (clipped into the box)
// takes the place of the first draw, which is drawn all the same, so the random stream
// after the population is the same with and without it.
InitialPopulation random_population(const LocalProblem& problem, int size, Random& random,
                                    const std::optional<Eigen::VectorXd>& seeded = std::nullopt);

}  // namespace skein::solvers
