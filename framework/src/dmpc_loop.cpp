#include "skein/framework/dmpc_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include <unistd.h>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "skein/framework/error.hpp"
#include "skein/framework/random.hpp"
#include "skein/framework/spatial_partition.hpp"
#include "message_board.hpp"
#include "wire.hpp"

namespace skein {

namespace {

// A broadcast as published, with the sender's positions precomputed once.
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

int whole_ratio(double numerator, double denominator, const std::string& what) {
  const auto steps = steps_per_period(numerator, denominator);
  if (!steps) {
    throw InputError(what + " (" + number_text(numerator) +
                     " s) must be a whole multiple of the base period (" +
                     number_text(denominator) + " s)");
  }
  return *steps;
}

// The machine's memory, or the container's where a cgroup (v2) limits it lower.
double physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page_size = ::sysconf(_SC_PAGE_SIZE);
  double bytes = pages > 0 && page_size > 0
                     ? static_cast<double>(pages) * static_cast<double>(page_size)
                     : std::numeric_limits<double>::infinity();
  std::ifstream cgroup("/sys/fs/cgroup/memory.max");
  double limit = 0.0;
  if (cgroup >> limit && limit > 0.0) bytes = std::min(bytes, limit);  // "max" reads as no limit
  return bytes;
}

std::string gibibytes(double bytes) {
  std::ostringstream text;
  text << std::setprecision(3) << bytes / (1024.0 * 1024.0 * 1024.0) << " GiB";
  return text.str();
}

std::string at_time(int tick, double base_period_s) {
  return "t = " + number_text(tick * base_period_s) + " s";
}

// Which columns of a plain prediction make the window of N + 1 states every dt of
// `horizon` from `tick`: first, stride, and the count the prediction must reach.
struct WindowLayout {
  int first = 0;
  int stride = 1;
  int needed = 0;
};
WindowLayout window_layout(const Mailbox& box, const Agent& sender, const Agent& receiver,
                           const Horizon& horizon, int tick, double base_period_s) {
  // A finer prediction is sampled at the receiver's dt (a guidance law predicting every
  // 0.1 s for an MPC neighbour planning every 0.5 s); a coarser or incommensurate one
  // cannot be, without inventing states.
  const double ratio = horizon.dt_s / box.prediction.dt_s;
  const long stride = std::lround(ratio);
  if (stride < 1 || std::abs(ratio - static_cast<double>(stride)) > 1e-9) {
    throw InputError("agent '" + sender.name + "' predicts every " +
                     number_text(box.prediction.dt_s) + " s but agent '" + receiver.name +
                     "' needs predictions every " + number_text(horizon.dt_s) +
                     " s, which is not a whole multiple of it");
  }
  const double offset =
      (tick * base_period_s - box.prediction.start_time_s) / box.prediction.dt_s;
  WindowLayout layout;
  layout.first = static_cast<int>(std::lround(offset));
  layout.stride = static_cast<int>(stride);
  layout.needed = layout.first + horizon.steps * layout.stride + 1;
  return layout;
}

// A broadcast's age at `tick` in whole rounds of a receiver deciding every
// `period_ticks`: 0 for the newest broadcast it could have.
double age_of(const Mailbox& box, int tick, int period_ticks, double base_period_s) {
  return ((tick - 1 - box.published_after_tick) / period_ticks) * period_ticks * base_period_s;
}

// Whether no plan of `receiver` can come within the interest's reach of the window it
// would hear from `box` (neighbour_interest.hpp): the window's positions are columns of
// the box's, all inside its bounding sphere, and the receiver's own stay within
// `travel_m` of where it is now. Only for a plain prediction that covers the window; a
// stale one extended by the loop, or a committed plan, is always delivered.
bool out_of_reach(const Mailbox& box, const WindowLayout& layout,
                  const Eigen::Vector3d& here_m, double travel_m,
                  const NeighbourInterest& interest) {
  if (box.plan || layout.needed > box.prediction.count() || layout.first < 0) return false;
  double squared_m2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    if (interest.axes[a]) squared_m2 += (box.bound_center_m[a] - here_m[a]) * (box.bound_center_m[a] - here_m[a]);
  }
  // Rounding in the rollouts moves positions by ulps; a micrometre is far above that.
  constexpr double culling_slack_m = 1e-6;
  const double clearance_m = std::sqrt(squared_m2) - box.bound_radius_m - travel_m;
  return clearance_m >= interest.reach_m + culling_slack_m;
}

