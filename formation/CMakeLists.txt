skein_add_library(skein_formation EXPORT_NAME formation
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES
    src/fixed_wing.cpp
    src/formation_geometry.cpp
    src/formation_costs.cpp
    src/formation_lanes.cpp
    src/random_start.cpp
    src/agent_costs.cpp
    src/vehicle_setup.cpp
    src/mission_setup.cpp
    src/formation_setup.cpp
    src/leader_takeover.cpp
    src/takeover_report.cpp
    src/common_metrics.cpp
    src/assembly_metrics.cpp
    src/mission_metrics.cpp
    src/formation_metrics.cpp
    src/formation_headline.cpp
    src/formation_plugin.cpp
    src/paper_figures.cpp
    src/circle_guidance.cpp
    src/circle_controller.cpp
    src/flight_holds.cpp
    src/mission.cpp
    src/orbit_exit.cpp
    src/mission_controller.cpp)
# The formation plugin reports its runs through the experiment layer's optional
# interfaces (its headline, the paper's published figures).
target_link_libraries(skein_formation PUBLIC skein_experiment)

# The paper's published figures, from the repository's copy, compiled in so that a
# comparison can print them beside ours with nothing from outside the build.
find_package(nlohmann_json 3.10 REQUIRED)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/data/paper-results.json SKEIN_PAPER_RESULTS_JSON)
configure_file(src/paper_results_json.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/paper_results_json.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/data/paper-results.json)
target_include_directories(skein_formation PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# foreach_target.h re-includes formation_lanes.cpp by its name on the include path.
target_include_directories(skein_formation PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(skein_formation PRIVATE nlohmann_json::nlohmann_json)
# foreach_target.h re-includes the lane source per target: not in a unity build.
set_source_files_properties(src/formation_lanes.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
