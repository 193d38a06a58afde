#pragma once
// The Ipopt backend (`ipopt`): an interior-point method on the box-bounded local
// problem with exact gradients and, by default, exact Hessians from the problem's dual
// path (dual.hpp); L-BFGS Hessian approximation on request. One Ipopt application per
// solver, so per agent, reused from step to step; each solve starts from the shifted
// previous plan. This header does not need Ipopt: a build without it
// (SKEIN_WITH_IPOPT=OFF) still lists `ipopt` and answers "not compiled in".
//
// Log format: one entry per Ipopt iteration, the best objective so far among the
// iterates; entry 0 is the start.
#include <memory>
#include <string>

#include "skein/framework/optimization/options.hpp"
#include "skein/framework/optimization/solver.hpp"

namespace skein::solvers {

struct IpoptOptions {
  double tolerance = 1e-8;  // Ipopt's tol
  // Ipopt's max_iter. 50, not Ipopt's 3000: where a plan's optimum sits on a model
  // kink (a speed limit) the interior point cannot meet its KKT tolerance and would
  // spend every iteration; on paper-sim2 a cap of 30 already forms as well as 200.
  int max_iterations = 50;
  std::string hessian = "exact";  // exact | limited-memory
  double max_time_s = 0.0;        // Ipopt's max_cpu_time (0: unlimited)
  int print_level = 0;            // Ipopt's print_level, 0-12
  // Start each solve from the previous solve's bound and constraint multipliers too
  // (Ipopt's warm_start_init_point, with its pushes at 1e-9 and mu_init 1e-6), when
  // the problem has the same shape. On paper-sim2 that cut Ipopt's iterations by about
  // a quarter and its solve time by a fifth (docs/solvers.md).
  bool warm_start_multipliers = true;
  std::string extra;  // further Ipopt options: "name=value; name=value"

  template <class Visitor>
  void visit(Visitor& v) {
    v("tolerance", tolerance, "convergence tolerance (Ipopt tol), > 0");
    v("max_iterations", max_iterations, "iteration cap per solve (Ipopt max_iter), >= 1");
    v("hessian", hessian, "exact (second derivatives of the cost) or limited-memory (L-BFGS)");
    v("max_time_s", max_time_s, "CPU time per solve in seconds (0: unlimited), >= 0");
    v("print_level", print_level, "Ipopt's output on stdout, 0 (none) to 12");
    v("warm_start_multipliers", warm_start_multipliers,
      "also start from the previous solve's multipliers (Ipopt warm_start_init_point)");
    v("extra", extra,
      "further Ipopt options as 'name=value; ...', checked against Ipopt's own option list");
  }
  void validate(const std::string& owner) const;
};

bool ipopt_compiled_in();

// What the backend declares: exact gradients needed, constraints of both kinds taken.
SolverCapabilities ipopt_capabilities();

// Throws InputError for an option Ipopt rejects, Error when Ipopt is not compiled in.
std::unique_ptr<Solver> make_ipopt_solver(IpoptOptions options);

}  // namespace skein::solvers
