# Speed lives here, never in unit tests. Run: build/bin/skein_bench
add_executable(skein_bench solver_bench.cpp)
target_link_libraries(skein_bench PRIVATE skein_framework skein_scenario skein_solvers skein_rendezvous skein_formation skein_plugins
                      benchmark::benchmark skein_warnings)
target_compile_definitions(skein_bench PRIVATE SKEIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# skein's de against pagmo2's de on the same problems and budgets. Run:
# build/bin/skein_pagmo_bench
if(pagmo_FOUND)
  add_executable(skein_pagmo_bench pagmo_bench.cpp)
  target_link_libraries(skein_pagmo_bench PRIVATE skein_framework skein_scenario skein_solvers skein_formation
                        skein_plugins Pagmo::pagmo CLI11::CLI11 skein_warnings)
  target_compile_definitions(skein_pagmo_bench PRIVATE SKEIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
else()
  message(STATUS "pagmo2 not found (Debian: libpagmo-dev): skipping skein_pagmo_bench")
endif()
