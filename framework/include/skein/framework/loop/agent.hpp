#pragma once
// Agent: one member of the multi-agent system — who it is, how it moves, where it is,
// and what controls it.
#include <memory>
#include <string>

#include <Eigen/Core>

#include "skein/framework/mpc/controller.hpp"
#include "skein/framework/mpc/dynamics.hpp"

namespace skein {

struct Agent {
  int id = -1;       // index in the run, 0-based; seeds and records use it
  std::string name;  // "uav1", "r2": for people
  std::string role;  // plugin-defined ("leader", "wing", "robot")
  std::shared_ptr<const Dynamics> dynamics;
  Eigen::VectorXd state;
  std::unique_ptr<Controller> controller;
};

}  // namespace skein
