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

namespace {

// One GL-PSO solve: each particle follows an exemplar bred from its own best and the
// global best, and a stalled exemplar is replaced by a tournament winner.
class GlpsoSearch {
 public:
  GlpsoSearch(const GlpsoOptions& options, const LocalProblem& problem, std::uint64_t seed)
      : options_(options),
        size_(options.population),
        dim_(problem.dimension()),
        lower_(problem.lower_bounds()),
        upper_(problem.upper_bounds()),
        policy_(parse_bounds_policy(options.bounds, "solver 'glpso'")),
        max_velocity_(options.max_velocity_fraction * (upper_ - lower_)),
        // A tournament of one would be no selection at all.
        tournament_(std::clamp(static_cast<int>(std::lround(options.tournament_fraction * size_)),
                               2, size_)),
        random_(seed),
        evaluate_(problem),
        tracker_(options.stopping, 2LL * size_, evaluate_.tolerance()),
        stagnation_(static_cast<std::size_t>(size_), 0),
        entrants_(static_cast<std::size_t>(size_)),
        offspring_(dim_),
        previous_(dim_) {
    InitialPopulation initial = random_population(problem, evaluate_, size_, random_);
    positions_ = std::move(initial.members);  // particles are columns
    velocities_ = Eigen::MatrixXd::Zero(dim_, size_);
    pbest_fitness_ = std::move(initial.fitness);
    evaluations_ = initial.evaluations;
    pbest_ = positions_;
    gbest_ = pbest_.col(initial.best);
    gbest_fitness_ = pbest_fitness_[initial.best];
    exemplars_ = pbest_;
    exemplar_fitness_ = pbest_fitness_;
    std::iota(entrants_.begin(), entrants_.end(), 0);
    tracker_.record(gbest_fitness_, evaluations_);
  }

  SolveResult run() {
    std::optional<SolveStatus> stop;
    while (!(stop = tracker_.stop_reason())) {
      // Particle by particle, not in one batch: each particle's offspring is evaluated
      // before it moves, and its move is evaluated before the next particle breeds from
      // the global best it may have improved (GL-PSO's own order). A batch would be a
      // different, synchronous algorithm. The initial swarm is one batch.
      for (int i = 0; i < size_; ++i) {
        breed_offspring(i);
        update_exemplar(i);
        move_particle(i);
      }
      tracker_.record(gbest_fitness_, evaluations_);
    }
    return tracker_.result(*stop, std::move(gbest_), gbest_fitness_.cost, std::move(pbest_));
  }

 private:
  // Genetic learning: per dimension, crossover of the particle's best and the global
  // best, or a better random particle's best, then uniform mutation.
  void breed_offspring(int i) {
    const double pm = options_.mutation_probability;
    for (Eigen::Index d = 0; d < dim_; ++d) {
      const auto k = static_cast<Eigen::Index>(random_.index(size_));
      if (evaluate_.better(pbest_fitness_[i], pbest_fitness_[k])) {
        const double r = random_.uniform();
        offspring_[d] = r * pbest_(d, i) + (1.0 - r) * gbest_[d];
      } else {
        offspring_[d] = pbest_(d, k);
      }
      if (random_.uniform() < pm) offspring_[d] = random_.uniform(lower_[d], upper_[d]);
    }
  }

  void update_exemplar(int i) {
    const Fitness offspring_fitness = evaluate_(offspring_);
    ++evaluations_;
    auto& stalled = stagnation_[static_cast<std::size_t>(i)];
    if (evaluate_.better(offspring_fitness, exemplar_fitness_[i])) {
      exemplars_.col(i) = offspring_;
      exemplar_fitness_.set(i, offspring_fitness);
      stalled = 0;
    } else if (++stalled > options_.stagnation_generations) {
      // A stuck exemplar would pin the particle to one basin; a good pbest moves it on.
      const int winner = tournament_winner();
      exemplars_.col(i) = pbest_.col(winner);
      exemplar_fitness_.set(i, pbest_fitness_[winner]);
      stalled = 0;
    }
  }

  // Kept across tournaments: a partial shuffle of any permutation draws distinct entrants.
  int tournament_winner() {
    int winner = -1;
    for (int t = 0; t < tournament_; ++t) {
      const auto pick = static_cast<std::size_t>(t) + random_.index(size_ - t);
      std::swap(entrants_[static_cast<std::size_t>(t)], entrants_[pick]);
      const int entrant = entrants_[static_cast<std::size_t>(t)];
      if (winner < 0 || evaluate_.better(pbest_fitness_[entrant], pbest_fitness_[winner])) {
        winner = entrant;
      }
    }
    return winner;
  }

  void move_particle(int i) {
    const double w = options_.inertia;
    const double c = options_.acceleration;
    previous_ = positions_.col(i);
    for (Eigen::Index d = 0; d < dim_; ++d) {
      double v = w * velocities_(d, i) + c * random_.uniform() * (exemplars_(d, i) - previous_[d]);
      v = std::clamp(v, -max_velocity_[d], max_velocity_[d]);
      const double x = previous_[d] + v;
      // Momentum that carried a particle out of the box would carry it out again.
      if (x < lower_[d] || x > upper_[d]) v = 0.0;
      velocities_(d, i) = v;
      positions_(d, i) = x;
    }
    repair(policy_, positions_.col(i), previous_, lower_, upper_, random_);
    const Fitness moved = evaluate_(positions_.col(i));
    ++evaluations_;
    if (evaluate_.better(moved, pbest_fitness_[i])) {
      pbest_.col(i) = positions_.col(i);
      pbest_fitness_.set(i, moved);
      // Shared at once, so particles later in this generation already breed from it.
      if (evaluate_.better(moved, gbest_fitness_)) {
        gbest_ = positions_.col(i);
        gbest_fitness_ = moved;
      }
    }
  }

  const GlpsoOptions& options_;
  const int size_;
  const int dim_;
  const Eigen::VectorXd& lower_;
  const Eigen::VectorXd& upper_;
  const BoundsPolicy policy_;
  const Eigen::VectorXd max_velocity_;
  const int tournament_;
  Random random_;
  FitnessEvaluator evaluate_;
  ConvergenceTracker tracker_;
  Eigen::MatrixXd positions_;
  Eigen::MatrixXd velocities_;
  PopulationFitness pbest_fitness_;
  long long evaluations_ = 0;
  Eigen::MatrixXd pbest_;
  Eigen::VectorXd gbest_;
  Fitness gbest_fitness_;
  Eigen::MatrixXd exemplars_;
  PopulationFitness exemplar_fitness_;
  std::vector<int> stagnation_;
  std::vector<int> entrants_;
  Eigen::VectorXd offspring_;
  Eigen::VectorXd previous_;
};

}  // namespace

SolveResult GlpsoSolver::do_solve(const LocalProblem& problem, const WarmStart&,
                                  std::uint64_t seed) {
  GlpsoSearch search(options_, problem, seed);
  return search.run();
}

}  // namespace skein::solvers
