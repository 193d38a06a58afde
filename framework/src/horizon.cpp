#include "skein/framework/mpc/horizon.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "skein/framework/error.hpp"

namespace skein {

void Horizon::validate() const {
  if (steps < 1) throw InputError("horizon steps must be >= 1 (got " + std::to_string(steps) + ")");
  if (steps > max_horizon_steps) {
    throw InputError("horizon steps must be <= " + std::to_string(max_horizon_steps) + " (got " +
                     std::to_string(steps) + ")");
  }
  if (!std::isfinite(dt_s) || dt_s <= 0.0) {
    throw InputError("horizon dt_s must be > 0 (got " + number_text(dt_s) + ")");
  }
}

std::optional<int> steps_per_period(double period_s, double step_s) {
  const double ratio = period_s / step_s;
  // lround is undefined past long's range; no whole count that large is usable anyway.
  if (!(ratio >= 0.5 && ratio < static_cast<double>(std::numeric_limits<int>::max()))) {
    return std::nullopt;
  }
  const long rounded = std::lround(ratio);
  if (rounded < 1 || std::abs(ratio - static_cast<double>(rounded)) > 1e-9 * ratio) {
    return std::nullopt;
  }
  return static_cast<int>(rounded);
}

}  // namespace skein
