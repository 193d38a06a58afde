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

// Calls visit(j, q, d_jq) for every neighbour j and step q in `steps`, on any scalar,
// with D the number of selected components (with_point_size). Each offset is computed
// once and reused as the start of the next interval.
template <int D, class Context, class Visit>
void for_each_separation(const Context& c, const PositionSelector& selector,
                         SeparationSampling sampling, const StepRange& steps, Visit&& visit) {
  using Point = PointOf<typename Context::Scalar, D>;
  const Eigen::Index end = steps.end(c.states.cols());
  if (steps.first >= end) return;
  for (std::size_t j = 0; j < c.neighbours.size(); ++j) {
    const Eigen::Matrix3Xd& other = c.neighbours[j].positions_m;
    const auto offset = [&](Eigen::Index q) -> Point {
      return select<D>(selector, c.states, q) - neighbour_point<D>(selector, other, q);
    };
    const bool intervals = sampling == SeparationSampling::intervals;
    Point before = offset(intervals && steps.first > 0 ? steps.first - 1 : steps.first);
    for (Eigen::Index q = steps.first; q < end; ++q) {
      const Point after = offset(q);
      visit(j, q, intervals && q > 0 ? closest_approach_m(before, after) : norm_of(after));
      if (intervals) before = after;
    }
  }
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
    return with_point_size(selector_, [&](auto size) -> T {
      constexpr int D = decltype(size)::value;
      T sum = zero(c);
      for_each_separation<D>(c, selector_, settings_.sampling, settings_.steps,
                             [&](std::size_t, Eigen::Index, const T& d) {
                               if (!(value_of(d) < settings_.activation_distance_m)) return;
                               const T intrusion = settings_.activation_distance_m - d;
                               if (settings_.penalty == SeparationPenalty::squared) {
                                 sum += intrusion * intrusion;
                               } else {
                                 sum += intrusion;
                               }
                             });
      return sum;
    });
  }

 private:
  std::string name_;
  PositionSelector selector_;
  Settings settings_;
};

}  // namespace skein
