#include "skein/formation/mission.hpp"

#include <algorithm>
#include <cmath>

#include "skein/formation/formation_geometry.hpp"
#include "skein/framework/error.hpp"

namespace skein::formation {

std::string to_string(MissionPhase phase) {
  switch (phase) {
    case MissionPhase::ground:
      return "ground";
    case MissionPhase::takeoff:
      return "takeoff";
    case MissionPhase::circle:
      return "circle";
    case MissionPhase::climb:
      return "climb";
    case MissionPhase::reconfigure:
      return "reconfigure";
    case MissionPhase::cruise:
      return "cruise";
  }
  return "unknown";
}

std::string phase_event(MissionPhase phase) { return "phase_" + to_string(phase); }

void MissionSettings::validate() const {
  // The guidance law checks its own settings when it is built.
  CircleGuidance check(guidance);
  auto positive = [](double value, const char* what) {
    if (!(value > 0.0)) throw InputError(std::string(what) + " must be > 0");
  };
  positive(rotation_speed_mps, "rotation speed");
  positive(climb_tolerance_m, "climb tolerance");
  positive(spacing_m, "spacing");
  positive(spacing_tolerance_m, "spacing tolerance");
  positive(spacing_gain_per_s, "spacing gain");
  positive(spacing_speed_band_mps, "spacing speed band");
  positive(stable.tolerance_m, "stable tolerance");
  positive(stable.hold_s, "stable hold");
  positive(decision_period_s, "decision period");
  if (fleet.empty()) throw InputError("a mission needs at least one vehicle");
  const double circumference_m = 2.0 * std::numbers::pi * guidance.orbit.radius_m;
  if (assembly == AssemblyMode::circle &&
      static_cast<double>(fleet.size() - 1) * spacing_m >= circumference_m) {
    throw InputError(std::to_string(fleet.size()) + " vehicles spaced " + number_text(spacing_m) +
                     " m apart do not fit on an orbit of " + number_text(circumference_m) +
                     " m: lower spacing_m or enlarge the orbit");
  }
  for (std::size_t i = 0; i < fleet.size(); ++i) {
    SKEIN_ASSERT(fleet[i].agent_id == static_cast<int>(i), "fleet is indexed by agent id");
    if (!(fleet[i].departure_s >= 0.0)) throw InputError("departure times must be >= 0");
  }
}

bool on_orbit(const Eigen::VectorXd& state, const CircleGuidanceSettings& guidance) {
  const Orbit& orbit = guidance.orbit;
  return tracking_error(state.head<3>(), orbit) < guidance.tolerance &&
         std::abs(state[FixedWing::h] - orbit.altitude_m) < guidance.tolerance * orbit.radius_m;
}

double arc_gap_m(const Eigen::Vector3d& follower_m, const Eigen::Vector3d& ahead_m,
                 const Orbit& orbit) {
  const Eigen::Vector2d f = follower_m.head<2>() - orbit.centre_m;
  const Eigen::Vector2d a = ahead_m.head<2>() - orbit.centre_m;
  double angle = std::atan2(a.y(), a.x()) - std::atan2(f.y(), f.x());
  if (!orbit.counter_clockwise) angle = -angle;
  angle = std::fmod(angle, 2.0 * std::numbers::pi);
  if (angle < 0.0) angle += 2.0 * std::numbers::pi;
  return orbit.radius_m * angle;
}

std::vector<int> departure_order(const std::vector<FleetMember>& fleet) {
  std::vector<int> order;
  for (const FleetMember& member : fleet) order.push_back(member.agent_id);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return fleet[static_cast<std::size_t>(a)].departure_s <
           fleet[static_cast<std::size_t>(b)].departure_s;
  });
  return order;
}

