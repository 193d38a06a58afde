#include "skein/framework/loop/dmpc_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

// glibc's malloc_trim, where glibc's allocator is the process's: a sanitizer's or a
// preloaded allocator (jemalloc, tcmalloc) leaves glibc's arenas unused, and trimming
// them then reads memory that was never set up.
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#include <malloc.h>
extern "C" void* __libc_malloc(std::size_t size);
#define SKEIN_TRIM_GLIBC_HEAP 1
#endif

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "delivery.hpp"
#include "exchange.hpp"
#include "message_board.hpp"
#include "reach_index.hpp"
#include "record_builder.hpp"
#include "run_limits.hpp"
#include "skein/framework/error.hpp"
#include "skein/framework/random.hpp"
#include "spatial_partition.hpp"
#include "verified_plans.hpp"

namespace skein {

namespace {

// How many others each agent can hear at the start: everyone, or on a network with a
// reach those near it that the network carries.
std::vector<double> neighbours_at(const Network& network,
                                  const std::vector<Eigen::Vector3d>& positions_m) {
  const auto n = static_cast<double>(positions_m.size());
  std::vector<double> neighbours(positions_m.size(), n - 1.0);
  const auto reach_m = network.reach_m();
  if (!reach_m) return neighbours;
  ReachIndex index(*reach_m);
  index.rebuild(positions_m);
  std::vector<int> near;
  for (std::size_t i = 0; i < positions_m.size(); ++i) {
    near.clear();
    index.near(positions_m[i], near);
    const int receiver = static_cast<int>(i);
    neighbours[i] = static_cast<double>(std::count_if(near.begin(), near.end(), [&](int j) {
      return j != receiver &&
             network.delivers(j, receiver, positions_m[static_cast<std::size_t>(j)], positions_m[i]);
    }));
  }
  return neighbours;
}

// Hands the heap's freed pages back to the system, where glibc's allocator is in use.
void return_freed_memory() {
#ifdef SKEIN_TRIM_GLIBC_HEAP
  void* (*const in_use)(std::size_t) = &::malloc;
  if (in_use == &__libc_malloc) malloc_trim(0);
#endif
}

// What a process keeps of a run once its ticks are over: the record of its own agents,
// and what merging the processes' parts needs (DmpcLoop::run).
struct OwnPart {
  RecordBuilder record;
  bool local = false;                  // the run was local (DmpcLoop::Run)
  RunRecord::ProcessShare share;       // this process's, but for the bytes it sent
  long long bytes_before_records = 0;  // sent before the record's parts
};

}  // namespace

DmpcLoop::DmpcLoop(std::vector<Agent> agents, std::unique_ptr<Network> network,
                   LoopSettings settings)
    : agents_(std::move(agents)), network_(std::move(network)), settings_(settings) {
  if (!network_) network_ = std::make_unique<AllToAllNetwork>();
  tick_count_ = checked_tick_count(settings_);
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    Agent& agent = agents_[i];
    SKEIN_ASSERT(agent.id == static_cast<int>(i), "agent ids must be 0..n-1 in order");
    SKEIN_ASSERT(agent.dynamics && agent.controller, "agent needs dynamics and a controller");
    SKEIN_ASSERT(agent.state.size() == agent.dynamics->state_dim(), "agent state dimension");
    ticks_per_decision_.push_back(whole_ratio(agent.controller->period_s(), settings_.base_period_s,
                                              "controller period of agent '" + agent.name + "'"));
  }
  std::vector<Eigen::Vector3d> start_positions_m;
  start_positions_m.reserve(agents_.size());
  for (const Agent& agent : agents_)
    start_positions_m.push_back(agent.dynamics->position_m(agent.state));
  check_memory(agents_, neighbours_at(*network_, start_positions_m), ticks_per_decision_,
               tick_count_);
  transport_ = settings_.transport ? settings_.transport : std::make_shared<InProcessTransport>();
  owner_ = spatial_partition(start_positions_m, transport_->process_count());
  if (settings_.repartition_every_s < 0.0 || !std::isfinite(settings_.repartition_every_s)) {
    throw InputError("repartition_every_s must be >= 0 (0: never; got " +
                     number_text(settings_.repartition_every_s) + ")");
  }
  if (settings_.repartition_every_s > 0.0) {
    ticks_per_repartition_ =
        whole_ratio(settings_.repartition_every_s, settings_.base_period_s, "repartition_every_s");
  }
  if (settings_.safety.on()) {
    const FaultModel* faults = settings_.faults.get();
    VerifiedPlans::Delivery delivery;
    delivery.delay_rounds = faults ? faults->delay_steps() : 0;
    delivery.silence_means_stopped =
        network_->delivers_everything() &&
        (!faults || faults->settings().message_loss_probability == 0.0);
    verified_ = std::make_unique<VerifiedPlans>(agents_, settings_.safety, settings_.base_period_s,
                                                ticks_per_decision_, settings_.seed, delivery);
  }
}

