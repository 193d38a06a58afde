include(GoogleTest)

add_library(skein_test_support INTERFACE)
target_include_directories(skein_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(skein_test_support INTERFACE
  SKEIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SKEIN_CLI_PATH="$<TARGET_FILE:skein>")
target_link_libraries(skein_test_support INTERFACE GTest::gtest_main nlohmann_json::nlohmann_json skein_warnings)

# A test binary: its sources, and the libraries it links, which are the library it
# tests and those below it (skein_test_support adds GoogleTest and the helpers).
# The sanitizer stages of CI build it as a unity build (CMAKE_UNITY_BUILD: several
# sources compiled as one), so a helper in one file's anonymous namespace must not share
# its name with another file's of the same binary; shared helpers belong in support/.
# `cmake -S . -B build-unity -DCMAKE_UNITY_BUILD=ON` and a build finds a clash early.
function(skein_test name)
  cmake_parse_arguments(PARSE_ARGV 1 test "" "" "SOURCES;LIBRARIES")
  add_executable(${name} ${test_SOURCES})
  target_link_libraries(${name} PRIVATE ${test_LIBRARIES} skein_test_support)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

skein_test(skein_framework_tests
  SOURCES
    framework/options_test.cpp
    framework/random_test.cpp
    framework/rollout_test.cpp
    framework/cost_test.cpp
    framework/solver_test.cpp
    framework/network_test.cpp
    framework/dmpc_loop_test.cpp
    framework/track_test.cpp
    framework/derivatives_test.cpp
    framework/error_test.cpp
    framework/terms_test.cpp
    framework/fault_model_test.cpp
    framework/safety_test.cpp
    framework/neighbour_culling_test.cpp
    framework/transport_test.cpp
    framework/hearing_test.cpp
    framework/migration_test.cpp
    framework/record_gather_test.cpp
    framework/lanes_test.cpp
  LIBRARIES skein_framework)
# The framework's own tests also reach its internal headers (spatial_partition.hpp),
# which are not installed.
target_include_directories(skein_framework_tests PRIVATE ${PROJECT_SOURCE_DIR}/framework/src)
skein_test(skein_scenario_tests
  SOURCES
    scenario/scenario_test.cpp
    scenario/scenario_node_test.cpp
    scenario/scenario_keys_test.cpp
    scenario/fault_keys_test.cpp
    scenario/culling_run_test.cpp
    scenario/shared_run_test.cpp
    scenario/solver_choice_test.cpp
  LIBRARIES skein_scenario skein_plugins skein_solvers)
skein_test(skein_experiment_tests
  SOURCES
    experiment/recorder_test.cpp
    experiment/report_test.cpp
    experiment/headline_test.cpp
  LIBRARIES skein_experiment)
skein_test(skein_solver_tests
  SOURCES
    solvers/de_test.cpp
    solvers/stopping_rule_test.cpp
    solvers/bounds_policy_test.cpp
    solvers/conformance_test.cpp
    solvers/nlopt_test.cpp
    solvers/ipopt_test.cpp
    solvers/constrained_test.cpp
    solvers/golden_test.cpp
    solvers/batch_test.cpp
    solvers/de_trial_test.cpp
  LIBRARIES skein_solvers)
skein_test(skein_rendezvous_tests
  SOURCES rendezvous/rendezvous_test.cpp
  LIBRARIES skein_rendezvous skein_plugins skein_solvers)
skein_test(skein_formation_tests
  SOURCES
    formation/formation_test.cpp
    formation/formation_step_test.cpp
    formation/circle_guidance_test.cpp
    formation/mission_test.cpp
    formation/orbit_exit_test.cpp
    formation/formation_hardening_test.cpp
    formation/scale_test.cpp
    formation/headline_test.cpp
    formation/neighbour_interest_test.cpp
    formation/loiter_test.cpp
    formation/formation_lanes_test.cpp
  LIBRARIES skein_formation skein_experiment skein_plugins skein_solvers)
# The command line as users run it: these tests start the `skein` binary.
skein_test(skein_cli_tests
  SOURCES
    cli/cli_test.cpp
    cli/compare_test.cpp
    cli/plot_test.cpp
    cli/hardening_cli_test.cpp
    cli/run_summary_test.cpp
    docs_test.cpp
  LIBRARIES skein_framework)
add_dependencies(skein_cli_tests skein)

# Properties of the safety scheme over many seeds (tests/safety/safety_property_test.cpp):
# every hard scenario, four solvers, each fault, solvers written to collide. Minutes,
# not seconds: select them with `ctest -L safety`.
add_executable(skein_safety_tests safety/safety_property_test.cpp)
target_link_libraries(skein_safety_tests PRIVATE skein_framework skein_solvers skein_plugins
                      skein_test_support)
gtest_discover_tests(skein_safety_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "safety."
                     PROPERTIES LABELS safety TIMEOUT 600)

# The layers: every file includes only its layer and those below, and the core links
# no YAML (tests/layers/check_layers.cmake).
find_program(SKEIN_READELF readelf)
add_test(NAME layers.includes
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DFRAMEWORK_LIBRARY=$<TARGET_FILE:skein_framework> -DREADELF=${SKEIN_READELF}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.cmake)

# find_package(skein CONFIG) from a separate project against an installed tree.
add_test(NAME install.find_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check_install.cmake)

# The same tree without NLopt and Ipopt: the backends stay listed as not compiled in.
add_test(NAME build.without_gradient_backends
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/without_gradient_backends
          -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
          "-DCXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check_without_backends.cmake)
set_tests_properties(build.without_gradient_backends PROPERTIES TIMEOUT 1200)

# Seeded scalar mutations of every shipped scenario's numeric keys, each a short `skein
# run`: exit 0 with finite results or exit 2 with one error line (see the file's header
# for SKEIN_MUTATION_BUDGET and friends). Select it with `ctest -L mutation`.
add_executable(skein_mutation_tests cli/mutation_property_test.cpp)
target_link_libraries(skein_mutation_tests PRIVATE skein_test_support yaml-cpp)
target_compile_definitions(skein_mutation_tests PRIVATE
  SKEIN_MUTATION_KEEP_DIR="${CMAKE_CURRENT_BINARY_DIR}/mutation_failures")
add_dependencies(skein_mutation_tests skein)
gtest_discover_tests(skein_mutation_tests DISCOVERY_TIMEOUT 60 TEST_PREFIX "mutation."
                     PROPERTIES LABELS mutation TIMEOUT 3600)

# Run-time plugins for the loader's tests: one source, built as a good plugin and as
# the ways a plugin can be wrong (tests/plugins/test_plugin.cpp).
foreach(variant "" _old _throws _clash _no_entry)
  add_library(skein_test_plugin${variant} MODULE plugins/test_plugin.cpp)
  target_link_libraries(skein_test_plugin${variant} PRIVATE skein_framework skein_rendezvous skein_warnings)
  set_target_properties(skein_test_plugin${variant} PROPERTIES
    PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/plugins)
endforeach()
target_compile_definitions(skein_test_plugin_old PRIVATE SKEIN_TEST_PLUGIN_VERSION="0.0.1")
target_compile_definitions(skein_test_plugin_throws PRIVATE SKEIN_TEST_PLUGIN_THROWS)
target_compile_definitions(skein_test_plugin_clash PRIVATE SKEIN_TEST_PLUGIN_CLASH)
target_compile_definitions(skein_test_plugin_no_entry PRIVATE SKEIN_TEST_PLUGIN_NO_ENTRY)
skein_test(skein_plugin_tests
  SOURCES
    plugins/plugin_loader_test.cpp
    plugins/plugin_derivatives_test.cpp
  LIBRARIES skein_plugins skein_solvers)
target_compile_definitions(skein_plugin_tests PRIVATE
  SKEIN_TEST_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}/plugins")
add_dependencies(skein_plugin_tests skein skein_test_plugin skein_test_plugin_old
  skein_test_plugin_throws skein_test_plugin_clash skein_test_plugin_no_entry)

# A plugin built outside the tree: examples/plugin-unicycle against an installed tree,
# loaded by the installed `skein` (--plugin and a scenario's plugins:), run with three
# solvers by name.
add_test(NAME install.plugin_unicycle
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/plugin_unicycle
          -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
          "-DCXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check_plugin.cmake)
set_tests_properties(install.plugin_unicycle PROPERTIES TIMEOUT 300)

# Runs shared between MPI ranks (tests/mpi): each run byte-identical to one process's
# on 2 and 3 ranks, or ("moving") on 2, 3 and 4 ranks (oversubscribed here) with the
# partition redone every decision so that agents move between them, and the ways a
# shared run ends early. Select them with `ctest -L mpi`.
if(SKEIN_WITH_MPI)
  # The moving runs: wings taking over the lead after the leader is lost, and two groups
  # swapping sides on a range network, where each rank steps and hears for its own
  # agents alone (a local run).
  set(skein_mpi_runs
    "same|table7_10|scenarios/table7-10.yaml|--set|duration_s=15"
    "same|faults|scenarios/table7-10.yaml|--solver|de|--set|duration_s=10|--set|faults={message_loss_probability: 0.3, delay_steps: 1, leader_loss_s: 2, solver_failure_probability: 0.2}"
    "same|safety|scenarios/crossing-wings.yaml|--set|safety=verified|--set|duration_s=20"
    "same|mission|scenarios/paper-sim3.yaml"
    "same|range_network|scenarios/rendezvous-4.yaml|--set|network={type: range, range_m: 6}"
    "moving|moving_agents|scenarios/table7-10.yaml|--solver|pre-dmpc-de|--set|duration_s=10|--set|processes.repartition_every_s=0.5|--set|problem.leader_timeout_s=1|--set|faults={message_loss_probability: 0.3, delay_steps: 1, leader_loss_s: 1}"
    "moving|local_moving_agents|scenarios/group-swap.yaml|--set|safety=none|--set|duration_s=12|--set|network={type: range, range_m: 120}|--set|processes.repartition_every_s=0.5|--set|problem.leader_timeout_s=1|--set|faults={message_loss_probability: 0.2, delay_steps: 1, leader_loss_s: 1}")
  foreach(run IN LISTS skein_mpi_runs)
    string(REPLACE "|" ";" words "${run}")
    list(POP_FRONT words kind name scenario)
    set(moving)
    if(kind STREQUAL "moving")
      set(moving "SHAPES=2x1 3x1 4x1" MOVES=1)
    endif()
    add_test(NAME mpi.byte_identity.${name}
      COMMAND ${CMAKE_COMMAND} -E env ${moving}
              ${CMAKE_CURRENT_SOURCE_DIR}/mpi/byte_identity.sh $<TARGET_FILE:skein> ${SKEIN_MPIEXEC}
              ${CMAKE_CURRENT_BINARY_DIR}/mpi/${name} ${PROJECT_SOURCE_DIR}/${scenario} ${words})
    set_tests_properties(mpi.byte_identity.${name} PROPERTIES LABELS mpi TIMEOUT 600)
  endforeach()
  add_test(NAME mpi.failures
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi/failures.sh $<TARGET_FILE:skein> ${SKEIN_MPIEXEC}
            ${CMAKE_CURRENT_BINARY_DIR}/mpi/failures ${PROJECT_SOURCE_DIR})
  set_tests_properties(mpi.failures PROPERTIES LABELS mpi TIMEOUT 300)
endif()
