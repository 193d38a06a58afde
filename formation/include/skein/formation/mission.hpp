#pragma once
// Mission: from the runway to the formation (SPEC section 2; paper simulations 1 and 3).
// Every vehicle flies the same phases and switches between them on what it can see:
// its own state, and the states its fleet broadcast.
//
//   ground       on the runway, at rest, until its departure time (Table 2: 1, 2, 3, ... s)
//   takeoff      the ground roll: full acceleration along the runway heading, level,
//                until the rotation speed (a reading: the paper does not model the roll)
//   circle       (circle assembly) CTFAP guidance onto the orbit; on it, each vehicle
//                holds its arc gap to the vehicle that departed before it by its speed
//   climb        (line assembly, the baseline) straight out along the runway heading at
//                the expected speed, climbing to the assembly altitude
//   reconfigure  DMPC with the scenario's solver: the wings take their slots behind the
//                leader, which heads for the destination
//   cruise       the formation is stable (StableCriterion); DMPC goes on holding it on the
//                way to the destination
//
// Leaving the orbit (circle -> reconfigure) needs every vehicle heard, each on the orbit
// (on_orbit below), each gap within its tolerance and the exit rule met (orbit_exit.hpp:
// at once, with the leader's exit phase in a window, or at the predicted best step); or a
// neighbour heard that has left already, so that the decision spreads where not everyone hears everyone. In the line
// baseline each vehicle hands over to DMPC on its own once it reaches the assembly altitude.
// Hand-overs happen at DMPC steps only (multiples of the DMPC period), so every plan is made on one
// grid.
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "skein/formation/circle_guidance.hpp"
#include "skein/formation/orbit_exit.hpp"

namespace skein::formation {

enum class MissionPhase { ground, takeoff, circle, climb, reconfigure, cruise };
std::string to_string(MissionPhase phase);
// The event a controller reports on entering `phase`: "phase_<name>".
std::string phase_event(MissionPhase phase);

enum class AssemblyMode { circle, line };

struct FleetMember {
  int agent_id = -1;
  double departure_s = 0.0;
  std::optional<Eigen::Vector3d> slot_m;  // in the leader's frame; the leader has none
};

// "Stable" (Table 3, Fig. 8): every wing within tolerance_m of its slot around the
// leader, for hold_s without a break (a reading: the paper reads it off Fig. 8).
struct StableCriterion {
  double tolerance_m = 5.0;
  double hold_s = 5.0;
};

struct MissionSettings {
  AssemblyMode assembly = AssemblyMode::circle;
  // The orbit and its law; the orbit's altitude is where every vehicle climbs to, in
  // both modes. Its expected_speed_mps is replaced by each vehicle's own.
  CircleGuidanceSettings guidance;
  double rotation_speed_mps = 20.0;      // the roll ends here
  double climb_tolerance_m = 2.0;        // line: DMPC takes over this close to the altitude
  double spacing_m = 60.0;               // arc gap to the vehicle that departed before
  double spacing_tolerance_m = 5.0;      // a gap counted as spaced
  double spacing_gain_per_s = 0.2;       // speed change per metre of gap error, m/s per m
  double spacing_speed_band_mps = 10.0;  // the spacing law's speed stays this near V_0
  ExitRule exit_rule = ExitRule::when_ready;
  PhaseWindow exit_window;          // ExitRule::window
  FoldModel fold;                   // circle: the spaced fleet's fold (fold_model below)
  FoldTable predicted_folds;        // ExitRule::predicted: `fold` over the circle
  double decision_period_s = 0.5;   // DMPC's: the exit is decided at its steps
  Eigen::Vector2d destination_m = Eigen::Vector2d::Zero();
  StableCriterion stable;
  std::vector<FleetMember> fleet;  // by agent id; [0] is the leader

  // Throws InputError naming the setting out of range.
  void validate() const;
};

// The fold model of `mission`'s spaced fleet (orbit_exit.hpp), with each vehicle's orbit
// speed and limits by agent id, and the table ExitRule::predicted decides on.
FoldModel fold_model(const MissionSettings& mission, const std::vector<double>& orbit_speeds_mps,
                     const std::vector<VehicleLimits>& limits, double horizon_s);
inline constexpr int kFoldTableSamples = 360;

// The speeds the spacing law may command on the orbit: within spacing_speed_band_mps of
// V_0 and the vehicle's own range, and above V_0 only while V / R stays within its
// heading-rate limit (with a margin): faster, it would leave the circle it is spacing
// itself on.
struct SpeedRange {
  double lower_mps = 0.0;
  double upper_mps = 0.0;
};
SpeedRange spacing_speed_range(const MissionSettings& mission, double expected_speed_mps,
                               const VehicleLimits& limits);

// On the orbit: within the tracking tolerance of it horizontally (Fig. 7's error), and
// within the same fraction of R of its altitude.
bool on_orbit(const Eigen::VectorXd& state, const CircleGuidanceSettings& guidance);

// The arc from `follower` forward to `ahead` along the orbit's direction, in [0, 2 pi R).
double arc_gap_m(const Eigen::Vector3d& follower_m, const Eigen::Vector3d& ahead_m,
                 const Orbit& orbit);

// The fleet's agent ids in departure order (ties: the lower id first).
std::vector<int> departure_order(const std::vector<FleetMember>& fleet);
// The agent that departed just before `agent_id`; nullopt for the first to depart.
std::optional<int> predecessor(const std::vector<FleetMember>& fleet, int agent_id);

// States of the whole fleet by agent id; an entry is empty when that vehicle is not heard.
using FleetStates = std::vector<std::optional<Eigen::VectorXd>>;

// The largest wing-to-slot distance, slots placed around the leader's state; nullopt
// unless the leader and every wing are known.
std::optional<double> largest_slot_error_m(const FleetStates& states,
                                           const std::vector<FleetMember>& fleet);

// The orbit exit condition above (the DMPC-grid alignment aside).
bool ready_to_leave_orbit(const FleetStates& states, const MissionSettings& mission);

}  // namespace skein::formation
