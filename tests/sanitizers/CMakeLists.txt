# Programs for the sanitizer stages of CI (scripts/ci-sanitizers), not part of ctest.
add_executable(skein_dmpc_threads dmpc_threads.cpp)
target_link_libraries(skein_dmpc_threads PRIVATE skein_framework skein_solvers skein_plugins
                      skein_warnings)
target_compile_definitions(skein_dmpc_threads PRIVATE SKEIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
