#include "skein/formation/mission_controller.hpp"

#include <algorithm>
#include <cmath>

#include "skein/formation/flight_holds.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/wire.hpp"

namespace skein::formation {

namespace {

// A settled comparison of times on the guidance grid.
constexpr double kTimeSlack_s = 1e-9;

CircleGuidanceSettings own_guidance(const MissionSettings& mission, double expected_speed_mps) {
  CircleGuidanceSettings settings = mission.guidance;
  settings.expected_speed_mps = expected_speed_mps;
  return settings;
}

// The columns of `plan` from `offset` on, as a prediction starting there.
Prediction tail(const Prediction& plan, int offset) {
  Prediction out;
  out.start_time_s = plan.start_time_s + offset * plan.dt_s;
  out.dt_s = plan.dt_s;
  out.states = plan.states.rightCols(plan.count() - offset);
  out.controls = ControlSequence(
      Eigen::MatrixXd(plan.controls.values().rightCols(plan.controls.steps() - offset)));
  return out;
}

}  // namespace

MissionController::MissionController(std::shared_ptr<const FixedWing> dynamics,
                                     std::shared_ptr<const MissionSettings> mission,
                                     Vehicle vehicle, std::unique_ptr<MpcController> mpc)
    : dynamics_(std::move(dynamics)),
      mission_(std::move(mission)),
      vehicle_(vehicle),
      mpc_(std::move(mpc)),
      guidance_(own_guidance(*mission_, vehicle.expected_speed_mps)) {
  SKEIN_ASSERT(dynamics_ && mission_ && mpc_,
               "MissionController needs dynamics, a mission and MPC");
  SKEIN_ASSERT(
      vehicle_.agent_id >= 0 && vehicle_.agent_id < static_cast<int>(mission_->fleet.size()),
      "MissionController's agent must be in the fleet");
  const Horizon horizon = *mpc_->prediction_horizon();
  const auto ticks_per_plan = steps_per_period(horizon.dt_s, period_s());
  if (!ticks_per_plan) {
    throw InputError("the DMPC period (horizon.dt_s = " + number_text(horizon.dt_s) +
                     " s) must be a whole multiple of the mission's guidance period (" +
                     number_text(period_s()) + " s)");
  }
  ticks_per_plan_ = *ticks_per_plan;
  // A neighbour deciding one guidance step from now needs N DMPC periods beyond that.
  broadcast_steps_ = 1 + horizon.steps * ticks_per_plan_;
  order_ = departure_order(mission_->fleet);
}

MissionPhase MissionController::own_transition(MissionPhase phase, const Eigen::VectorXd& state,
                                               double time_s) const {
  const double departure_s =
      mission_->fleet[static_cast<std::size_t>(vehicle_.agent_id)].departure_s;
  if (phase == MissionPhase::ground && time_s >= departure_s - kTimeSlack_s) {
    return MissionPhase::takeoff;
  }
  if (phase == MissionPhase::takeoff && state[FixedWing::speed] >= mission_->rotation_speed_mps) {
    return mission_->assembly == AssemblyMode::circle ? MissionPhase::circle : MissionPhase::climb;
  }
  return phase;
}

Eigen::Vector3d MissionController::guide(MissionPhase phase, const Eigen::VectorXd& state,
                                         double speed_target_mps) const {
  const VehicleLimits& limits = dynamics_->limits();
  const double dt = period_s();
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  switch (phase) {
    case MissionPhase::ground:  // at rest on the runway
      u[FixedWing::accel] = speed_hold_mps2(state[FixedWing::speed], 0.0, dt, limits);
      break;
    case MissionPhase::takeoff:  // full power along the runway, level
      u[FixedWing::accel] = limits.max_acceleration_mps2;
      u[FixedWing::heading_rate] =
          heading_hold_radps(state[FixedWing::heading], vehicle_.runway_heading_rad, dt, limits);
      u[FixedWing::flight_path_rate] =
          std::clamp(-state[FixedWing::flight_path] / dt, -limits.max_flight_path_rate_radps,
                     limits.max_flight_path_rate_radps);
      break;
    case MissionPhase::circle:
      u = guidance_.command(state, limits, speed_target_mps);
      break;
    case MissionPhase::climb:  // straight out, climbing to the assembly altitude
      u[FixedWing::accel] =
          speed_hold_mps2(state[FixedWing::speed], vehicle_.expected_speed_mps, dt, limits);
      u[FixedWing::heading_rate] =
          heading_hold_radps(state[FixedWing::heading], vehicle_.runway_heading_rad, dt, limits);
      u[FixedWing::flight_path_rate] =
          altitude_hold_radps(state, guidance_.settings().orbit.altitude_m,
                              guidance_.settings().altitude_lookahead_s, dt, limits);
      break;
    case MissionPhase::reconfigure:
    case MissionPhase::cruise:
      SKEIN_ASSERT(false, "DMPC phases are not guided");
  }
  return u;
}

double MissionController::spacing_speed_mps(const FleetStates& fleet) const {
  const double v0 = vehicle_.expected_speed_mps;
  const Orbit& orbit = guidance_.settings().orbit;
  const double tolerance = guidance_.settings().tolerance;
  const auto circling = [&](int id) -> const Eigen::VectorXd* {
    const auto& other = fleet[static_cast<std::size_t>(id)];
    return other && tracking_error(other->head<3>(), orbit) < tolerance ? &*other : nullptr;
  };
  const Eigen::VectorXd* first = circling(order_.front());
  if (!first || !circling(vehicle_.agent_id)) return v0;
  // Each vehicle's place error e: how much farther behind the first to depart it is than
  // its rank times spacing_m, over the vehicles on the circle. The one farthest behind
  // (e_max) flies as fast as the orbit allows, up to V_0 + k e_max; every other is slower
  // by k (e_max - e). Relative to the first, each error then decays at the rate k, even
  // where the orbit's turn allows no speed above V_0 (the first slows down instead).
  const double k = mission_->spacing_gain_per_s;
  double own_error_m = 0.0;
  double largest_error_m = 0.0;
  for (std::size_t rank = 0; rank < order_.size(); ++rank) {
    const Eigen::VectorXd* other = circling(order_[rank]);
    if (!other) continue;
    const double error_m = arc_gap_m(other->head<3>(), first->head<3>(), orbit) -
                           static_cast<double>(rank) * mission_->spacing_m;
    largest_error_m = std::max(largest_error_m, error_m);
    if (order_[rank] == vehicle_.agent_id) own_error_m = error_m;
  }
  const auto [lower, upper] = spacing_speed_range(*mission_, v0, dynamics_->limits());
  const double target =
      v0 + k * (own_error_m - largest_error_m) + std::min(upper - v0, k * largest_error_m);
  return std::clamp(target, lower, upper);
}

Prediction MissionController::guided_prediction(MissionPhase phase, const Eigen::VectorXd& state,
                                                double time_s, double speed_target_mps) const {
  Prediction out;
  out.start_time_s = time_s;
  out.dt_s = period_s();
  out.states.resize(state.size(), broadcast_steps_ + 1);
  Eigen::MatrixXd controls(dynamics_->control_dim(), broadcast_steps_);
  out.states.col(0) = state;
  Eigen::VectorXd next(state.size());
  for (int q = 0; q < broadcast_steps_; ++q) {
    const Eigen::VectorXd now = out.states.col(q);
    const double t = time_s + q * period_s();
    for (MissionPhase p = own_transition(phase, now, t); p != phase;
         p = own_transition(phase, now, t)) {
      phase = p;
    }
    controls.col(q) = guide(phase, now, speed_target_mps);
    dynamics_->step(now, controls.col(q), period_s(), next);
    out.states.col(q + 1) = next;
  }
  out.controls = ControlSequence(std::move(controls));
  return out;
}

Prediction MissionController::initial_broadcast(const Eigen::VectorXd& state, double time_s) const {
  return guided_prediction(phase_, state, time_s, vehicle_.expected_speed_mps);
}

void MissionController::enter(MissionPhase phase, ControlDecision& decision) {
  phase_ = phase;
  decision.events.push_back(phase_event(phase));
}

ControlDecision MissionController::decide(const ControlInput& input) {
  ControlDecision decision;
  const Eigen::VectorXd& state = input.state;
  const double time_s = input.time_s;
  // The fleet as heard: every neighbour's broadcast at this tick.
  FleetStates fleet(mission_->fleet.size());
  fleet[static_cast<std::size_t>(vehicle_.agent_id)] = state;
  for (const NeighbourPrediction& heard : input.neighbours) {
    fleet[static_cast<std::size_t>(heard.agent_id)] = heard.states.col(0);
  }

  for (MissionPhase next = own_transition(phase_, state, time_s); next != phase_;
       next = own_transition(phase_, state, time_s)) {
    enter(next, decision);
  }
  const bool plan_step = input.step % ticks_per_plan_ == 0;
  // Leaving is sticky: a vehicle also leaves when it hears one that has left, so the
  // fleet leaves together even when not everyone hears everyone (a range network).
  const bool one_has_left = std::any_of(
      input.neighbours.begin(), input.neighbours.end(), [](const NeighbourPrediction& heard) {
        return heard.mode == static_cast<int>(MissionPhase::reconfigure) ||
               heard.mode == static_cast<int>(MissionPhase::cruise);
      });
  if (plan_step && phase_ == MissionPhase::circle &&
      (one_has_left || ready_to_leave_orbit(fleet, *mission_))) {
    enter(MissionPhase::reconfigure, decision);
  }
  if (plan_step && phase_ == MissionPhase::climb &&
      std::abs(state[FixedWing::h] - guidance_.settings().orbit.altitude_m) <=
          mission_->climb_tolerance_m) {
    enter(MissionPhase::reconfigure, decision);
  }

  if (phase_ == MissionPhase::reconfigure || phase_ == MissionPhase::cruise) {
    const auto error = largest_slot_error_m(fleet, mission_->fleet);
    if (error && *error < mission_->stable.tolerance_m) {
      if (!stable_since_s_) stable_since_s_ = time_s;
    } else {
      stable_since_s_.reset();
    }
    if (phase_ == MissionPhase::reconfigure && stable_since_s_ &&
        time_s - *stable_since_s_ >= mission_->stable.hold_s - kTimeSlack_s) {
      enter(MissionPhase::cruise, decision);
    }
    if (plan_step) {
      ControlInput planning = input;
      planning.step = input.step / ticks_per_plan_;
      ControlDecision planned = mpc_->decide(planning);
      decision.solve = std::move(planned.solve);
      decision.fell_back = planned.fell_back;
      // The plan's controls, each held for a DMPC period, on the guidance grid.
      const Eigen::MatrixXd& coarse = planned.broadcast.controls.values();
      Eigen::MatrixXd fine(coarse.rows(), coarse.cols() * ticks_per_plan_);
      for (Eigen::Index c = 0; c < coarse.cols(); ++c) {
        fine.middleCols(c * ticks_per_plan_, ticks_per_plan_) =
            coarse.col(c).replicate(1, ticks_per_plan_);
      }
      plan_ = rollout(*dynamics_, state, ControlSequence(std::move(fine)), period_s(), time_s);
      plan_time_s_ = time_s;
    }
    const int offset = static_cast<int>(std::lround((time_s - plan_time_s_) / period_s()));
    decision.control = plan_.controls.at(offset);
    decision.broadcast = tail(plan_, offset);
    decision.broadcast.mode = static_cast<int>(phase_);
    return decision;
  }

  const double speed_target_mps =
      phase_ == MissionPhase::circle ? spacing_speed_mps(fleet) : vehicle_.expected_speed_mps;
  decision.control = guide(phase_, state, speed_target_mps);
  decision.broadcast = guided_prediction(phase_, state, time_s, speed_target_mps);
  decision.broadcast.mode = static_cast<int>(phase_);
  if (phase_ == MissionPhase::circle) {
    if (auto event = orbit_.update(dynamics_->position_m(state), guidance_.settings().orbit,
                                   guidance_.settings().tolerance)) {
      decision.events.push_back(std::move(*event));
    }
  }
  return decision;
}

void MissionController::save_state(wire::Writer& out) const {
  wire::Put put(out);
  put(phase_);
  put(orbit_.on_orbit());
  put(plan_);
  put(plan_time_s_);
  put(stable_since_s_);
  mpc_->save_state(out);
}

void MissionController::restore_state(wire::Reader& in) {
  wire::Get get(in);
  get(phase_);
  orbit_.set_on_orbit(in.get<bool>());
  get(plan_);
  get(plan_time_s_);
  get(stable_since_s_);
  mpc_->restore_state(in);
}

}  // namespace skein::formation
