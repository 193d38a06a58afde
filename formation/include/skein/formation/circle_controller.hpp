#pragma once
// CircleController: a vehicle flying CTFAP circle guidance (circle_guidance.hpp) at the
// guidance period, listening to no one. Its broadcast is its state held one guidance
// step ahead under its current command. It reports "orbit_reached" when its tracking
// error falls below the tolerance and "orbit_left" when it rises to it again.
#include <memory>

#include "skein/formation/circle_guidance.hpp"
#include "skein/formation/fixed_wing.hpp"
#include "skein/framework/mpc/controller.hpp"

namespace skein::formation {

class CircleController final : public Controller {
 public:
  CircleController(std::shared_ptr<const FixedWing> vehicle, CircleGuidance guidance);

  std::string name() const override { return "ctfap"; }
  double period_s() const override { return guidance_.settings().period_s; }
  std::optional<Horizon> prediction_horizon() const override { return std::nullopt; }
  Prediction initial_broadcast(const Eigen::VectorXd& state, double time_s) const override;
  ControlDecision decide(const ControlInput& input) override;
  // Guidance reads the state alone; only the orbit watch remembers.
  bool migrates() const override { return true; }
  void save_state(wire::Writer& out) const override;
  void restore_state(wire::Reader& in) override;

 private:
  Prediction held(const Eigen::VectorXd& state, const Eigen::Vector3d& control,
                  double time_s) const;

  std::shared_ptr<const FixedWing> vehicle_;
  CircleGuidance guidance_;
  OrbitWatch orbit_;
};

}  // namespace skein::formation