// What `receiver` sees of `sender`'s broadcast `box` at `tick`: N + 1 states every dt of
// its horizon from now. A committed plan reaches its rest however old it is; a plain
// prediction heard rounds ago is extended by holding its last control (the sender's
// extrapolated course) until it covers the window.
NeighbourPrediction heard_window(const Mailbox& box, const Agent& sender, const Agent& receiver,
                                 const Horizon& horizon, int tick, double base_period_s) {
  NeighbourPrediction heard;
  heard.agent_id = sender.id;
  heard.mode = box.mode;
  const int period_ticks = static_cast<int>(std::lround(horizon.dt_s / base_period_s));
  heard.age_s = age_of(box, tick, period_ticks, base_period_s);
  const int count = horizon.steps + 1;
  if (box.plan) {
    const int stride = static_cast<int>(std::lround(horizon.dt_s / base_period_s));
    heard.states.resize(box.plan->state_at(tick).size(), count);
    heard.positions_m.resize(3, count);
    for (int q = 0; q < count; ++q) {
      heard.states.col(q) = box.plan->state_at(tick + q * stride);
      heard.positions_m.col(q) = box.plan->position_at(tick + q * stride);
    }
    return heard;
  }
  const double time_s = tick * base_period_s;
  const WindowLayout layout = window_layout(box, sender, receiver, horizon, tick, base_period_s);
  const int first = layout.first;
  const int stride = layout.stride;
  const int needed = layout.needed;
  if (needed <= box.prediction.count()) {
    heard.states = box.prediction.window(time_s, count, static_cast<int>(stride));
    heard.positions_m =
        box.positions_m(Eigen::all, Eigen::seqN(first, count, static_cast<int>(stride)));
    return heard;
  }
  // The states as the sender said them, then its last control held (or, without one,
  // its last state standing) for the steps it did not cover.
  Prediction extended = box.prediction;
  const int said = extended.count();
  extended.states.conservativeResize(Eigen::NoChange, needed);
  Eigen::VectorXd next(extended.states.rows());
  for (int q = said; q < needed; ++q) {
    if (extended.controls.steps() >= 1) {
      const Eigen::VectorXd held = extended.controls.values().col(extended.controls.steps() - 1);
      sender.dynamics->step(extended.states.col(q - 1), held, extended.dt_s, next);
      extended.states.col(q) = next;
    } else {
      extended.states.col(q) = extended.states.col(q - 1);
    }
  }
  heard.states = extended.window(time_s, count, static_cast<int>(stride));
  heard.positions_m.resize(3, count);
  for (int q = 0; q < count; ++q) {
    heard.positions_m.col(q) = sender.dynamics->position_m(heard.states.col(q));
  }
  return heard;
}

// What one receiver can feel this tick, for neighbour culling: known to the receiver's
// process, and shared with the others when several share the run, so that a sender's
// process can tell which of its predictions the receiver needs.
struct ReceiverView {
  NeighbourInterest interest = NeighbourInterest::everyone();
  std::optional<double> travel_m;  // how far its plans can take it, where culling needs it
  bool cull = false;               // whether some predictions may be left out
  Eigen::Vector3d here_m = Eigen::Vector3d::Zero();

  // Whether the receiver needs nothing of sender j's broadcast `box` this tick.
  bool culls(const Mailbox& box, const Agent& sender, const Agent& receiver,
             const Horizon& horizon, int tick, double base_period_s, int j) const {
    if (!cull || interest.reads_always(j)) return false;
    if (interest.reach_m == 0.0) return true;
    const WindowLayout layout =
        box.plan ? WindowLayout{} : window_layout(box, sender, receiver, horizon, tick, base_period_s);
    return out_of_reach(box, layout, here_m, *travel_m, interest);
  }
};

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

// The exchanges of a run shared by several processes (transport.hpp). Each is
// collective: every process calls it at the same point of the same tick.

// Hands every other process's message (by process, as the exchanges return them) to
// `read`, which takes one record from it at a time until the message ends.
template <class Read>
void read_from_others(const Transport& transport, const std::vector<std::string>& messages,
                      Read read) {
  for (int p = 0; p < static_cast<int>(messages.size()); ++p) {
    if (p == transport.process()) continue;
    wire::Reader in(messages[static_cast<std::size_t>(p)]);
    while (!in.done()) read(in);
  }
}

// All-gathers `out`, then reads the others' messages as read_from_others does.
template <class Read>
void gather_from_others(Transport& transport, wire::Writer& out, Read read) {
  read_from_others(transport, transport.all_gather(out.bytes()), read);
}

// Every process learns what the others' due receivers can feel.
void share_views(Transport& transport, const std::vector<int>& due_mine,
                 const std::vector<Eigen::Vector3d>& positions_now,
                 std::vector<ReceiverView>& views) {
  wire::Writer out;
  for (const int i : due_mine) {
    const ReceiverView& view = views[static_cast<std::size_t>(i)];
    out.put(i);
    out.put(view.cull);
    if (!view.cull) continue;
    out.put(view.interest.reach_m);
    out.put(view.interest.axes);
    out.put(static_cast<std::uint64_t>(view.interest.always.size()));
    for (const int id : view.interest.always) out.put(id);
    out.put(view.travel_m.has_value());
    if (view.travel_m) out.put(*view.travel_m);
  }
  gather_from_others(transport, out, [&](wire::Reader& in) {
    const auto i = in.get<int>();
    ReceiverView view;
    view.here_m = positions_now[static_cast<std::size_t>(i)];
    view.cull = in.get<bool>();
    if (view.cull) {
      view.interest.reach_m = in.get<double>();
      view.interest.axes = in.get<std::array<bool, 3>>();
      view.interest.always.resize(in.get<std::uint64_t>());
      for (int& id : view.interest.always) id = in.get<int>();
      if (in.get<bool>()) view.travel_m = in.get<double>();
    }
    views[static_cast<std::size_t>(i)] = std::move(view);
  });
}

// Whether every process holds this broadcast whole: the initial broadcasts (every
// process computes them) and committed plans (every process keeps all of them).
bool whole_everywhere(const Mailbox& box) { return box.plan || box.published_after_tick < 0; }