DmpcLoop::~DmpcLoop() = default;
DmpcLoop::DmpcLoop(DmpcLoop&&) noexcept = default;
DmpcLoop& DmpcLoop::operator=(DmpcLoop&&) noexcept = default;

// One run: the board, the record and every per-tick list, and the phases of a tick.
// Each process decides, delivers to and records (decisions and tracks) only its own
// agents, and process 0 gathers the others' records at the end. How much of the others'
// agents a process follows depends on the network:
// - On a network with a reach and without the safety scheme (a local run), each
//   process steps and hears for its own agents alone. At each decision tick it learns
//   the states and broadcasts of the others' agents within the network's reach of its
//   own, its halo (share_halo), which is all that any receiver of its can hear; of
//   the rest it knows only when they published.
// - Otherwise every process follows every pair that can hear each other through the
//   network and the fault model (on a network with a reach, the pairs within it, found
//   through a ReachIndex) and steps every agent from the controls every process learns.
class DmpcLoop::Run {
 public:
  explicit Run(DmpcLoop& loop);

  // An agent that drops out decides and sends nothing from its time on; it flies its
  // committed plan (with the safety scheme) or holds its last control.
  void drop_outs(int tick);
  bool anyone_due(int tick) const;
  // With several processes, redo the partition from where the agents are now, every
  // repartition_every_s; an agent whose owner changes takes its controller's state
  // there (Controller::save_state). Every process computes the same partition.
  void repartition(int tick);
  // Deliver the previous broadcasts to every agent whose controller is due. With the
  // safety scheme on, every agent first broadcasts its committed plan, once a round.
  void hear(int tick);
  // Decide together, in parallel (Jacobi: each controller reads only last round's
  // broadcasts and touches only its own state); every process learns every decision.
  void decide(int tick);
  // The safety scheme: roll every proposal out to rest, then refuse those that break the
  // separation or the floor (safety.hpp).
  void verify(int tick);
  // Whether the proposal `sender` makes at `tick` reaches `receiver` at once: the round's
  // second message, which the network carries only within its reach and the fault model
  // may lose like any other (its draw apart from the broadcasts'); a late one arrives
  // after the round.
  bool proposal_heard(int sender, int receiver, int tick) const;
  // Adopt or keep each plan, and publish this round's broadcasts, only after everyone
  // decided; record the decisions.
  void adopt_and_publish(int tick);
  // A tick at which some controller ran an optimiser is a decision step, timed from the
  // start of `decide`; ticks of guidance laws alone (microseconds) would only dilute it.
  void time_decision_step(int tick, std::chrono::steady_clock::time_point decide_start);
  // At a decision step, the loop's own work is the rest of the tick from `tick_start`.
  void time_loop_work(std::chrono::steady_clock::time_point tick_start);
  // Record this tick (this process's agents), then advance every agent one base period
  // from the controls every process knows (with the safety scheme, by its committed
  // plan), so all hold the same states.
  void record_and_advance(int tick);
  // The messages' tallies and whom each receiver heard, then this process's part of the
  // record; in a local run process 0 learns here whom the others' receivers heard.
  OwnPart finish();

