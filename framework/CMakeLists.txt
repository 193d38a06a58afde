skein_add_library(skein_framework EXPORT_NAME framework
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES
    src/error.cpp
    src/input_text.cpp
    src/random.cpp
    src/options.cpp
    src/horizon.cpp
    src/control_sequence.cpp
    src/prediction.cpp
    src/cost.cpp
    src/local_problem.cpp
    src/mpc_problem.cpp
    src/solver.cpp
    src/solver_registry.cpp
    src/network.cpp
    src/mpc_controller.cpp
    src/dmpc_loop.cpp
    src/scenario_node.cpp
    src/scenario_keys.cpp
    src/scenario.cpp
    src/plugin.cpp
    src/run_record.cpp
    src/recorder.cpp
    src/report.cpp
    src/scenario_run.cpp
    src/comparison.cpp
    src/dual.cpp
    src/dynamics.cpp
    src/cost_term.cpp
    src/plan_constraint.cpp
    src/problem_comparison.cpp)
# The core API exposes Eigen only; YAML, JSON and TBB stay behind the sources.
target_link_libraries(skein_framework
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json TBB::tbb)

# The paper's published figures, from the repository's copy, compiled in so that
# reports can print them beside ours with nothing from outside the build.
file(READ ${PROJECT_SOURCE_DIR}/data/paper-results.json SKEIN_PAPER_RESULTS_JSON)
configure_file(src/paper_results_json.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/paper_results_json.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/data/paper-results.json)
target_include_directories(skein_framework PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
