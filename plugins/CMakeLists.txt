skein_add_library(skein_rendezvous EXPORT_NAME rendezvous
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/rendezvous/include
  SOURCES
    rendezvous/src/rendezvous_plugin.cpp)
target_link_libraries(skein_rendezvous PUBLIC skein_scenario)

# Every problem plugin linked into the `skein` tool, registered under its name, and the
# loader of run-time plugins (Boost.DLL, header-only here: std::filesystem stands in for
# Boost.Filesystem, so nothing of Boost is linked).
skein_add_library(skein_plugins EXPORT_NAME plugins
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include
  SOURCES builtin_plugins.cpp plugin_loader.cpp)
target_link_libraries(skein_plugins PUBLIC skein_scenario
  PRIVATE skein_rendezvous skein_formation skein_solvers Boost::headers ${CMAKE_DL_LIBS})
target_compile_definitions(skein_plugins PRIVATE BOOST_DLL_USE_STD_FS)
