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
  if (!(exit_heading_tolerance_rad > 0.0 && exit_heading_tolerance_rad <= std::numbers::pi)) {
    throw InputError("exit heading tolerance must be in (0, 180] deg");
  }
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
  const Eigen::Vector2d to_go = mission.destination_m - leader.head<2>();
  const double bearing = std::atan2(to_go.y(), to_go.x());
  return std::abs(wrap_angle(bearing - leader[FixedWing::heading])) <=
         mission.exit_heading_tolerance_rad;
}

}  // namespace skein::formation
