#include "formation_config.hpp"

#include <cmath>
#include <numbers>

#include <skein/framework/error.hpp>

namespace unicycle {

const std::vector<skein::ScenarioKey>& formation_keys() {
  static const std::vector<skein::ScenarioKey> keys{
      {"max_speed_mps", "forward speed limit, m/s (default 2)"},
      {"max_turn_rate_rps", "turn rate limit either way, rad/s (default 1.5)"},
      {"separation_m", "no two robots may come closer, m (default 1); slots must be further apart"},
      {"separation_activation_m",
       "distance below which the separation penalty acts, m (default 2 x separation_m)"},
      {"formed_tolerance_m",
       "largest slot error counted as formed, m (default 0.3), for formed_at_s"},
      {"formation.radius_m", "circumradius of the regular polygon of slots, m"},
      {"formation.rotation_deg", "angle of slot 0 from east, degrees (default 0)"},
      {"reference.start_m", "[x, y] of the formation's centre at t = 0, m (default [0, 0])"},
      {"reference.velocity_mps", "[vx, vy] of the centre, constant, m/s (default [0.5, 0])"},
      {"robots[].name", "robot name (default u1, u2, ...)"},
      {"robots[].position_m", "[x, y] start, m"},
      {"robots[].heading_deg", "start heading from east, degrees (default 0)"},
      {"robots[].slot", "polygon vertex this robot takes (default its index)"},
  };
  return keys;
}

namespace {

Eigen::Vector2d pair_of(const skein::ScenarioNode& node) {
  const auto values = node.as_doubles(2);
  return {values[0], values[1]};
}

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

}  // namespace

FormationConfig read_formation_config(const skein::ScenarioNode& problem) {
  const auto& keys = formation_keys();
  skein::expect_keys(problem, keys);
  FormationConfig c;
  c.max_speed_mps = problem.positive_double("max_speed_mps", 2.0);
  c.max_turn_rate_rps = problem.positive_double("max_turn_rate_rps", 1.5);
  c.separation_m = problem.positive_double("separation_m", 1.0);
  c.separation_activation_m =
      problem.positive_double("separation_activation_m", 2.0 * c.separation_m);
  c.formed_tolerance_m = problem.positive_double("formed_tolerance_m", 0.3);

  const auto reference = problem.find("reference");
  if (reference) {
    skein::expect_keys(*reference, keys, "reference.");
    if (reference->has("start_m")) c.reference_start_m = pair_of((*reference)["start_m"]);
    if (reference->has("velocity_mps")) {
      c.reference_velocity_mps = pair_of((*reference)["velocity_mps"]);
    }
  }
  // A robot has to outrun the centre to reach its slot, and then keep pace.
  if (!(c.reference_velocity_mps.norm() < c.max_speed_mps)) {
    const skein::ScenarioNode at = reference && reference->has("velocity_mps")
                                       ? (*reference)["velocity_mps"]
                                       : problem["max_speed_mps"];
    at.fail("the centre moves at " + skein::number_text(c.reference_velocity_mps.norm()) +
            " m/s; it must be slower than max_speed_mps (" + skein::number_text(c.max_speed_mps) +
            " m/s)");
  }

  const skein::ScenarioNode formation = problem["formation"];
  skein::expect_keys(formation, keys, "formation.");
  const double radius_m = formation.positive_double("radius_m");
  const double rotation_rad = radians(formation.get_double("rotation_deg", 0.0));

  const skein::ScenarioNode robots = problem["robots"];
  const std::size_t count = robots.size();
  if (count < 1) robots.fail("needs at least one robot");
  // Neighbouring slots are a polygon side apart; closer than the separation, the
  // formation itself would break it.
  const double side_m = 2.0 * radius_m * std::sin(std::numbers::pi / static_cast<double>(count));
  if (count > 1 && !(side_m > c.separation_m)) {
    formation["radius_m"].fail("with " + std::to_string(count) + " robots the slots are " +
                               skein::number_text(side_m) +
                               " m apart; they must be further apart than separation_m (" +
                               skein::number_text(c.separation_m) + " m)");
  }
  std::vector<bool> taken(count, false);
  for (std::size_t i = 0; i < count; ++i) {
    const skein::ScenarioNode entry = robots.at(i);
    skein::expect_keys(entry, keys, "robots[].");
    Robot robot;
    robot.name = entry.get_string("name", "u" + std::to_string(i + 1));
    const Eigen::Vector2d position = pair_of(entry["position_m"]);
    robot.start = {position.x(), position.y(), radians(entry.get_double("heading_deg", 0.0))};
    const long long slot = entry.get_int("slot", static_cast<long long>(i));
    if (slot < 0 || slot >= static_cast<long long>(count)) {
      entry["slot"].fail("must be in [0, " + std::to_string(count - 1) + "]");
    }
    if (taken[static_cast<std::size_t>(slot)]) {
      entry[entry.has("slot") ? "slot" : "position_m"].fail("slot " + std::to_string(slot) +
                                                            " is taken by another robot");
    }
    taken[static_cast<std::size_t>(slot)] = true;
    const double angle = rotation_rad + 2.0 * std::numbers::pi * static_cast<double>(slot) /
                                            static_cast<double>(count);
    robot.offset_m = radius_m * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    c.robots.push_back(std::move(robot));
  }
  return c;
}

}  // namespace unicycle
