#pragma once
// Leaving the orbit: at which point of the circle the fleet turns for its destination
// (mission.hpp), and the fold that follows, predicted.
//
// The exit phase is the leader's heading relative to the bearing from it to the
// destination, counter-clockwise positive, in [-pi, pi). On a counter-clockwise orbit the
// phase grows as the leader flies round: at -90 deg it still has a quarter turn to make
// towards the destination, at +90 deg it has passed the bearing and must turn back
// against the orbit's direction. On a clockwise orbit all of it is mirrored: the phase
// falls, and +90 deg is short of the bearing. The phase winds once a revolution only
// with the destination outside the orbit; setup asks for it beyond 2 R.
//
// Where the fleet leaves decides the fold after the orbit. The wings are strung out
// behind the leader along the arc, spacing_m apart. Leaving with the leader short of the
// bearing, its turn onto course continues the orbit's turn and carries it away from the
// string, which must then chase the slots round the outside of the turn. Leaving with
// the leader past the bearing, its turn back sweeps its slots across the string, and the
// wings meet them on the way. How long each takes is predicted here by a kinematic
// model, not by flying the mission:
//
//   - the fleet is spaced on the orbit as the exit condition requires: each vehicle at
//     its orbit speed, heading along the circle, spacing_m of arc behind the vehicle
//     that departed before it;
//   - the leader turns towards the destination at its heading-rate limit and flies on
//     at its orbit speed;
//   - each wing steers its velocity towards its slot's velocity plus pursuit_gain_per_s
//     times its distance from the slot, within its speed, acceleration and heading-rate
//     limits (the DMPC stand-in: a horizon of N steps closes an error in about N dt, so
//     the gain is 1 / (N dt));
//   - the fold is the time from leaving until every wing is within tolerance_m of its
//     slot horizontally, measured on the guidance grid (the spaced fleet is level, and
//     a slot's height offset is left out).
//
// The model leaves out what DMPC adds — the collision cost, the effort cost, the
// leader's own slower turn when its heading weight is small — so it predicts which
// phases fold fast rather than the mission's exact times; docs/results.md sets the two
// side by side.
#include <numbers>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "skein/formation/circle_guidance.hpp"
#include "skein/formation/fixed_wing.hpp"

namespace skein::formation {

// When the fleet, once on the orbit and spaced, may leave it.
enum class ExitRule {
  when_ready,  // at the first DMPC step it is ready (the paper's "when all are converged")
  window,      // and the leader's exit phase lies in exit_window
  predicted,   // at the step the fold model says gives the earliest formation
};

// Phases from `from_rad` counter-clockwise to `to_rad` (it may wrap through +-pi).
struct PhaseWindow {
  double from_rad = -std::numbers::pi;
  double to_rad = std::numbers::pi;
};
// The window's angular width, in (0, 2 pi]; from == to is the whole circle.
double window_width_rad(const PhaseWindow& window);
bool in_window(double phase_rad, const PhaseWindow& window);

// The leader's exit phase (above) in [-pi, pi).
double exit_phase_rad(const Eigen::VectorXd& leader_state, const Eigen::Vector2d& destination_m);

// One vehicle of the string, in departure order: [k] flies k x spacing_m of arc behind
// [0], the first to depart.
struct FoldVehicle {
  double orbit_speed_mps = 60.0;
  VehicleLimits limits;
  std::optional<Eigen::Vector3d> slot_m;  // in the leader's frame; the leader has none
};

struct FoldModel {
  Orbit orbit;
  Eigen::Vector2d destination_m = Eigen::Vector2d::Zero();
  double spacing_m = 60.0;
  double tolerance_m = 5.0;        // the stable criterion's
  double period_s = 0.1;           // the model's step: the guidance period
  double pursuit_gain_per_s = 0.4;  // 1 / (N dt): the paper's 5 x 0.5 s horizon
  double limit_s = 120.0;          // folds longer than this are +inf
  std::vector<FoldVehicle> string;
  std::size_t leader = 0;  // the leader's place in the string
};

// Seconds from leaving at `phase_rad` until every wing is within tolerance of its slot;
// +inf when the model does not get there within limit_s.
double predicted_fold_s(const FoldModel& model, double phase_rad);

// predicted_fold_s at `samples` phases evenly over the circle, from -pi, and between
// them by linear interpolation.
class FoldTable {
 public:
  FoldTable() = default;
  FoldTable(const FoldModel& model, int samples);
  bool empty() const { return fold_s_.empty(); }
  double at(double phase_rad) const;
  // The phase of the shortest fold (the first of equals).
  double best_phase_rad() const;

 private:
  std::vector<double> fold_s_;
};

// The predicted rule, asked at a DMPC step with the fleet ready: leave now when no
// later step within one revolution promises an earlier formation. A step k periods on
// finds the leader at phase + k x phase_rate x period (the spaced fleet turns as one; the
// bearing's slower swing is left out) and costs k x period of waiting; ties leave now.
// Every vehicle asks with the leader's state as it hears it, so on a network that
// delivers every broadcast they agree; where one does not, a vehicle that left is heard
// by the rest, who follow at their next DMPC step (mission.hpp). A fleet that waited
// leaves at about the step the first asking chose, since later asking compares the same
// future steps.
bool leave_now_is_best(const FoldTable& folds, double phase_rad, double phase_rate_radps,
                       double decision_period_s);

}  // namespace skein::formation