 private:
  bool mine(int agent) const { return loop_.owner_[static_cast<std::size_t>(agent)] == here_; }
  // Whether this process may have to send the broadcast's contents to another: it
  // computed them (its owner then; the sender may have moved since), and not every
  // process holds them.
  static bool sends(const Mailbox& box) { return !box.contents_elsewhere && !whole_everywhere(box); }
  // The position now of every agent this process knows the state of, into positions_now_.
  void locate();
  // Whether this process knows where agent j is now: everywhere, but in a local run
  // only its own agents and its halo.
  bool known(int j) const { return !local_ || known_[static_cast<std::size_t>(j)]; }
  void prepare_input(int i, int tick);
  void listen(int i, int tick);
  // The senders receiver i is asked about this tick, in id order, without itself: all,
  // or on a network with a reach those near it and those it heard before.
  void gather_senders(int i);
  void deliver(int i, int tick);
  // Cuts receiver i's windows of what deliver() planned, into its input.
  void hand_windows(int i, int tick);
  // Where each agent's input, view and decision are kept: in a run that follows every
  // agent, at its id (the exchanges read them so); in a local run only this process's
  // own agents have them, so that a process keeps no decision's room (about 480 B) for
  // each of the others'. Redone when agents move.
  void assign_slots();
  ControlInput& input_of(int i) { return inputs_[static_cast<std::size_t>(slot_[i])]; }
  ReceiverView& view_of(int i) { return views_[static_cast<std::size_t>(slot_[i])]; }
  ControlDecision& decision_of(int i) { return decisions_[static_cast<std::size_t>(slot_[i])]; }

  DmpcLoop& loop_;
  const int n_;
  const double base_;
  const FaultModel* faults_;
  VerifiedPlans* verified_;
  Transport& transport_;
  const bool shared_;
  const bool local_;  // shared, on a network with a reach, without the safety scheme
  const int here_;
  RecordBuilder record_;
  MessageBoard board_;
  std::vector<Eigen::VectorXd> held_;
  std::vector<int> modes_;  // each agent's last broadcast mode
  std::vector<char> dropped_;
  tbb::task_arena arena_;
  // This tick's: every agent deciding, in id order, and those this process decides.
  std::vector<int> due_;
  std::vector<int> due_mine_;
  // Per agent: where its input, view and decision of this tick are kept (assign_slots),
  // or -1.
  std::vector<int> slot_;
  std::vector<ControlInput> inputs_;
  std::vector<ReceiverView> views_;
  std::vector<ControlDecision> decisions_;
  std::vector<char> solved_;  // per due agent: whether an optimiser ran at this decision
  std::vector<std::shared_ptr<Mailbox>> posted_;  // this tick's broadcasts
  std::vector<Eigen::Vector3d> positions_now_;
  std::optional<ReachIndex> reach_;  // on a network with a reach
  std::optional<Halo> halo_;         // in a local run
  std::vector<char> known_;          // in a local run: known(j)
  bool solved_anywhere_ = false;     // in a local run, at this decision: by some process
  std::vector<int> senders_;         // gather_senders' answer, for one receiver at a time
  // What each due agent heard: for this process's agents every sender; for the others'
  // only the broadcasts this process may have to send (sends()). In one process a
  // receiver's list is used at once, so one list serves all.
  HeardBoxes heard_boxes_;
  ArrivedPredictions arrived_;  // kept until the decisions that read them are made
  // One prediction a receiver is handed this tick, as deliver() planned it: the sender,
  // the broadcast (its contents here) and the window's layout where culling worked it
  // out, or the window itself where cutting it steps the sender's dynamics (a
  // prediction too short, extended). The others' windows are cut in decide(), in the
  // receiver's own task, and dropped once it has decided, so that a tick holds the
  // windows of the receivers being decided rather than every receiver's at once.
  struct Delivery {
    int sender = 0;
    const Mailbox* box = nullptr;
    std::optional<WindowLayout> layout;
    int extended = -1;  // index into extended_, or -1
  };
  std::vector<Delivery> deliveries_;                  // this tick's, receiver by receiver
  std::vector<std::pair<int, int>> delivery_ranges_;  // [receiver]: first and end
  std::vector<NeighbourPrediction> extended_;
  long long halo_predictions_ = 0;  // predictions sent here by the others, over the run
  Eigen::VectorXd next_;
  std::optional<double> step_wall_s_;  // this tick's decision step, if it was one
};

