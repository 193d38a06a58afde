#include "delivery.hpp"

#include <cmath>
#include <string>

#include "skein/framework/error.hpp"

namespace skein {

namespace {

// Whether no plan of `receiver` can come within the interest's reach of the window it
// would hear from `box` (neighbour_interest.hpp): the window's positions are columns of
// the box's, all inside its bounding sphere, and the receiver's own stay within
// `travel_m` of where it is now. Only for a plain prediction that covers the window; a
// stale one extended by the loop, or a committed plan, is always delivered.
bool out_of_reach(const Mailbox& box, const WindowLayout& layout, const Eigen::Vector3d& here_m,
                  double travel_m, const NeighbourInterest& interest) {
  if (box.plan || layout.needed > box.prediction.count() || layout.first < 0) return false;
  double squared_m2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    if (interest.axes[a]) {
      squared_m2 += (box.bound_center_m[a] - here_m[a]) * (box.bound_center_m[a] - here_m[a]);
    }
  }
  // Rounding in the rollouts moves positions by ulps; a micrometre is far above that.
  constexpr double culling_slack_m = 1e-6;
  const double clearance_m = std::sqrt(squared_m2) - box.bound_radius_m - travel_m;
  return clearance_m >= interest.reach_m + culling_slack_m;
}

// A committed plan's states and positions every dt of the receiver's horizon from now.
void sample_plan(const CommittedPlan& plan, const WindowClock& clock, NeighbourPrediction& heard) {
  const int count = clock.horizon.steps + 1;
  heard.states.resize(plan.state_at(clock.tick).size(), count);
  heard.positions_m.resize(3, count);
  for (int q = 0; q < count; ++q) {
    heard.states.col(q) = plan.state_at(clock.tick + q * clock.plan_step_ticks);
    heard.positions_m.col(q) = plan.position_at(clock.tick + q * clock.plan_step_ticks);
  }
}

// A prediction too short for the window: the states as the sender said them, then its
// last control held (or, without one, its last state standing) for the steps it did not
// cover.
void sample_extended(const Mailbox& box, const Agent& sender, const WindowClock& clock,
                     const WindowLayout& layout, NeighbourPrediction& heard) {
  const int count = clock.horizon.steps + 1;
  Prediction extended = box.prediction;
  const int said = extended.count();
  extended.states.conservativeResize(Eigen::NoChange, layout.needed);
  Eigen::VectorXd next(extended.states.rows());
  for (int q = said; q < layout.needed; ++q) {
    if (extended.controls.steps() >= 1) {
      const Eigen::VectorXd held = extended.controls.values().col(extended.controls.steps() - 1);
      sender.dynamics->step(extended.states.col(q - 1), held, extended.dt_s, next);
      extended.states.col(q) = next;
    } else {
      extended.states.col(q) = extended.states.col(q - 1);
    }
  }
  heard.states = extended.window(clock.tick * clock.base_period_s, count, layout.stride);
  heard.positions_m.resize(3, count);
  for (int q = 0; q < count; ++q) {
    heard.positions_m.col(q) = sender.dynamics->position_m(heard.states.col(q));
  }
}

}  // namespace

Mailbox post(const Dynamics& dynamics, Prediction prediction) {
  Mailbox box;
  box.positions_m.resize(3, prediction.count());
  for (int q = 0; q < prediction.count(); ++q) {
    box.positions_m.col(q) = dynamics.position_m(prediction.states.col(q));
  }
  box.mode = prediction.mode;
  box.prediction = std::move(prediction);
  bound_positions(box);
  return box;
}

WindowLayout window_layout(const Mailbox& box, const Agent& sender, const Agent& receiver,
                           const WindowClock& clock) {
  // A finer prediction is sampled at the receiver's dt (a guidance law predicting every
  // 0.1 s for an MPC neighbour planning every 0.5 s); a coarser or incommensurate one
  // cannot be, without inventing states.
  const double ratio = clock.horizon.dt_s / box.prediction.dt_s;
  const long stride = std::lround(ratio);
  if (stride < 1 || std::abs(ratio - static_cast<double>(stride)) > 1e-9) {
    throw InputError("agent '" + sender.name + "' predicts every " +
                     number_text(box.prediction.dt_s) + " s but agent '" + receiver.name +
                     "' needs predictions every " + number_text(clock.horizon.dt_s) +
                     " s, which is not a whole multiple of it");
  }
  const double offset =
      (clock.tick * clock.base_period_s - box.prediction.start_time_s) / box.prediction.dt_s;
  WindowLayout layout;
  layout.first = static_cast<int>(std::lround(offset));
  layout.stride = static_cast<int>(stride);
  layout.needed = layout.first + clock.horizon.steps * layout.stride + 1;
  return layout;
}

WindowClock window_clock(const Horizon& horizon, int tick, double base_period_s) {
  return {horizon, tick, base_period_s,
          static_cast<int>(std::lround(horizon.dt_s / base_period_s))};
}

double age_of(const Mailbox& box, int tick, int period_ticks, double base_period_s) {
  return ((tick - 1 - box.published_after_tick) / period_ticks) * period_ticks * base_period_s;
}

NeighbourPrediction heard_window(const Mailbox& box, const Agent& sender, const Agent& receiver,
                                 const WindowClock& clock,
                                 const std::optional<WindowLayout>& known_layout) {
  NeighbourPrediction heard;
  heard.agent_id = sender.id;
  heard.mode = box.mode;
  heard.age_s = age_of(box, clock.tick, clock.plan_step_ticks, clock.base_period_s);
  if (box.plan) {
    sample_plan(*box.plan, clock, heard);
    return heard;
  }
  const WindowLayout layout =
      known_layout ? *known_layout : window_layout(box, sender, receiver, clock);
  if (layout.needed <= box.prediction.count()) {
    const int count = clock.horizon.steps + 1;
    heard.states = box.prediction.window(clock.tick * clock.base_period_s, count, layout.stride);
    heard.positions_m =
        box.positions_m(Eigen::all, Eigen::seqN(layout.first, count, layout.stride));
    return heard;
  }
  sample_extended(box, sender, clock, layout, heard);
  return heard;
}

bool ReceiverView::culls(const Mailbox& box, const Agent& sender, const Agent& receiver,
                         const WindowClock& clock, int j,
                         std::optional<WindowLayout>& layout) const {
  if (!cull || interest.reads_always(j)) return false;
  if (interest.reach_m == 0.0) return true;
  if (box.plan) return out_of_reach(box, WindowLayout{}, here_m, *travel_m, interest);
  layout = window_layout(box, sender, receiver, clock);
  return out_of_reach(box, *layout, here_m, *travel_m, interest);
}

ReceiverView receiver_view(const Agent& agent, const Horizon& horizon, const ControlInput& input,
                           const Eigen::Vector3d& here_m, bool culling) {
  ReceiverView view;
  view.here_m = here_m;
  if (culling) view.interest = agent.controller->neighbour_interest(input);
  const NeighbourInterest& interest = view.interest;
  if (!interest.everyone_matters() && interest.reach_m > 0.0) {
    view.travel_m = agent.dynamics->travel_bound_m(agent.state, horizon.steps, horizon.dt_s);
  }
  view.cull = !interest.everyone_matters() && (interest.reach_m == 0.0 || view.travel_m);
  return view;
}

}  // namespace skein
