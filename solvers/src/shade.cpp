#include "skein/solvers/shade.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <vector>

#include "skein/framework/random.hpp"
#include "skein/solvers/bounds_policy.hpp"
#include "skein/solvers/crossover_select.hpp"
#include "skein/solvers/initial_population.hpp"

namespace skein::solvers {

void ShadeOptions::validate() const {
  const std::string owner = "solver 'shade'";
  check_population(owner, population, 4);
  if (memory_size < 1) reject_option(owner, "memory_size", ">= 1", std::to_string(memory_size));
  // Below 2/NP the pbest pool would be padded to two anyway, so p would mean nothing.
  const double p_min = 2.0 / population;
  if (!(p_best_fraction_max >= p_min && p_best_fraction_max <= 1.0)) {
    reject_option(owner, "p_best_fraction_max",
                  "in [2/population, 1], here [" + format_option_value(p_min) + ", 1]",
                  format_option_value(p_best_fraction_max));
  }
  if (!(archive_rate >= 0.0 && std::isfinite(archive_rate))) {
    reject_option(owner, "archive_rate", "finite and >= 0", format_option_value(archive_rate));
  }
  validate_bounds_policy(bounds, owner);
  stopping.validate(owner);
}

ShadeSolver::ShadeSolver(ShadeOptions options) : options_(std::move(options)) {
  options_.validate();
}

SolverCapabilities ShadeSolver::capabilities() const {
  SolverCapabilities capabilities;
  capabilities.stochastic = true;
  capabilities.handles_constraints = true;  // feasibility first (feasibility_rule.hpp)
  return capabilities;
}

SolveResult ShadeSolver::do_solve(const LocalProblem& problem, const WarmStart&,
                                  std::uint64_t seed) {
  const int dim = problem.dimension();
  const int size = options_.population;
  const int memory = options_.memory_size;
  const auto& lower = problem.lower_bounds();
  const auto& upper = problem.upper_bounds();
  const BoundsPolicy policy = parse_bounds_policy(options_.bounds, "solver 'shade'");
  const double p_min = 2.0 / size;
  const double p_max = options_.p_best_fraction_max;
  const auto capacity = static_cast<int>(std::lround(options_.archive_rate * size));
  Random random(seed);
  FitnessEvaluator evaluate(problem);

  InitialPopulation initial = random_population(problem, evaluate, size, random);
  Eigen::MatrixXd population = std::move(initial.members);  // individuals are columns
  PopulationFitness fitness = std::move(initial.fitness);
  Eigen::Index best = initial.best;
  long long evaluations = initial.evaluations;

  ConvergenceTracker tracker(options_.stopping, size, evaluate.tolerance());
  tracker.record(fitness[best], evaluations);

  Eigen::VectorXd memory_cr = Eigen::VectorXd::Constant(memory, 0.5);
  Eigen::VectorXd memory_f = Eigen::VectorXd::Constant(memory, 0.5);
  int slot = 0;
  Eigen::MatrixXd archive(dim, capacity);
  int archived = 0;
  std::vector<int> order(static_cast<std::size_t>(size));
  std::iota(order.begin(), order.end(), 0);
  Eigen::VectorXd success_cr(size);
  Eigen::VectorXd success_f(size);
  Eigen::VectorXd success_gain(size);

  // NaN ranks last so the sort keeps a strict weak order whatever the objective returns.
  const auto rank_key = [&fitness](int i) {
    const double cost = fitness.costs[i];
    return Fitness{std::isnan(cost) ? std::numeric_limits<double>::infinity() : cost,
                   fitness.violations[i]};
  };

  Eigen::MatrixXd next = population;
  PopulationFitness next_fitness = fitness;
  Eigen::VectorXd trial(dim);
  std::optional<SolveStatus> stop;
  while (!(stop = tracker.stop_reason())) {
    // Index order breaks ties, so the ranking is a total order and any sort gives the
    // same one. An insertion sort from the last generation's ranking, which few
    // successes disturb, does it in close to one comparison per member and allocates
    // nothing.
    const auto ranks_before = [&rank_key, &evaluate](int a, int b) {
      const Fitness ka = rank_key(a);
      const Fitness kb = rank_key(b);
      return evaluate.better(ka, kb) || (!evaluate.better(kb, ka) && a < b);
    };
    for (std::size_t k = 1; k < order.size(); ++k) {
      const int moving = order[k];
      std::size_t j = k;
      for (; j > 0 && ranks_before(moving, order[j - 1]); --j) order[j] = order[j - 1];
      order[j] = moving;
    }
    int successes = 0;
    int violation_gains = 0;  // successes whose gain is violation removed, not cost
    for (int i = 0; i < size; ++i) {
      const auto r = static_cast<Eigen::Index>(random.index(memory));
      const double cr = std::clamp(memory_cr[r] + 0.1 * random.normal(), 0.0, 1.0);
      double f;
      do f = memory_f[r] + 0.1 * std::tan(std::numbers::pi * (random.uniform() - 0.5));
      while (f <= 0.0);
      f = std::min(f, 1.0);

      const double p = random.uniform(p_min, p_max);
      const int pool = std::clamp(static_cast<int>(std::lround(p * size)), 2, size);
      const int pbest = order[random.index(pool)];
      int r1, r2;
      do r1 = static_cast<int>(random.index(size));
      while (r1 == i);
      // Indices from `size` on name archive members, which never coincide with i or r1.
      do r2 = static_cast<int>(random.index(size + archived));
      while (r2 == i || r2 == r1);
      const auto x_r2 = r2 < size ? population.col(r2) : archive.col(r2 - size);

      const auto forced = static_cast<Eigen::Index>(random.index(dim));
      for (Eigen::Index d = 0; d < dim; ++d) {
        const double x = population(d, i);
        const double mutant =
            x + f * (population(d, pbest) - x) + f * (population(d, r1) - x_r2[d]);
        const bool from_mutant = d == forced || random.uniform() < cr;
        trial[d] = crossover_select(from_mutant, mutant, x);
      }
      repair(policy, trial, population.col(i), lower, upper, random);
      const Fitness candidate = evaluate(trial);
      const Fitness target = fitness[i];
      ++evaluations;
      if (evaluate.no_worse(candidate, target)) {
        next.col(i) = trial;
        next_fitness.set(i, candidate);
        // A tie carries no evidence that (CR, F) helped, so only gains adapt the history.
        if (evaluate.better(candidate, target)) {
          success_cr[successes] = cr;
          success_f[successes] = f;
          if (is_feasible(target, evaluate.tolerance())) {
            success_gain[successes] = target.cost - candidate.cost;
          } else {
            success_gain[successes] = target.violation - candidate.violation;
            ++violation_gains;
          }
          ++successes;
        }
      } else {
        next.col(i) = population.col(i);
        next_fitness.set(i, target);
      }
    }

    // Archived after the generation, so every target drew r2 from the same archive.
    if (capacity > 0) {
      for (int i = 0; i < size; ++i) {
        if (!evaluate.better(next_fitness[i], fitness[i])) continue;
        const int place =
            archived < capacity ? archived++ : static_cast<int>(random.index(capacity));
        archive.col(place) = population.col(i);
      }
    }

    if (successes > 0) {
      auto gains = success_gain.head(successes);
      const double total = gains.sum();
      // An infinite gain (a parent that cost inf) would turn every weight into NaN.
      // Nor can a cost be weighed against a violation.
      if (!(std::isfinite(total) && total > 0.0) ||
          (violation_gains > 0 && violation_gains < successes)) {
        gains.setOnes();
      }
      const auto crs = success_cr.head(successes);
      const auto fs = success_f.head(successes);
      memory_cr[slot] = gains.dot(crs) / gains.sum();
      memory_f[slot] = gains.dot(fs.cwiseProduct(fs)) / gains.dot(fs);
      slot = (slot + 1) % memory;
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
