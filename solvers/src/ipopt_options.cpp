#include <cmath>

#include "skein/solvers/ipopt_solver.hpp"

namespace skein::solvers {

void IpoptOptions::validate(const std::string& owner) const {
  if (!(tolerance > 0.0 && std::isfinite(tolerance))) {
    reject_option(owner, "tolerance", "finite and > 0", format_option_value(tolerance));
  }
  if (max_iterations < 1) {
    reject_option(owner, "max_iterations", ">= 1", std::to_string(max_iterations));
  }
  if (hessian != "exact" && hessian != "limited-memory") {
    reject_option(owner, "hessian", "one of exact, limited-memory", hessian);
  }
  if (!(max_time_s >= 0.0 && std::isfinite(max_time_s))) {
    reject_option(owner, "max_time_s", "finite and >= 0", format_option_value(max_time_s));
  }
  if (print_level < 0 || print_level > 12) {
    reject_option(owner, "print_level", "in [0, 12]", std::to_string(print_level));
  }
}

SolverCapabilities ipopt_capabilities() {
  SolverCapabilities c;
  c.needs_gradient = true;
  c.handles_constraints = true;
  c.handles_equality_constraints = true;
  c.uses_previous_best = true;
  return c;
}

}  // namespace skein::solvers
