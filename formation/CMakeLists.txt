skein_add_library(skein_formation EXPORT_NAME formation
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES
    src/fixed_wing.cpp
    src/formation_geometry.cpp
    src/formation_costs.cpp
    src/random_start.cpp
    src/formation_setup.cpp
    src/formation_metrics.cpp
    src/formation_plugin.cpp
    src/circle_guidance.cpp
    src/circle_controller.cpp
    src/flight_holds.cpp
    src/mission.cpp
    src/mission_controller.cpp)
target_link_libraries(skein_formation PUBLIC skein_framework)
