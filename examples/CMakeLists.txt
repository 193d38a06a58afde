# Every example is a program the docs include; ctest builds and runs each one and
# checks what it prints.
function(skein_example name)
  add_executable(example_${name} ${name}.cpp)
  target_link_libraries(example_${name} PRIVATE skein_framework skein_solvers skein_warnings)
  add_test(NAME example.${name} COMMAND example_${name})
endfunction()

skein_example(minimise_function)
set_tests_properties(example.minimise_function PROPERTIES
  PASS_REGULAR_EXPRESSION "rosenbrock-6: cost [0-9.e-]+ after [0-9]+ generations .*x = \\(1\\.000")

skein_example(two_cart_mpc)
set_tests_properties(example.two_cart_mpc PROPERTIES
  PASS_REGULAR_EXPRESSION "cart 0 ends at -?[0-9.]+ m, cart 1 at [0-9.]+ m; closest approach [0-9.]+ m \\(kept apart: yes\\)")

skein_example(constrained_function)
set_tests_properties(example.constrained_function PROPERTIES
  PASS_REGULAR_EXPRESSION "ipopt +cost 17\\.01401[78], violation [0-9.e+-]+ \\(converged\\), x = \\(1\\.0000, 4\\.7430, 3\\.821[12], 1\\.3794\\)")

# A program of one's own sharing a run between MPI ranks (guide.md), run on 2 ranks.
if(SKEIN_WITH_MPI)
  add_executable(example_shared_run shared_run.cpp)
  target_link_libraries(example_shared_run PRIVATE skein_framework skein_solvers skein_plugins
                        skein_mpi skein_warnings)
  add_test(NAME example.shared_run
    COMMAND ${SKEIN_MPIEXEC} --allow-run-as-root --oversubscribe -np 2
            $<TARGET_FILE:example_shared_run> ${PROJECT_SOURCE_DIR}/scenarios/table7-10.yaml)
  set_tests_properties(example.shared_run PROPERTIES LABELS mpi
    PASS_REGULAR_EXPRESSION "10 agents shared by 2 ranks, [0-9]+ bytes exchanged; same as one process: yes")
endif()