DmpcLoop::Run::Run(DmpcLoop& loop)
    : loop_(loop),
      n_(static_cast<int>(loop.agents_.size())),
      base_(loop.settings_.base_period_s),
      faults_(loop.settings_.faults.get()),
      verified_(loop.verified_.get()),
      transport_(*loop.transport_),
      shared_(loop.transport_->process_count() > 1),
      local_(shared_ && loop.network_->reach_m() && !loop.verified_),
      here_(loop.transport_->process()),
      record_(loop.agents_, loop.tick_count_, loop.ticks_per_decision_,
              loop.transport_->process_count(), loop.owner_, here_),
      board_(n_, faults_),
      held_(n_),
      modes_(n_, 0),
      dropped_(n_, 0),
      arena_(loop.settings_.threads > 0 ? loop.settings_.threads
                                        : tbb::this_task_arena::max_concurrency()),
      slot_(n_),
      solved_(n_, 0),
      posted_(n_),
      positions_now_(n_),
      heard_boxes_(shared_ ? n_ : 1),
      delivery_ranges_(n_) {
  if (const auto reach_m = loop.network_->reach_m()) reach_.emplace(*reach_m);
  if (local_) {
    halo_.emplace(n_, loop.owner_, here_, transport_.process_count());
    known_.assign(static_cast<std::size_t>(n_), 1);
  }
  assign_slots();
  for (const Agent& agent : loop.agents_) {
    // Every process computes every initial broadcast (from the start states it shares),
    // so these are whole everywhere.
    auto box = std::make_shared<Mailbox>(
        post(*agent.dynamics, agent.controller->initial_broadcast(agent.state, 0.0)));
    modes_[agent.id] = box->mode;
    if (verified_) box->plan = verified_->committed(agent.id);
    board_.publish(agent.id, std::move(box));
    held_[agent.id] = agent.dynamics->neutral_control();
  }
}

void DmpcLoop::Run::locate() {
  for (int j = 0; j < n_; ++j) {
    if (known(j)) positions_now_[j] = loop_.agents_[j].dynamics->position_m(loop_.agents_[j].state);
  }
}

void DmpcLoop::Run::repartition(int tick) {
  const int every = loop_.ticks_per_repartition_;
  if (!shared_ || every == 0 || tick == 0 || tick % every != 0 || tick == loop_.tick_count_) return;
  locate();
  if (local_) share_positions(transport_, loop_.owner_, positions_now_);
  std::vector<int> owner = spatial_partition(positions_now_, transport_.process_count());
  long long moved = 0;
  for (int i = 0; i < n_; ++i) {
    int& to = owner[static_cast<std::size_t>(i)];
    if (!loop_.agents_[i].controller->migrates()) to = loop_.owner_[static_cast<std::size_t>(i)];
    if (to != loop_.owner_[static_cast<std::size_t>(i)]) ++moved;
  }
  // Every process knows every move, so all skip the exchange alike when none is due.
  if (moved == 0) return;
  std::optional<LocalAgents> books;
  if (local_) books.emplace(LocalAgents{board_, held_, *halo_});
  move_controllers(transport_, loop_.owner_, owner, loop_.agents_, books ? &*books : nullptr);
  loop_.owner_ = std::move(owner);
  if (local_) assign_slots();
  record_.record().agents_moved += moved;
}

void DmpcLoop::Run::assign_slots() {
  int count = 0;
  for (int i = 0; i < n_; ++i) slot_[i] = !local_ || mine(i) ? count++ : -1;
  inputs_.resize(static_cast<std::size_t>(count));
  views_.resize(static_cast<std::size_t>(count));
  decisions_.resize(static_cast<std::size_t>(count));
}

void DmpcLoop::Run::drop_outs(int tick) {
  const double time_s = tick * base_;
  for (int i = 0; faults_ && i < n_; ++i) {
    if (!dropped_[i] && faults_->dropped(i, time_s)) {
      dropped_[i] = 1;
      if (mine(i)) record_.dropout(loop_.agents_[i], tick, time_s, faults_->leader() == i);
    }
  }
}

bool DmpcLoop::Run::anyone_due(int tick) const {
  return tick != loop_.tick_count_ &&
         std::any_of(loop_.ticks_per_decision_.begin(), loop_.ticks_per_decision_.end(),
                     [&](int every) { return tick % every == 0; });
}

