// A build without pagmo (SKEIN_WITH_PAGMO=OFF): the algorithms stay listed and say why
// they cannot be made.
#include "skein/framework/error.hpp"
#include "skein/solvers/pagmo_solver.hpp"

namespace skein::solvers {

bool pagmo_compiled_in() { return false; }

std::unique_ptr<Solver> make_pagmo_solver(const PagmoAlgorithm& algorithm, PagmoOptions) {
  throw InputError("solver 'pagmo:" + algorithm.name +
                   "' is not compiled in (SKEIN_WITH_PAGMO=OFF); rebuild with pagmo2");
}

}  // namespace skein::solvers
