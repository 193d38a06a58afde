#pragma once
// The `problem:` keys of the unicycle plugin, declared once (formation_config.cpp: name,
// default, valid values and meaning, for reading and for `skein plugins`), and what they
// are read into. Every slot of the regular polygon is a fixed offset from a reference
// point moving at a constant velocity:
//
//   slot_i(t) = start + velocity t + radius (cos a_i, sin a_i),
//   a_i = rotation + 2 pi slot_i / (number of robots)
#include <string>
#include <vector>

#include <Eigen/Core>
#include <skein/scenario/plugin.hpp>

namespace unicycle {

std::vector<skein::ScenarioKey> formation_keys();

struct Robot {
  std::string name;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();     // x_m, y_m, heading_rad
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();  // its slot relative to the reference point
};

struct FormationConfig {
  double max_speed_mps = 2.0;
  double max_turn_rate_rps = 1.5;
  double separation_m = 1.0;
  double separation_activation_m = 2.0;
  double formed_tolerance_m = 0.3;
  Eigen::Vector2d reference_start_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d reference_velocity_mps = Eigen::Vector2d(0.5, 0.0);
  std::vector<Robot> robots;

  Eigen::Vector2d reference_m(double time_s) const {
    return reference_start_m + reference_velocity_mps * time_s;
  }
  Eigen::Vector2d slot_m(int robot, double time_s) const {
    return reference_m(time_s) + robots[static_cast<std::size_t>(robot)].offset_m;
  }
};

// Reads and checks `problem:`; throws skein::InputError naming the file, line and key.
FormationConfig read_formation_config(const skein::ScenarioNode& problem);

}  // namespace unicycle
