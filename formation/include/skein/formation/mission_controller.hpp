#pragma once
// MissionController: one vehicle flying the mission of mission.hpp. It runs at the
// guidance period (0.1 s) throughout, so that guidance phases steer at their own rate;
// in the DMPC phases it calls its MPC controller every DMPC period (every fifth step for
// 0.5 s) and flies the plan's controls in between.
//
// Its broadcast is always on the guidance grid and covers the DMPC horizon one guidance
// step ahead, so a DMPC neighbour can sample it at its own dt at any tick: in guidance
// phases the guidance law rolled out closed loop (its own phase changes included, the
// fleet's not), in DMPC phases the plan's controls rolled out on that grid. Its mode is
// its phase (MissionPhase as int), so that neighbours see who has left the orbit. Each
// phase change is reported as an event "phase_<name>"; on the orbit, "orbit_reached" and
// "orbit_left" as circle guidance reports them.
#include <memory>

#include "skein/formation/circle_guidance.hpp"
#include "skein/formation/fixed_wing.hpp"
#include "skein/formation/mission.hpp"
#include "skein/framework/mpc/mpc_controller.hpp"

namespace skein::formation {

class MissionController final : public Controller {
 public:
  struct Vehicle {
    int agent_id = -1;
    double expected_speed_mps = 60.0;  // V_0: held in guidance, asked for by DMPC
    double runway_heading_rad = 0.0;   // the roll and the line climb-out hold it
  };
  // Throws InputError unless the DMPC period is a whole multiple of the guidance period.
  MissionController(std::shared_ptr<const FixedWing> dynamics,
                    std::shared_ptr<const MissionSettings> mission, Vehicle vehicle,
                    std::unique_ptr<MpcController> mpc);

  std::string name() const override { return "mission"; }
  double period_s() const override { return guidance_.settings().period_s; }
  std::optional<Horizon> prediction_horizon() const override { return mpc_->prediction_horizon(); }
  Prediction initial_broadcast(const Eigen::VectorXd& state, double time_s) const override;
  ControlDecision decide(const ControlInput& input) override;
  // The phase, the orbit watch, the last DMPC plan and the stability clock, then the
  // MPC controller's state.
  bool migrates() const override { return mpc_->migrates(); }
  void save_state(wire::Writer& out) const override;
  void restore_state(wire::Reader& in) override;

  MissionPhase phase() const { return phase_; }

 private:
  // The phase a vehicle moves to on its own (departure, rotation), or `phase`.
  MissionPhase own_transition(MissionPhase phase, const Eigen::VectorXd& state,
                              double time_s) const;
  // The guidance phases' control.
  Eigen::Vector3d guide(MissionPhase phase, const Eigen::VectorXd& state,
                        double speed_target_mps) const;
  // The circle phase's speed: V_0, or the spacing law's when both are on the orbit.
  double spacing_speed_mps(const FleetStates& fleet) const;
  Prediction guided_prediction(MissionPhase phase, const Eigen::VectorXd& state, double time_s,
                               double speed_target_mps) const;
  void enter(MissionPhase phase, ControlDecision& decision);

  std::shared_ptr<const FixedWing> dynamics_;
  std::shared_ptr<const MissionSettings> mission_;
  Vehicle vehicle_;
  std::unique_ptr<MpcController> mpc_;
  CircleGuidance guidance_;
  int ticks_per_plan_ = 1;   // guidance steps per DMPC step
  int broadcast_steps_ = 1;  // guidance steps a broadcast covers
  std::vector<int> order_;   // the fleet's agent ids in departure order
  MissionPhase phase_ = MissionPhase::ground;
  OrbitWatch orbit_;
  Prediction plan_;           // the last DMPC plan on the guidance grid
  double plan_time_s_ = 0.0;  // when it was made
  std::optional<double> stable_since_s_;
};

}  // namespace skein::formation
