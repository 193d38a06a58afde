#include "formation_config.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <optional>

#include <skein/framework/error.hpp>
#include <skein/framework/mpc/polygon_slots.hpp>
#include <skein/scenario/scenario_keys.hpp>

namespace unicycle {

namespace {

// The `problem:` keys, each declared once (skein/scenario/scenario_keys.hpp): name,
// default (the field's initial value), valid values and meaning. read_formation_config
// reads them and `skein plugins` lists them from this one list.
struct FormationKeys {
  double radius_m = 0.0;
  double rotation_deg = 0.0;

  template <class V>
  void visit(V& v) {
    v("radius_m", radius_m, "circumradius of the regular polygon of slots",
      skein::KeyRules::positive().as_required());
    v("rotation_deg", rotation_deg, "angle of slot 0 from east");
  }
};

struct ReferenceKeys {
  std::array<double, 2> start_m{0.0, 0.0};
  std::array<double, 2> velocity_mps{0.5, 0.0};

  template <class V>
  void visit(V& v) {
    v("start_m", start_m, "[x, y] of the formation's centre at t = 0");
    v("velocity_mps", velocity_mps, "[vx, vy] of the centre, constant");
  }
};

struct RobotKeys {
  std::optional<std::string> name;
  std::array<double, 2> position_m{};
  double heading_deg = 0.0;
  std::optional<long long> slot;

  template <class V>
  void visit(V& v) {
    v("name", name, "robot name", skein::KeyRules::defaults_to("u1, u2, ..."));
    v("position_m", position_m, "[x, y] start", skein::KeyRules::required_key());
    v("heading_deg", heading_deg, "start heading from east");
    v("slot", slot, "polygon vertex this robot takes, below the number of robots",
      skein::KeyRules::nonnegative().with_default("its index"));
  }
};

struct UnicycleKeys {
  double max_speed_mps = 2.0;
  double max_turn_rate_rps = 1.5;
  double separation_m = 1.0;
  std::optional<double> separation_activation_m;
  double formed_tolerance_m = 0.3;
  FormationKeys formation;
  ReferenceKeys reference;
  std::vector<RobotKeys> robots;

  template <class V>
  void visit(V& v) {
    const skein::KeyRules positive = skein::KeyRules::positive();
    v("max_speed_mps", max_speed_mps, "forward speed limit", positive);
    v("max_turn_rate_rps", max_turn_rate_rps, "turn rate limit either way", positive);
    v("separation_m", separation_m,
      "no two robots may come closer; neighbouring slots must be further apart", positive);
    v("separation_activation_m", separation_activation_m,
      "distance below which the separation penalty acts",
      positive.with_default("2 x separation_m"));
    v("formed_tolerance_m", formed_tolerance_m,
      "largest slot error counted as formed, for formed_at_s", positive);
    v.map("formation", formation, "the polygon of slots", skein::KeyRules::required_key());
    v.map("reference", reference, "the point the formation moves with");
    v.list("robots", robots, "one entry per robot",
           skein::KeyRules::entries(1, "robot").as_required());
  }
};

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

Eigen::Vector2d vector_of(const std::array<double, 2>& pair) { return {pair[0], pair[1]}; }

}  // namespace

std::vector<skein::ScenarioKey> formation_keys() { return skein::describe_keys<UnicycleKeys>(); }

FormationConfig read_formation_config(const skein::ScenarioNode& problem) {
  const auto keys = skein::read_keys<UnicycleKeys>(problem);
  FormationConfig c;
  c.max_speed_mps = keys.max_speed_mps;
  c.max_turn_rate_rps = keys.max_turn_rate_rps;
  c.separation_m = keys.separation_m;
  c.separation_activation_m = keys.separation_activation_m.value_or(2.0 * c.separation_m);
  c.formed_tolerance_m = keys.formed_tolerance_m;
  c.reference_start_m = vector_of(keys.reference.start_m);
  c.reference_velocity_mps = vector_of(keys.reference.velocity_mps);

  // Checks that relate several keys stay here, reported at the key concerned.
  // A robot has to outrun the centre to reach its slot, and then keep pace.
  if (!(c.reference_velocity_mps.norm() < c.max_speed_mps)) {
    const auto reference = problem.find("reference");
    const skein::ScenarioNode at = reference && reference->has("velocity_mps")
                                       ? (*reference)["velocity_mps"]
                                       : problem["max_speed_mps"];
    at.fail("the centre moves at " + skein::number_text(c.reference_velocity_mps.norm()) +
            " m/s; it must be slower than max_speed_mps (" + skein::number_text(c.max_speed_mps) +
            " m/s)");
  }
  const skein::ScenarioNode robots = problem["robots"];
  const std::size_t count = keys.robots.size();
  // Neighbouring slots are a polygon side apart; closer than the separation, the
  // formation itself would break it.
  const double radius_m = keys.formation.radius_m;
  const double side_m = 2.0 * radius_m * std::sin(std::numbers::pi / static_cast<double>(count));
  if (count > 1 && !(side_m > c.separation_m)) {
    problem["formation"]["radius_m"].fail(
        "with " + std::to_string(count) + " robots the slots are " + skein::number_text(side_m) +
        " m apart; they must be further apart than separation_m (" +
        skein::number_text(c.separation_m) + " m)");
  }
  skein::PolygonSlotAssignment slots(count, "robot");
  for (std::size_t i = 0; i < count; ++i) {
    const RobotKeys& keyed = keys.robots[i];
    const skein::ScenarioNode entry = robots.at(i);
    Robot robot;
    robot.name = keyed.name.value_or("u" + std::to_string(i + 1));
    robot.start = {keyed.position_m[0], keyed.position_m[1], radians(keyed.heading_deg)};
    const std::size_t slot =
        slots.claim(i, keyed.slot, [&entry](const skein::SlotRefusal& refusal) {
          entry[refusal.slot_named ? "slot" : "position_m"].fail(refusal.message);
        });
    robot.offset_m =
        skein::polygon_vertex_offset_m(radius_m, radians(keys.formation.rotation_deg), slot, count);
    c.robots.push_back(std::move(robot));
  }
  return c;
}

}  // namespace unicycle
