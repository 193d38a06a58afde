// The plugin's one entry point: what `skein --plugin libskein_unicycle.so` adds to the
// tool's registries, a problem type and a solver backend.
#include <skein/scenario/plugin_export.hpp>

#include "coordinate_search.hpp"
#include "formation_problem.hpp"

namespace {

void register_unicycle(skein::Registries& registries) {
  registries.problems.add(unicycle::make_formation_problem());
  skein::add_solver<unicycle::CoordinateSearchOptions>(
      registries.solvers, unicycle::CoordinateSearch::registered_name,
      "compass search from the warm start, one control at a time (the unicycle plugin's)",
      [](unicycle::CoordinateSearchOptions options) {
        return std::make_unique<unicycle::CoordinateSearch>(options);
      },
      unicycle::CoordinateSearch(unicycle::CoordinateSearchOptions{}).capabilities());
}

}  // namespace

SKEIN_PLUGIN(register_unicycle)
