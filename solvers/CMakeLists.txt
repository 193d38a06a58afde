add_library(skein_solvers
  src/stopping_rule.cpp
  src/bounds_policy.cpp
  src/de.cpp
  src/builtin_solvers.cpp
)
add_library(skein::solvers ALIAS skein_solvers)
set_target_properties(skein_solvers PROPERTIES EXPORT_NAME solvers OUTPUT_NAME skein_solvers)
target_include_directories(skein_solvers PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(skein_solvers PUBLIC skein_framework PRIVATE $<BUILD_INTERFACE:skein_warnings>)
install(TARGETS skein_solvers EXPORT skeinTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
