skein_add_library(skein_solvers EXPORT_NAME solvers
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES
    src/stopping_rule.cpp
    src/bounds_policy.cpp
    src/initial_population.cpp
    src/de.cpp
    src/pso.cpp
    src/ga.cpp
    src/glpso.cpp
    src/shade.cpp
    src/builtin_solvers.cpp)
target_link_libraries(skein_solvers PUBLIC skein_framework)
