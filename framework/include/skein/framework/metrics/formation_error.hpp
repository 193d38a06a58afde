#pragma once
// The formation-error metric of a finished run. Each member a has a slot s_a(t) (a
// fixed goal, a point around a moving reference, a place relative to a leader), and
//
//   e_a(t) = |p_a(t) - s_a(t)|,   E(t) = sum_a e_a(t),   E_max(t) = max_a e_a(t)
//
// over the recorded ticks, with p_a the recorded world position. "Formed at" is the
// first time from which the chosen measure stays below a threshold to the end
// (settled_time.hpp).
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "skein/framework/loop/run_record.hpp"
#include "skein/framework/metrics/settled_time.hpp"

namespace skein {

// Where member `agent` should be at tick `tick`, world frame, m.
using SlotFunction = std::function<Eigen::Vector3d(const RunRecord& record, int agent, int tick)>;

struct FormationError {
  std::vector<int> members;                   // agent indices, in the order of the columns
  std::vector<std::vector<double>> per_tick;  // [tick][member]: e_a(t)
  std::vector<double> summed;                 // [tick]: E(t)
  std::vector<double> largest;                // [tick]: E_max(t) (0 without members)
};
// Error for a member index outside the record.
FormationError formation_error(const RunRecord& record, std::vector<int> members,
                               const SlotFunction& slot);

enum class FormationMeasure { summed, largest };

struct FormationSummary {
  double initial_summed_m = 0.0;  // E at the first tick (0 for an empty record)
  double final_summed_m = 0.0;
  double final_largest_m = 0.0;
  double formed_at_s = 0.0;  // NaN: never formed
};
FormationSummary summarise(const FormationError& error, const RunRecord& record, double threshold_m,
                           FormationMeasure measure = FormationMeasure::summed,
                           Bound bound = Bound::below);

}  // namespace skein
