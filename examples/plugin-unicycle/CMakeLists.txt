# A skein plugin built outside skein's tree, against an installed skein:
#
#   cmake --install build --prefix ~/skein          (in skein's checkout)
#   cmake -S examples/plugin-unicycle -B build-unicycle -DCMAKE_PREFIX_PATH=~/skein
#   cmake --build build-unicycle
#   ~/skein/bin/skein run examples/plugin-unicycle/hexagon.yaml \
#       --plugin build-unicycle/libskein_unicycle.so
#
# It adds the problem type `unicycle` and the solver `unicycle:coordinate-search`;
# check_unicycle_derivatives checks the plugin's exact derivatives.
cmake_minimum_required(VERSION 3.25)
project(skein_unicycle LANGUAGES CXX)

# A plugin runs inside the `skein` tool and shares its libraries, so it is built
# against exactly the skein it runs in: the tool refuses any other version by name.
find_package(skein 0.2.0 EXACT CONFIG REQUIRED)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

# The model and the cost, compiled once for the plugin and the derivative check below.
# unicycle_lanes.cpp is the model's and the heading term's SIMD lane versions: Highway's
# foreach_target.h compiles it once per target, re-including it by its name.
add_library(unicycle_model OBJECT unicycle.cpp formation_cost.cpp unicycle_lanes.cpp)
set_target_properties(unicycle_model PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(unicycle_model PUBLIC skein::framework)
target_include_directories(unicycle_model PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

add_library(skein_unicycle MODULE
  formation_config.cpp
  formation_metrics.cpp
  formation_problem.cpp
  coordinate_search.cpp
  register_plugin.cpp)
target_link_libraries(skein_unicycle PRIVATE unicycle_model skein::scenario skein::experiment)

# Not part of the plugin: a program that checks its exact derivatives against central
# differences (the install.plugin_unicycle test runs it).
add_executable(check_unicycle_derivatives check_derivatives.cpp)
target_link_libraries(check_unicycle_derivatives PRIVATE unicycle_model skein::framework)

foreach(target unicycle_model skein_unicycle check_unicycle_derivatives)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
  # GCC 12 reports a false -Wrestrict inside libstdc++ for `"literal" + std::string&&`
  # (GCC bug 105329, fixed in GCC 13).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
endforeach()
