#pragma once
// The fixed-wing vehicles of a run: read from a vehicles list or drawn in a random_start
// box, with their limits and starts, and the agents they fly as.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "formation_config.hpp"
#include "formation_keys.hpp"
#include "skein/scenario/plugin.hpp"

namespace skein::formation {

inline Eigen::Vector3d vector3(const std::array<double, 3>& values) {
  return {values[0], values[1], values[2]};
}

// The vehicles `keys` (read from `problem`) give, the leader first; `mission` (null
// without one) adds its checks: every vehicle starts at rest on the runway. Throws
// InputError naming the file, line and key of a bad entry.
std::vector<Vehicle> read_vehicles(const FormationKeys& keys, const ScenarioNode& problem,
                                   std::uint64_t seed, const MissionSettings* mission);

// One AgentSetup per vehicle; a mission's controllers share `mission`, which is given
// exactly when the phase is a Mission. Without a phase, every vehicle's MPC controller
// flies inside a LeaderTakeover.
std::vector<AgentSetup> make_agents(const std::shared_ptr<const Config>& shared_config,
                                    const std::shared_ptr<const MissionSettings>& mission);

}  // namespace skein::formation
