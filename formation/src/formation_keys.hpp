#pragma once
// The formation plugin's `problem:` keys, each declared once (scenario_keys.hpp): the
// same lists fill these structs from a scenario and print them in `skein plugins`.
// Values are as the file writes them (degrees, [x, y] lists); make_config turns them
// into the plugin's settings and checks what relates several keys.
#include <array>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "skein/formation/circle_guidance.hpp"
#include "skein/formation/fixed_wing.hpp"
#include "skein/formation/formation_constraints.hpp"
#include "skein/formation/formation_geometry.hpp"
#include "skein/formation/mission.hpp"
#include "skein/formation/random_start.hpp"
#include "skein/framework/error.hpp"
#include "skein/scenario/scenario_keys.hpp"

namespace skein::formation {

inline constexpr double kDegree = std::numbers::pi / 180.0;

// problem.leader_timeout_s: 4 DMPC rounds at the paper's 0.5 s, so that a few lost
// messages in a row do not hand the lead on, while a fleet that lost its leader is on
// its way again within 2 s (160 m at 80 m/s).
inline constexpr double kDefaultLeaderTimeoutS = 2.0;

// mission.exit_heading_tolerance_deg that lets the fleet leave the orbit at any heading.
inline constexpr double kAnyHeadingToleranceDeg = 180.0;

// V_0 of a vehicle that sets none (expected_speed_mps).
inline constexpr double kDefaultExpectedSpeedMps = 80.0;
// D of eq. 3-9, which the paper does not give (a reading; collision_radius_m).
inline constexpr double kDefaultCollisionRadiusM = 5.0;
// The summed wing error counted as formed (formation_threshold_m, Fig. 11).
inline constexpr double kDefaultFormationThresholdM = 30.0;

// Keys a vehicle may set, under vehicle_defaults: or per vehicle. The angular limits'
// defaults are VehicleLimits' radians in degrees, so that converting back gives them
// exactly.
struct VehicleParameterKeys {
  double expected_speed_mps = kDefaultExpectedSpeedMps;
  std::optional<double> speed_mps;
  double min_speed_mps = VehicleLimits{}.min_speed_mps;
  double max_speed_mps = VehicleLimits{}.max_speed_mps;
  double max_acceleration_mps2 = VehicleLimits{}.max_acceleration_mps2;
  double max_heading_rate_dps = VehicleLimits{}.max_heading_rate_radps / kDegree;
  double max_flight_path_rate_dps = VehicleLimits{}.max_flight_path_rate_radps / kDegree;
  double max_flight_path_angle_deg = VehicleLimits{}.max_flight_path_angle_rad / kDegree;

  template <class V>
  void visit(V& v) {
    const KeyRules positive = KeyRules::positive();
    v("expected_speed_mps", expected_speed_mps, "V_0, the speed the cost asks for", positive);
    v("speed_mps", speed_mps, "initial speed (a mission's vehicles start at rest)",
      KeyRules::nonnegative().with_default("expected_speed_mps"));
    v("min_speed_mps", min_speed_mps, "V_min (a stall speed if set)", KeyRules::nonnegative());
    v("max_speed_mps", max_speed_mps, "V_max_i", positive);
    v("max_acceleration_mps2", max_acceleration_mps2, "|a| limit", positive);
    v("max_heading_rate_dps", max_heading_rate_dps, "|chi_dot| limit", positive);
    v("max_flight_path_rate_dps", max_flight_path_rate_dps, "|gamma_dot| limit", positive);
    v("max_flight_path_angle_deg", max_flight_path_angle_deg, "|gamma| limit", positive);
  }
};

// One entry of `vehicles:`; its vehicle parameters start from vehicle_defaults.
struct VehicleKeys {
  std::optional<std::string> name;
  std::array<double, 3> start_m{};
  double heading_deg = 0.0;
  double departure_s = 0.0;
  VehicleParameterKeys parameters;

  static VehicleKeys from(const VehicleParameterKeys& defaults) {
    VehicleKeys entry;
    entry.parameters = defaults;
    return entry;
  }