// Sends each other process the predictions of this process's agents that its due
// receivers heard and need (culling leaves out the rest), each once; fills `arrived`
// with those sent here, by (sender, the tick it was published after).
void send_needed_predictions(
    Transport& transport, const std::vector<int>& due, const std::vector<int>& owner,
    const std::vector<std::vector<std::pair<int, const Mailbox*>>>& heard_boxes,
    const std::vector<ReceiverView>& views, const std::vector<Agent>& agents, int tick,
    double base_period_s, std::map<std::pair<int, int>, std::shared_ptr<const Mailbox>>& arrived) {
  const int me = transport.process();
  std::vector<wire::Writer> out(static_cast<std::size_t>(transport.process_count()));
  std::vector<std::set<std::pair<int, int>>> sent(out.size());
  for (const int i : due) {
    const int to = owner[static_cast<std::size_t>(i)];
    if (to == me) continue;
    const Agent& receiver = agents[static_cast<std::size_t>(i)];
    const auto horizon = receiver.controller->prediction_horizon();
    if (!horizon) continue;
    for (const auto& [j, box] : heard_boxes[static_cast<std::size_t>(i)]) {
      if (whole_everywhere(*box)) continue;
      if (views[static_cast<std::size_t>(i)].culls(*box, agents[static_cast<std::size_t>(j)],
                                                   receiver, *horizon, tick, base_period_s, j)) {
        continue;
      }
      if (!sent[static_cast<std::size_t>(to)].insert({j, box->published_after_tick}).second) continue;
      wire::Writer& w = out[static_cast<std::size_t>(to)];
      const Prediction& prediction = box->prediction;
      w.put(j);
      w.put(box->published_after_tick);
      w.put(prediction.start_time_s);
      w.put(prediction.dt_s);
      w.put(prediction.mode);
      w.put_matrix(prediction.states);
      w.put_matrix(prediction.controls.values());
    }
  }
  std::vector<std::string> outgoing;
  outgoing.reserve(out.size());
  for (auto& w : out) outgoing.push_back(std::move(w.bytes()));
  read_from_others(transport, transport.all_to_all(outgoing), [&](wire::Reader& in) {
    const auto j = in.get<int>();
    const auto published_after_tick = in.get<int>();
    Prediction prediction;
    prediction.start_time_s = in.get<double>();
    prediction.dt_s = in.get<double>();
    prediction.mode = in.get<int>();
    prediction.states = in.get_matrix<Eigen::MatrixXd>();
    prediction.controls = ControlSequence(in.get_matrix<Eigen::MatrixXd>());
    // The positions and bounding sphere are computed here as the sender computed
    // them: the same code on the same bits.
    auto box = std::make_shared<Mailbox>(
        post(*agents[static_cast<std::size_t>(j)].dynamics, std::move(prediction)));
    box->published_after_tick = published_after_tick;
    arrived[{j, published_after_tick}] = std::move(box);
  });
}

// Every process learns every decision of this tick: the control and the record of
// each, with the safety scheme its proposal, and without it what culling reads of each new
// broadcast; a broadcast decided elsewhere is kept here as that alone.
void share_decisions(Transport& transport, const std::vector<int>& due_mine,
                     std::vector<ControlDecision>& decisions,
                     std::vector<std::shared_ptr<Mailbox>>& posted, int tick, bool safety_on) {
  wire::Writer out;
  for (const int i : due_mine) {
    const ControlDecision& d = decisions[static_cast<std::size_t>(i)];
    out.put(i);
    out.put_matrix(d.control);
    out.put(d.fell_back);
    out.put_strings(d.events);
    if (safety_on) {  // only the safety scheme reads a proposal
      out.put(d.proposal.has_value());
      if (d.proposal) out.put_matrix(*d.proposal);
    }
    out.put(d.solve.has_value());
    if (d.solve) {
      const SolveResult& solve = *d.solve;
      out.put(solve.status);
      out.put_matrix(solve.best);
      out.put(solve.cost);
      out.put(solve.iterations);
      out.put(solve.iterations_to_best);
      out.put(solve.evaluations);
      out.put(solve.wall_time_s);
      out.put(solve.constraint_violation);
      out.put(solve.message);
    }
    if (safety_on) {
      out.put(d.broadcast.mode);
    } else {
      const Mailbox& box = *posted[static_cast<std::size_t>(i)];
      out.put(box.mode);
      out.put(box.prediction.start_time_s);
      out.put(box.prediction.dt_s);
      out.put(box.prediction.count());
      for (int a = 0; a < 3; ++a) out.put(box.bound_center_m[a]);
      out.put(box.bound_radius_m);
    }
  }
  gather_from_others(transport, out, [&](wire::Reader& in) {
    const auto i = in.get<int>();
    ControlDecision d;
    d.control = in.get_matrix<Eigen::VectorXd>();
    d.fell_back = in.get<bool>();
    d.events = in.get_strings();
    if (safety_on && in.get<bool>()) d.proposal = in.get_matrix<Eigen::VectorXd>();
    if (in.get<bool>()) {
      SolveResult solve;
      solve.status = in.get<SolveStatus>();
      solve.best = in.get_matrix<Eigen::VectorXd>();
      solve.cost = in.get<double>();
      solve.iterations = in.get<int>();
      solve.iterations_to_best = in.get<int>();
      solve.evaluations = in.get<long long>();
      solve.wall_time_s = in.get<double>();
      solve.constraint_violation = in.get<double>();
      solve.message = in.get_string();
      d.solve = std::move(solve);
    }
    if (safety_on) {
      d.broadcast.mode = in.get<int>();
    } else {
      auto box = std::make_shared<Mailbox>();
      box->published_after_tick = tick;
      box->mode = in.get<int>();
      box->prediction.mode = box->mode;
      box->prediction.start_time_s = in.get<double>();
      box->prediction.dt_s = in.get<double>();
      box->prediction.states.resize(0, in.get<int>());
      for (int a = 0; a < 3; ++a) box->bound_center_m[a] = in.get<double>();
      box->bound_radius_m = in.get<double>();
      box->contents_elsewhere = true;
      posted[static_cast<std::size_t>(i)] = std::move(box);
    }
    decisions[static_cast<std::size_t>(i)] = std::move(d);
  });
}

