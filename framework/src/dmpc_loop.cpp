#include "skein/framework/dmpc_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "skein/framework/error.hpp"
#include "skein/framework/random.hpp"

namespace skein {

namespace {

// A published broadcast, with the sender's positions precomputed once.
struct Mailbox {
  Prediction prediction;
  Eigen::Matrix3Xd positions_m;
};

Mailbox post(const Dynamics& dynamics, Prediction prediction) {
  Mailbox box;
  box.positions_m.resize(3, prediction.count());
  for (int q = 0; q < prediction.count(); ++q) {
    box.positions_m.col(q) = dynamics.position_m(prediction.states.col(q));
  }
  box.prediction = std::move(prediction);
  return box;
}

int whole_ratio(double numerator, double denominator, const std::string& what) {
  const auto steps = steps_per_period(numerator, denominator);
  if (!steps) {
    throw InputError(what + " (" + std::to_string(numerator) +
                     " s) must be a whole multiple of the base period (" +
                     std::to_string(denominator) + " s)");
  }
  return *steps;
}

}  // namespace

DmpcLoop::DmpcLoop(std::vector<Agent> agents, std::unique_ptr<Network> network,
                   LoopSettings settings)
    : agents_(std::move(agents)), network_(std::move(network)), settings_(settings) {
  if (!network_) network_ = std::make_unique<AllToAllNetwork>();
  if (!std::isfinite(settings_.base_period_s) || settings_.base_period_s <= 0.0) {
    throw InputError("base_period_s must be > 0 (got " + std::to_string(settings_.base_period_s) +
                     ")");
  }
  if (!std::isfinite(settings_.duration_s) || settings_.duration_s <= 0.0) {
    throw InputError("duration_s must be > 0 (got " + std::to_string(settings_.duration_s) + ")");
  }
  if (settings_.threads < 0) throw InputError("threads must be >= 0");
  tick_count_ = whole_ratio(settings_.duration_s, settings_.base_period_s, "duration_s");
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    Agent& agent = agents_[i];
    SKEIN_ASSERT(agent.id == static_cast<int>(i), "agent ids must be 0..n-1 in order");
    SKEIN_ASSERT(agent.dynamics && agent.controller, "agent needs dynamics and a controller");
    SKEIN_ASSERT(agent.state.size() == agent.dynamics->state_dim(), "agent state dimension");
    ticks_per_decision_.push_back(whole_ratio(agent.controller->period_s(), settings_.base_period_s,
                                              "controller period of agent '" + agent.name + "'"));
  }
}

RunRecord DmpcLoop::run(LoopObserver* observer) {
  if (has_run_) throw Error("DmpcLoop::run was already called; build a new loop for another run");
  has_run_ = true;
  const auto wall_start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(agents_.size());
  const double base = settings_.base_period_s;

  RunRecord record;
  record.states.resize(n);
  record.controls.resize(n);
  record.positions_m.resize(n);
  std::vector<Mailbox> mailboxes;
  std::vector<Eigen::VectorXd> held(n);
  for (const Agent& agent : agents_) {
    record.agents.push_back({agent.id, agent.name, agent.role, agent.dynamics->state_names(),
                             agent.dynamics->control_names()});
    mailboxes.push_back(
        post(*agent.dynamics, agent.controller->initial_broadcast(agent.state, 0.0)));
    held[agent.id] = agent.dynamics->neutral_control();
  }

  const int threads =
      settings_.threads > 0 ? settings_.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  std::vector<int> due;
  std::vector<ControlInput> inputs(n);
  std::vector<ControlDecision> decisions(n);
  Eigen::VectorXd next;

  for (int tick = 0; tick <= tick_count_; ++tick) {
    const double time_s = tick * base;
    const bool last = tick == tick_count_;

    // 1. Deliver the previous broadcasts to every agent whose controller is due.
    due.clear();
    for (int i = 0; i < n && !last; ++i) {
      if (tick % ticks_per_decision_[i] != 0) continue;
      due.push_back(i);
      const Agent& agent = agents_[i];
      ControlInput& input = inputs[i];
      input.agent_id = i;
      input.step = tick / ticks_per_decision_[i];
      input.time_s = time_s;
      input.state = agent.state;
      input.seed = derive_seed(settings_.seed, static_cast<std::uint64_t>(i),
                               static_cast<std::uint64_t>(input.step));
      input.neighbours.clear();
      const auto horizon = agent.controller->prediction_horizon();
      if (!horizon) continue;
      const Eigen::Vector3d here = agent.dynamics->position_m(agent.state);
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        const Eigen::Vector3d there = agents_[j].dynamics->position_m(agents_[j].state);
        if (!network_->delivers(j, i, there, here)) continue;
        const Mailbox& box = mailboxes[j];
        // A finer prediction is sampled at the receiver's dt (a guidance law predicting
        // every 0.1 s for an MPC neighbour planning every 0.5 s); a coarser or
        // incommensurate one cannot be, without inventing states.
        const double ratio = horizon->dt_s / box.prediction.dt_s;
        const long stride = std::lround(ratio);
        if (stride < 1 || std::abs(ratio - static_cast<double>(stride)) > 1e-9) {
          throw InputError("agent '" + agents_[j].name + "' predicts every " +
                           std::to_string(box.prediction.dt_s) + " s but agent '" + agent.name +
                           "' needs predictions every " + std::to_string(horizon->dt_s) +
                           " s, which is not a whole multiple of it");
        }
        const double offset = (time_s - box.prediction.start_time_s) / box.prediction.dt_s;
        const int first = static_cast<int>(std::lround(offset));
        const int count = horizon->steps + 1;
        NeighbourPrediction heard;
        heard.agent_id = j;
        heard.mode = box.prediction.mode;
        heard.states = box.prediction.window(time_s, count, static_cast<int>(stride));
        heard.positions_m =
            box.positions_m(Eigen::all, Eigen::seqN(first, count, static_cast<int>(stride)));
        input.neighbours.push_back(std::move(heard));
      }
    }

    // 2. Decide together, in parallel; each controller touches only its own state.
    const auto decide_start = std::chrono::steady_clock::now();
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, due.size(), [&](std::size_t slot) {
        const int i = due[slot];
        decisions[i] = agents_[i].controller->decide(inputs[i]);
      });
    });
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
      held[i] = decision.control;
      mailboxes[i] = post(*agents_[i].dynamics, std::move(decision.broadcast));
      DecisionRecord entry;
      entry.step = inputs[i].step;
      entry.time_s = time_s;
      entry.agent_id = i;
      entry.controller = agents_[i].controller->name();
      entry.solve = std::move(decision.solve);
      entry.fell_back = decision.fell_back;
      entry.events = std::move(decision.events);
      record.decisions.push_back(std::move(entry));
    }

    // 4. Record this tick, then advance every agent one base period.
    record.times_s.push_back(time_s);
    for (int i = 0; i < n; ++i) {
      Agent& agent = agents_[i];
      record.states[i].push_back(agent.state);
      record.controls[i].push_back(held[i]);
      record.positions_m[i].push_back(agent.dynamics->position_m(agent.state));
      if (!last) {
        next.resize(agent.state.size());
        agent.dynamics->step(agent.state, held[i], base, next);
        agent.state = next;
      }
    }
    if (observer) observer->on_tick(tick, tick_count_, time_s);
  }
  record.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return record;
}

}  // namespace skein