void DmpcLoop::Run::hear(int tick) {
  if (verified_ && tick > 0) verified_->publish(board_, dropped_, modes_, tick);
  due_.clear();
  due_mine_.clear();
  arrived_.clear();
  deliveries_.clear();
  extended_.clear();
  if (local_) {
    // Its own agents' positions, for the others' halos; then where its halo is.
    for (int j = 0; j < n_; ++j) known_[static_cast<std::size_t>(j)] = mine(j) ? 1 : 0;
    locate();
    share_halo(transport_, loop_.owner_, *loop_.network_->reach_m(), positions_now_, loop_.agents_,
               board_, *halo_);
    for (const int j : halo_->here) {
      known_[static_cast<std::size_t>(j)] = 1;
      positions_now_[j] = loop_.agents_[j].dynamics->position_m(loop_.agents_[j].state);
    }
  } else {
    locate();
  }
  if (reach_) reach_->rebuild(positions_now_, local_ ? &known_ : nullptr);
  for (int i = 0; i < n_; ++i) {
    if (tick % loop_.ticks_per_decision_[i] != 0 || dropped_[i]) continue;
    prepare_input(i, tick);
    if (!local_ || mine(i)) listen(i, tick);
  }
  if (shared_ && !local_ && !due_.empty()) {
    // Each process learns what the others' receivers can feel, then sends them the
    // predictions of its own agents they need and do not hold (transport.hpp).
    share_views(transport_, due_mine_, positions_now_, views_);
    send_needed_predictions(transport_,
                            {due_, loop_.owner_, heard_boxes_, views_, loop_.agents_, tick, base_},
                            arrived_);
    halo_predictions_ += static_cast<long long>(arrived_.size());
    for (const int i : due_mine_) {
      if (loop_.agents_[i].controller->prediction_horizon()) deliver(i, tick);
    }
  }
}

void DmpcLoop::Run::prepare_input(int i, int tick) {
  due_.push_back(i);
  delivery_ranges_[i] = {0, 0};
  if (slot_[i] < 0) return;  // another process's agent, in a local run
  ControlInput& input = input_of(i);
  input.agent_id = i;
  input.step = tick / loop_.ticks_per_decision_[i];
  input.time_s = tick * base_;
  input.solver_fails = faults_ && faults_->solver_fails(i, input.step);
  if (mine(i)) {
    due_mine_.push_back(i);
    input.state = loop_.agents_[i].state;
    input.seed = derive_seed(loop_.settings_.seed, static_cast<std::uint64_t>(i),
                             static_cast<std::uint64_t>(input.step));
  }
  input.neighbours.clear();
  input.heard.clear();
}

// What receiver i hears this tick from every sender, through the network and the fault
// model. Its own process keeps every broadcast it heard; another keeps only those whose
// contents it holds, which it may have to send.
void DmpcLoop::Run::listen(int i, int tick) {
  auto& boxes = heard_boxes_[shared_ ? i : 0];
  boxes.clear();
  const Agent& agent = loop_.agents_[i];
  const auto horizon = agent.controller->prediction_horizon();
  if (!horizon) return;
  const bool own = mine(i);
  ControlInput& input = input_of(i);
  const int period = loop_.ticks_per_decision_[i];
  const Eigen::Vector3d here = positions_now_[i];
  gather_senders(i);
  for (const int j : senders_) {
    // One this process does not know the state of is beyond the network's reach.
    const bool carried = known(j) && loop_.network_->delivers(j, i, positions_now_[j], here);
    const Mailbox* box = board_.hear(i, j, tick, period, carried);
    if (!box) continue;
    if (own) input.heard.push_back({j, box->mode, age_of(*box, tick, period, base_)});
    if (own || sends(*box)) boxes.emplace_back(j, box);
  }
  if (reach_) board_.out_of_reach(i, tick, period, senders_);
  if (!own) return;
  view_of(i) = receiver_view(agent, *horizon, input, here, loop_.settings_.neighbour_culling);
  if (!shared_ || local_) deliver(i, tick);
}