// Every process learns why each of the others' proposals was refused (empty: adopted).
void share_refusals(Transport& transport, const std::vector<int>& due_mine,
                    std::vector<std::string>& refusals) {
  wire::Writer out;
  for (const int i : due_mine) {
    out.put(i);
    out.put(refusals[static_cast<std::size_t>(i)]);
  }
  gather_from_others(transport, out, [&](wire::Reader& in) {
    const auto i = in.get<int>();
    refusals[static_cast<std::size_t>(i)] = in.get_string();
  });
}

// At the end, the tallies each process kept for its own receivers, summed, and the
// bytes all of them sent.
void share_tallies(Transport& transport, const std::vector<int>& owner, RunRecord& record) {
  wire::Writer out;
  // Every rank stepped every agent itself: the same build on the same kind of machine
  // gives the same bits, and a rank whose arithmetic differs (another CPU or libm) is
  // caught here rather than writing a run that is not the one-process run.
  // FNV-1a's constants, over the final states a 64-bit word at a time.
  std::uint64_t states_hash = 1469598103934665603ULL;
  for (const Track& track : record.states) {
    const auto last = track.back();
    for (Eigen::Index k = 0; k < last.size(); ++k) {
      std::uint64_t bits = 0;
      const double value = last[k];
      std::memcpy(&bits, &value, sizeof bits);
      states_hash = (states_hash ^ bits) * 1099511628211ULL;
    }
  }
  out.put(states_hash);
  out.put(record.predictions_delivered);
  out.put(record.predictions_culled);
  out.put(transport.bytes_sent());
  for (std::size_t i = 0; i < owner.size(); ++i) {
    if (owner[i] != transport.process()) continue;
    out.put(static_cast<int>(i));
    out.put(std::string(record.heard_ever[i].begin(), record.heard_ever[i].end()));
  }
  const auto all = transport.all_gather(out.bytes());
  record.predictions_delivered = 0;
  record.predictions_culled = 0;
  record.bytes_exchanged = 0;
  for (std::size_t p = 0; p < all.size(); ++p) {
    wire::Reader in(all[p]);
    if (in.get<std::uint64_t>() != states_hash) {
      throw Error("process " + std::to_string(p) + " of " + std::to_string(all.size()) +
                  " ended the run in other states than process " +
                  std::to_string(transport.process()) +
                  ": every process steps every agent, so all must run the same build of "
                  "skein on the same kind of processor, with the same libraries");
    }
    record.predictions_delivered += in.get<long long>();
    record.predictions_culled += in.get<long long>();
    record.bytes_exchanged += in.get<long long>();
    while (!in.done()) {
      const auto i = static_cast<std::size_t>(in.get<int>());
      const std::string row = in.get_string();
      record.heard_ever[i].assign(row.begin(), row.end());
    }
  }
}

// A lower bound on what the run holds in memory at its end: the record of every tick,
// every agent's inbox (all-to-all at worst; without culling the predictions in it too)
// and one record per decision. Heap overheads and solver work space come on top, so the bound is compared
// with a share of the machine's memory, not all of it.
void check_memory(const std::vector<Agent>& agents, const std::vector<int>& ticks_per_decision,
                  long long tick_count, bool culling) {
  const double n = static_cast<double>(agents.size());
  double per_tick = 0.0;
  double inbox = 0.0;
  double decisions = 0.0;
  int longest_horizon = 0;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const Agent& agent = agents[i];
    const double state = static_cast<double>(agent.dynamics->state_dim());
    const double control = static_cast<double>(agent.dynamics->control_dim());
    per_tick += 8.0 * (state + control + 3.0);  // one column of each track (track.hpp)
    const auto horizon = agent.controller->prediction_horizon();
    const double steps = horizon ? static_cast<double>(horizon->steps) : 0.0;
    longest_horizon = std::max(longest_horizon, horizon ? horizon->steps : 0);
    // Every pair keeps what it last heard (a pointer), a word and a flag. The
    // predictions themselves reach every neighbour unless culling can leave some out
    // (the controller reads less than everyone and the dynamics bound their travel);
    // how many it leaves out is not known before the run, so then none is charged.
    inbox += (n - 1.0) * (static_cast<double>(sizeof(NeighbourWord)) + 16.0 + 1.0);
    bool culled = false;
    if (culling && horizon) {
      ControlInput before_any;
      before_any.agent_id = agent.id;
      before_any.state = agent.state;
      culled = receiver_view(agent, *horizon, before_any, Eigen::Vector3d::Zero(), true).cull;
    }
    if (!culled) inbox += (n - 1.0) * (steps + 1.0) * 8.0 * (state + 3.0);
    const double decision_count =
        static_cast<double>(tick_count) / static_cast<double>(ticks_per_decision[i]) + 1.0;
    // The entry and its answer (recorded_solve drops the log and population).
    decisions +=
        decision_count * (static_cast<double>(sizeof(DecisionRecord)) + 8.0 * steps * control);
  }
  const double needed = static_cast<double>(tick_count + 1) * per_tick + inbox + decisions;
  constexpr double usable_share = 0.75;
  const double available = usable_share * physical_memory_bytes();
  if (needed > available) {
    throw InputError("this run would hold at least " + gibibytes(needed) + " in memory (" +
                     number_text(static_cast<double>(tick_count)) + " ticks of " + number_text(n) +
                     " agents, horizon up to " + std::to_string(longest_horizon) +
                     " steps), more than the " + gibibytes(available) +
                     " this machine allows a run; shorten duration_s, lengthen base_period_s, "
                     "or use fewer agents or a shorter horizon");
  }
}

}  // namespace

