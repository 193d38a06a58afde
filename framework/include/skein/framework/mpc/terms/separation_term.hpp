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
#include <type_traits>
#include <utility>

#include "skein/framework/mpc/terms/closest_approach.hpp"
#include "skein/framework/mpc/differentiable_term.hpp"
#include "skein/framework/mpc/position_selector.hpp"
#include "skein/framework/mpc/step_range.hpp"

namespace skein {

enum class SeparationSampling { intervals, samples };
enum class SeparationPenalty { squared, linear };

// Calls visit(j, q, d_jq) for every neighbour j and step q in `steps` where d_jq may be
// below within_m (infinity: everywhere), on any scalar, with D the number of selected
// components (with_point_size). Each offset is computed once and reused as the start of
// the next interval. Intervals are screened on plain values (certainly_apart, which
// passes every interval whose computed d_jq is below within_m, so results do not change
// in any bit); on dual numbers the dual offsets are built only for those that pass.
template <int D, class Context, class Visit>
void for_each_separation(const Context& c, const PositionSelector& selector,
                         SeparationSampling sampling, const StepRange& steps, double within_m,
                         Visit&& visit) {
  using T = typename Context::Scalar;
  using Point = PointOf<T, D>;
  using PlainPoint = PointOf<double, D>;
  const Eigen::Index end = steps.end(c.states.cols());
  if (steps.first >= end) return;
  const bool intervals = sampling == SeparationSampling::intervals;
  const Eigen::Index start = intervals && steps.first > 0 ? steps.first - 1 : steps.first;
  for (std::size_t j = 0; j < c.neighbours.size(); ++j) {
    const Eigen::Matrix3Xd& other = c.neighbours[j].positions_m;
    const auto offset = [&](Eigen::Index q) -> Point {
      return select<D>(selector, c.states, q) - neighbour_point<D>(selector, other, q);
    };
    if constexpr (std::is_same_v<T, double>) {
      Point before = offset(start);
      for (Eigen::Index q = steps.first; q < end; ++q) {
        const Point after = offset(q);
        const bool interval = intervals && q > 0;
        if (!certainly_apart(interval ? before : after, after, within_m)) {
          visit(j, q, interval ? closest_approach_m(before, after) : norm_of(after));
        }
        before = after;
      }
    } else {
      const auto value_offset = [&](Eigen::Index q) -> PlainPoint {
        PlainPoint value = neighbour_point<D>(selector, other, q);
        for (Eigen::Index i = 0; i < value.size(); ++i) {
          value[i] = value_of(c.states(selector[static_cast<int>(i)], q)) - value[i];
        }
        return value;
      };
      PlainPoint before_value = value_offset(start);
      Point before;               // the dual offset at q - 1, if built
      bool before_built = false;  // (not when the interval before was screened out)
      for (Eigen::Index q = steps.first; q < end; ++q) {
        const PlainPoint after_value = value_offset(q);
        const bool interval = intervals && q > 0;
        const bool apart =
            certainly_apart(interval ? before_value : after_value, after_value, within_m);
        before_value = after_value;
        if (apart) {
          before_built = false;
          continue;
        }
        Point after = offset(q);
        if (interval && !before_built) before = offset(q - 1);
        visit(j, q, interval ? closest_approach_m(before, after) : norm_of(after));
        before = std::move(after);
        before_built = true;
      }
    }
  }
}

// SeparationTerm's sum in SIMD lanes (term_lanes.cpp), for any term of the same form:
// over every neighbour and step q in [first, end) of the penalty on activation_m - d
// where d < activation_m, d from for_each_separation's sampling, with the scalar sum's
// bits in every lane. False (the scalar path is left to do it) for more than 3 selected
// components, or a block of another width than this machine's lanes.
bool separation_penalty_lanes(const LaneBlock& block, const PositionSelector& selector,
                              std::span<const NeighbourPrediction> neighbours, int first, int end,
                              SeparationSampling sampling, double activation_m,
                              SeparationPenalty penalty, double* values);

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
  // Beyond the activation distance every interval adds exactly 0 (it is not even
  // visited), measured on the selected world axes.
  NeighbourInterest neighbour_interest() const override {
    return NeighbourInterest::within(settings_.activation_distance_m, selected_axes(selector_));
  }

  // compute() in SIMD lanes (term_lanes.cpp) for 1 to 3 components; more take the
  // scalar path.
  bool value_lanes(const LaneCostContext& c, double* values) const override;

  template <class Context>
  typename Context::Scalar compute(const Context& c) const {
    using T = typename Context::Scalar;
    selector_.check(c.states.rows(), "separation term");
    return with_point_size(selector_, [&](auto size) -> T {
      constexpr int D = decltype(size)::value;
      T sum = zero(c);
      // Intervals at or beyond the activation distance add nothing: not visited.
      for_each_separation<D>(c, selector_, settings_.sampling, settings_.steps,
                             settings_.activation_distance_m,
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