void DmpcLoop::Run::gather_senders(int i) {
  senders_.clear();
  if (!reach_) {
    for (int j = 0; j < n_; ++j) {
      if (j != i) senders_.push_back(j);
    }
    return;
  }
  // Those it heard before stay asked, however far they are: it keeps hearing their
  // last broadcast (which grows older) and would hear their next where it gets through.
  reach_->near(positions_now_[i], senders_);
  for (const auto& heard : board_.heard_by(i)) senders_.push_back(heard.sender);
  std::sort(senders_.begin(), senders_.end());
  senders_.erase(std::unique(senders_.begin(), senders_.end()), senders_.end());
  senders_.erase(std::remove(senders_.begin(), senders_.end(), i), senders_.end());
}

// Plans what receiver i (this process's) is handed of the predictions it heard and
// needs. Neighbour culling (neighbour_interest.hpp) leaves out those no plan of it can
// feel; the costs are exactly what they would be with them. Every layout is worked out
// here, in receiver order, so that a bad one fails the run with the same error
// whatever the threads.
void DmpcLoop::Run::deliver(int i, int tick) {
  const Agent& agent = loop_.agents_[i];
  const auto horizon = agent.controller->prediction_horizon();
  const WindowClock clock = window_clock(*horizon, tick, base_);
  RunRecord& record = record_.record();
  const auto first = static_cast<int>(deliveries_.size());
  for (const auto& [j, heard] : heard_boxes_[shared_ ? i : 0]) {
    std::optional<WindowLayout> layout;
    if (view_of(i).culls(*heard, loop_.agents_[j], agent, clock, j, layout)) {
      ++record.predictions_culled;
      continue;
    }
    const Mailbox* box = heard;
    if (box->contents_elsewhere) {
      const auto found = arrived_.find({j, box->published_after_tick});
      SKEIN_ASSERT(found != arrived_.end(), "a needed prediction was not sent");
      box = found->second.get();
    }
    Delivery& delivery = deliveries_.emplace_back(Delivery{j, box, layout});
    if (box->plan) continue;
    if (!delivery.layout) delivery.layout = window_layout(*box, loop_.agents_[j], agent, clock);
    if (delivery.layout->needed > box->prediction.count()) {
      delivery.extended = static_cast<int>(extended_.size());
      extended_.push_back(heard_window(*box, loop_.agents_[j], agent, clock, delivery.layout));
    }
  }
  delivery_ranges_[i] = {first, static_cast<int>(deliveries_.size())};
  record.predictions_delivered += delivery_ranges_[i].second - first;
}

void DmpcLoop::Run::hand_windows(int i, int tick) {
  const auto [first, end] = delivery_ranges_[i];
  if (first == end) return;
  const Agent& agent = loop_.agents_[i];
  const auto horizon = agent.controller->prediction_horizon();  // the clock refers to it
  const WindowClock clock = window_clock(*horizon, tick, base_);
  auto& neighbours = input_of(i).neighbours;
  neighbours.reserve(static_cast<std::size_t>(end - first));
  for (int k = first; k < end; ++k) {
    Delivery& d = deliveries_[static_cast<std::size_t>(k)];
    if (d.extended >= 0) {
      neighbours.push_back(std::move(extended_[static_cast<std::size_t>(d.extended)]));
    } else {
      neighbours.push_back(heard_window(*d.box, loop_.agents_[d.sender], agent, clock, d.layout));
    }
  }
}

void DmpcLoop::Run::decide(int tick) {
  arena_.execute([&] {
    tbb::parallel_for(std::size_t{0}, due_mine_.size(), [&](std::size_t slot) {
      const int i = due_mine_[slot];
      const Agent& agent = loop_.agents_[i];
      hand_windows(i, tick);
      ControlDecision& decision = decision_of(i);
      decision = agent.controller->decide(input_of(i));
      // Its windows are read by nothing else: they go, with their memory.
      std::vector<NeighbourPrediction>().swap(input_of(i).neighbours);
      decision.solve = recorded_solve(std::move(decision.solve));
      solved_[i] = decision.solve.has_value() ? 1 : 0;
      if (!verified_) {
        posted_[i] =
            std::make_shared<Mailbox>(post(*agent.dynamics, std::move(decision.broadcast)));
        posted_[i]->published_after_tick = tick;
      }
    });
  });
  // In a local run, every process learns only whether some optimiser ran, to time the
  // step alike. Otherwise every process learns every decision's control each agent
  // flies, and its proposal (with the safety scheme) or what culling reads of its
  // broadcast. The record stays here.
  if (local_ && !due_.empty()) {
    solved_anywhere_ = any_process(transport_, std::any_of(due_mine_.begin(), due_mine_.end(),
                                                           [&](int i) { return solved_[i]; }));
  } else if (shared_ && !due_.empty()) {
    share_decisions(transport_, due_mine_, decisions_, solved_, posted_, tick,
                    verified_ != nullptr);
  }
}

