skein_add_library(skein_solvers EXPORT_NAME solvers
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES
    src/stopping_rule.cpp
    src/bounds_policy.cpp
    src/initial_population.cpp
    src/de.cpp
    src/de_trial_lanes.cpp
    src/pso.cpp
    src/ga.cpp
    src/glpso.cpp
    src/shade.cpp
    src/builtin_solvers.cpp
    src/nlopt_algorithms.cpp
    src/pagmo_algorithms.cpp
    src/ipopt_options.cpp)
target_link_libraries(skein_solvers PUBLIC skein_framework)
# The DE trial in SIMD lanes, compiled per Highway target as the core's lane sources are
# (framework/CMakeLists.txt): foreach_target.h re-includes it by its name, and a unity
# build must leave it whole.
target_include_directories(skein_solvers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_source_files_properties(src/de_trial_lanes.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# NLopt, through its own CMake package (Debian's libnlopt-dev ships one). Off, the
# algorithms stay listed and answer "not compiled in".
if(SKEIN_WITH_NLOPT)
  find_package(NLopt 2.7 CONFIG)
  if(NOT NLopt_FOUND)
    message(FATAL_ERROR "SKEIN_WITH_NLOPT is ON but NLopt was not found: run scripts/setup "
                        "(it installs libnlopt-dev) or configure with -DSKEIN_WITH_NLOPT=OFF")
  endif()
  target_sources(skein_solvers PRIVATE src/nlopt_solver.cpp)
  target_link_libraries(skein_solvers PRIVATE NLopt::nlopt)
else()
  target_sources(skein_solvers PRIVATE src/nlopt_unavailable.cpp)
endif()

# pagmo2 through its own CMake package (Debian's libpagmo-dev). Off, the algorithms stay
# listed and answer "not compiled in".
if(SKEIN_WITH_PAGMO)
  find_package(pagmo CONFIG)
  if(NOT pagmo_FOUND)
    message(FATAL_ERROR "SKEIN_WITH_PAGMO is ON but pagmo2 was not found: run scripts/setup "
                        "(it installs libpagmo-dev) or configure with -DSKEIN_WITH_PAGMO=OFF")
  endif()
  target_sources(skein_solvers PRIVATE src/pagmo_solver.cpp)
  target_link_libraries(skein_solvers PRIVATE Pagmo::pagmo)
else()
  target_sources(skein_solvers PRIVATE src/pagmo_unavailable.cpp)
endif()

# Ipopt through pkg-config (Debian's coinor-libipopt-dev, Ipopt 3.11 with MUMPS).
if(SKEIN_WITH_IPOPT)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(IPOPT IMPORTED_TARGET ipopt>=3.11)
  if(NOT IPOPT_FOUND)
    message(FATAL_ERROR "SKEIN_WITH_IPOPT is ON but Ipopt was not found: run scripts/setup "
                        "(it installs coinor-libipopt-dev) or configure with -DSKEIN_WITH_IPOPT=OFF")
  endif()
  target_sources(skein_solvers PRIVATE src/ipopt_solver.cpp)
  target_link_libraries(skein_solvers PRIVATE PkgConfig::IPOPT)
else()
  target_sources(skein_solvers PRIVATE src/ipopt_unavailable.cpp)
endif()