  template <class V>
  void visit(V& v) {
    v("name", name, "vehicle name; the first vehicle is the leader",
      KeyRules::defaults_to("uav1, uav2, ..."));
    v("start_m", start_m, "[x, y, h] start", KeyRules::required_key());
    v("heading_deg", heading_deg,
      "initial heading from east, counter-clockwise; in a mission, the runway heading");
    v("departure_s", departure_s, "mission only: when the vehicle starts its take-off",
      KeyRules::nonnegative());
    parameters.visit(v);
  }
};

struct OrbitKeys {
  std::array<double, 2> centre_m{Orbit{}.centre_m.x(), Orbit{}.centre_m.y()};
  double radius_m = Orbit{}.radius_m;
  std::string direction = "ccw";

  template <class V>
  void visit(V& v) {
    v("centre_m", centre_m, "[x, y] of the assembly circle");
    v("radius_m", radius_m, "R of the assembly circle", KeyRules::positive());
    v("direction", direction, "sense of travel on the circle", KeyRules::one_of({"ccw", "cw"}));
  }
};

// assembly.orbit: a mission's vehicles climb to mission.altitude_m instead.
struct AssemblyOrbitKeys {
  OrbitKeys orbit;
  double altitude_m = Orbit{}.altitude_m;

  template <class V>
  void visit(V& v) {
    orbit.visit(v);
    v("altitude_m", altitude_m, "altitude of the assembly circle");
  }
};

// The CTFAP law's keys, the same under assembly: and mission:.
struct GuidanceKeys {
  NameOrReal lambda{"adaptive", std::nullopt};
  double tolerance = CircleGuidanceSettings{}.tolerance;
  double guidance_period_s = CircleGuidanceSettings{}.period_s;
  bool aim_ahead = CircleGuidanceSettings{}.aim_ahead;
  double altitude_lookahead_s = CircleGuidanceSettings{}.altitude_lookahead_s;

  template <class V>
  void visit(V& v) {
    v("lambda", lambda,
      "adaptive (CTFAP) or a fixed lead angle in rad (the carrot-chasing baseline)",
      KeyRules::one_of({"adaptive"}).with_range(KeyRange::open(0.0, std::numbers::pi, "(0, pi)")));
    v("tolerance", tolerance, "a: the orbit tracking tolerance, a fraction of R",
      KeyRules::in(KeyRange::open(0.0, 1.0)));
    v("guidance_period_s", guidance_period_s,
      "guidance period; in a mission the DMPC period must be a whole multiple of it",
      KeyRules::positive());
    v("aim_ahead", aim_ahead,
      "aim from the position one guidance step ahead (false: the paper's law)");
    v("altitude_lookahead_s", altitude_lookahead_s,
      "the climb aims at the altitude this far ahead along the path; altitude errors decay with "
      "about this time constant",
      KeyRules::positive());
  }
};

// assembly: every vehicle flies circle guidance for the whole run.
struct AssemblyKeys {
  AssemblyOrbitKeys orbit;
  GuidanceKeys guidance;

  template <class V>
  void visit(V& v) {
    v.map("orbit", orbit, "the assembly circle");
    guidance.visit(v);
  }
};

// mission: take-off, assembly and reconfiguration (mission.hpp).
struct MissionKeys {
  std::string assembly = "circle";
  double altitude_m = Orbit{}.altitude_m;
  OrbitKeys orbit;
  GuidanceKeys guidance;
  double rotation_speed_mps = MissionSettings{}.rotation_speed_mps;
  double climb_tolerance_m = MissionSettings{}.climb_tolerance_m;
  double spacing_m = MissionSettings{}.spacing_m;
  double spacing_tolerance_m = MissionSettings{}.spacing_tolerance_m;
  double spacing_gain_per_s = MissionSettings{}.spacing_gain_per_s;
  double spacing_speed_band_mps = MissionSettings{}.spacing_speed_band_mps;
  double exit_heading_tolerance_deg = kAnyHeadingToleranceDeg;
  std::optional<std::array<double, 2>> exit_phase_deg;
  std::string exit_phase = "ready";
  double stable_tolerance_m = StableCriterion{}.tolerance_m;
  double stable_hold_s = StableCriterion{}.hold_s;

