#pragma once
// Horizon: N prediction steps of dt seconds each (N and dt in eq. 3-10).
#include <optional>

namespace skein {

// The longest horizon skein accepts: 1000 steps is already a problem of thousands of
// variables per agent per step; past it a run only exhausts memory.
inline constexpr int max_horizon_steps = 1000;

struct Horizon {
  int steps = 0;      // N
  double dt_s = 0.0;  // prediction and control period

  double duration_s() const { return steps * dt_s; }
  // Throws InputError unless 1 <= steps <= max_horizon_steps and dt_s > 0.
  void validate() const;
};

// How many steps of `step_s` make `period_s`, when that is a whole number >= 1 (within a
// relative 1e-9, which decimal periods such as 0.1 need); nullopt otherwise. Every grid
// check of the loop and its controllers uses it.
std::optional<int> steps_per_period(double period_s, double step_s);

}  // namespace skein