DmpcLoop::DmpcLoop(std::vector<Agent> agents, std::unique_ptr<Network> network,
                   LoopSettings settings)
    : agents_(std::move(agents)), network_(std::move(network)), settings_(settings) {
  if (!network_) network_ = std::make_unique<AllToAllNetwork>();
  if (!std::isfinite(settings_.base_period_s) || settings_.base_period_s <= 0.0) {
    throw InputError("base_period_s must be > 0 (got " + number_text(settings_.base_period_s) +
                     ")");
  }
  if (!std::isfinite(settings_.duration_s) || settings_.duration_s <= 0.0) {
    throw InputError("duration_s must be > 0 (got " + number_text(settings_.duration_s) + ")");
  }
  if (settings_.threads < 0) throw InputError("threads must be >= 0");
  // Ticks are counted in int; far below that a run is already days of wall time.
  const double ticks = settings_.duration_s / settings_.base_period_s;
  if (!(ticks <= static_cast<double>(max_tick_count))) {
    throw InputError("duration_s / base_period_s = " + number_text(settings_.duration_s) + " / " +
                     number_text(settings_.base_period_s) + " is " + number_text(ticks) +
                     " ticks; a run may take at most " + std::to_string(max_tick_count) +
                     " ticks (shorten duration_s or lengthen base_period_s)");
  }
  tick_count_ = whole_ratio(settings_.duration_s, settings_.base_period_s, "duration_s");
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    Agent& agent = agents_[i];
    SKEIN_ASSERT(agent.id == static_cast<int>(i), "agent ids must be 0..n-1 in order");
    SKEIN_ASSERT(agent.dynamics && agent.controller, "agent needs dynamics and a controller");
    SKEIN_ASSERT(agent.state.size() == agent.dynamics->state_dim(), "agent state dimension");
    ticks_per_decision_.push_back(whole_ratio(agent.controller->period_s(), settings_.base_period_s,
                                              "controller period of agent '" + agent.name + "'"));
  }
  check_memory(agents_, ticks_per_decision_, tick_count_, settings_.neighbour_culling);
  transport_ = settings_.transport ? settings_.transport : std::make_shared<InProcessTransport>();
  std::vector<Eigen::Vector3d> start_positions_m;
  start_positions_m.reserve(agents_.size());
  for (const Agent& agent : agents_) start_positions_m.push_back(agent.dynamics->position_m(agent.state));
  owner_ = spatial_partition(start_positions_m, transport_->process_count());
  if (settings_.safety.on()) start_safety();
}

void DmpcLoop::start_safety() {
  const SafetySettings& safety = settings_.safety;
  safety.validate();
  const int n = static_cast<int>(agents_.size());
  for (const Agent& agent : agents_) {
    const auto horizon = agent.controller->prediction_horizon();
    if (!agent.controller->proposes_plans() || !horizon) {
      throw InputError("safety: verified covers agents under DMPC alone, but agent '" +
                       agent.name + "' flies controller '" + agent.controller->name() +
                       "', which proposes no plans the scheme can verify (use safety: none)");
    }
    ticks_per_plan_step_.push_back(
        whole_ratio(horizon->dt_s, settings_.base_period_s,
                    "the horizon's dt_s of agent '" + agent.name + "'"));
    try {
      committed_.push_back(
          CommittedPlan::build(*agent.dynamics, agent.state, 0, {}, 1, settings_.base_period_s));
    } catch (const InputError& error) {
      throw InputError("safety: verified needs agents that can stop: agent '" + agent.name +
                       "': " + error.what());
    }
  }
  // The scheme's induction starts from committed plans that are safe already: every
  // agent stopping from where it starts.
  for (int i = 0; i < n; ++i) {
    if (safety.floor_m) {
      if (const auto low = first_floor_breach(committed_[i], 0, *safety.floor_m)) {
        throw InputError("safety: verified cannot start: agent '" + agents_[i].name +
                         "', stopping from its start, reaches " + number_text(low->distance_m) +
                         " m at " + at_time(low->tick, settings_.base_period_s) +
                         ", below the floor of " + number_text(*safety.floor_m) +
                         " m; start it higher or lower the floor");
      }
    }
    for (int j = i + 1; j < n; ++j) {
      if (const auto c = first_conflict(committed_[i], committed_[j], 0, safety.separation_m)) {
        throw InputError("safety: verified cannot start: agents '" + agents_[i].name + "' and '" +
                         agents_[j].name + "', each stopping from its start, come within " +
                         number_text(c->distance_m) + " m at " +
                         at_time(c->tick, settings_.base_period_s) + " (separation " +
                         number_text(safety.separation_m) +
                         " m); start them farther apart or on courses that do not converge");
      }
    }
  }
}

