#pragma once
// One DE/rand/1/bin trial built from its parts, once component by component and once in
// SIMD lanes (de_trial_lanes.cpp), with the same bits. The crossover's coins come as
// engine words taken before the build (Random::next_words), so building the trial draws
// nothing and the two builds are interchangeable.
#include <cstdint>
#include <optional>

#include "skein/framework/random.hpp"
#include "skein/solvers/bounds_policy.hpp"
#include "skein/solvers/crossover_select.hpp"

namespace skein::solvers {

// trial[d] = x1[d] + weight (x2[d] - x3[d]) where the crossover takes the mutant's
// component, else target[d]; then, with a repair policy, repaired into
// [lower[d], upper[d]] with the target as parent. The crossover takes the mutant's at
// `forced` and wherever the component's coin is below the rate. The coins are
// uniform_of_word of the words, one a component but the forced one, in component order.
struct DeTrialParts {
  int dimension = 0;
  int forced = 0;                             // in [0, dimension)
  const std::uint64_t* coin_words = nullptr;  // dimension - 1 of them
  const double* target = nullptr;
  const double* x1 = nullptr;
  const double* x2 = nullptr;
  const double* x3 = nullptr;
  const double* lower = nullptr;
  const double* upper = nullptr;
  double weight = 0.0;
  double rate = 0.0;
  // clip, reflect or midpoint. Empty (or resample): left outside the box and counted,
  // for a pass that draws.
  std::optional<BoundsPolicy> repair;
  double* trial = nullptr;
  // Without a repair policy: bit c % 64 of word c / 64 set for every component c left
  // outside, the others untouched (room for (dimension + 63) / 64 words, zeroed).
  std::uint64_t* outside = nullptr;
};

// Component by component: the reference, and the path of a machine without AVX2.
// Returns how many components it left outside [lower, upper] (or NaN): none with a
// repair policy, else those a drawing pass must repair.
inline int build_de_trial(const DeTrialParts& parts) {
  const bool repairs = parts.repair.value_or(BoundsPolicy::resample) != BoundsPolicy::resample;
  int outside = 0;
  for (int d = 0; d < parts.dimension; ++d) {
    const double mutant = parts.x1[d] + parts.weight * (parts.x2[d] - parts.x3[d]);
    const bool from_mutant =
        d == parts.forced ||
        Random::uniform_of_word(parts.coin_words[d < parts.forced ? d : d - 1]) < parts.rate;
    double v = crossover_select(from_mutant, mutant, parts.target[d]);
    if (!(v >= parts.lower[d] && v <= parts.upper[d])) {
      if (repairs) {
        v = repaired_without_draws(*parts.repair, v, parts.target[d], parts.lower[d],
                                   parts.upper[d]);
      } else {
        ++outside;
        parts.outside[d / 64] |= std::uint64_t{1} << (d % 64);
      }
    }
    parts.trial[d] = v;
  }
  return outside;
}

// build_de_trial_lanes's answer where the dispatch target has fewer than 4 double lanes.
inline constexpr int kNoLanes = -1;

// The same in SIMD lanes, on the dispatch target Highway chose: build_de_trial's answer,
// or kNoLanes, with nothing written, where that target has fewer than 4 double lanes
// (the portable baseline, which would be slower than build_de_trial). A plain int, not
// an optional: the optional came back through memory in two parts and stalled the load
// that read it whole, a fifth of a trial's time.
int build_de_trial_lanes(const DeTrialParts& parts);

}  // namespace skein::solvers
