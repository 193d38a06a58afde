#pragma once
// DmpcLoop: the closed-loop simulation of a multi-agent system.
//
// Each tick is the DMPC step as named phases (DmpcLoop::run): drop-outs, hear, decide,
// verify, adopt and publish, then record and advance.
//
// The simulation advances every agent at a base period. Each agent's controller runs
// at its own period (an integer multiple of the base period) and its control is held
// in between. When controllers are due at the same tick they decide together, in
// parallel, Jacobi-style: every agent sees the others' broadcasts from their previous
// decisions (the step-(k-1) predictions, extended by one held step, SPEC section 3),
// filtered by the network; new broadcasts are published only after all have decided.
//
// Determinism: the stream of agent i at its controller step k is seeded with
// derive_seed(seed, i, k), and agents share no mutable state, so a run is the same for
// any thread count, and for any number of processes sharing it (transport.hpp): only the
// owner of an agent runs its controller (an agent moving to another owner takes its
// controller's state) and records its decisions and samples; process 0 gathers them at
// the end, so its record is the one process's (RunRecord::holds_whole_run). On a
// network with a reach (without the safety scheme) the owner alone steps the agent and
// follows what it hears; otherwise every process steps every agent.
#include <cstdint>
#include <memory>
#include <vector>

#include "skein/framework/loop/agent.hpp"
#include "skein/framework/loop/fault_model.hpp"
#include "skein/framework/loop/network.hpp"
#include "skein/framework/loop/run_record.hpp"
#include "skein/framework/loop/safety.hpp"
#include "skein/framework/loop/transport.hpp"

namespace skein {

class VerifiedPlans;  // the safety scheme's state in a run (internal)

// The most ticks (duration_s / base_period_s) one run may take. Past it a run is days of
// wall time, and tick arithmetic is in int.
inline constexpr int max_tick_count = 100'000'000;

struct LoopSettings {
  double base_period_s = 0.1;                // simulation period
  double duration_s = 10.0;                  // simulated time
  std::uint64_t seed = 0;                    // scenario seed
  int threads = 0;                           // agents solved in parallel; 0 = all hardware threads
  SafetySettings safety;                     // none: the solvers' answers fly as they are
  std::shared_ptr<const FaultModel> faults;  // null: no faults
  // Hand each agent only the neighbour predictions its controller can feel
  // (neighbour_interest.hpp). Exact: the costs, and so the run, are the same either way.
  bool neighbour_culling = true;
  // How the processes sharing the run exchange what their agents decide (transport.hpp);
  // null: one process decides every agent. Each process owns the agents of one part of
  // a spatial partition of the start positions (spatial_partition.hpp)...
  std::shared_ptr<Transport> transport;
  // ...redone from the positions every repartition_every_s (a whole multiple of
  // base_period_s; 0: never), so that neighbours stay on one process as they fly. An
  // agent whose owner changes moves there with its controller's state
  // (Controller::migrates); one whose controller cannot move stays where it started. The
  // run is the same either way: only where each decision is computed changes.
  double repartition_every_s = 5.0;
  // Keep the controllers after run(), to read what they hold. False releases them once
  // the ticks are over, before process 0 gathers the whole record: a large run's solvers
  // keep buffers for every agent (about a sixth of its memory at 100 000 vehicles), and
  // the record then takes their room instead of adding to it.
  bool keep_controllers = true;
};

// Told about progress as the loop runs (progress displays, live plots).
class LoopObserver {
 public:
  virtual ~LoopObserver() = default;
  virtual void on_tick(int tick, int tick_count, double time_s) = 0;
};

class DmpcLoop {
 public:
  // Throws InputError if a controller period is not a multiple of the base period or
  // longer than the run, the safety scheme is on and some agent cannot take part (no
  // plans to verify, no stop) or the start is not safe already (two agents whose stops
  // from their start states come within separation_m, or one that stops below the
  // floor), the run has more than max_tick_count ticks or would need more
  // memory than the machine has (checked before anything is allocated), or settings
  // are invalid.
  DmpcLoop(std::vector<Agent> agents, std::unique_ptr<Network> network, LoopSettings settings);
  ~DmpcLoop();
  DmpcLoop(DmpcLoop&&) noexcept;
  DmpcLoop& operator=(DmpcLoop&&) noexcept;

  // Runs the whole simulation once; the agents end in their final states (without their
  // controllers unless LoopSettings::keep_controllers), so a second call is an error
  // (build a new loop).
  RunRecord run(LoopObserver* observer = nullptr);

  int tick_count() const { return tick_count_; }
  const std::vector<Agent>& agents() const { return agents_; }

 private:
  // One run's state and its phases, tick by tick (dmpc_loop.cpp).
  class Run;

  std::vector<Agent> agents_;
  std::unique_ptr<Network> network_;
  LoopSettings settings_;
  std::shared_ptr<Transport> transport_;
  std::vector<int> owner_;                   // per agent: the process that runs its controller
  int ticks_per_repartition_ = 0;            // 0: the start partition is kept
  int tick_count_ = 0;                       // ticks after t = 0
  std::vector<int> ticks_per_decision_;      // per agent
  std::unique_ptr<VerifiedPlans> verified_;  // with the safety scheme on
  bool has_run_ = false;
};

}  // namespace skein
