#pragma once
// SeparationTerm: a penalty for coming close to the neighbours' step-(k-1) predictions.
//
//   sum_j sum_q phi(d_jq),   phi(d) = max(0, r_a - d)^2   (squared, default)
//                                   = max(0, r_a - d)     (linear)
//
// over every neighbour j heard and q in `steps` (default 1 .. N), with r_a the
// activation distance. d_jq is, by `sampling`:
//   intervals (default)  the closest approach during (q-1, q], both plans linear in
//                        between (closest_approach.hpp): fast agents cannot pass
//                        through each other between samples;
//   samples              the distance at q, |S x_i(k+q|k) - p_j(k+q|k-1)|.
// S is the position selector (position_selector.hpp); p_j the neighbour's broadcast
// world position, rows 0 .. S.size()-1.
#include <string>
#include <utility>

#include "skein/framework/closest_approach.hpp"
#include "skein/framework/differentiable_term.hpp"
#include "skein/framework/position_selector.hpp"
#include "skein/framework/step_range.hpp"

namespace skein {

enum class SeparationSampling { intervals, samples };
enum class SeparationPenalty { squared, linear };

// The distance from the agent's plan to neighbour j's prediction at step q, on any scalar.
template <class Context>
typename Context::Scalar separation_distance_m(const Context& c, const PositionSelector& selector,
                                               const NeighbourPrediction& neighbour, Eigen::Index q,
                                               SeparationSampling sampling) {
  using Point = SelectedPoint<typename Context::Scalar>;
  const Point after =
      select(selector, c.states, q) - neighbour_point(selector, neighbour.positions_m, q);
  if (sampling == SeparationSampling::samples || q == 0) return norm_of(after);
  const Point before =
      select(selector, c.states, q - 1) - neighbour_point(selector, neighbour.positions_m, q - 1);
  return closest_approach_m(before, after);
}

class SeparationTerm : public DifferentiableTerm<SeparationTerm> {
 public:
  struct Settings {
    double activation_distance_m = 1.0;  // r_a: the penalty acts below it
    SeparationSampling sampling = SeparationSampling::intervals;
    SeparationPenalty penalty = SeparationPenalty::squared;
    StepRange steps{};
  };

  // Error unless the activation distance is positive and finite.
  SeparationTerm(std::string name, PositionSelector selector, Settings settings);

  std::string name() const override { return name_; }
  std::string description() const override;
  const Settings& settings() const { return settings_; }

  template <class Context>
  typename Context::Scalar compute(const Context& c) const {
    using T = typename Context::Scalar;
    selector_.check(c.states.rows(), "separation term");
    T sum = zero(c);
    const Eigen::Index end = settings_.steps.end(c.states.cols());
    for (const auto& neighbour : c.neighbours) {
      for (Eigen::Index q = settings_.steps.first; q < end; ++q) {
        const T d = separation_distance_m(c, selector_, neighbour, q, settings_.sampling);
        if (!(value_of(d) < settings_.activation_distance_m)) continue;
        const T intrusion = settings_.activation_distance_m - d;
        if (settings_.penalty == SeparationPenalty::squared) {
          sum += intrusion * intrusion;
        } else {
          sum += intrusion;
        }
      }
    }
    return sum;
  }

 private:
  std::string name_;
  PositionSelector selector_;
  Settings settings_;
};

}  // namespace skein
