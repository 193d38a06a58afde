// A build without Ipopt (SKEIN_WITH_IPOPT=OFF): `ipopt` stays listed and says why it
// cannot be made.
#include "skein/framework/error.hpp"
#include "skein/solvers/ipopt_solver.hpp"

namespace skein::solvers {

bool ipopt_compiled_in() { return false; }

std::unique_ptr<Solver> make_ipopt_solver(IpoptOptions) {
  throw InputError("solver 'ipopt' is not compiled in (SKEIN_WITH_IPOPT=OFF); rebuild with Ipopt");
}

}  // namespace skein::solvers