  template <class V>
  void visit(V& v) {
    const KeyRules positive = KeyRules::positive();
    v("assembly", assembly,
      "circle (CTFAP on the orbit) or line (straight climb-out, the baseline)",
      KeyRules::one_of({"circle", "line"}));
    v("altitude_m", altitude_m, "altitude every vehicle climbs to: the orbit's", positive);
    v.map("orbit", orbit, "circle: the assembly circle");
    guidance.visit(v);
    v("rotation_speed_mps", rotation_speed_mps, "speed at which the ground roll ends", positive);
    v("climb_tolerance_m", climb_tolerance_m, "line: DMPC takes over within this of the altitude",
      positive);
    v("spacing_m", spacing_m, "circle: arc gap to the vehicle that departed before", positive);
    v("spacing_tolerance_m", spacing_tolerance_m, "circle: a gap counted as spaced, +-", positive);
    v("spacing_gain_per_s", spacing_gain_per_s,
      "circle: speed change per metre of gap error, m/s per m", positive);
    v("spacing_speed_band_mps", spacing_speed_band_mps,
      "circle: the spacing law keeps speeds within this of V_0", positive);
    const std::string heading_tolerance_meaning =
        "circle: leave the orbit only with the leader heading within this of the destination's "
        "bearing (" +
        number_text(kAnyHeadingToleranceDeg) + ": at any heading)";
    v("exit_heading_tolerance_deg", exit_heading_tolerance_deg, heading_tolerance_meaning,
      KeyRules::in(KeyRange::above_to(0.0, kAnyHeadingToleranceDeg)));
    v("exit_phase_deg", exit_phase_deg,
      "circle: leave the orbit only with the leader's heading, relative to the destination's "
      "bearing and counter-clockwise positive, in this window [from, to] (it may wrap through "
      "180)",
      KeyRules::in(KeyRange::closed(-180.0, 180.0)).with_default("any phase"));
    v("exit_phase", exit_phase,
      "circle: ready (leave once on the orbit and spaced) or auto (leave at the step a fold "
      "model predicts gives the earliest formation)",
      KeyRules::one_of({"ready", "auto"}));
    v("stable_tolerance_m", stable_tolerance_m, "stable: every wing within this of its slot",
      positive);
    v("stable_hold_s", stable_hold_s, "stable: for this long without a break", positive);
  }
};

// formation: the wings' slots, a named shape or explicit offsets.
struct FormationShapeKeys {
  std::optional<std::string> shape;
  std::optional<double> spacing_m;
  std::optional<std::vector<std::array<double, 3>>> slots;

  template <class V>
  void visit(V& v) {
    std::vector<std::string> shapes = shape_names();
    shapes.push_back("v");  // gable's other name
    v("shape", shape, "a named shape (v is gable), with spacing_m",
      KeyRules::one_of(std::move(shapes))
          .with_noun("formation shape")
          .with_default("required without slots"));
    v("spacing_m", spacing_m, "spacing of a named shape",
      KeyRules::positive().with_default("required with shape"));
    v("slots", slots,
      "explicit wing offsets [[x, y, z], ...] in the leader's frame (x forward, y left, z up), "
      "one per wing in order");
  }
};

// random_start: wings drawn in a box (seeded by the scenario), the leader fixed.
struct RandomStartKeys {
  long long count = 0;
  std::array<double, 3> leader_start_m{0.0, 0.0, 60.0};
  Interval x_m;
  Interval y_m;
  Interval h_m{RandomStartBox{}.h_m.x(), RandomStartBox{}.h_m.y()};
  Interval heading_deg{RandomStartBox{}.heading_rad.x() / kDegree,
                       RandomStartBox{}.heading_rad.y() / kDegree};
  double min_separation_m = RandomStartBox{}.min_separation_m;

