#pragma once
// The exchanges of a run shared by several processes (transport.hpp). Internal to the
// DMPC loop. Each is collective: every process calls it at the same point of the same
// tick. Each record's fields are listed once, in a codec (wire.hpp) that serves both
// the process that puts them and the processes that get them.
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "delivery.hpp"
#include "message_board.hpp"
#include "record_builder.hpp"
#include "skein/framework/loop/agent.hpp"
#include "skein/framework/loop/run_record.hpp"
#include "skein/framework/loop/transport.hpp"

namespace skein {

// What each due receiver heard, as (sender, box).
using HeardBoxes = std::vector<std::vector<std::pair<int, const Mailbox*>>>;
// Predictions sent to this process for its receivers, by (sender, the tick it was
// published after).
using ArrivedPredictions = std::map<std::pair<int, int>, std::shared_ptr<const Mailbox>>;

// Every process learns what the others' due receivers can feel.
void share_views(Transport& transport, const std::vector<int>& due_mine,
                 const std::vector<Eigen::Vector3d>& positions_now,
                 std::vector<ReceiverView>& views);

// Whether every process holds this broadcast whole: the initial broadcasts (every
// process computes them) and committed plans (every process keeps all of them).
bool whole_everywhere(const Mailbox& box);

// What the due receivers of this tick need to lay out their windows.
struct DueReceivers {
  const std::vector<int>& due;
  const std::vector<int>& owner;  // per agent: the process that decides it
  const HeardBoxes& heard_boxes;
  const std::vector<ReceiverView>& views;
  const std::vector<Agent>& agents;
  int tick = 0;
  double base_period_s = 0.0;
};

// Sends each other process the predictions whose contents this process holds (those
// decided here, by the sender's owner at the time) that its due receivers heard and need
// (culling leaves out the rest), each once; fills `arrived` with those sent here.
void send_needed_predictions(Transport& transport, const DueReceivers& receivers,
                             ArrivedPredictions& arrived);

// Every process learns what it steps and checks by of every decision of this tick: the
// control, whether an optimiser ran (`solved`, per agent), with the safety scheme the
// proposal, and without it what culling reads of the new broadcast; a broadcast decided
// elsewhere is kept here as that alone. The decision's record (the solver's answer and
// statistics, the events) stays with the process that decided it, until
// gather_decisions.
void share_decisions(Transport& transport, const std::vector<int>& due_mine,
                     std::vector<ControlDecision>& decisions, std::vector<char>& solved,
                     std::vector<std::shared_ptr<Mailbox>>& posted, int tick, bool safety_on);

// What the end of a shared run sends process 0 in one exchange, at most (or one agent's
// samples, if they are more; a decision's record, which is far less): the messages in
// flight, which a transport may copy again, then add little to a process's peak, and a
// round of 8 MiB is a few milliseconds of exchange (10 000 vehicles over a minute take
// about 70 rounds of samples).
inline constexpr std::size_t gather_round_bytes = std::size_t{8} << 20;

// At the end, process 0 gathers the decisions and dropouts the others recorded (each its
// own agents', with their places in the record's order: RecordBuilder::decision_order)
// and merges them with its own into the order one process records; the others keep
// their own and say so (RunRecord::holds_whole_run). In rounds of about `round_bytes`.
void gather_decisions(Transport& transport, const std::vector<long long>& order, RunRecord& record,
                      std::size_t round_bytes = gather_round_bytes);

// At the end, process 0 gathers the tracks the others sampled (each its own agents', at
// the ticks `runs` lists: RecordBuilder::tick_runs) and lays each agent's parts end to
// end into its whole track; the others' tracks are left empty. The agents go in rounds
// of at most `round_bytes` of samples.
void gather_tracks(Transport& transport, const std::vector<std::vector<TickRun>>& runs,
                   RunRecord& record, std::size_t round_bytes = gather_round_bytes);

// Every process learns why each of the others' proposals was refused (empty: adopted),
// and the share of it that passed the check (VerifiedPlans::shares).
void share_refusals(Transport& transport, const std::vector<int>& due_mine,
                    std::vector<std::string>& refusals, std::vector<double>& shares);

// A local run (dmpc_loop.cpp): on a network with a reach, each process steps and hears
// for its own agents alone, and keeps of the others' only those within the network's
// reach of its own (its halo).
//
// What a process tells the others of its agents at each decision tick, and knows of
// theirs.
struct Halo {
  static constexpr int nothing = -2;  // no broadcast of the agent held there
  // [process][agent], for this process's agents: the publication time of the newest of
  // its broadcasts that process holds, or `nothing` (out of its halo at the last
  // exchange).
  std::vector<std::vector<int>> sent;
  std::vector<int> here;              // the others' agents in this process's halo, in id order
  long long broadcasts_received = 0;  // over the run
  // At the start every process holds every initial broadcast (it computed them), and
  // every other agent counts as in its halo until the first exchange says otherwise.
  Halo(int agent_count, const std::vector<int>& owner, int process, int process_count);
};

// Each process sends every other the states of its agents within `reach_m` of that
// process's agents (the box around them), with the broadcasts of theirs it does not
// hold yet; each learns its halo's states (into `agents`) and broadcasts (into the
// board), and forgets the broadcasts of agents that left it.
void share_halo(Transport& transport, const std::vector<int>& owner, double reach_m,
                const std::vector<Eigen::Vector3d>& positions_m, std::vector<Agent>& agents,
                MessageBoard& board, Halo& halo);

// Every process learns where every agent is, from its owner (to redo the partition).
void share_positions(Transport& transport, const std::vector<int>& owner,
                     std::vector<Eigen::Vector3d>& positions_m);

// Whether some process's flag is set.
bool any_process(Transport& transport, bool mine);

// What a moving agent takes along in a local run besides its controller's state: its
// state, the control it holds, its broadcasts and what it heard as a receiver.
// What each process holds of its broadcasts goes with it too (Halo::sent), so the new
// owner sends each only what it lacks; the old owner holds them all, as a halo agent.
struct LocalAgents {
  MessageBoard& board;
  std::vector<Eigen::VectorXd>& held;
  Halo& halo;
};

// Agents whose owner changes from `from` to `to` (per agent: the process) move: each
// old owner sends its controllers' state (Controller::save_state), and each new owner
// reads it into its own copy of the controller. In a local run (`local`), the rest of
// the agent goes too.
void move_controllers(Transport& transport, const std::vector<int>& from,
                      const std::vector<int>& to, std::vector<Agent>& agents,
                      LocalAgents* local = nullptr);

// In a local run, process 0 learns whom each receiver heard (RunRecord::heard_ever)
// from the process that owns it at the end.
void gather_heard(Transport& transport, const std::vector<int>& owner, const MessageBoard& board,
                  RunRecord& record);

// At the end, the tallies each process kept for its own receivers, summed, and each
// process's share (`mine`: this one's). Where every process stepped every agent
// (`local` false) it throws Error if another ended with its agents in other states; in
// a local run the messages delivered and lost are summed too.
void share_tallies(Transport& transport, const RunRecord::ProcessShare& mine,
                   const std::vector<Agent>& agents, bool local, RunRecord& record);

}  // namespace skein
