add_library(skein_rendezvous
  rendezvous/src/double_integrator.cpp
  rendezvous/src/rendezvous_costs.cpp
  rendezvous/src/rendezvous_plugin.cpp
)
add_library(skein::rendezvous ALIAS skein_rendezvous)
set_target_properties(skein_rendezvous PROPERTIES EXPORT_NAME rendezvous OUTPUT_NAME skein_rendezvous)
target_include_directories(skein_rendezvous PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/rendezvous/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(skein_rendezvous PUBLIC skein_framework PRIVATE $<BUILD_INTERFACE:skein_warnings>)

# Every problem plugin linked into the `skein` tool, registered under its name.
add_library(skein_plugins builtin_plugins.cpp)
add_library(skein::plugins ALIAS skein_plugins)
set_target_properties(skein_plugins PROPERTIES EXPORT_NAME plugins OUTPUT_NAME skein_plugins)
target_include_directories(skein_plugins PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(skein_plugins PUBLIC skein_framework PRIVATE skein_rendezvous $<BUILD_INTERFACE:skein_warnings>)

install(TARGETS skein_rendezvous skein_plugins EXPORT skeinTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY rendezvous/include/ include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
