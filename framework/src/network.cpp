#include "skein/framework/loop/network.hpp"

#include <cmath>

#include "skein/framework/error.hpp"

namespace skein {

RangeLimitedNetwork::RangeLimitedNetwork(double range_m) : range_m_(range_m) {
  if (!std::isfinite(range_m) || range_m <= 0.0) {
    throw InputError("network range_m must be > 0 (got " + std::to_string(range_m) + ")");
  }
}

std::string RangeLimitedNetwork::describe() const {
  return "range-limited (" + std::to_string(range_m_) + " m)";
}

bool RangeLimitedNetwork::delivers(int, int, const Eigen::Vector3d& sender_position_m,
                                   const Eigen::Vector3d& receiver_position_m) const {
  return (sender_position_m - receiver_position_m).norm() <= range_m_;
}

}  // namespace skein
