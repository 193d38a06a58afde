# libFuzzer targets (SKEIN_BUILD_FUZZERS=ON, clang). The libraries they link are built
# with -fsanitize=fuzzer-no-link by the top-level CMakeLists.txt, so that the fuzzer
# sees coverage inside skein, not only in the target's own file. scripts/ci-sanitizers
# builds and runs them with AddressSanitizer and UndefinedBehaviorSanitizer.
add_executable(skein_scenario_fuzzer scenario_fuzzer.cpp)
target_compile_options(skein_scenario_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(skein_scenario_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_libraries(skein_scenario_fuzzer PRIVATE skein_framework skein_solvers skein_plugins
                      skein_warnings)
