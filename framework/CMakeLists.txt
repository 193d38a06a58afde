# version.hpp is generated from the project's version, and installed with the headers.
configure_file(src/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/skein/framework/version.hpp @ONLY)
skein_add_library(skein_framework EXPORT_NAME framework
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/include
  SOURCES
    src/error.cpp
    src/version.cpp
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
    src/spatial_partition.cpp
    src/message_board.cpp
    src/scenario_node.cpp
    src/scenario_keys.cpp
    src/scenario.cpp
    src/plugin.cpp
    src/run_record.cpp
  src/safety.cpp
    src/scenario_run.cpp
    src/dual.cpp
    src/dynamics.cpp
    src/cost_term.cpp
    src/plan_constraint.cpp
    src/position_selector.cpp
    src/reference.cpp
    src/separation_term.cpp
    src/floor_constraint.cpp
    src/tracking_term.cpp
    src/terminal_term.cpp
    src/effort_term.cpp
    src/consistency_term.cpp
    src/closest_pair.cpp
    src/headline.cpp
  src/committed_plan.cpp
    src/settled_time.cpp
    src/formation_error.cpp
    src/fault_model.cpp
    src/polygon_slots.cpp)
# The core API exposes Eigen only; YAML and TBB stay behind the sources.
target_link_libraries(skein_framework
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp TBB::tbb)
