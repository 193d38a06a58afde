#include "skein/formation/circle_controller.hpp"

#include "skein/framework/error.hpp"
#include "skein/framework/wire.hpp"

namespace skein::formation {

CircleController::CircleController(std::shared_ptr<const FixedWing> vehicle,
                                   CircleGuidance guidance)
    : vehicle_(std::move(vehicle)), guidance_(std::move(guidance)) {
  SKEIN_ASSERT(vehicle_ != nullptr, "CircleController needs a vehicle");
}

Prediction CircleController::held(const Eigen::VectorXd& state, const Eigen::Vector3d& control,
                                  double time_s) const {
  return rollout(*vehicle_, state, ControlSequence(Eigen::MatrixXd(control)), period_s(), time_s);
}

Prediction CircleController::initial_broadcast(const Eigen::VectorXd& state, double time_s) const {
  return held(state, Eigen::Vector3d::Zero(), time_s);
}

ControlDecision CircleController::decide(const ControlInput& input) {
  ControlDecision decision;
  const Eigen::Vector3d u = guidance_.command(input.state, vehicle_->limits());
  decision.control = u;
  if (auto event = orbit_.update(vehicle_->position_m(input.state), guidance_.settings().orbit,
                                 guidance_.settings().tolerance)) {
    decision.events.push_back(std::move(*event));
  }
  decision.broadcast = held(input.state, u, input.time_s);
  return decision;
}

void CircleController::save_state(wire::Writer& out) const { out.put(orbit_.on_orbit()); }

void CircleController::restore_state(wire::Reader& in) { orbit_.set_on_orbit(in.get<bool>()); }

}  // namespace skein::formation
