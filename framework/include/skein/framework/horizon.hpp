#pragma once
// Horizon: N prediction steps of dt seconds each (N and dt in eq. 3-10).
namespace skein {

struct Horizon {
  int steps = 0;      // N
  double dt_s = 0.0;  // prediction and control period

  double duration_s() const { return steps * dt_s; }
  // Throws InputError unless steps >= 1 and dt_s > 0.
  void validate() const;
};

}  // namespace skein