std::optional<int> predecessor(const std::vector<FleetMember>& fleet, int agent_id) {
  const std::vector<int> order = departure_order(fleet);
  const auto at = std::find(order.begin(), order.end(), agent_id);
  SKEIN_ASSERT(at != order.end(), "predecessor of an agent outside the fleet");
  if (at == order.begin()) return std::nullopt;
  return *(at - 1);
}

std::optional<double> largest_slot_error_m(const FleetStates& states,
                                           const std::vector<FleetMember>& fleet) {
  if (states.empty() || !states[0]) return std::nullopt;
  const Eigen::VectorXd& leader = *states[0];
  const Eigen::Vector3d leader_m = leader.head<3>();
  double largest = 0.0;
  for (const FleetMember& member : fleet) {
    if (!member.slot_m) continue;
    const auto& state = states[static_cast<std::size_t>(member.agent_id)];
    if (!state) return std::nullopt;
    const Eigen::Vector3d slot =
        slot_position(leader_m, leader[FixedWing::heading], *member.slot_m);
    largest = std::max(largest, (state->head<3>() - slot).norm());
  }
  return largest;
}

bool ready_to_leave_orbit(const FleetStates& states, const MissionSettings& mission) {
  const Orbit& orbit = mission.guidance.orbit;
  for (const FleetMember& member : mission.fleet) {
    const auto& state = states[static_cast<std::size_t>(member.agent_id)];
    if (!state) return false;
    if (!on_orbit(*state, mission.guidance)) return false;
    const auto ahead = predecessor(mission.fleet, member.agent_id);
    if (!ahead) continue;
    const auto& ahead_state = states[static_cast<std::size_t>(*ahead)];
    if (!ahead_state) return false;
    const double gap = arc_gap_m(state->head<3>(), ahead_state->head<3>(), orbit);
    if (std::abs(gap - mission.spacing_m) > mission.spacing_tolerance_m) return false;
  }
  const Eigen::VectorXd& leader = *states[0];
  const double phase = exit_phase_rad(leader, mission.destination_m);
  switch (mission.exit_rule) {
    case ExitRule::when_ready:
      return true;
    case ExitRule::window:
      return in_window(phase, mission.exit_window);
    case ExitRule::predicted: {
      SKEIN_ASSERT(!mission.predicted_folds.empty(), "the predicted exit needs its fold table");
      // The spaced fleet turns round the centre at the leader's angular speed.
      const double turn = orbit.counter_clockwise ? 1.0 : -1.0;
      const double rate = turn * leader[FixedWing::speed] / orbit.radius_m;
      return leave_now_is_best(mission.predicted_folds, phase, rate, mission.decision_period_s);
    }
  }
  return true;
}

SpeedRange spacing_speed_range(const MissionSettings& mission, double expected_speed_mps,
                               const VehicleLimits& limits) {
  const double v0 = expected_speed_mps;
  const double band = mission.spacing_speed_band_mps;
  const double ceiling = std::max(
      v0, std::min(limits.max_speed_mps,
                   0.95 * mission.guidance.orbit.radius_m * limits.max_heading_rate_radps));
  return {std::max(limits.min_speed_mps, v0 - band), std::min(ceiling, v0 + band)};
}

FoldModel fold_model(const MissionSettings& mission, const std::vector<double>& orbit_speeds_mps,
                     const std::vector<VehicleLimits>& limits, double horizon_s) {
  FoldModel model;
  model.orbit = mission.guidance.orbit;
  model.destination_m = mission.destination_m;
  model.spacing_m = mission.spacing_m;
  model.tolerance_m = mission.stable.tolerance_m;
  model.period_s = mission.guidance.period_s;
  model.pursuit_gain_per_s = 1.0 / horizon_s;
  for (const int id : departure_order(mission.fleet)) {
    const auto i = static_cast<std::size_t>(id);
    if (id == 0) model.leader = model.string.size();
    model.string.push_back({orbit_speeds_mps[i], limits[i], mission.fleet[i].slot_m});
  }
  return model;
}

}  // namespace skein::formation
