#pragma once
// RunRecord: everything a run produced, in memory; the Recorder writes it to a run
// directory and plugins compute their metrics from it.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "skein/framework/optimization/solver.hpp"
#include "skein/framework/loop/track.hpp"

namespace skein {

using NameList = std::shared_ptr<const std::vector<std::string>>;

// A NameList, for a record built by hand (a test of a plugin's metrics).
inline NameList name_list(std::vector<std::string> names) {
  return std::make_shared<const std::vector<std::string>>(std::move(names));
}

struct AgentRecordInfo {
  int id = -1;
  std::string name;
  std::string role;
  // Shared by every agent whose dynamics name them alike: one list, not one a vehicle
  // (33 MB at 100 000 fixed wings).
  NameList state_names;
  NameList control_names;
};

// One controller decision of one agent.
struct DecisionRecord {
  int step = 0;  // the agent's controller step
  double time_s = 0.0;
  int agent_id = -1;
  std::string controller;
  // Present when an optimiser ran: its answer and statistics, without the per-iteration
  // log and the final population (see recorded_solve).
  std::optional<SolveResult> solve;
  bool fell_back = false;            // the optimiser failed; the shifted previous plan ran
  // The safety scheme refused the proposal (safety.hpp): the committed plan flew on, and
  // `events` has a "safety_fallback: ..." entry saying why.
  bool refused = false;
  // The fault model failed this solve on purpose; not counted against the solver.
  bool injected_failure = false;
  std::vector<std::string> events;   // the controller's, at this decision
  // The senders whose broadcasts it held at this decision (ControlInput::heard): on a
  // network with a reach, its neighbours past and present.
  int neighbours_heard = 0;
};

// What a DecisionRecord keeps of a solve: everything but `best_cost_log` and
// `final_population`, which nothing reads from a record (the run files, metrics and
// reports use the statistics) and which would be most of it: a few hundred doubles per
// solve for the log and population-size times more for the population, 120 solves per
// agent in a minute. A reader that needs them sees each solve whole through
// MpcController::observe_problems.
std::optional<SolveResult> recorded_solve(std::optional<SolveResult> solve);

struct RunRecord {
  std::vector<AgentRecordInfo> agents;
  std::vector<double> times_s;                            // one per recorded tick
  std::vector<Track> states;               // [agent][tick]
  std::vector<Track> controls;             // [agent][tick]: applied from that tick
  std::vector<PositionTrack> positions_m;  // [agent][tick]
  std::vector<DecisionRecord> decisions;                  // in (time, agent) order
  // False on the processes of a shared run (transport.hpp) other than process 0: there
  // `decisions` holds only the decisions and dropouts of the agents that process owned
  // when they happened, the tracks are empty (it sent its agents' samples to process 0)
  // and plugins compute no metrics from it. Process 0 gathers the others' decisions and
  // samples at the end and holds the whole record, as one process does.
  bool holds_whole_run = true;
  // Wall time of each tick at which some controller ran an optimiser: the whole
  // system's decision step, agents solved in parallel.
  std::vector<double> step_times_s;
  std::vector<double> step_wall_times_s;
  // At each of those ticks, the wall time of the loop's own work (hearing and delivery,
  // adopting and publishing, recording and advancing): the tick outside the decision step.
  std::vector<double> loop_wall_times_s;
  double wall_time_s = 0.0;
  // Broadcasts heard and lost (out of range or by the fault model), over the run.
  long long messages_delivered = 0;
  long long messages_lost = 0;
  // Neighbour predictions handed to controllers, and those neighbour culling left out
  // as unable to change a cost (dmpc_loop.hpp), over the run.
  long long predictions_delivered = 0;
  long long predictions_culled = 0;
  // Bytes the processes sharing the run sent each other (transport.hpp), over the run;
  // 0 in one process.
  long long bytes_exchanged = 0;
  // Agents that moved to another process when the run's partition was redone
  // (LoopSettings::repartition_every_s), over the run; 0 in one process.
  long long agents_moved = 0;
  // Each process's share of a shared run, by process (empty in one process).
  struct ProcessShare {
    int agents_at_end = 0;           // the agents it owned when the run ended
    long long bytes_sent = 0;        // to the other processes, over the run
    // Of bytes_sent, the records of its agents (their decisions and samples, and in a
    // run on a network with a reach whom they heard), sent to
    // process 0 at the end (RunRecord::holds_whole_run); the rest went during the
    // decision steps.
    long long record_bytes_sent = 0;
    // Predictions of other processes' agents sent to it over the run: those its receivers
    // needed, or on a network with a reach (without the safety scheme) the new
    // broadcasts of the agents within reach of its own, its halo.
    long long halo_predictions = 0;
  };
  std::vector<ProcessShare> process_shares;
  // heard_ever[i]: the agents i heard some broadcast of during the run, ascending (a wing
  // that never heard its leader had nothing to form on). Kept per receiver for the
  // senders it heard, not as a table of every pair. Where a run was shared on a network
  // with a reach, the processes other than 0 hold only the rows of their own agents.
  std::vector<std::vector<int>> heard_ever;

  // Whether `receiver` heard some broadcast of `sender` during the run.
  bool heard(int receiver, int sender) const;
  int agent_count() const { return static_cast<int>(agents.size()); }
  int tick_count() const { return static_cast<int>(times_s.size()); }
};

// The closest any two agents came, over every recorded tick.
struct SeparationSummary {
  double min_distance_m = 0.0;  // +inf with fewer than two agents
  double time_s = 0.0;
  int agent_a = -1;
  int agent_b = -1;
};
SeparationSummary min_separation(const RunRecord& record);

// Ticks at which some pair was closer than `distance_m`.
int ticks_closer_than(const RunRecord& record, double distance_m);

// Solves that gave no usable answer (failed or infeasible), out of all that ran.
struct SolveFailures {
  long long solves = 0;
  long long failed = 0;
  std::string first_message;  // the first failure's message, with its agent and time
  // More than max_failed_solve_share of the solves failed: the shifted previous plan then
  // flew most of the run, and its metrics describe no solver. `skein` exits 1.
  bool too_many() const;
  std::string describe() const;  // "20 of 20 solves failed (first: ...)"
};
inline constexpr double max_failed_solve_share = 0.5;
SolveFailures solve_failures(const RunRecord& record);

// Median, 95th percentile and maximum of a sample (nearest-rank percentile); zeros
// for an empty sample.
struct Spread {
  double median = 0.0;
  double p95 = 0.0;
  double max = 0.0;
};
Spread spread_of(std::vector<double> values);

// The senders each decision that ran an optimiser held (DecisionRecord::neighbours_heard).
Spread neighbours_heard_spread(const RunRecord& record);

}  // namespace skein
