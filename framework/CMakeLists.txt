# version.hpp is generated from the project's version, and installed with the headers.
configure_file(src/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/skein/framework/version.hpp @ONLY)
skein_add_library(skein_framework EXPORT_NAME framework
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/include
  SOURCES
    src/error.cpp
    src/input_text.cpp
    src/key_rules.cpp
    src/version.cpp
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
    src/delivery.cpp
    src/exchange.cpp
    src/verified_plans.cpp
    src/run_limits.cpp
    src/record_builder.cpp
    src/spatial_partition.cpp
    src/message_board.cpp
    src/run_record.cpp
    src/safety.cpp
    src/dual.cpp
    src/dynamics.cpp
    src/holding_pattern.cpp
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
    src/committed_plan.cpp
    src/settled_time.cpp
    src/formation_error.cpp
    src/fault_model.cpp
    src/polygon_slots.cpp
    src/planar_double_integrator.cpp
    src/lane_math.cpp
    src/term_lanes.cpp
    src/constraint_lanes.cpp
    src/model_lanes.cpp
    src/random_lanes.cpp)
# The core API exposes Eigen only; TBB stays behind the sources. The core reads no
# files and links no YAML: scenario files are the scenario layer's (scenario/).
target_link_libraries(skein_framework
  PUBLIC Eigen3::Eigen hwy::hwy ${SLEEF_LIBRARY}
  PRIVATE TBB::tbb)
target_include_directories(skein_framework PUBLIC ${SLEEF_INCLUDE_DIR})
# Lane code must round as the scalar code does (lanes/lane_math.hpp): no contraction of
# a * b + c into a fused multiply-add, in skein and in what instantiates its templates.
# Highway compiles AVX-512, AVX2 and its portable baseline: the SSE4 and SSSE3 targets
# would add a copy of every lane kernel for machines older than AVX2 that the baseline
# already serves.
target_compile_options(skein_framework PUBLIC -ffp-contract=off)
target_compile_definitions(skein_framework PUBLIC "HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_SSE4)")
# foreach_target.h re-includes each lane source by its name on the include path.
target_include_directories(skein_framework PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# foreach_target.h compiles a source once per target by re-including it: a unity build
# (CI's sanitizer stages) must leave such sources whole.
set_source_files_properties(src/lane_math.cpp src/term_lanes.cpp src/constraint_lanes.cpp
  src/model_lanes.cpp src/random_lanes.cpp
  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
