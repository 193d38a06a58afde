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

namespace {

// SHADE's success history (Tanabe & Fukunaga 2013): `memory_size` (CR, F) means, and
// the successes of the generation under way, which replace the oldest mean when it ends.
class SuccessHistory {
 public:
  SuccessHistory(int memory, int population)
      : memory_cr_(Eigen::VectorXd::Constant(memory, 0.5)),
        memory_f_(Eigen::VectorXd::Constant(memory, 0.5)),
        success_cr_(population),
        success_f_(population),
        success_gain_(population) {}

  // One trial's CR (normal about a remembered mean, clamped to [0, 1]) and F (Cauchy,
  // redrawn until positive, capped at 1).
  void draw(Random& random, double& cr, double& f) const {
    const auto r = static_cast<Eigen::Index>(random.index(memory_cr_.size()));
    cr = std::clamp(memory_cr_[r] + 0.1 * random.normal(), 0.0, 1.0);
    do f = memory_f_[r] + 0.1 * std::tan(std::numbers::pi * (random.uniform() - 0.5));
    while (f <= 0.0);
    f = std::min(f, 1.0);
  }

  // A trial that beat its target by `gain`, in cost or (`violation_gain`) in violation.
  void succeed(double cr, double f, double gain, bool violation_gain) {
    success_cr_[successes_] = cr;
    success_f_[successes_] = f;
    success_gain_[successes_] = gain;
    violation_gains_ += violation_gain ? 1 : 0;
    ++successes_;
  }

  // Ends the generation: its successes, weighted by gain, become the next mean.
  void adapt() {
    if (successes_ > 0) {
      auto gains = success_gain_.head(successes_);
      const double total = gains.sum();
      // An infinite gain (a parent that cost inf) would turn every weight into NaN.
      // Nor can a cost be weighed against a violation.
      if (!(std::isfinite(total) && total > 0.0) ||
          (violation_gains_ > 0 && violation_gains_ < successes_)) {
        gains.setOnes();
      }
      const auto crs = success_cr_.head(successes_);
      const auto fs = success_f_.head(successes_);
      memory_cr_[slot_] = gains.dot(crs) / gains.sum();
      memory_f_[slot_] = gains.dot(fs.cwiseProduct(fs)) / gains.dot(fs);
      slot_ = (slot_ + 1) % static_cast<int>(memory_cr_.size());
    }
    successes_ = 0;
    violation_gains_ = 0;
  }

 private:
  Eigen::VectorXd memory_cr_;
  Eigen::VectorXd memory_f_;
  int slot_ = 0;
  Eigen::VectorXd success_cr_;
  Eigen::VectorXd success_f_;
  Eigen::VectorXd success_gain_;
  int successes_ = 0;
  int violation_gains_ = 0;  // successes whose gain is violation removed, not cost
};

// One SHADE solve: current-to-pbest/1 mutation with an archive of replaced parents,
// binomial crossover and the success history.
class ShadeSearch {
 public:
  ShadeSearch(const ShadeOptions& options, const LocalProblem& problem, std::uint64_t seed)
      : size_(options.population),
        dim_(problem.dimension()),
        lower_(problem.lower_bounds()),
        upper_(problem.upper_bounds()),
        policy_(parse_bounds_policy(options.bounds, "solver 'shade'")),
        p_min_(2.0 / size_),
        p_max_(options.p_best_fraction_max),
        capacity_(static_cast<int>(std::lround(options.archive_rate * size_))),
        random_(seed),
        evaluate_(problem),
        tracker_(options.stopping, size_, evaluate_.tolerance()),
        history_(options.memory_size, size_),
        archive_(dim_, capacity_),
        order_(static_cast<std::size_t>(size_)),
        trials_(dim_, size_),
        crossover_rates_(static_cast<std::size_t>(size_)),
        weights_(static_cast<std::size_t>(size_)) {
    InitialPopulation initial = random_population(problem, evaluate_, size_, random_);
    population_ = std::move(initial.members);  // individuals are columns
    fitness_ = std::move(initial.fitness);
    best_ = initial.best;
    evaluations_ = initial.evaluations;
    tracker_.record(fitness_[best_], evaluations_);
    std::iota(order_.begin(), order_.end(), 0);
    next_ = population_;
    next_fitness_ = fitness_;
    trial_fitness_.resize(size_);
  }

  SolveResult run() {
    std::optional<SolveStatus> stop;
    while (!(stop = tracker_.stop_reason())) {
      rank_members();
      // Every trial from this generation, in one batch, then the selections in target
      // order: the history adapts only after the generation, so the draws and the
      // successes come as a target-by-target loop has them.
      for (int i = 0; i < size_; ++i) build_trial(i);
      evaluate_(trials_, trial_fitness_);
      evaluations_ += size_;
      for (int i = 0; i < size_; ++i) select(i);
      archive_replaced_parents();
      history_.adapt();
      population_.swap(next_);
      fitness_.swap(next_fitness_);
      best_ = best_member(fitness_, evaluate_);
      tracker_.record(fitness_[best_], evaluations_);
    }
    Eigen::VectorXd answer = population_.col(best_);  // before the population moves
    return tracker_.result(*stop, std::move(answer), fitness_.costs[best_], std::move(population_));
  }

