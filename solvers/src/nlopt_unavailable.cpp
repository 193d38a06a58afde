// A build without NLopt (SKEIN_WITH_NLOPT=OFF): the algorithms stay listed and say why
// they cannot be made.
#include "skein/framework/error.hpp"
#include "skein/solvers/nlopt_solver.hpp"

namespace skein::solvers {

bool nlopt_compiled_in() { return false; }

std::unique_ptr<Solver> make_nlopt_solver(const NloptAlgorithm& algorithm, NloptOptions) {
  throw InputError("solver 'nlopt:" + algorithm.name +
                   "' is not compiled in (SKEIN_WITH_NLOPT=OFF); rebuild with NLopt");
}

}  // namespace skein::solvers
