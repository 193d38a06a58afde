# The experiment layer between the DMPC core and the `skein` tool: run directories,
# comparisons of solvers, comparisons on the same local problems, and report.html.
skein_add_library(skein_experiment EXPORT_NAME experiment
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES
    src/headline.cpp
    src/output_directory.cpp
    src/recorder.cpp
    src/report.cpp
    src/result_text.cpp
    src/comparison.cpp
    src/problem_comparison.cpp)
target_link_libraries(skein_experiment PUBLIC skein_scenario PRIVATE nlohmann_json::nlohmann_json)
