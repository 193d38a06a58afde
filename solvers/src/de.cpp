#include "skein/solvers/de.hpp"

#include <bit>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "skein/framework/random.hpp"
#include "skein/solvers/bounds_policy.hpp"
#include "skein/solvers/de_trial.hpp"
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

namespace {

// One DE/rand/1/bin solve. The generation is synchronous: every target's trial is built
// from this generation's members into one block of trials, the block is evaluated in one
// batch (LocalProblem::evaluate_batch), and only then does each trial that is no worse
// than its target take its place. The random draws come in the order a trial-by-trial
// loop draws them (evaluating draws nothing), so the batch changes no result.
class DeSearch {
 public:
  DeSearch(const DeOptions& options, const std::string& owner, bool warm,
           const LocalProblem& problem, const WarmStart& warm_start, std::uint64_t seed)
      : size_(options.population),
        dim_(problem.dimension()),
        lo_(problem.lower_bounds().data()),
        hi_(problem.upper_bounds().data()),
        policy_(parse_bounds_policy(options.bounds, owner)),
        weight_(options.differential_weight),
        rate_(options.crossover_rate),
        // The random-free policies are applied per component as the trial is built;
        // resample draws, so it runs after the crossover's draws, as its own pass.
        fused_repair_(policy_ != BoundsPolicy::resample),
        random_(seed),
        evaluate_(problem),
        // While member 0 is still the inherited plan, the tracker is told the best of
        // the others, so that a best nothing has come near is not taken for a stall.
        inherited_held_(warm && warm_start.previous_best.has_value()),
        tracker_(options.stopping, size_, evaluate_.tolerance()),
        trials_(dim_, size_),
        spill_(static_cast<std::size_t>(dim_)),
        outside_(static_cast<std::size_t>((dim_ + 63) / 64), 0) {
    // eq. 3-11: the shifted previous best takes the place of the first random individual
    // (drawn all the same, so the random stream is the one `de` sees).
    InitialPopulation initial =
        random_population(problem, evaluate_, size_, random_,
                          warm ? warm_start.previous_best : std::optional<Eigen::VectorXd>());
    members_ = std::move(initial.members);
    fitness_ = std::move(initial.fitness);
    best_ = initial.best;
    evaluations_ = initial.evaluations;
    trial_fitness_.resize(size_);
    tracker_.record(fitness_[best_], evaluations_, best_searched());
  }

  SolveResult run() {
    std::optional<SolveStatus> stop;
    while (!(stop = tracker_.stop_reason())) {
      for (int i = 0; i < size_; ++i) build_trial(i);
      evaluate_(trials_, trial_fitness_);
      evaluations_ += size_;
      for (int i = 0; i < size_; ++i) select(i);
      best_ = best_member(fitness_, evaluate_);
      tracker_.record(fitness_[best_], evaluations_, best_searched());
    }
    Eigen::VectorXd answer = members_.col(best_);  // before the population moves
    return tracker_.result(*stop, std::move(answer), fitness_.costs[best_], std::move(members_));
  }

 private:
  std::optional<Fitness> best_searched() const {
    if (!inherited_held_) return std::nullopt;
    return fitness_[best_member(fitness_, evaluate_, 1)];
  }

  // Target i's trial, in column i of the trials: x_r1 + F (x_r2 - x_r3), crossed with
  // the target.
  void build_trial(int i) {
    int r1, r2, r3;
    do r1 = static_cast<int>(random_.index(size_));
    while (r1 == i);
    do r2 = static_cast<int>(random_.index(size_));
    while (r2 == i || r2 == r1);
    do r3 = static_cast<int>(random_.index(size_));
    while (r3 == i || r3 == r1 || r3 == r2);
    const auto forced = static_cast<int>(random_.index(dim_));
    // The crossover's coins, one a component but the forced one, as the engine words a
    // component-by-component loop would draw them from.
    const DeTrialParts parts{
        .dimension = dim_,
        .forced = forced,
        .coin_words = random_.next_words(static_cast<std::size_t>(dim_ - 1), spill_.data()),
        .target = members_.col(i).data(),
        .x1 = members_.col(r1).data(),
        .x2 = members_.col(r2).data(),
        .x3 = members_.col(r3).data(),
        .lower = lo_,
        .upper = hi_,
        .weight = weight_,
        .rate = rate_,
        .repair = fused_repair_ ? std::optional(policy_) : std::nullopt,
        .trial = trials_.col(i).data(),
        .outside = outside_.data()};
    int outside = build_de_trial_lanes(parts);
    if (outside == kNoLanes) outside = build_de_trial(parts);
    if (outside > 0) resample_outside(parts.trial);
  }

  // The resample policy's pass: a fresh draw in the box for each component the build
  // left outside, in index order (as a component-by-component repair draws them).
  void resample_outside(double* trial) {
    for (std::size_t w = 0; w < outside_.size(); ++w) {
      for (std::uint64_t bits = std::exchange(outside_[w], 0); bits != 0; bits &= bits - 1) {
        const std::size_t d = 64 * w + static_cast<std::size_t>(std::countr_zero(bits));
        trial[d] = random_.uniform(lo_[d], hi_[d]);
      }
    }
  }

  // Trial i replaces its target if it is no worse. Every trial was built before any
  // replacement, so each read this generation's members.
  void select(int i) {
    const Fitness candidate = trial_fitness_[i];
    if (evaluate_.no_worse(candidate, fitness_[i])) {
      if (i == 0) inherited_held_ = false;
      members_.col(i) = trials_.col(i);
      fitness_.set(i, candidate);
    }
  }

  const int size_;
  const int dim_;
  const double* lo_;
  const double* hi_;
  const BoundsPolicy policy_;
  const double weight_;
  const double rate_;
  const bool fused_repair_;
  Random random_;
  FitnessEvaluator evaluate_;
  bool inherited_held_;
  ConvergenceTracker tracker_;
  Eigen::MatrixXd members_;  // one per column
  PopulationFitness fitness_;
  Eigen::MatrixXd trials_;              // column i: target i's trial
  std::vector<std::uint64_t> spill_;    // a trial's coin words where they straddle a refill
  std::vector<std::uint64_t> outside_;  // the trial's components left for resample_outside
  PopulationFitness trial_fitness_;
  Eigen::Index best_ = 0;
  long long evaluations_ = 0;
};

}  // namespace

SolveResult DeSolver::do_solve(const LocalProblem& problem, const WarmStart& warm_start,
                               std::uint64_t seed) {
  DeSearch search(options_, "solver '" + name() + "'", start_ == Start::warm, problem, warm_start,
                  seed);
  return search.run();
}

}  // namespace skein::solvers