RunRecord DmpcLoop::run(LoopObserver* observer) {
  if (has_run_) throw Error("DmpcLoop::run was already called; build a new loop for another run");
  has_run_ = true;
  const auto wall_start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(agents_.size());
  const double base = settings_.base_period_s;
  const FaultModel* faults = settings_.faults.get();
  const bool safety_on = settings_.safety.on();
  Transport& transport = *transport_;
  const bool shared = transport.process_count() > 1;
  const int here_process = transport.process();
  const auto mine = [&](int agent) { return owner_[static_cast<std::size_t>(agent)] == here_process; };

  RunRecord record;
  // Each series is one block sized for the whole run (tick_count_ + 1 ticks).
  record.states.resize(n);
  record.controls.resize(n);
  record.positions_m.resize(n);
  for (int i = 0; i < n; ++i) {
    record.states[i].reserve(tick_count_ + 1);
    record.controls[i].reserve(tick_count_ + 1);
    record.positions_m[i].reserve(tick_count_ + 1);
  }
  // At most one decision per agent at each of its controller's ticks before the last,
  // and one dropout each: grown by doubling, the list could hold twice that, and thrice
  // while it moves.
  std::size_t most_decisions = static_cast<std::size_t>(n);
  for (int i = 0; i < n; ++i) {
    const int period = ticks_per_decision_[i];
    most_decisions += static_cast<std::size_t>((tick_count_ + period - 1) / period);
  }
  record.decisions.reserve(most_decisions);
  record.heard_ever.assign(n, std::vector<char>(n, 0));
  MessageBoard board(n, faults);
  std::vector<Eigen::VectorXd> held(n);
  std::vector<int> modes(n, 0);  // each agent's last broadcast mode
  for (const Agent& agent : agents_) {
    record.agents.push_back({agent.id, agent.name, agent.role, agent.dynamics->state_names(),
                             agent.dynamics->control_names()});
    // Every process computes every initial broadcast (from the start states it shares),
    // so these are whole everywhere.
    auto box = std::make_shared<Mailbox>(
        post(*agent.dynamics, agent.controller->initial_broadcast(agent.state, 0.0)));
    modes[agent.id] = box->mode;
    if (safety_on) box->plan = std::make_shared<const CommittedPlan>(committed_[agent.id]);
    board.publish(agent.id, std::move(box));
    held[agent.id] = agent.dynamics->neutral_control();
  }
  std::vector<std::optional<CommittedPlan>> proposals(n);
  std::vector<std::string> refusals(n);
  std::vector<char> dropped(n, 0);
  // Why agent i's proposal may not be adopted at `tick`, or empty when it may
  // (safety.hpp): current word from every other agent, whose committed plan it must
  // keep clear of, and whose proposal too if its id is lower; and the floor.
  const SafetySettings& safety = settings_.safety;
  const auto refusal = [&](int i, int tick, const CommittedPlan& proposal) -> std::string {
    if (safety.floor_m) {
      if (const auto low = first_floor_breach(proposal, tick, *safety.floor_m)) {
        return "would descend to " + number_text(low->distance_m) + " m, below the floor of " +
               number_text(*safety.floor_m) + " m, at " + at_time(low->tick, base);
      }
    }
    const auto too_close = [&](const Conflict& c, int j, const char* whose) {
      return "would come within " + number_text(c.distance_m) + " m of " + agents_[j].name +
             "'s " + whose + " at " + at_time(c.tick, base) + " (separation " +
             number_text(safety.separation_m) + " m)";
    };
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      if (!board.current(i, j, tick, ticks_per_decision_[i])) {
        return "has no current word from " + agents_[j].name +
               " (out of range, lost, late or silent), so cannot check against its plan";
      }
      if (const auto c = first_conflict(proposal, committed_[j], tick, safety.separation_m)) {
        return too_close(*c, j, "committed plan");
      }
      if (j < i && proposals[j]) {
        if (!board.proposal_arrives(j, i, tick)) {
          return "missed " + agents_[j].name + "'s proposal of this round";
        }
        if (const auto c = first_conflict(proposal, *proposals[j], tick, safety.separation_m)) {
          return too_close(*c, j, "proposal");
        }
      }
    }
    return {};
  };

  const int threads =
      settings_.threads > 0 ? settings_.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  std::vector<int> due;      // every agent deciding this tick, in id order
  std::vector<int> due_mine;  // those this process decides
  std::vector<ControlInput> inputs(n);
  std::vector<ReceiverView> views(n);
  std::vector<ControlDecision> decisions(n);
  std::vector<std::shared_ptr<Mailbox>> posted(n);  // this tick's broadcasts
  std::vector<Eigen::Vector3d> positions_now(n);
  // What each due agent heard, as (sender, box): for this process's agents every sender;
  // for the others' only the senders this process owns (it may have to send those). In
  // one process a receiver's list is used at once, so one list serves all.
  std::vector<std::vector<std::pair<int, const Mailbox*>>> heard_boxes(shared ? n : 1);
  // Predictions sent here this tick for this process's receivers, by (sender, tick).
  std::map<std::pair<int, int>, std::shared_ptr<const Mailbox>> arrived;
  Eigen::VectorXd next;

  for (int tick = 0; tick <= tick_count_; ++tick) {
    const double time_s = tick * base;
    const bool last = tick == tick_count_;

    // 0. Dropouts: from its time on an agent decides and sends nothing; it flies its
    // committed plan (with the safety scheme) or holds its last control.
    for (int i = 0; faults && i < n; ++i) {
      if (!dropped[i] && faults->dropped(i, time_s)) {
        dropped[i] = 1;
        DecisionRecord entry;
        entry.time_s = time_s;
        entry.agent_id = i;
        entry.controller = agents_[i].controller->name();
        entry.events.push_back(faults->leader() == i ? "leader_lost" : "dropout");
        record.decisions.push_back(std::move(entry));
      }
    }

    // 1. Deliver the previous broadcasts to every agent whose controller is due. With
    // the safety scheme on, every agent broadcasts its committed plan once a round.
    const bool anyone_due = !last && std::any_of(ticks_per_decision_.begin(),
                                                 ticks_per_decision_.end(),
                                                 [&](int every) { return tick % every == 0; });
    if (safety_on && anyone_due && tick > 0) {
      for (int j = 0; j < n; ++j) {
        if (dropped[j]) continue;
        auto box = std::make_shared<Mailbox>();
        box->published_after_tick = tick - 1;
        box->mode = modes[j];
        box->plan = std::make_shared<const CommittedPlan>(committed_[j]);
        board.publish(j, std::move(box));
      }
    }
    due.clear();
    due_mine.clear();
    if (anyone_due) {
      for (int j = 0; j < n; ++j) positions_now[j] = agents_[j].dynamics->position_m(agents_[j].state);
    }
    // Hands receiver i (this process's) the predictions it heard and needs. Neighbour
    // culling (neighbour_interest.hpp) leaves out those no plan of it can feel; the costs
    // are exactly what they would be with them.
    const auto deliver = [&](int i, const std::vector<std::pair<int, const Mailbox*>>& boxes) {
      const Agent& agent = agents_[i];
      const auto horizon = agent.controller->prediction_horizon();
      ControlInput& input = inputs[i];
      for (const auto& [j, heard] : boxes) {
        if (views[i].culls(*heard, agents_[j], agent, *horizon, tick, base, j)) {
          ++record.predictions_culled;
          continue;
        }
        const Mailbox* box = heard;
        if (box->contents_elsewhere) {
          const auto found = arrived.find({j, box->published_after_tick});
          SKEIN_ASSERT(found != arrived.end(), "a needed prediction was not sent");
          box = found->second.get();
        }
        input.neighbours.push_back(heard_window(*box, agents_[j], agent, *horizon, tick, base));
      }
      record.predictions_delivered += static_cast<long long>(input.neighbours.size());
    };
    // Every process follows every pair through the network and the fault model (the
    // board's bookkeeping is cheap and the same everywhere) and fills in the inputs of
    // its own agents. In one process each is delivered at once; shared by several, after
    // the processes have sent each other what their receivers need.
    for (int i = 0; i < n && !last; ++i) {
      if (tick % ticks_per_decision_[i] != 0 || dropped[i]) continue;
      due.push_back(i);
      const bool own = mine(i);
      const Agent& agent = agents_[i];
      ControlInput& input = inputs[i];
      input.agent_id = i;
      input.step = tick / ticks_per_decision_[i];
      input.time_s = time_s;
      input.solver_fails = faults && faults->solver_fails(i, input.step);
      if (own) {
        due_mine.push_back(i);
        input.state = agent.state;
        input.seed = derive_seed(settings_.seed, static_cast<std::uint64_t>(i),
                                 static_cast<std::uint64_t>(input.step));
      }
      input.neighbours.clear();
      input.heard.clear();
      auto& boxes = heard_boxes[shared ? i : 0];
      boxes.clear();
      const auto horizon = agent.controller->prediction_horizon();
      if (!horizon) continue;
      const Eigen::Vector3d here = positions_now[i];
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        const bool carried = network_->delivers(j, i, positions_now[j], here);
        const Mailbox* box = board.hear(i, j, tick, ticks_per_decision_[i], carried);
        if (!box) continue;
        if (own) {
          record.heard_ever[i][j] = 1;
          input.heard.push_back({j, box->mode, age_of(*box, tick, ticks_per_decision_[i], base)});
        }
        if (own || mine(j)) boxes.emplace_back(j, box);
      }
      if (own) {
        views[i] = receiver_view(agent, *horizon, input, here, settings_.neighbour_culling);
        if (!shared) deliver(i, boxes);
      }
    }
    if (shared && !due.empty()) {
      // Each process learns what the others' receivers can feel, then sends them the
      // predictions of its own agents they need and do not hold (transport.hpp).
      share_views(transport, due_mine, positions_now, views);
      send_needed_predictions(transport, due, owner_, heard_boxes, views, agents_, tick, base,
                              arrived);
      for (const int i : due_mine) {
        if (agents_[i].controller->prediction_horizon()) deliver(i, heard_boxes[i]);
      }
    }
    arrived.clear();

    // 2. Decide together, in parallel; each controller touches only its own state.
    const auto decide_start = std::chrono::steady_clock::now();
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, due_mine.size(), [&](std::size_t slot) {
        const int i = due_mine[slot];
        decisions[i] = agents_[i].controller->decide(inputs[i]);
        decisions[i].solve = recorded_solve(std::move(decisions[i].solve));
        if (!safety_on) {
          posted[i] = std::make_shared<Mailbox>(
              post(*agents_[i].dynamics, std::move(decisions[i].broadcast)));
          posted[i]->published_after_tick = tick;
        }
      });
    });
    // Every process learns every decision: the control each agent flies, its record,
    // and its proposal (with the safety scheme) or what culling reads of its broadcast.
    if (shared && !due.empty()) {
      share_decisions(transport, due_mine, decisions, posted, tick, safety_on);
    }

    // 2b. The safety scheme: roll every proposal out to rest, then adopt those that keep
    // the separation and the floor (safety.hpp); each check reads only this tick's
    // plans, so the agents are checked in parallel. Every process rolls out every
    // proposal (they are the committed plans all of them check against) and checks its
    // own agents'.
    if (safety_on) {
      const int delay = faults ? faults->delay_steps() : 0;
      arena.execute([&] {
        tbb::parallel_for(std::size_t{0}, due.size(), [&](std::size_t slot) {
          const int i = due[slot];
          proposals[i].reset();
          refusals[i].clear();
          if (!decisions[i].proposal) return;
          // With late messages no word is ever current while others adopt, so one
          // agent at a time adopts, in turn, with the delay between turns.
          if (delay > 0) {
            const int round = inputs[i].step;
            if (round % (delay + 1) != 0 || (round / (delay + 1)) % n != i) {
              refusals[i] = "waits for its turn to adopt (messages arrive " +
                            std::to_string(delay) + " rounds late)";
              return;
            }
          }
          try {
            proposals[i] = CommittedPlan::build(*agents_[i].dynamics, agents_[i].state, tick,
                                                *decisions[i].proposal, ticks_per_plan_step_[i],
                                                base);
          } catch (const InputError& error) {
            refusals[i] = error.what();
          }
        });
        tbb::parallel_for(std::size_t{0}, due_mine.size(), [&](std::size_t slot) {
          const int i = due_mine[slot];
          if (!proposals[i]) return;
          refusals[i] = refusal(i, tick, *proposals[i]);
        });
      });
      if (shared && !due.empty()) share_refusals(transport, due_mine, refusals);
    }
    // A decision step, for timing, is a tick at which some controller ran an optimiser;
    // ticks of guidance laws alone (microseconds) would only dilute the figure.
    const bool solved =
        std::any_of(due.begin(), due.end(), [&](int i) { return decisions[i].solve.has_value(); });
    if (solved) {
      record.step_times_s.push_back(time_s);
      record.step_wall_times_s.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - decide_start).count());
    }

    // 3. Publish (Jacobi: only after everyone decided) and record the decisions.
    for (const int i : due) {
      ControlDecision& decision = decisions[i];
      bool refused = false;
      if (safety_on) {
        modes[i] = decision.broadcast.mode;
        if (proposals[i] && refusals[i].empty()) {
          committed_[i] = std::move(*proposals[i]);
        } else {
          // Kept: the committed plan flies on, and the controller warm-starts from it.
          if (mine(i)) {
            const auto horizon = agents_[i].controller->prediction_horizon();
            agents_[i].controller->proposal_refused(
                agents_[i].state,
                committed_[i].plan_from(tick, horizon->steps, ticks_per_plan_step_[i]), time_s);
          }
          if (decision.proposal) {
            refused = true;
            decision.events.push_back("safety_fallback: " + refusals[i]);
          }
        }
        proposals[i].reset();
      } else {
        held[i] = decision.control;
        board.publish(i, std::move(posted[i]));
      }
      DecisionRecord entry;
      entry.step = inputs[i].step;
      entry.time_s = time_s;
      entry.agent_id = i;
      entry.controller = agents_[i].controller->name();
      entry.solve = std::move(decision.solve);
      entry.fell_back = decision.fell_back;
      entry.refused = refused;
      entry.injected_failure = inputs[i].solver_fails;
      entry.events = std::move(decision.events);
      record.decisions.push_back(std::move(entry));
    }

    // 4. Record this tick, then advance every agent one base period: with the safety
    // scheme on, by its committed plan (the stop applied to the actual state once the
    // plan is at rest). Every process advances every agent, from the controls all of
    // them know, so all hold the same states.
    record.times_s.push_back(time_s);
    for (int i = 0; i < n; ++i) {
      Agent& agent = agents_[i];
      if (safety_on) {
        auto control = committed_[i].control_at(tick);
        if (!control) control = agent.dynamics->stopping_control(agent.state, base);
        held[i] = std::move(*control);
      }
      record.states[i].push_back(agent.state);
      record.controls[i].push_back(held[i]);
      record.positions_m[i].push_back(agent.dynamics->position_m(agent.state));
      if (!last) {
        next.resize(agent.state.size());
        agent.dynamics->step(agent.state, held[i], base, next);
        // A state that overflowed would make every later cost, metric and file nonsense;
        // the run stops here instead of finishing as if it had worked.
        if (!next.allFinite()) {
          throw Error("agent '" + agent.name +
                      "' reached a state that is not finite at t = " + number_text(time_s + base) +
                      " s; the problem's scale overflows double precision");
        }
        agent.state = next;
      }
    }
    if (observer) observer->on_tick(tick, tick_count_, time_s);
  }
  record.messages_delivered = board.delivered();
  record.messages_lost = board.lost();
  if (shared) share_tallies(transport, owner_, record);
  record.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return record;
}

}  // namespace skein
