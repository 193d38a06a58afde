// A run-time plugin for the loader's tests, compiled several ways (tests/CMakeLists.txt):
// as built, it adds the problem type "test-rendezvous" (the rendezvous plugin under
// another name) and the solver "test-hold" (returns its start: the warm start or the
// box's middle). The variants record another skein version, throw from registration,
// take a name that exists, or define no entry points at all.
#include <memory>

#include "skein/framework/error.hpp"
#include "skein/scenario/plugin_export.hpp"
#include "skein/rendezvous/rendezvous_plugin.hpp"

namespace {

class RenamedPlugin final : public skein::ProblemPlugin {
 public:
  explicit RenamedPlugin(std::shared_ptr<const skein::ProblemPlugin> inner)
      : inner_(std::move(inner)) {}
  std::string name() const override { return "test-rendezvous"; }
  std::string summary() const override { return "rendezvous, loaded from a plugin"; }
  std::vector<skein::ScenarioKey> keys() const override { return inner_->keys(); }
  std::vector<skein::CostTermInfo> cost_terms() const override { return inner_->cost_terms(); }
  std::unique_ptr<skein::ProblemInstance> build(const skein::ScenarioNode& problem,
                                                const skein::PluginContext& context) const override {
    return inner_->build(problem, context);
  }

 private:
  std::shared_ptr<const skein::ProblemPlugin> inner_;
};

struct HoldOptions {
  double scale = 1.0;
  template <class Visitor>
  void visit(Visitor& v) {
    v("scale", scale, "multiplies the start (1: hold it)");
  }
  void validate() const {
    if (!(scale >= 0.0)) skein::reject_option("solver 'test-hold'", "scale", ">= 0", std::to_string(scale));
  }
};

class HoldSolver final : public skein::Solver {
 public:
  explicit HoldSolver(HoldOptions options) : options_(options) {}
  std::string name() const override { return "test-hold"; }
  skein::SolverCapabilities capabilities() const override {
    skein::SolverCapabilities c;
    c.uses_previous_best = true;
    return c;
  }

 protected:
  skein::SolveResult do_solve(const skein::LocalProblem& problem, const skein::WarmStart& warm,
                              std::uint64_t) override {
    skein::SolveResult result;
    Eigen::VectorXd start = warm.previous_best
                                ? *warm.previous_best
                                : Eigen::VectorXd(0.5 * (problem.lower_bounds() + problem.upper_bounds()));
    result.best = (options_.scale * start).cwiseMax(problem.lower_bounds()).cwiseMin(problem.upper_bounds());
    result.cost = problem.evaluate(result.best);
    result.evaluations = 1;
    result.status = skein::SolveStatus::iteration_limit;
    result.best_cost_log = {result.cost};
    return result;
  }

 private:
  HoldOptions options_;
};

void register_test_plugin(skein::Registries& registries) {
#if defined(SKEIN_TEST_PLUGIN_THROWS)
  throw skein::InputError("test plugin: its configuration is bad");
#endif
  registries.problems.add(
      std::make_shared<RenamedPlugin>(skein::rendezvous::make_rendezvous_plugin()));
#if defined(SKEIN_TEST_PLUGIN_CLASH)
  const std::string solver_name = "de";
#else
  const std::string solver_name = "test-hold";
#endif
  skein::add_solver<HoldOptions>(
      registries.solvers, solver_name, "holds its start (a plugin's solver, for tests)",
      [](HoldOptions o) { return std::make_unique<HoldSolver>(o); },
      HoldSolver(HoldOptions{}).capabilities());
}

}  // namespace

#if defined(SKEIN_TEST_PLUGIN_VERSION)
// A plugin compiled against another skein: what the loader must refuse.
#undef SKEIN_VERSION_STRING
#define SKEIN_VERSION_STRING SKEIN_TEST_PLUGIN_VERSION
#endif

#if !defined(SKEIN_TEST_PLUGIN_NO_ENTRY)
SKEIN_PLUGIN(register_test_plugin)
#else
// Keeps the function from being unused in the variant without entry points.
extern "C" __attribute__((visibility("default"))) void skein_test_not_a_plugin(skein::Registries& r) {
  register_test_plugin(r);
}
#endif
