#pragma once
// Hearing and delivery, the first phase of a DMPC tick: what a receiver is handed of the
// broadcasts it heard. Internal to the DMPC loop (dmpc_loop.cpp).
//
// A receiver hears each sender's newest broadcast the network and the fault model let
// through (message_board.hpp). It is handed the N + 1 states of that broadcast every dt
// of its own horizon from now (heard_window), unless neighbour culling shows that no
// plan of the receiver can feel them (ReceiverView::culls; neighbour_interest.hpp).
#include <optional>

#include <Eigen/Core>

#include "message_board.hpp"
#include "skein/framework/loop/agent.hpp"
#include "skein/framework/mpc/controller.hpp"
#include "skein/framework/mpc/horizon.hpp"
#include "skein/framework/mpc/neighbour_interest.hpp"

namespace skein {

// A broadcast as published, with the sender's positions precomputed once.
Mailbox post(const Dynamics& dynamics, Prediction prediction);

// What a receiver's window is taken against at one tick: its horizon, and that horizon's
// dt in base periods (the loop works it out once per receiver).
struct WindowClock {
  const Horizon& horizon;
  int tick = 0;
  double base_period_s = 0.0;
  int plan_step_ticks = 1;
};
// The clock of a receiver with `horizon` at `tick`: its plan step in base periods,
// rounded (the safety scheme checks it is whole where it must be).
WindowClock window_clock(const Horizon& horizon, int tick, double base_period_s);

// Which columns of a plain prediction make the window of N + 1 states every dt of the
// receiver's horizon from `tick`: first, stride, and the count the prediction must reach.
struct WindowLayout {
  int first = 0;
  int stride = 1;
  int needed = 0;
};
// Throws InputError when the prediction's dt does not divide the receiver's.
WindowLayout window_layout(const Mailbox& box, const Agent& sender, const Agent& receiver,
                           const WindowClock& clock);

// A broadcast's age at `tick` in whole rounds of a receiver deciding every
// `period_ticks`: 0 for the newest broadcast it could have.
double age_of(const Mailbox& box, int tick, int period_ticks, double base_period_s);

// What `receiver` sees of `sender`'s broadcast `box`: N + 1 states every dt of its
// horizon from now. A committed plan reaches its rest however old it is; a plain
// prediction heard rounds ago is extended by holding its last control (the sender's
// extrapolated course) until it covers the window. `layout`: the box's, where culling
// already worked it out.
NeighbourPrediction heard_window(const Mailbox& box, const Agent& sender, const Agent& receiver,
                                 const WindowClock& clock,
                                 const std::optional<WindowLayout>& layout);

// What one receiver can feel this tick, for neighbour culling: known to the receiver's
// process, and shared with the others when several share the run, so that a sender's
// process can tell which of its predictions the receiver needs.
struct ReceiverView {
  NeighbourInterest interest = NeighbourInterest::everyone();
  std::optional<double> travel_m;  // how far its plans can take it, where culling needs it
  bool cull = false;               // whether some predictions may be left out
  Eigen::Vector3d here_m = Eigen::Vector3d::Zero();

  // Whether the receiver needs nothing of sender j's broadcast `box` this tick. Where it
  // had to lay the window out to tell, the layout is left in `layout`.
  bool culls(const Mailbox& box, const Agent& sender, const Agent& receiver,
             const WindowClock& clock, int j, std::optional<WindowLayout>& layout) const;
};

ReceiverView receiver_view(const Agent& agent, const Horizon& horizon, const ControlInput& input,
                           const Eigen::Vector3d& here_m, bool culling);

}  // namespace skein
