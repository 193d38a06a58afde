#include "skein/formation/orbit_exit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "skein/formation/formation_geometry.hpp"
#include "skein/framework/error.hpp"

namespace skein::formation {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// An angle in [0, 2 pi).
double turn_from_zero(double angle_rad) {
  const double a = std::fmod(angle_rad, kTwoPi);
  return a < 0.0 ? a + kTwoPi : a;
}

double bearing_rad(const Eigen::Vector2d& from_m, const Eigen::Vector2d& to_m) {
  const Eigen::Vector2d d = to_m - from_m;
  return std::atan2(d.y(), d.x());
}

// A vehicle of the model: horizontal only (the spaced fleet is level at one altitude).
struct Flyer {
  Eigen::Vector2d position_m;
  double speed_mps;
  double heading_rad;
};

// One step as FixedWing takes it: the position with the step's starting speed and
// heading, then speed and heading towards their targets within the limits.
void fly(Flyer& f, double target_speed_mps, double target_heading_rad, const VehicleLimits& l,
         double dt_s) {
  f.position_m += f.speed_mps * dt_s * Eigen::Vector2d(std::cos(f.heading_rad), std::sin(f.heading_rad));
  const double accel = std::clamp((target_speed_mps - f.speed_mps) / dt_s,
                                  -l.max_acceleration_mps2, l.max_acceleration_mps2);
  f.speed_mps = std::clamp(f.speed_mps + accel * dt_s, l.min_speed_mps, l.max_speed_mps);
  const double rate = std::clamp(wrap_angle(target_heading_rad - f.heading_rad) / dt_s,
                                 -l.max_heading_rate_radps, l.max_heading_rate_radps);
  f.heading_rad = wrap_angle(f.heading_rad + rate * dt_s);
}

// The spaced fleet on the orbit with the leader at exit phase `phase_rad`.
std::vector<Flyer> spaced_string(const FoldModel& model, double phase_rad) {
  const Orbit& orbit = model.orbit;
  const double turn = orbit.counter_clockwise ? 1.0 : -1.0;
  // The leader's point on the circle: its heading is the tangent there, and the phase is
  // measured from the bearing at that point, so settle the two together (the bearing
  // moves by less than R / distance over the circle; three rounds are plenty).
  double heading = bearing_rad(orbit.centre_m, model.destination_m) + phase_rad;
  Eigen::Vector2d at = orbit.centre_m;
  for (int round = 0; round < 3; ++round) {
    const double angle = heading - turn * std::numbers::pi / 2.0;
    at = orbit.centre_m + orbit.radius_m * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    heading = bearing_rad(at, model.destination_m) + phase_rad;
  }
  const double leader_angle = heading - turn * std::numbers::pi / 2.0;
  std::vector<Flyer> string;
  for (std::size_t k = 0; k < model.string.size(); ++k) {
    const double places_behind = static_cast<double>(k) - static_cast<double>(model.leader);
    const double angle = leader_angle - turn * places_behind * model.spacing_m / orbit.radius_m;
    string.push_back(
        {orbit.centre_m + orbit.radius_m * Eigen::Vector2d(std::cos(angle), std::sin(angle)),
         model.string[k].orbit_speed_mps,
         wrap_angle(angle + turn * std::numbers::pi / 2.0)});
  }
  return string;
}

}  // namespace

double window_width_rad(const PhaseWindow& window) {
  const double width = turn_from_zero(window.to_rad - window.from_rad);
  return width == 0.0 ? kTwoPi : width;
}

bool in_window(double phase_rad, const PhaseWindow& window) {
  return turn_from_zero(phase_rad - window.from_rad) <= window_width_rad(window);
}

double exit_phase_rad(const Eigen::VectorXd& leader_state, const Eigen::Vector2d& destination_m) {
  const Eigen::Vector2d at = leader_state.head<2>();
  return wrap_angle(leader_state[FixedWing::heading] - bearing_rad(at, destination_m));
}