  template <class V>
  void visit(V& v) {
    v("count", count, "vehicles, the leader included",
      KeyRules::in(KeyRange::closed(1, 100000)).as_required());
    v("leader_start_m", leader_start_m, "[x, y, h] of the leader, heading east");
    v("x_m", x_m, "east range of the wings' starts", KeyRules::required_key());
    v("y_m", y_m, "north range of the wings' starts", KeyRules::required_key());
    v("h_m", h_m, "altitude range of the wings' starts");
    v("heading_deg", heading_deg, "range of the wings' initial headings");
    v("min_separation_m", min_separation_m, "least distance between any two starts",
      KeyRules::positive());
  }
};

struct FormationKeys {
  std::optional<std::array<double, 2>> destination_m;
  double collision_radius_m = kDefaultCollisionRadiusM;
  std::string collision = "penalty";
  double min_altitude_m = kDefaultMinAltitudeM;
  bool leader_holds_altitude = true;
  std::optional<double> leader_altitude_m;
  double formation_threshold_m = kDefaultFormationThresholdM;
  double leader_timeout_s = kDefaultLeaderTimeoutS;
  std::optional<FormationShapeKeys> formation;
  std::optional<AssemblyKeys> assembly;
  std::optional<MissionKeys> mission;
  VehicleParameterKeys vehicle_defaults;
  std::optional<std::vector<VehicleKeys>> vehicles;
  std::optional<RandomStartKeys> random_start;

  template <class V>
  void visit(V& v) {
    v("destination_m", destination_m, "[x, y] the formation heads for",
      KeyRules::defaults_to("required unless assembly"));
    v("collision_radius_m", collision_radius_m, "D of eq. 3-9 (a reading)", KeyRules::positive());
    v("collision", collision,
      "penalty (eq. 3-9's term formation.collision) or constraint (formation.separation: "
      "d >= 2D at every horizon step, for solvers that take constraints)",
      KeyRules::one_of({"penalty", "constraint"}).with_noun("collision handling"));
    v("formation_threshold_m", formation_threshold_m,
      "summed wing error counted as formed (Fig. 11)", KeyRules::positive());
    v("min_altitude_m", min_altitude_m,
      "h_min: least altitude above ground once airborne; with collision: constraint every "
      "DMPC plan keeps h >= h_min (formation.floor); every run reports the lowest",
      KeyRules::nonnegative());
    v("leader_timeout_s", leader_timeout_s,
      "a vehicle that heard no word of the leader, directly or relayed by others, for longer "
      "than this takes part in a takeover: the lowest-id vehicle it still hears leads and the "
      "slots move to it (docs/formation.md); at least one DMPC period",
      KeyRules::positive());
    v("leader_holds_altitude", leader_holds_altitude,
      "the leader's cost holds leader_altitude_m (formation.altitude_hold; not in eq. 3-10, "
      "whose altitude is free: false reproduces the paper)");
    v("leader_altitude_m", leader_altitude_m, "h_ref, the altitude the leader holds",
      KeyRules::positive().with_default("the leader's start altitude; a mission's altitude_m"));
    v.map("formation", formation, "the wings' slots",
          KeyRules::defaults_to("required unless assembly"));
    v.map("assembly", assembly,
          "every vehicle flies CTFAP circle guidance for the whole run (no DMPC)");
    v.map("mission", mission, "take-off, assembly, then DMPC reconfiguration");
    v.map("vehicle_defaults", vehicle_defaults,
          "every vehicle's parameters unless it sets its own");
    v.list("vehicles", vehicles,
           "one entry per vehicle, the leader first; an entry's vehicle parameters default to "
           "vehicle_defaults'; give this or random_start",
           KeyRules::entries(1, "vehicle"), VehicleKeys::from(vehicle_defaults));
    v.map("random_start", random_start, "random wing starts instead of a vehicles list");
  }
};

}  // namespace skein::formation
