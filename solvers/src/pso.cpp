#include "skein/solvers/pso.hpp"

#include "skein/framework/random.hpp"
#include "skein/solvers/bounds_policy.hpp"
#include "skein/solvers/initial_population.hpp"

namespace skein::solvers {

void PsoOptions::validate() const {
  const std::string owner = "solver 'pso'";
  check_population(owner, population, 2);
  if (!(inertia >= 0.0 && inertia <= 1.0)) {
    reject_option(owner, "inertia", "in [0, 1]", format_option_value(inertia));
  }
  if (!(cognitive >= 0.0))
    reject_option(owner, "cognitive", ">= 0", format_option_value(cognitive));
  if (!(social >= 0.0)) reject_option(owner, "social", ">= 0", format_option_value(social));
  if (!(max_velocity_fraction > 0.0 && max_velocity_fraction <= 1.0)) {
    reject_option(owner, "max_velocity_fraction", "in (0, 1]",
                  format_option_value(max_velocity_fraction));
  }
  validate_bounds_policy(bounds, owner);
  stopping.validate(owner);
}

PsoSolver::PsoSolver(PsoOptions options) : options_(std::move(options)) { options_.validate(); }

SolverCapabilities PsoSolver::capabilities() const {
  SolverCapabilities capabilities;
  capabilities.stochastic = true;
  capabilities.handles_constraints = true;  // feasibility first (feasibility_rule.hpp)
  return capabilities;
}

SolveResult PsoSolver::do_solve(const LocalProblem& problem, const WarmStart&, std::uint64_t seed) {
  const int dim = problem.dimension();
  const int size = options_.population;
  const auto& lower = problem.lower_bounds();
  const auto& upper = problem.upper_bounds();
  const BoundsPolicy policy = parse_bounds_policy(options_.bounds, "solver 'pso'");
  const Eigen::VectorXd max_velocity = options_.max_velocity_fraction * (upper - lower);
  Random random(seed);
  FitnessEvaluator evaluate(problem);

  InitialPopulation initial = random_population(problem, evaluate, size, random);
  Eigen::MatrixXd position = std::move(initial.members);  // particles are columns
  Eigen::MatrixXd velocity = Eigen::MatrixXd::Zero(dim, size);
  long long evaluations = initial.evaluations;
  Eigen::MatrixXd personal_best = position;
  PopulationFitness personal = std::move(initial.fitness);
  Eigen::Index global = initial.best;
  Eigen::VectorXd global_best = personal_best.col(global);
  Fitness global_fitness = personal[global];

  ConvergenceTracker tracker(options_.stopping, size, evaluate.tolerance());
  tracker.record(global_fitness, evaluations);
  Eigen::VectorXd previous(dim);
  PopulationFitness moved;
  moved.resize(size);
  std::optional<SolveStatus> stop;
  while (!(stop = tracker.stop_reason())) {
    // Every particle moves, the swarm is evaluated in one batch, then the personal
    // bests: a particle's move reads only its own best and the generation's global
    // best, so the order is the particle-by-particle loop's.
    for (int i = 0; i < size; ++i) {
      previous = position.col(i);
      for (int d = 0; d < dim; ++d) {
        double v = options_.inertia * velocity(d, i) +
                   options_.cognitive * random.uniform() * (personal_best(d, i) - position(d, i)) +
                   options_.social * random.uniform() * (global_best[d] - position(d, i));
        v = std::clamp(v, -max_velocity[d], max_velocity[d]);
        velocity(d, i) = v;
        position(d, i) += v;
      }
      repair(policy, position.col(i), previous, lower, upper, random);
      for (int d = 0; d < dim; ++d) {
        if (position(d, i) <= lower[d] || position(d, i) >= upper[d]) velocity(d, i) = 0.0;
      }
    }
    evaluate(position, moved);
    evaluations += size;
    for (int i = 0; i < size; ++i) {
      if (evaluate.better(moved[i], personal[i])) {
        personal.set(i, moved[i]);
        personal_best.col(i) = position.col(i);
      }
    }
    global = best_member(personal, evaluate);
    if (evaluate.better(personal[global], global_fitness)) {
      global_fitness = personal[global];
      global_best = personal_best.col(global);
    }
    tracker.record(global_fitness, evaluations);
  }

  return tracker.result(*stop, std::move(global_best), global_fitness.cost,
                        std::move(personal_best));
}

}  // namespace skein::solvers
