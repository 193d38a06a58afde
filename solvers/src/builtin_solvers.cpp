#include "skein/solvers/builtin_solvers.hpp"

#include "skein/solvers/de.hpp"
#include "skein/solvers/ga.hpp"
#include "skein/solvers/glpso.hpp"
#include "skein/solvers/ipopt_solver.hpp"
#include "skein/solvers/nlopt_solver.hpp"
#include "skein/solvers/pagmo_solver.hpp"
#include "skein/solvers/pso.hpp"
#include "skein/solvers/shade.hpp"

namespace skein::solvers {

namespace {

// Whether a backend was built in, and if not, why (it stays listed either way).
struct Availability {
  bool compiled_in = true;
  std::string reason;
};

// Registers a backend from its options struct and a maker taking the parsed options.
// `capabilities` is what the backend's capabilities() answers, stated for the listing
// (a backend compiled out cannot be asked); a test checks the two agree.
template <class Options, class Make>
void add_backend(SolverRegistry& registry, const std::string& name, const std::string& summary,
                 Make make, SolverCapabilities capabilities, Availability availability = {}) {
  add_solver<Options>(registry, name, summary, make, capabilities, availability.compiled_in,
                      availability.reason);
}

// The evolutionary backends are always built: their capabilities come from a default one.
template <class Options, class Make>
void add_builtin_backend(SolverRegistry& registry, const std::string& name,
                         const std::string& summary, Make make) {
  add_backend<Options>(registry, name, summary, make, make(Options{})->capabilities());
}

template <class SolverType, class Options>
void add_builtin_backend(SolverRegistry& registry, const std::string& name,
                         const std::string& summary) {
  add_builtin_backend<Options>(registry, name, summary, [](Options options) {
    return std::make_unique<SolverType>(std::move(options));
  });
}

}  // namespace

void register_builtin_solvers(SolverRegistry& registry) {
  add_builtin_backend<DeSolver, DeOptions>(
      registry, "de", "classic differential evolution DE/rand/1/bin, fresh population each solve");
  add_builtin_backend<DeOptions>(
      registry, "pre-dmpc-de",
      "the paper's DE warm-started with the previous best sequence shifted by one step (eq. 3-11)",
      [](DeOptions options) {
        return std::make_unique<DeSolver>(std::move(options), DeSolver::Start::warm);
      });
  add_builtin_backend<PsoSolver, PsoOptions>(
      registry, "pso", "global-best particle swarm, constriction form with velocity clamping");
  add_builtin_backend<GaSolver, GaOptions>(
      registry, "ga", "real-coded GA: tournament selection, arithmetic crossover, uniform reset");
  add_builtin_backend<GlpsoSolver, GlpsoOptions>(
      registry, "glpso",
      "genetic-learning PSO (Gong et al. 2016); two evaluations per particle per generation");
  add_builtin_backend<ShadeSolver, ShadeOptions>(
      registry, "shade",
      "success-history adaptive DE, current-to-pbest/1 with archive; stands in for HHDE");
  add_backend<IpoptOptions>(
      registry, "ipopt",
      "Ipopt interior point, exact gradients and Hessians, warm-started from the shifted plan",
      make_ipopt_solver, ipopt_capabilities(),
      {ipopt_compiled_in(), "not compiled in (SKEIN_WITH_IPOPT=OFF)"});
  for (const NloptAlgorithm& algorithm : nlopt_algorithms()) {
    add_backend<NloptOptions>(
        registry, "nlopt:" + algorithm.name, algorithm.summary,
        [algorithm](NloptOptions options) { return make_nlopt_solver(algorithm, options); },
        nlopt_capabilities(algorithm),
        {nlopt_compiled_in(), "not compiled in (SKEIN_WITH_NLOPT=OFF)"});
  }
  for (const PagmoAlgorithm& algorithm : pagmo_algorithms()) {
    add_backend<PagmoOptions>(
        registry, "pagmo:" + algorithm.name, algorithm.summary,
        [algorithm](PagmoOptions options) { return make_pagmo_solver(algorithm, options); },
        pagmo_capabilities(algorithm),
        {pagmo_compiled_in(), "not compiled in (SKEIN_WITH_PAGMO=OFF)"});
  }
}

const SolverRegistry& builtin_solvers() {
  static const SolverRegistry registry = [] {
    SolverRegistry r;
    register_builtin_solvers(r);
    return r;
  }();
  return registry;
}

}  // namespace skein::solvers
