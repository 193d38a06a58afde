# Speed lives here, never in unit tests. Run: build/bin/skein_bench
add_executable(skein_bench solver_bench.cpp)
target_link_libraries(skein_bench PRIVATE skein_framework skein_solvers skein_rendezvous skein_formation skein_plugins
                      benchmark::benchmark skein_warnings)
target_compile_definitions(skein_bench PRIVATE SKEIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
