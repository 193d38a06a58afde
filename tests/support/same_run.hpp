#pragma once
// same_run: whether two runs recorded the same thing to the bit, field by field of what
// a RunRecord keeps (run_record.hpp). Wall-clock times never count, nor the bytes the
// processes of a shared run sent each other (0 in one process: the transport tests
// check them apart). A solve is compared as a record keeps it (recorded_solve), so
// its log and final population, which records drop, are not.
#include <algorithm>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "skein/framework/loop/run_record.hpp"

namespace skein::testing {

// What two runs may differ in besides wall-clock times.
enum class RunComparison {
  everything,
  // Neighbour culling on against off: the same run, with other tallies of the
  // predictions handed to controllers and left out.
  except_culling_tallies,
};

namespace detail {

// NaN where both have NaN is the same record.
template <class X, class Y>
bool same_values(const X& x, const Y& y) {
  if (x.rows() != y.rows() || x.cols() != y.cols()) return false;
  return ((x.array() == y.array()) || (x.array().isNaN() && y.array().isNaN())).all();
}

// The first tick at which two tracks differ, or -1.
template <class Tracks>
long first_different_tick(const Tracks& xs, const Tracks& ys) {
  if (xs.size() != ys.size()) return 0;
  for (long t = 0; t < static_cast<long>(xs.size()); ++t) {
    if (!same_values(xs[t], ys[t])) return t;
  }
  return -1;
}

inline std::optional<std::string> agent_difference(const RunRecord& a, const RunRecord& b) {
  if (a.agent_count() != b.agent_count()) return "the agent count";
  for (int i = 0; i < a.agent_count(); ++i) {
    const AgentRecordInfo& x = a.agents[i];
    const AgentRecordInfo& y = b.agents[i];
    if (x.id != y.id || x.name != y.name || x.role != y.role || *x.state_names != *y.state_names ||
        *x.control_names != *y.control_names) {
      return "the description of agent " + std::to_string(i);
    }
    const std::string at = " of agent " + std::to_string(i) + " at tick ";
    if (const long t = first_different_tick(a.states[i], b.states[i]); t >= 0) {
      return "the state" + at + std::to_string(t);
    }
    if (const long t = first_different_tick(a.controls[i], b.controls[i]); t >= 0) {
      return "the control" + at + std::to_string(t);
    }
    if (const long t = first_different_tick(a.positions_m[i], b.positions_m[i]); t >= 0) {
      return "the position" + at + std::to_string(t);
    }
  }
  return std::nullopt;
}

inline std::optional<std::string> solve_difference(const SolveResult& r, const SolveResult& s) {
  if (r.status != s.status || r.message != s.message) return "the status or message";
  if (!same_values(r.best, s.best) || r.cost != s.cost) return "the answer or its cost";
  if (r.iterations != s.iterations || r.iterations_to_best != s.iterations_to_best ||
      r.evaluations != s.evaluations) {
    return "the iteration or evaluation counts";
  }
  if (r.constraint_violation != s.constraint_violation) return "the violation";
  return std::nullopt;
}

inline std::optional<std::string> decision_difference(const DecisionRecord& x,
                                                      const DecisionRecord& y) {
  if (x.agent_id != y.agent_id || x.step != y.step || x.time_s != y.time_s) {
    return "whose decision it is";
  }
  if (x.controller != y.controller || x.fell_back != y.fell_back || x.events != y.events) {
    return "the controller, fallback or events";
  }
  if (x.refused != y.refused || x.injected_failure != y.injected_failure) {
    return "the refusal or injected failure";
  }
  if (x.neighbours_heard != y.neighbours_heard) return "the neighbours heard";
  if (x.solve.has_value() != y.solve.has_value()) return "whether a solver ran";
  if (!x.solve) return std::nullopt;
  return solve_difference(*x.solve, *y.solve);
}

inline std::optional<std::string> tally_difference(const RunRecord& a, const RunRecord& b,
                                                   RunComparison comparison) {
  if (a.messages_delivered != b.messages_delivered || a.messages_lost != b.messages_lost) {
    return "the messages delivered or lost";
  }
  if (comparison == RunComparison::everything &&
      (a.predictions_delivered != b.predictions_delivered ||
       a.predictions_culled != b.predictions_culled)) {
    return "the predictions delivered or culled";
  }
  if (a.heard_ever != b.heard_ever) return "who heard whom";
  return std::nullopt;
}

}  // namespace detail

// Says where the first difference is.
inline ::testing::AssertionResult same_run(const RunRecord& a, const RunRecord& b,
                                           RunComparison comparison = RunComparison::everything) {
  const auto differ = [](const std::string& what) {
    return ::testing::AssertionFailure() << what << " differs";
  };
  if (const auto what = detail::agent_difference(a, b)) return differ(*what);
  if (a.times_s != b.times_s) return differ("the tick times");
  if (a.step_times_s != b.step_times_s) return differ("the decision-step times");
  if (a.decisions.size() != b.decisions.size()) return differ("the number of decisions");
  for (std::size_t k = 0; k < a.decisions.size(); ++k) {
    if (const auto what = detail::decision_difference(a.decisions[k], b.decisions[k])) {
      const DecisionRecord& x = a.decisions[k];
      return differ("decision " + std::to_string(k) + " (agent " + std::to_string(x.agent_id) +
                    ", step " + std::to_string(x.step) + "): " + *what);
    }
  }
  if (const auto what = detail::tally_difference(a, b, comparison)) return differ(*what);
  return ::testing::AssertionSuccess();
}

// Whether `part`, the record of a process of a shared run other than 0, is its part of
// `whole`, process 0's: the same agents, tick times and tallies, no samples (it sent
// them to process 0), and of the decisions some of whole's (its own agents'), in the
// same order.
inline ::testing::AssertionResult part_of_run(const RunRecord& whole, const RunRecord& part) {
  if (!whole.holds_whole_run) return ::testing::AssertionFailure() << "the whole is a part";
  if (part.holds_whole_run) return ::testing::AssertionFailure() << "the part is whole";
  const auto none = [](const auto& tracks) {
    return std::all_of(tracks.begin(), tracks.end(), [](const auto& t) { return t.empty(); });
  };
  if (!none(part.states) || !none(part.controls) || !none(part.positions_m)) {
    return ::testing::AssertionFailure() << "the part kept samples it sent to process 0";
  }
  // In a local run a part holds only the rows of whom its own receivers heard.
  if (part.heard_ever.size() != whole.heard_ever.size()) {
    return ::testing::AssertionFailure() << "who heard whom has another size";
  }
  for (std::size_t i = 0; i < part.heard_ever.size(); ++i) {
    if (!part.heard_ever[i].empty() && part.heard_ever[i] != whole.heard_ever[i]) {
      return ::testing::AssertionFailure() << "whom agent " << i << " heard differs";
    }
  }
  RunRecord rest = part;
  rest.heard_ever = whole.heard_ever;
  rest.decisions = whole.decisions;
  rest.states = whole.states;
  rest.controls = whole.controls;
  rest.positions_m = whole.positions_m;
  rest.holds_whole_run = true;
  if (auto same = same_run(whole, rest); !same) return same;
  std::size_t k = 0;
  for (const DecisionRecord& d : part.decisions) {
    while (k < whole.decisions.size() && detail::decision_difference(whole.decisions[k], d)) ++k;
    if (k == whole.decisions.size()) {
      return ::testing::AssertionFailure() << "agent " << d.agent_id << "'s decision at "
                                           << d.time_s << " s is not the whole's, in order";
    }
    ++k;
  }
  return ::testing::AssertionSuccess();
}

}  // namespace skein::testing
