#pragma once
// The binomial crossover's choice of a trial component, mutant or target, made without
// a branch. The coin flip behind it (CR 0.6 in the paper) is a branch no predictor can
// learn, and the compiler turns a plain `?:` on it back into one; a mispredict per
// component cost more than the rest of a DE trial's arithmetic.
#include <bit>
#include <cstdint>

namespace skein::solvers {

// Exactly `from_mutant ? mutant : target`, bit for bit (NaNs and signed zeros too).
inline double crossover_select(bool from_mutant, double mutant, double target) {
  const std::uint64_t mask = 0 - static_cast<std::uint64_t>(from_mutant);
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(mutant) & mask) |
                               (std::bit_cast<std::uint64_t>(target) & ~mask));
}

}  // namespace skein::solvers
