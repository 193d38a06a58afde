#pragma once
// `unicycle:coordinate-search`: a compass search, the plainest local optimiser there
// is, as a skein solver backend. From the warm start (the previous plan, shifted) or the
// middle of the box it tries one coordinate at a time a step up and a step down, keeps
// the first move that lowers the cost, and shrinks the steps (by half, by default) after
// a sweep over every coordinate that found none. It stops when the steps fall below
// min_step (converged) or the evaluations run out.
//
// It needs no gradient, takes no constraints and draws no random numbers: its
// capabilities say so, and skein refuses it for a problem with constraints.
#include <skein/framework/optimization/solver.hpp>

namespace unicycle {

struct CoordinateSearchOptions {
  double initial_step = 0.25;  // fraction of each coordinate's box width
  double min_step = 1e-3;      // the same fraction at which it stops
  double shrink = 0.5;         // the steps' factor after a sweep without a move
  int max_evaluations = 2000;

  template <class Visitor>
  void visit(Visitor& v) {
    v("initial_step", initial_step, "first step, as a fraction of each control's range");
    v("min_step", min_step, "stop when the step falls below this fraction of the range");
    v("shrink", shrink, "factor applied to the step after a sweep that found no better point");
    v("max_evaluations", max_evaluations, "cost evaluations per solve");
  }
  void validate() const;  // throws skein::InputError naming the option and what is valid
};

class CoordinateSearch final : public skein::Solver {
 public:
  static constexpr const char* registered_name = "unicycle:coordinate-search";

  explicit CoordinateSearch(CoordinateSearchOptions options) : options_(options) {}
  std::string name() const override { return registered_name; }
  skein::SolverCapabilities capabilities() const override;

 protected:
  skein::SolveResult do_solve(const skein::LocalProblem& problem, const skein::WarmStart& warm,
                              std::uint64_t seed) override;

 private:
  CoordinateSearchOptions options_;
};

}  // namespace unicycle
