#include "skein/rendezvous/rendezvous_costs.hpp"

#include <algorithm>

namespace skein::rendezvous {

double TerminalTerm::value(const CostContext& context) const {
  const auto last = context.states.cols() - 1;
  return (context.states.col(last).head<2>() - goal_m_).squaredNorm();
}

double TerminalSpeedTerm::value(const CostContext& context) const {
  const auto last = context.states.cols() - 1;
  return context.states.col(last).tail<2>().squaredNorm();
}

double TrackingTerm::value(const CostContext& context) const {
  double sum = 0.0;
  for (Eigen::Index q = 1; q < context.states.cols(); ++q) {
    sum += (context.states.col(q).head<2>() - goal_m_).squaredNorm();
  }
  return sum;
}

double EffortTerm::value(const CostContext& context) const {
  return context.controls.squaredNorm();
}

double ConsistencyTerm::value(const CostContext& context) const {
  if (context.own_previous_states == nullptr) return 0.0;
  const Eigen::MatrixXd& previous = *context.own_previous_states;
  double sum = 0.0;
  for (Eigen::Index q = 1; q < context.states.cols(); ++q) {
    sum += (context.states.col(q).head<2>() - previous.col(q).head<2>()).squaredNorm();
  }
  return sum;
}

double closest_approach_m(const Eigen::Vector2d& offset_start, const Eigen::Vector2d& offset_end) {
  const Eigen::Vector2d change = offset_end - offset_start;
  const double length_squared = change.squaredNorm();
  const double tau =
      length_squared > 0.0 ? std::clamp(-offset_start.dot(change) / length_squared, 0.0, 1.0) : 0.0;
  return (offset_start + tau * change).norm();
}

double CollisionTerm::value(const CostContext& context) const {
  double sum = 0.0;
  for (const auto& neighbour : context.neighbours) {
    for (Eigen::Index q = 1; q < context.states.cols(); ++q) {
      const Eigen::Vector2d before =
          context.states.col(q - 1).head<2>() - neighbour.positions_m.col(q - 1).head<2>();
      const Eigen::Vector2d after =
          context.states.col(q).head<2>() - neighbour.positions_m.col(q).head<2>();
      const double d = closest_approach_m(before, after);
      const double intrusion = std::max(0.0, activation_distance_m_ - d);
      sum += intrusion * intrusion;
    }
  }
  return sum;
}

}  // namespace skein::rendezvous
