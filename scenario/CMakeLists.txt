# The scenario layer: YAML scenario files and the keys they hold (read against the
# declarations of key_rules.hpp), the common top-level keys, the registries of problem
# types and solvers, ScenarioRun (a scenario turned into a DMPC loop) and what a
# run-time plugin exports. The only skein library that links yaml-cpp.
skein_add_library(skein_scenario EXPORT_NAME scenario
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES
    src/scenario_node.cpp
    src/scenario_keys.cpp
    src/fault_keys.cpp
    src/scenario.cpp
    src/solver_choice.cpp
    src/plugin.cpp
    src/scenario_run.cpp)
target_link_libraries(skein_scenario PUBLIC skein_framework PRIVATE yaml-cpp)
# The scenario reader shows bad input bytes as the core's error messages do, with the
# core's internal UTF-8 decoder (framework/src/utf8.hpp).
target_include_directories(skein_scenario PRIVATE ${PROJECT_SOURCE_DIR}/framework/src)
