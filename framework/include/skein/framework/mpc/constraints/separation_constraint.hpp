#pragma once
// SeparationConstraint: the separation rule as hard constraints, for backends that take
// them (plan_constraint.hpp):
//
//   D - d_jq <= 0   for every neighbour j heard and q in `steps` (default 1 .. N)
//
// with D the least distance and d_jq as in SeparationTerm (separation_term.hpp): by
// default the closest approach within each interval (q-1, q], else the sampled distance.
// Value j * (number of steps) + (q - first) belongs to neighbour j and step q.
#include <limits>
#include <string>

#include "skein/framework/mpc/differentiable_constraint.hpp"
#include "skein/framework/mpc/terms/separation_term.hpp"

namespace skein {

class SeparationConstraint final : public DifferentiableConstraint<SeparationConstraint> {
 public:
  struct Settings {
    double distance_m = 1.0;  // D
    SeparationSampling sampling = SeparationSampling::intervals;
    StepRange steps{};
    double tolerance_m = 1e-3;  // the violation an answer may keep
  };

  // Error unless the distance is positive and finite and the tolerance positive.
  SeparationConstraint(std::string name, PositionSelector selector, Settings settings);

  std::string name() const override { return name_; }
  std::string description() const override;
  int count(const Horizon& horizon,
            std::span<const NeighbourPrediction> neighbours) const override {
    return steps_per_neighbour(horizon) * static_cast<int>(neighbours.size());
  }
  double tolerance() const override { return settings_.tolerance_m; }
  // "separation from agent 3 at k+2"
  std::string label(int index, const Horizon& horizon,
                    std::span<const NeighbourPrediction> neighbours) const override;

  // compute() in SIMD lanes (constraint_lanes.cpp).
  bool values_lanes(const LaneCostContext& c, double* out) const override;

  template <class Context, class Out>
  void compute(const Context& c, Out& out) const {
    selector_.check(c.states.rows(), "separation constraint");
    with_point_size(selector_, [&](auto size) {
      constexpr int D = decltype(size)::value;
      const Eigen::Index per = steps_per_neighbour(c.horizon);
      using T = typename Context::Scalar;
      // Every value is needed, near or far.
      for_each_separation<D>(c, selector_, settings_.sampling, settings_.steps,
                             std::numeric_limits<double>::infinity(),
                             [&](std::size_t j, Eigen::Index q, const T& d) {
                               out[static_cast<Eigen::Index>(j) * per + q - settings_.steps.first] =
                                   settings_.distance_m - d;
                             });
    });
  }

 private:
  int steps_per_neighbour(const Horizon& horizon) const {
    const Eigen::Index end = settings_.steps.end(horizon.steps + 1);
    return static_cast<int>(std::max<Eigen::Index>(0, end - settings_.steps.first));
  }

  std::string name_;
  PositionSelector selector_;
  Settings settings_;
};

}  // namespace skein
