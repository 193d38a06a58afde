#include "skein/framework/mpc/constraints/floor_constraint.hpp"

#include <cmath>

#include "skein/framework/error.hpp"

namespace skein {

FloorConstraint::FloorConstraint(std::string name, PositionSelector vertical, Settings settings)
    : name_(std::move(name)), vertical_(std::move(vertical)), settings_(settings) {
  if (vertical_.size() != 1) {
    throw Error(name_ + ": the floor reads one vertical state component (got " +
                std::to_string(vertical_.size()) + ")");
  }
  if (!std::isfinite(settings_.floor_m)) {
    throw Error(name_ + ": the floor must be finite (got " + number_text(settings_.floor_m) + ")");
  }
  if (!(settings_.tolerance_m > 0.0)) {
    throw Error(name_ + ": the tolerance must be positive (got " +
                number_text(settings_.tolerance_m) + ")");
  }
  if (settings_.steps.first < 0 || settings_.steps.end_offset < 0) {
    throw Error(name_ + ": the step range must not be negative (first " +
                std::to_string(settings_.steps.first) + ", end offset " +
                std::to_string(settings_.steps.end_offset) + ")");
  }
}

std::string FloorConstraint::description() const {
  return "state " + std::to_string(vertical_[0]) + " >= " + number_text(settings_.floor_m) +
         " m, q = " + std::to_string(settings_.steps.first) + "..N" +
         (settings_.steps.end_offset == 0 ? std::string()
                                          : "-" + std::to_string(settings_.steps.end_offset));
}

std::string FloorConstraint::label(int index, const Horizon&,
                                   std::span<const NeighbourPrediction>) const {
  return "floor at k+" + std::to_string(settings_.steps.first + index);
}

}  // namespace skein
