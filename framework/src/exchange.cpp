#include "exchange.hpp"

#include <algorithm>
#include <cstring>
#include <iterator>
#include <limits>
#include <set>
#include <string>
#include <type_traits>

#include "record_builder.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/wire.hpp"

namespace skein {

// A solve's answer and statistics, as a decision's record keeps them (recorded_solve);
// found by the codecs' argument-dependent lookup (wire.hpp).
template <class Io, class S>
requires std::is_same_v<std::remove_const_t<S>, SolveResult>
void transfer(Io& io, S& solve) {
  io(solve.status);
  io(solve.best);
  io(solve.cost);
  io(solve.iterations);
  io(solve.iterations_to_best);
  io(solve.evaluations);
  io(solve.wall_time_s);
  io(solve.constraint_violation);
  io(solve.message);
}

namespace {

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

// Sends out[p] to each process p, then reads what the others sent here as
// read_from_others does.
template <class Read>
void exchange_with_others(Transport& transport, std::vector<wire::Writer>& out, Read read) {
  std::vector<std::string> outgoing;
  outgoing.reserve(out.size());
  for (auto& w : out) outgoing.push_back(std::move(w.bytes()));
  read_from_others(transport, transport.all_to_all(outgoing), read);
}

// The codecs: each record's fields, once, for both directions (wire.hpp).

// What culling needs of a receiver's view; where it is here is known everywhere.
template <class Io, class View>
void transfer_view(Io& io, View& view) {
  io(view.cull);
  if (!view.cull) return;
  io(view.interest.reach_m);
  io(view.interest.axes);
  io(view.interest.always);
  io(view.travel_m);
}

// A decision as the other processes step and check by.
template <class Io, class D>
void transfer_decision(Io& io, D& decision, bool safety_on) {
  io(decision.control);
  if (safety_on) io(decision.proposal);  // only the safety scheme reads a proposal
}

// A decision's record, as process 0 gathers it at the end.
template <class Io, class R>
void transfer_record(Io& io, R& record) {
  io(record.step);
  io(record.time_s);
  io(record.agent_id);
  io(record.controller);
  io(record.solve);
  io(record.fell_back);
  io(record.refused);
  io(record.injected_failure);
  io(record.events);
  io(record.neighbours_heard);
}

// What culling reads of a broadcast: its times, column count and bounding sphere.
template <class Io, class B>
void transfer_stub(Io& io, B& box) {
  io(box.mode);
  io(box.prediction.start_time_s);
  io(box.prediction.dt_s);
  io.columns(box.prediction.states);
  for (int a = 0; a < 3; ++a) io(box.bound_center_m[a]);
  io(box.bound_radius_m);
}

// A broadcast whole, as a process that holds its contents sends it: its time and
// prediction.
void put_box(wire::Put& put, const Mailbox& box) {
  put(box.published_after_tick);
  put(box.prediction);
}

// The broadcast put_box sent, of an agent with `dynamics`: its positions and bounding
// sphere are computed here as the sender computed them, the same code on the same bits.
std::shared_ptr<const Mailbox> get_box(wire::Reader& in, const Dynamics& dynamics) {
  const auto published_after_tick = in.get<int>();
  Prediction prediction;
  wire::Get get(in);
  get(prediction);
  auto box = std::make_shared<Mailbox>(post(dynamics, std::move(prediction)));
  box->published_after_tick = published_after_tick;
  return box;
}

// FNV-1a's constants, over the agents' states a 64-bit word at a time.
std::uint64_t states_hash(const std::vector<Agent>& agents) {
  std::uint64_t hash = 1469598103934665603ULL;
  for (const Agent& agent : agents) {
    for (Eigen::Index k = 0; k < agent.state.size(); ++k) {
      std::uint64_t bits = 0;
      const double value = agent.state[k];
      std::memcpy(&bits, &value, sizeof bits);
      hash = (hash ^ bits) * 1099511628211ULL;
    }
  }
  return hash;
}

// One agent's ticks [first, first + count) of its three series, where they lie: in this
// process's tracks or in a message another sent.
struct TrackPiece {
  int first = 0;
  int count = 0;
  const void* states = nullptr;
  const void* controls = nullptr;
  const void* positions_m = nullptr;
};

// Agent i's three tracks, from its pieces (every tick of the run in one of them).
void lay_end_to_end(std::vector<TrackPiece>& pieces, std::size_t i, RunRecord& record) {
  const int ticks = record.tick_count();
  std::sort(pieces.begin(), pieces.end(),
            [](const TrackPiece& a, const TrackPiece& b) { return a.first < b.first; });
  Track states(record.states[i].dim());
  Track controls(record.controls[i].dim());
  PositionTrack positions_m;
  states.reserve(ticks);
  controls.reserve(ticks);
  positions_m.reserve(ticks);
  int filled = 0;
  for (const TrackPiece& piece : pieces) {
    // Each tick had exactly one owner, who sampled it.
    SKEIN_ASSERT(piece.first == filled, "the parts of a track meet end to end");
    states.append_raw(piece.states, piece.count);
    controls.append_raw(piece.controls, piece.count);
    positions_m.append_raw(piece.positions_m, piece.count);
    filled += piece.count;
  }
  SKEIN_ASSERT(filled == ticks, "the parts of a track cover the run");
  record.states[i] = std::move(states);
  record.controls[i] = std::move(controls);
  record.positions_m[i] = std::move(positions_m);
}

// Bytes one tick of agent i's three series takes.
std::size_t tick_bytes(const RunRecord& record, std::size_t i) {
  return sizeof(double) *
         static_cast<std::size_t>(record.states[i].dim() + record.controls[i].dim() + 3);
}

}  // namespace

void share_views(Transport& transport, const std::vector<int>& due_mine,
                 const std::vector<Eigen::Vector3d>& positions_now,
                 std::vector<ReceiverView>& views) {
  wire::Writer out;
  wire::Put put(out);
  for (const int i : due_mine) {
    put(i);
    transfer_view(put, views[static_cast<std::size_t>(i)]);
  }
  gather_from_others(transport, out, [&](wire::Reader& in) {
    const auto i = in.get<int>();
    ReceiverView view;
    view.here_m = positions_now[static_cast<std::size_t>(i)];
    wire::Get get(in);
    transfer_view(get, view);
    views[static_cast<std::size_t>(i)] = std::move(view);
  });
}

bool whole_everywhere(const Mailbox& box) { return box.plan || box.published_after_tick < 0; }

void send_needed_predictions(Transport& transport, const DueReceivers& r,
                             ArrivedPredictions& arrived) {
  const int me = transport.process();
  std::vector<wire::Writer> out(static_cast<std::size_t>(transport.process_count()));
  std::vector<std::set<std::pair<int, int>>> sent(out.size());
  for (const int i : r.due) {
    const auto to = static_cast<std::size_t>(r.owner[static_cast<std::size_t>(i)]);
    if (static_cast<int>(to) == me) continue;
    const Agent& receiver = r.agents[static_cast<std::size_t>(i)];
    const auto horizon = receiver.controller->prediction_horizon();
    if (!horizon) continue;
    const WindowClock clock = window_clock(*horizon, r.tick, r.base_period_s);
    for (const auto& [j, box] : r.heard_boxes[static_cast<std::size_t>(i)]) {
      if (whole_everywhere(*box)) continue;
      std::optional<WindowLayout> layout;
      if (r.views[static_cast<std::size_t>(i)].culls(*box, r.agents[static_cast<std::size_t>(j)],
                                                     receiver, clock, j, layout)) {
        continue;
      }
      if (!sent[to].insert({j, box->published_after_tick}).second) continue;
      wire::Put put(out[to]);
      put(j);
      put_box(put, *box);
    }
  }
  exchange_with_others(transport, out, [&](wire::Reader& in) {
    const auto j = in.get<int>();
    auto box = get_box(in, *r.agents[static_cast<std::size_t>(j)].dynamics);
    arrived[{j, box->published_after_tick}] = std::move(box);
  });
}

void share_decisions(Transport& transport, const std::vector<int>& due_mine,
                     std::vector<ControlDecision>& decisions, std::vector<char>& solved,
                     std::vector<std::shared_ptr<Mailbox>>& posted, int tick, bool safety_on) {
  wire::Writer out;
  wire::Put put(out);
  for (const int i : due_mine) {
    const ControlDecision& d = decisions[static_cast<std::size_t>(i)];
    put(i);
    put(solved[static_cast<std::size_t>(i)]);
    transfer_decision(put, d, safety_on);
    if (safety_on) {
      put(d.broadcast.mode);
    } else {
      transfer_stub(put, *posted[static_cast<std::size_t>(i)]);
    }
  }
  gather_from_others(transport, out, [&](wire::Reader& in) {
    const auto i = static_cast<std::size_t>(in.get<int>());
    solved[i] = in.get<char>();
    wire::Get get(in);
    ControlDecision d;
    transfer_decision(get, d, safety_on);
    if (safety_on) {
      get(d.broadcast.mode);
    } else {
      auto box = std::make_shared<Mailbox>();
      box->published_after_tick = tick;
      transfer_stub(get, *box);
      box->prediction.mode = box->mode;
      box->contents_elsewhere = true;
      posted[i] = std::move(box);
    }
    decisions[i] = std::move(d);
  });
}

void gather_decisions(Transport& transport, const std::vector<long long>& order, RunRecord& record,
                      std::size_t round_bytes) {
  // The records go in messages of about round_bytes, so that a long run of a large fleet
  // stays within what one exchange carries (MPI counts bytes in int) and the copies a
  // transport makes of a message stay small.
  std::vector<std::string> messages;
  if (transport.process() != 0) {
    wire::Writer message;
    wire::Put put(message);
    for (std::size_t k = 0; k < record.decisions.size(); ++k) {
      put(order[k]);
      transfer_record(put, record.decisions[k]);
      if (message.bytes().size() >= round_bytes || k + 1 == record.decisions.size()) {
        messages.push_back(std::move(message.bytes()));
        message.bytes().clear();
      }
    }
  }
  // Every process learns how many rounds the process with the most records needs, and
  // process 0 how many records come, so that its list grows once.
  std::size_t rounds = 0;
  std::size_t total = record.decisions.size();
  wire::Writer counts;
  counts.put(static_cast<std::uint64_t>(messages.size()));
  counts.put(static_cast<std::uint64_t>(record.decisions.size()));
  const auto all = transport.all_gather(counts.bytes());
  for (std::size_t p = 0; p < all.size(); ++p) {
    wire::Reader in(all[p]);
    rounds = std::max<std::size_t>(rounds, in.get<std::uint64_t>());
    if (p != static_cast<std::size_t>(transport.process())) total += in.get<std::uint64_t>();
  }
  std::vector<long long> places;
  if (transport.process() == 0) {
    places.reserve(total);
    places.assign(order.begin(), order.end());
    record.decisions.reserve(total);
  }
  for (std::size_t round = 0; round < rounds; ++round) {
    std::vector<wire::Writer> out(static_cast<std::size_t>(transport.process_count()));
    if (round < messages.size()) out[0].bytes() = std::move(messages[round]);
    exchange_with_others(transport, out, [&](wire::Reader& in) {
      wire::Get get(in);
      get(places.emplace_back());
      transfer_record(get, record.decisions.emplace_back());
    });
  }
  if (transport.process() != 0) {
    record.holds_whole_run = false;
    return;
  }
  order_decisions(record.decisions, places);
}

void gather_tracks(Transport& transport, const std::vector<std::vector<TickRun>>& runs,
                   RunRecord& record, std::size_t round_bytes) {
  const std::size_t n = record.states.size();
  const int ticks = record.tick_count();
  const bool gathers = transport.process() == 0;
  std::vector<std::vector<TrackPiece>> pieces;
  for (std::size_t first = 0; first < n;) {
    // This round's agents: [first, end), by the same rule everywhere.
    std::size_t end = first;
    std::size_t taken = 0;
    do {
      taken += tick_bytes(record, end) * static_cast<std::size_t>(ticks);
      ++end;
    } while (end < n &&
             taken + tick_bytes(record, end) * static_cast<std::size_t>(ticks) <= round_bytes);
    std::vector<wire::Writer> out(static_cast<std::size_t>(transport.process_count()));
    pieces.assign(end - first, {});
    for (std::size_t i = first; i < end; ++i) {
      int held = 0;  // ticks before this run in the tracks here
      for (const TickRun& run : runs[i]) {
        const TrackPiece piece{run.first, run.count, record.states[i].data_from(held),
                               record.controls[i].data_from(held),
                               record.positions_m[i].data_from(held)};
        held += run.count;
        if (gathers) {
          pieces[i - first].push_back(piece);
          continue;
        }
        wire::Writer& to = out[0];
        to.put(static_cast<int>(i));
        to.put(run.first);
        to.put(run.count);
        to.put_raw(piece.states, sizeof(double) * record.states[i].dim() * run.count);
        to.put_raw(piece.controls, sizeof(double) * record.controls[i].dim() * run.count);
        to.put_raw(piece.positions_m, sizeof(double) * 3 * run.count);
      }
    }
    if (!gathers) {
      // In the message: this process's part of these tracks goes, with its memory.
      for (std::size_t i = first; i < end; ++i) {
        record.states[i] = Track(record.states[i].dim());
        record.controls[i] = Track(record.controls[i].dim());
        record.positions_m[i] = PositionTrack();
      }
    }
    std::vector<std::string> outgoing;
    for (auto& w : out) outgoing.push_back(std::move(w.bytes()));
    const std::vector<std::string> messages = transport.all_to_all(outgoing);
    if (!gathers) {
      first = end;
      continue;
    }
    for (std::size_t p = 1; p < messages.size(); ++p) {
      wire::Reader in(messages[p]);
      while (!in.done()) {
        const auto i = static_cast<std::size_t>(in.get<int>());
        TrackPiece piece;
        piece.first = in.get<int>();
        piece.count = in.get<int>();
        piece.states = in.get_raw(sizeof(double) * record.states[i].dim() * piece.count);
        piece.controls = in.get_raw(sizeof(double) * record.controls[i].dim() * piece.count);
        piece.positions_m = in.get_raw(sizeof(double) * 3 * piece.count);
        pieces[i - first].push_back(piece);
      }
    }
    for (std::size_t i = first; i < end; ++i) {
      // An agent this process owned throughout (most, where few move) is whole here.
      if (record.states[i].size() != ticks) lay_end_to_end(pieces[i - first], i, record);
    }
    first = end;
  }
}

void share_refusals(Transport& transport, const std::vector<int>& due_mine,
                    std::vector<std::string>& refusals, std::vector<double>& shares) {
  wire::Writer out;
  for (const int i : due_mine) {
    out.put(i);
    out.put(refusals[static_cast<std::size_t>(i)]);
    out.put(shares[static_cast<std::size_t>(i)]);
  }
  gather_from_others(transport, out, [&](wire::Reader& in) {
    const auto i = in.get<int>();
    refusals[static_cast<std::size_t>(i)] = in.get_string();
    shares[static_cast<std::size_t>(i)] = in.get<double>();
  });
}

void move_controllers(Transport& transport, const std::vector<int>& from,
                      const std::vector<int>& to, std::vector<Agent>& agents, LocalAgents* local) {
  std::vector<wire::Writer> out(static_cast<std::size_t>(transport.process_count()));
  for (std::size_t i = 0; i < agents.size(); ++i) {
    if (from[i] != transport.process() || to[i] == from[i]) continue;
    wire::Writer state;
    agents[i].controller->save_state(state);
    wire::Writer& w = out[static_cast<std::size_t>(to[i])];
    w.put(static_cast<int>(i));
    w.put(state.bytes());
    if (!local) continue;
    wire::Put put(w);
    put(agents[i].state);
    put(local->held[i]);
    // Its broadcasts, which the owner holds whole, and the row of what it heard.
    const auto kept = local->board.kept(static_cast<int>(i));
    put(kept.size());
    for (const auto& box : kept) put_box(put, *box);
    const auto row = local->board.take_row(static_cast<int>(i));
    put(row.size());
    for (const auto& heard : row) {
      put(heard.sender);
      put_box(put, *heard.box);
    }
    for (const auto& held_there : local->halo.sent) put(held_there[i]);
    // This process keeps its broadcasts, as those of an agent in its halo.
    auto& here = local->halo.here;
    here.insert(std::lower_bound(here.begin(), here.end(), static_cast<int>(i)),
                static_cast<int>(i));
  }
  exchange_with_others(transport, out, [&](wire::Reader& in) {
    const auto i = in.get<int>();
    Agent& agent = agents[static_cast<std::size_t>(i)];
    const std::string bytes = in.get_string();
    wire::Reader state(bytes);
    agent.controller->restore_state(state);
    if (!state.done()) {
      throw Error("the controller '" + agent.controller->name() + "' of agent '" + agent.name +
                  "' read back less state than it saved (Controller::restore_state)");
    }
    if (!local) return;
    wire::Get get(in);
    get(agent.state);
    get(local->held[static_cast<std::size_t>(i)]);
    for (auto k = in.get<std::size_t>(); k > 0; --k)
      local->board.fill(i, get_box(in, *agent.dynamics));
    std::vector<MessageBoard::Heard> row(in.get<std::size_t>());
    for (auto& heard : row) {
      heard.sender = in.get<int>();
      heard.box = get_box(in, *agents[static_cast<std::size_t>(heard.sender)].dynamics);
    }
    local->board.set_row(i, std::move(row));
    auto& sent = local->halo.sent;
    for (std::size_t p = 0; p < sent.size(); ++p)
      sent[p][static_cast<std::size_t>(i)] = in.get<int>();
    sent[static_cast<std::size_t>(from[static_cast<std::size_t>(i)])][static_cast<std::size_t>(i)] =
        local->board.kept(i).back()->published_after_tick;
    auto& here = local->halo.here;
    const auto at = std::lower_bound(here.begin(), here.end(), i);
    if (at != here.end() && *at == i) here.erase(at);
  });
}

Halo::Halo(int agent_count, const std::vector<int>& owner, int process, int process_count)
    : sent(static_cast<std::size_t>(process_count),
           std::vector<int>(static_cast<std::size_t>(agent_count), -1)) {
  for (int j = 0; j < agent_count; ++j) {
    if (owner[static_cast<std::size_t>(j)] != process) here.push_back(j);
  }
}

namespace {

// The box around a process's agents: low above high where it has none.
struct Region {
  Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d high = -low;
  // Whether p lies within reach_m of the box. The margin keeps every agent the network
  // could carry to one inside it whatever the rounding of either distance.
  bool within(const Eigen::Vector3d& p, double reach_m) const {
    if ((low.array() > high.array()).any()) return false;
    const Eigen::Vector3d outside = (low - p).cwiseMax(p - high).cwiseMax(0.0);
    const double margin_m = reach_m * 1e-9 + 1e-9;
    return outside.norm() <= reach_m + margin_m;
  }
};

}  // namespace

void share_halo(Transport& transport, const std::vector<int>& owner, double reach_m,
                const std::vector<Eigen::Vector3d>& positions_m, std::vector<Agent>& agents,
                MessageBoard& board, Halo& halo) {
  const int me = transport.process();
  const int n = static_cast<int>(agents.size());
  Region mine;
  for (int j = 0; j < n; ++j) {
    if (owner[static_cast<std::size_t>(j)] != me) continue;
    mine.low = mine.low.cwiseMin(positions_m[static_cast<std::size_t>(j)]);
    mine.high = mine.high.cwiseMax(positions_m[static_cast<std::size_t>(j)]);
  }
  wire::Writer region;
  for (int a = 0; a < 3; ++a) region.put(mine.low[a]);
  for (int a = 0; a < 3; ++a) region.put(mine.high[a]);
  std::vector<Region> regions;
  for (const std::string& bytes : transport.all_gather(region.bytes())) {
    wire::Reader in(bytes);
    Region& r = regions.emplace_back();
    for (int a = 0; a < 3; ++a) r.low[a] = in.get<double>();
    for (int a = 0; a < 3; ++a) r.high[a] = in.get<double>();
  }
  std::vector<wire::Writer> out(regions.size());
  for (int j = 0; j < n; ++j) {
    if (owner[static_cast<std::size_t>(j)] != me) continue;
    std::vector<std::shared_ptr<const Mailbox>> kept;
    for (std::size_t p = 0; p < regions.size(); ++p) {
      if (static_cast<int>(p) == me) continue;
      int& held_after_tick = halo.sent[p][static_cast<std::size_t>(j)];
      if (!regions[p].within(positions_m[static_cast<std::size_t>(j)], reach_m)) {
        held_after_tick = Halo::nothing;
        continue;
      }
      if (kept.empty()) kept = board.kept(j);
      wire::Put put(out[p]);
      put(j);
      put(agents[static_cast<std::size_t>(j)].state);
      const auto first_new = std::find_if(kept.begin(), kept.end(), [&](const auto& box) {
        return box->published_after_tick > held_after_tick;
      });
      put(static_cast<std::size_t>(kept.end() - first_new));
      for (auto it = first_new; it != kept.end(); ++it) {
        SKEIN_ASSERT(*it, "an agent's owner holds its broadcasts whole");
        put_box(put, **it);
        held_after_tick = (*it)->published_after_tick;
      }
    }
  }
  std::vector<int> was_here = std::move(halo.here);
  halo.here.clear();
  exchange_with_others(transport, out, [&](wire::Reader& in) {
    const auto j = in.get<int>();
    Agent& agent = agents[static_cast<std::size_t>(j)];
    wire::Get get(in);
    get(agent.state);
    halo.here.push_back(j);
    for (auto k = in.get<std::size_t>(); k > 0; --k) {
      board.fill(j, get_box(in, *agent.dynamics));
      ++halo.broadcasts_received;
    }
  });
  std::sort(halo.here.begin(), halo.here.end());
  // An agent that left the halo cannot be heard here: its broadcasts go (what a receiver
  // here heard of them stays with it).
  std::vector<int> left;
  std::set_difference(was_here.begin(), was_here.end(), halo.here.begin(), halo.here.end(),
                      std::back_inserter(left));
  for (const int j : left) board.forget_contents(j);
}

void share_positions(Transport& transport, const std::vector<int>& owner,
                     std::vector<Eigen::Vector3d>& positions_m) {
  wire::Writer out;
  for (std::size_t j = 0; j < owner.size(); ++j) {
    if (owner[j] != transport.process()) continue;
    out.put(static_cast<int>(j));
    for (int a = 0; a < 3; ++a) out.put(positions_m[j][a]);
  }
  gather_from_others(transport, out, [&](wire::Reader& in) {
    auto& p = positions_m[static_cast<std::size_t>(in.get<int>())];
    for (int a = 0; a < 3; ++a) p[a] = in.get<double>();
  });
}

bool any_process(Transport& transport, bool mine) {
  const auto all = transport.all_gather(std::string(1, mine ? '1' : '0'));
  return std::any_of(all.begin(), all.end(), [](const std::string& flag) { return flag == "1"; });
}

void gather_heard(Transport& transport, const std::vector<int>& owner, const MessageBoard& board,
                  RunRecord& record) {
  const std::size_t n = owner.size();
  record.heard_ever.assign(n, {});
  std::vector<wire::Writer> out(static_cast<std::size_t>(transport.process_count()));
  for (std::size_t i = 0; i < n; ++i) {
    if (owner[i] != transport.process()) continue;
    auto& senders = record.heard_ever[i];
    senders = board.senders_heard(static_cast<int>(i));
    if (transport.process() == 0) continue;
    wire::Put put(out[0]);
    put(static_cast<int>(i));
    put(senders);
  }
  exchange_with_others(transport, out, [&](wire::Reader& in) {
    const auto i = static_cast<std::size_t>(in.get<int>());
    wire::Get get(in);
    get(record.heard_ever[i]);
  });
}

void share_tallies(Transport& transport, const RunRecord::ProcessShare& mine,
                   const std::vector<Agent>& agents, bool local, RunRecord& record) {
  wire::Writer out;
  // Where every rank stepped every agent itself, the same build on the same kind of
  // machine gives the same bits, and a rank whose arithmetic differs (another CPU or
  // libm) is caught here rather than writing a run that is not the one-process run. In a
  // local run each rank holds only its own agents' states.
  const std::uint64_t final_states_hash = local ? 0 : states_hash(agents);
  out.put(final_states_hash);
  out.put(record.predictions_delivered);
  out.put(record.predictions_culled);
  out.put(record.messages_delivered);
  out.put(record.messages_lost);
  out.put(mine.agents_at_end);
  out.put(mine.bytes_sent);
  out.put(mine.record_bytes_sent);
  out.put(mine.halo_predictions);
  const auto all = transport.all_gather(out.bytes());
  record.predictions_delivered = 0;
  record.predictions_culled = 0;
  if (local) {
    record.messages_delivered = 0;
    record.messages_lost = 0;
  }
  record.bytes_exchanged = 0;
  record.process_shares.clear();
  for (std::size_t p = 0; p < all.size(); ++p) {
    wire::Reader in(all[p]);
    if (in.get<std::uint64_t>() != final_states_hash) {
      throw Error("process " + std::to_string(p) + " of " + std::to_string(all.size()) +
                  " ended the run in other states than process " +
                  std::to_string(transport.process()) +
                  ": every process steps every agent here, so all must run the same build of "
                  "skein on the same kind of processor, with the same libraries");
    }
    record.predictions_delivered += in.get<long long>();
    record.predictions_culled += in.get<long long>();
    const auto delivered = in.get<long long>();
    const auto lost = in.get<long long>();
    if (local) {
      record.messages_delivered += delivered;
      record.messages_lost += lost;
    }
    RunRecord::ProcessShare& share = record.process_shares.emplace_back();
    share.agents_at_end = in.get<int>();
    share.bytes_sent = in.get<long long>();
    share.record_bytes_sent = in.get<long long>();
    share.halo_predictions = in.get<long long>();
    record.bytes_exchanged += share.bytes_sent;
  }
}

}  // namespace skein