double predicted_fold_s(const FoldModel& model, double phase_rad) {
  SKEIN_ASSERT(model.leader < model.string.size(), "a fold model needs its leader in the string");
  SKEIN_ASSERT(model.period_s > 0.0, "a fold model needs a step > 0");
  std::vector<Flyer> fleet = spaced_string(model, phase_rad);
  const FoldVehicle& lead = model.string[model.leader];
  const double dt = model.period_s;
  const auto steps = static_cast<int>(std::ceil(model.limit_s / dt));
  std::vector<std::pair<double, double>> targets(fleet.size());  // speed, heading
  for (int step = 0; step <= steps; ++step) {
    const Flyer& leader = fleet[model.leader];
    const Eigen::Vector3d leader_m(leader.position_m.x(), leader.position_m.y(), 0.0);
    const double course = bearing_rad(leader.position_m, model.destination_m);
    const double leader_rate = std::clamp(wrap_angle(course - leader.heading_rad) / dt,
                                          -lead.limits.max_heading_rate_radps,
                                          lead.limits.max_heading_rate_radps);
    const Eigen::Vector2d leader_velocity =
        leader.speed_mps *
        Eigen::Vector2d(std::cos(leader.heading_rad), std::sin(leader.heading_rad));
    bool all_in = true;
    for (std::size_t k = 0; k < fleet.size(); ++k) {
      if (k == model.leader) {
        targets[k] = {lead.orbit_speed_mps, course};
        continue;
      }
      const Eigen::Vector2d slot =
          slot_position(leader_m, leader.heading_rad, *model.string[k].slot_m).head<2>();
      const Eigen::Vector2d offset = slot - leader.position_m;
      // The slot moves with the leader and turns with it.
      const Eigen::Vector2d slot_velocity =
          leader_velocity + leader_rate * Eigen::Vector2d(-offset.y(), offset.x());
      const Eigen::Vector2d error = slot - fleet[k].position_m;
      if (!(error.norm() < model.tolerance_m)) all_in = false;
      const Eigen::Vector2d wanted = slot_velocity + model.pursuit_gain_per_s * error;
      targets[k] = {wanted.norm(), std::atan2(wanted.y(), wanted.x())};
    }
    if (all_in) return step * dt;
    for (std::size_t k = 0; k < fleet.size(); ++k) {
      fly(fleet[k], targets[k].first, targets[k].second, model.string[k].limits, dt);
    }
  }
  return std::numeric_limits<double>::infinity();
}

FoldTable::FoldTable(const FoldModel& model, int samples) {
  SKEIN_ASSERT(samples > 0, "a fold table needs samples");
  fold_s_.reserve(static_cast<std::size_t>(samples));
  for (int i = 0; i < samples; ++i) {
    fold_s_.push_back(predicted_fold_s(model, -std::numbers::pi + kTwoPi * i / samples));
  }
}

double FoldTable::at(double phase_rad) const {
  SKEIN_ASSERT(!fold_s_.empty(), "an empty fold table");
  const double n = static_cast<double>(fold_s_.size());
  const double position = turn_from_zero(phase_rad + std::numbers::pi) / kTwoPi * n;
  const auto below = static_cast<std::size_t>(std::floor(position)) % fold_s_.size();
  const std::size_t above = (below + 1) % fold_s_.size();
  const double share = position - std::floor(position);
  if (share == 0.0) return fold_s_[below];
  return (1.0 - share) * fold_s_[below] + share * fold_s_[above];
}

double FoldTable::best_phase_rad() const {
  SKEIN_ASSERT(!fold_s_.empty(), "an empty fold table");
  const auto best = std::min_element(fold_s_.begin(), fold_s_.end()) - fold_s_.begin();
  return -std::numbers::pi + kTwoPi * static_cast<double>(best) / static_cast<double>(fold_s_.size());
}

bool leave_now_is_best(const FoldTable& folds, double phase_rad, double phase_rate_radps,
                       double decision_period_s) {
  const double now = folds.at(phase_rad);
  const double sweep = std::abs(phase_rate_radps) * decision_period_s;
  // Enough steps to come round once more (at most as many as the table has samples
  // ten times over: a leader that slow gains nothing finer); a rate of 0 (a stopped
  // leader) never gets anywhere by waiting.
  const double steps = sweep > 0.0 ? std::ceil(kTwoPi / sweep) : 0.0;
  const int revolution = static_cast<int>(std::min(steps, 10.0 * 360.0));
  for (int k = 1; k <= revolution; ++k) {
    const double later = k * decision_period_s + folds.at(phase_rad + k * phase_rate_radps * decision_period_s);
    if (later < now) return false;
  }
  return true;
}

}  // namespace skein::formation
