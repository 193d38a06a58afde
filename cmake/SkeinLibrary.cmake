# skein_add_library(<target> EXPORT_NAME <name> INCLUDE_DIRS <dir>... SOURCES <file>...)
#
# One skein library: a shared library `<target>` with the alias `skein::<name>`,
# exported under that name, its public headers from INCLUDE_DIRS (each holding a
# `skein/` tree), installed with the headers. Dependencies are added by the caller.
#
# Shared, so that a run-time plugin links the very libraries the `skein` tool runs (one
# copy of every registry and type in the process), and so that a consumer links skein
# alone: the backends' libraries (NLopt, Ipopt, yaml-cpp, oneTBB) are private to it.
# skein makes no binary-compatibility promise between versions, so the libraries carry
# no soname version: the plugin loader checks versions itself and names both.
function(skein_add_library target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "EXPORT_NAME" "INCLUDE_DIRS;SOURCES")
  add_library(${target} SHARED ${arg_SOURCES})
  add_library(skein::${arg_EXPORT_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${arg_EXPORT_NAME} OUTPUT_NAME ${target})
  foreach(dir IN LISTS arg_INCLUDE_DIRS)
    target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${dir}>)
    install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endforeach()
  target_include_directories(${target} PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # Public headers use C++20: consumers of the exported targets need it too.
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:skein_warnings>)
  # Calls inside a library stay direct (and inlinable), as in a static build; nothing
  # outside skein interposes its functions.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -fno-semantic-interposition)
  endif()
  install(TARGETS ${target} EXPORT skeinTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()