// Every process rolls out every proposal (they are the committed plans all of them check
// against) and checks its own agents'; each check reads only this round's plans, so the
// agents are checked in parallel.
void DmpcLoop::Run::verify(int tick) {
  if (!verified_) return;
  arena_.execute([&] {
    tbb::parallel_for(std::size_t{0}, due_.size(), [&](std::size_t slot) {
      const int i = due_[slot];
      verified_->roll_out(i, loop_.agents_[i], decision_of(i).proposal, tick);
    });
    tbb::parallel_for(std::size_t{0}, due_mine_.size(), [&](std::size_t slot) {
      const int i = due_mine_[slot];
      verified_->check(i, board_, tick, loop_.agents_,
                       [&](int j) { return proposal_heard(j, i, tick); });
    });
  });
  if (shared_ && !due_.empty()) {
    share_refusals(transport_, due_mine_, verified_->refusals(), verified_->shares());
  }
}

bool DmpcLoop::Run::proposal_heard(int sender, int receiver, int tick) const {
  if (faults_ && (faults_->delay_steps() > 0 || faults_->lost(sender, receiver, 2LL * tick + 1))) {
    return false;
  }
  return loop_.network_->delivers(sender, receiver, positions_now_[sender],
                                  positions_now_[receiver]);
}

void DmpcLoop::Run::time_decision_step(int tick,
                                       std::chrono::steady_clock::time_point decide_start) {
  const bool solved =
      local_ ? solved_anywhere_
             : std::any_of(due_.begin(), due_.end(), [&](int i) { return solved_[i]; });
  if (!solved) return;
  step_wall_s_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - decide_start).count();
  record_.decision_step(tick * base_, *step_wall_s_);
}

void DmpcLoop::Run::time_loop_work(std::chrono::steady_clock::time_point tick_start) {
  if (!step_wall_s_) return;
  const double tick_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - tick_start).count();
  record_.loop_work(std::max(0.0, tick_s - *step_wall_s_));
  step_wall_s_.reset();
}

void DmpcLoop::Run::adopt_and_publish(int tick) {
  for (const int i : due_) {
    if (local_ && !mine(i)) {
      board_.publish_unseen(i, tick);  // its contents reach the halos that need them
      continue;
    }
    ControlDecision& decision = decision_of(i);
    Agent& agent = loop_.agents_[i];
    bool refused = false;
    if (verified_) {
      modes_[i] = decision.broadcast.mode;
      using Adoption = VerifiedPlans::Adoption;
      const Adoption adopted = verified_->adopt(i, agent, tick);
      if (adopted != Adoption::whole) {
        // Kept, or a part adopted: the committed plan flies on, and the controller
        // warm-starts from it.
        if (mine(i)) {
          const auto horizon = agent.controller->prediction_horizon();
          agent.controller->proposal_refused(
              agent.state, verified_->plan_from(i, tick, horizon->steps), tick * base_);
        }
        if (decision.proposal && adopted == Adoption::part) {
          if (mine(i)) {
            decision.events.push_back("safety_partial: adopted " +
                                      number_text(100.0 * verified_->shares()[i]) +
                                      " % of the way to a proposal that " + verified_->refusal(i));
          }
        } else if (decision.proposal) {
          refused = true;
          if (mine(i)) decision.events.push_back("safety_fallback: " + verified_->refusal(i));
        }
      }
    } else {
      held_[i] = decision.control;
      board_.publish(i, std::move(posted_[i]));
    }
    if (!mine(i)) continue;
    const auto heard = static_cast<int>(board_.heard_by(i).size());
    record_.decision(agent, tick, input_of(i), std::move(decision), refused, heard);
  }
}