 private:
  // NaN ranks last so the sort keeps a strict weak order whatever the objective returns.
  Fitness rank_key(int i) const {
    const double cost = fitness_.costs[i];
    return Fitness{std::isnan(cost) ? std::numeric_limits<double>::infinity() : cost,
                   fitness_.violations[i]};
  }

  // Index order breaks ties, so the ranking is a total order and any sort gives the
  // same one. An insertion sort from the last generation's ranking, which few
  // successes disturb, does it in close to one comparison per member and allocates
  // nothing.
  void rank_members() {
    const auto ranks_before = [this](int a, int b) {
      const Fitness ka = rank_key(a);
      const Fitness kb = rank_key(b);
      return evaluate_.better(ka, kb) || (!evaluate_.better(kb, ka) && a < b);
    };
    for (std::size_t k = 1; k < order_.size(); ++k) {
      const int moving = order_[k];
      std::size_t j = k;
      for (; j > 0 && ranks_before(moving, order_[j - 1]); --j) order_[j] = order_[j - 1];
      order_[j] = moving;
    }
  }

  // Keeps the better of target i and its trial for the next generation.
  void select(int i) {
    const Fitness candidate = trial_fitness_[i];
    const Fitness target = fitness_[i];
    if (evaluate_.no_worse(candidate, target)) {
      next_.col(i) = trials_.col(i);
      next_fitness_.set(i, candidate);
      // A tie carries no evidence that (CR, F) helped, so only gains adapt the history.
      const double cr = crossover_rates_[static_cast<std::size_t>(i)];
      const double f = weights_[static_cast<std::size_t>(i)];
      if (evaluate_.better(candidate, target)) {
        if (is_feasible(target, evaluate_.tolerance())) {
          history_.succeed(cr, f, target.cost - candidate.cost, false);
        } else {
          history_.succeed(cr, f, target.violation - candidate.violation, true);
        }
      }
    } else {
      next_.col(i) = population_.col(i);
      next_fitness_.set(i, target);
    }
  }

  // Target i's (CR, F) from the history and its trial, in column i of the trials.
  void build_trial(int i) {
    double& cr = crossover_rates_[static_cast<std::size_t>(i)];
    double& f = weights_[static_cast<std::size_t>(i)];
    history_.draw(random_, cr, f);
    auto trial = trials_.col(i);
    const double p = random_.uniform(p_min_, p_max_);
    const int pool = std::clamp(static_cast<int>(std::lround(p * size_)), 2, size_);
    const int pbest = order_[random_.index(pool)];
    int r1, r2;
    do r1 = static_cast<int>(random_.index(size_));
    while (r1 == i);
    // Indices from `size` on name archive members, which never coincide with i or r1.
    do r2 = static_cast<int>(random_.index(size_ + archived_));
    while (r2 == i || r2 == r1);
    const auto x_r2 = r2 < size_ ? population_.col(r2) : archive_.col(r2 - size_);

    const auto forced = static_cast<Eigen::Index>(random_.index(dim_));
    for (Eigen::Index d = 0; d < dim_; ++d) {
      const double x = population_(d, i);
      const double mutant =
          x + f * (population_(d, pbest) - x) + f * (population_(d, r1) - x_r2[d]);
      const bool from_mutant = d == forced || random_.uniform() < cr;
      trial[d] = crossover_select(from_mutant, mutant, x);
    }
    repair(policy_, trial, population_.col(i), lower_, upper_, random_);
  }

  // Archived after the generation, so every target drew r2 from the same archive.
  void archive_replaced_parents() {
    if (capacity_ <= 0) return;
    for (int i = 0; i < size_; ++i) {
      if (!evaluate_.better(next_fitness_[i], fitness_[i])) continue;
      const int place =
          archived_ < capacity_ ? archived_++ : static_cast<int>(random_.index(capacity_));
      archive_.col(place) = population_.col(i);
    }
  }

  const int size_;
  const int dim_;
  const Eigen::VectorXd& lower_;
  const Eigen::VectorXd& upper_;
  const BoundsPolicy policy_;
  const double p_min_;
  const double p_max_;
  const int capacity_;
  Random random_;
  FitnessEvaluator evaluate_;
  ConvergenceTracker tracker_;
  SuccessHistory history_;
  Eigen::MatrixXd population_;
  PopulationFitness fitness_;
  Eigen::Index best_ = 0;
  long long evaluations_ = 0;
  Eigen::MatrixXd archive_;
  int archived_ = 0;
  std::vector<int> order_;
  Eigen::MatrixXd next_;
  PopulationFitness next_fitness_;
  Eigen::MatrixXd trials_;  // column i: target i's trial this generation
  PopulationFitness trial_fitness_;
  std::vector<double> crossover_rates_;  // the (CR, F) each trial was built with
  std::vector<double> weights_;
};

}  // namespace

SolveResult ShadeSolver::do_solve(const LocalProblem& problem, const WarmStart&,
                                  std::uint64_t seed) {
  ShadeSearch search(options_, problem, seed);
  return search.run();
}

}  // namespace skein::solvers
