#include "skein/solvers/builtin_solvers.hpp"

#include "skein/solvers/de.hpp"

namespace skein::solvers {

namespace {

// Registers a backend whose options struct and solver class follow the usual shape.
template <class SolverType, class Options>
void add_backend(SolverRegistry& registry, const std::string& name, const std::string& summary) {
  registry.add({name, summary, describe_options<Options>(), true, ""},
               [name](const OptionMap& values) -> std::unique_ptr<Solver> {
                 return std::make_unique<SolverType>(
                     parse_options<Options>(values, "solver '" + name + "'"));
               });
}

}  // namespace

void register_builtin_solvers(SolverRegistry& registry) {
  add_backend<DeSolver, DeOptions>(
      registry, "de", "classic differential evolution DE/rand/1/bin, fresh population each solve");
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
