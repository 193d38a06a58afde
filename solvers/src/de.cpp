#include "skein/solvers/de.hpp"

#include <optional>
#include <vector>

#include "skein/framework/random.hpp"
#include "skein/solvers/bounds_policy.hpp"
#include "skein/solvers/crossover_select.hpp"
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
  PopulationFitness fitness = std::move(initial.fitness);
  Eigen::Index best = initial.best;
  long long evaluations = initial.evaluations;

  // While member 0 is still the inherited plan, the tracker is told the best of the
  // others, so that a best nothing has come near is not taken for a stall.
  bool inherited_held = start_ == Start::warm && warm_start.previous_best.has_value();
  const auto best_searched = [&]() -> std::optional<Fitness> {
    if (!inherited_held) return std::nullopt;
    return fitness[best_member(fitness, evaluate, 1)];
  };
  ConvergenceTracker tracker(options_.stopping, size, evaluate.tolerance());
  tracker.record(fitness[best], evaluations, best_searched());

  // Two columns per target: the member of this generation and a spare the trial is
  // built in. A trial that wins becomes the member of the next generation by a pointer
  // swap, a target that survives stays where it is, so no column is ever copied. The
  // generation stays synchronous: every mutant reads `member`, which only changes
  // between generations.
  Eigen::MatrixXd storage(dim, 2 * static_cast<Eigen::Index>(size));
  storage.leftCols(size) = initial.members;
  std::vector<double*> member(static_cast<std::size_t>(size));
  std::vector<double*> spare(static_cast<std::size_t>(size));
  std::vector<double*> next(static_cast<std::size_t>(size));
  for (int i = 0; i < size; ++i) {
    member[static_cast<std::size_t>(i)] = storage.col(i).data();
    spare[static_cast<std::size_t>(i)] = storage.col(size + i).data();
  }
  const double* lo = lower.data();
  const double* hi = upper.data();
  const double weight = options_.differential_weight;
  const double rate = options_.crossover_rate;
  // The random-free policies are applied per component as the trial is built; resample
  // draws, so it runs after the crossover's draws, as its own pass.
  const bool fused_repair = policy != BoundsPolicy::resample;
  const auto column = [](const std::vector<double*>& columns, int k) {
    return columns[static_cast<std::size_t>(k)];
  };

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
      const double* target = column(member, i);
      const double* x1 = column(member, r1);
      const double* x2 = column(member, r2);
      const double* x3 = column(member, r3);
      double* trial = column(spare, i);
      for (Eigen::Index d = 0; d < dim; ++d) {
        const double mutant = x1[d] + weight * (x2[d] - x3[d]);
        const bool from_mutant = d == forced || random.uniform() < rate;
        double v = crossover_select(from_mutant, mutant, target[d]);
        if (fused_repair) v = within_bounds(policy, v, target[d], lo[d], hi[d], random);
        trial[d] = v;
      }
      if (!fused_repair) repair(policy, trial, target, lo, hi, dim, random);
      const Fitness candidate = evaluate(Eigen::Map<const Eigen::VectorXd>(trial, dim));
      ++evaluations;
      // Only target i reads fitness[i] in a generation, so it is updated in place.
      if (evaluate.no_worse(candidate, fitness[i])) {
        if (i == 0) inherited_held = false;
        next[static_cast<std::size_t>(i)] = trial;
        spare[static_cast<std::size_t>(i)] = column(member, i);
        fitness.set(i, candidate);
      } else {
        next[static_cast<std::size_t>(i)] = column(member, i);
      }
    }
    member.swap(next);
    best = best_member(fitness, evaluate);
    tracker.record(fitness[best], evaluations, best_searched());
  }

  Eigen::MatrixXd population(dim, size);
  for (int i = 0; i < size; ++i) {
    population.col(i) = Eigen::Map<const Eigen::VectorXd>(column(member, i), dim);
  }
  Eigen::VectorXd answer = population.col(best);  // before the population moves
  return tracker.result(*stop, std::move(answer), fitness.costs[best], std::move(population));
}

}  // namespace skein::solvers
