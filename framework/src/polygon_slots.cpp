#include "skein/framework/mpc/polygon_slots.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace skein {

Eigen::Vector2d polygon_vertex_offset_m(double radius_m, double rotation_rad, std::size_t slot,
                                        std::size_t count) {
  const double angle = rotation_rad + 2.0 * std::numbers::pi * static_cast<double>(slot) /
                                          static_cast<double>(count);
  return radius_m * Eigen::Vector2d(std::cos(angle), std::sin(angle));
}

PolygonSlotAssignment::PolygonSlotAssignment(std::size_t count, std::string agent_noun)
    : taken_(count, false), agent_noun_(std::move(agent_noun)) {}

std::size_t PolygonSlotAssignment::claim(std::size_t agent_index,
                                         std::optional<long long> named_slot,
                                         const std::function<void(const SlotRefusal&)>& refuse) {
  const std::size_t count = taken_.size();
  const long long slot = named_slot.value_or(static_cast<long long>(agent_index));
  const auto refuse_or_throw = [&refuse](SlotRefusal refusal) {
    refuse(refusal);
    throw std::logic_error("PolygonSlotAssignment: refuse returned for '" + refusal.message + "'");
  };
  if (slot >= static_cast<long long>(count)) {
    refuse_or_throw({"must be in [0, " + std::to_string(count - 1) + "]", named_slot.has_value()});
  }
  if (taken_[static_cast<std::size_t>(slot)]) {
    refuse_or_throw({"slot " + std::to_string(slot) + " is taken by another " + agent_noun_,
                     named_slot.has_value()});
  }
  taken_[static_cast<std::size_t>(slot)] = true;
  return static_cast<std::size_t>(slot);
}

}  // namespace skein
