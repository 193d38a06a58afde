skein_add_library(skein_framework EXPORT_NAME framework
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES
    src/error.cpp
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
    src/scenario.cpp
    src/plugin.cpp
    src/run_record.cpp
    src/recorder.cpp
    src/scenario_run.cpp)
# The core API exposes Eigen only; YAML, JSON and TBB stay behind the sources.
target_link_libraries(skein_framework
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json TBB::tbb)
