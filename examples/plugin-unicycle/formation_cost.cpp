#include "formation_cost.hpp"

#include <cmath>

#include <skein/framework/mpc/terms/effort_term.hpp>
#include <skein/framework/mpc/terms/separation_term.hpp>
#include <skein/framework/mpc/terms/tracking_term.hpp>

#include "heading_term.hpp"
#include "unicycle.hpp"

namespace unicycle {

std::shared_ptr<skein::Cost> robot_cost(const FormationConfig& config, const Robot& robot) {
  // The core's terms read the position from the state through a selector; neighbours'
  // positions come from their broadcasts.
  const skein::PositionSelector position{Unicycle::x, Unicycle::y};
  // r(t) = start + velocity t, plus the robot's own offset: its slot.
  const skein::Reference slot(
      2,
      [start = config.reference_start_m, velocity = config.reference_velocity_mps](
          double time_s, Eigen::Ref<Eigen::VectorXd> target) {
        target = start + velocity * time_s;
      },
      robot.offset_m);
  skein::SeparationTerm::Settings separation;
  separation.activation_distance_m = config.separation_activation_m;
  const Eigen::Vector2d velocity = config.reference_velocity_mps;

  auto cost = std::make_shared<skein::Cost>();
  cost->add(std::make_shared<skein::TrackingTerm>("unicycle.slot", position, slot), 1.0);
  cost->add(std::make_shared<skein::SeparationTerm>("unicycle.separation", position, separation),
            100.0);
  cost->add(std::make_shared<skein::EffortTerm>("unicycle.effort"), 0.05);
  cost->add(std::make_shared<HeadingTerm>(std::atan2(velocity.y(), velocity.x())), 0.5);
  return cost;
}

}  // namespace unicycle