void DmpcLoop::Run::record_and_advance(int tick) {
  const double time_s = tick * base_;
  const bool last = tick == loop_.tick_count_;
  record_.tick(time_s);
  for (int i = 0; i < n_; ++i) {
    Agent& agent = loop_.agents_[i];
    if (verified_) held_[i] = verified_->control_at(i, agent, tick);
    if (!shared_ || mine(i)) record_.sample(agent, held_[i]);
    if (last || (local_ && !mine(i))) continue;
    next_.resize(agent.state.size());
    agent.dynamics->step(agent.state, held_[i], base_, next_);
    // A state that overflowed would make every later cost, metric and file nonsense;
    // the run stops here instead of finishing as if it had worked.
    if (!next_.allFinite()) {
      throw Error("agent '" + agent.name +
                  "' reached a state that is not finite at t = " + number_text(time_s + base_) +
                  " s; the problem's scale overflows double precision");
    }
    agent.state = next_;
  }
}

OwnPart DmpcLoop::Run::finish() {
  RunRecord& record = record_.record();
  if (!local_) {
    // Every process followed every receiver's hearing, so each knows who heard whom.
    record.heard_ever.resize(static_cast<std::size_t>(n_));
    for (int i = 0; i < n_; ++i) record.heard_ever[i] = board_.senders_heard(i);
  }
  record.messages_delivered = board_.delivered();
  record.messages_lost = board_.lost();
  RunRecord::ProcessShare mine;
  long long before_records = 0;
  if (shared_) {
    mine.agents_at_end =
        static_cast<int>(std::count(loop_.owner_.begin(), loop_.owner_.end(), here_));
    mine.halo_predictions = local_ ? halo_->broadcasts_received : halo_predictions_;
    before_records = transport_.bytes_sent();
    // In a local run each process followed its own receivers' hearing.
    if (local_) gather_heard(transport_, loop_.owner_, board_, record);
  }
  return {std::move(record_), local_, mine, before_records};
}

namespace {

// Process 0 gathers the others' parts of the record into the whole (the others keep
// theirs), and every process learns the tallies and each one's share.
RunRecord merge_parts(Transport& transport, const std::vector<Agent>& agents, OwnPart part) {
  RunRecord& record = part.record.record();
  if (transport.process_count() == 1) return std::move(record);
  gather_tracks(transport, part.record.tick_runs(), record);
  gather_decisions(transport, part.record.decision_order(), record);
  part.share.bytes_sent = transport.bytes_sent();
  part.share.record_bytes_sent = part.share.bytes_sent - part.bytes_before_records;
  share_tallies(transport, part.share, agents, part.local, record);
  return std::move(record);
}

}  // namespace

RunRecord DmpcLoop::run(LoopObserver* observer) {
  if (has_run_) throw Error("DmpcLoop::run was already called; build a new loop for another run");
  has_run_ = true;
  const auto wall_start = std::chrono::steady_clock::now();
  std::optional<OwnPart> part;
  {
    Run run(*this);
    for (int tick = 0; tick <= tick_count_; ++tick) {
      const auto tick_start = std::chrono::steady_clock::now();
      run.repartition(tick);
      run.drop_outs(tick);
      if (run.anyone_due(tick)) {
        run.hear(tick);
        const auto decide_start = std::chrono::steady_clock::now();
        run.decide(tick);
        run.verify(tick);
        run.time_decision_step(tick, decide_start);
        run.adopt_and_publish(tick);
      }
      run.record_and_advance(tick);
      run.time_loop_work(tick_start);
      if (observer) observer->on_tick(tick, tick_count_, tick * settings_.base_period_s);
    }
    part.emplace(run.finish());
  }
  // The run's boards, broadcasts and scratch are gone, and without keep_controllers the
  // controllers go too, before process 0 gathers the whole record into their room.
  if (!settings_.keep_controllers) {
    for (Agent& agent : agents_) agent.controller.reset();
  }
  // glibc keeps what was freed for reuse, spread over the heap in small pieces; the
  // record's larger blocks would take fresh pages beside it.
  if (transport_->process_count() > 1) return_freed_memory();
  RunRecord record = merge_parts(*transport_, agents_, std::move(*part));
  record.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return record;
}

}  // namespace skein
