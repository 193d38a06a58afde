add_library(skein_framework
  src/error.cpp
  src/random.cpp
  src/options.cpp
  src/horizon.cpp
  src/control_sequence.cpp
  src/prediction.cpp
  src/cost.cpp
  src/local_problem.cpp
  src/mpc_problem.cpp
  src/solver.cpp
  src/solver_registry.cpp
  src/network.cpp
  src/mpc_controller.cpp
  src/dmpc_loop.cpp
  src/scenario_node.cpp
  src/scenario.cpp
  src/plugin.cpp
  src/run_record.cpp
  src/recorder.cpp
  src/scenario_run.cpp
)
add_library(skein::framework ALIAS skein_framework)
set_target_properties(skein_framework PROPERTIES EXPORT_NAME framework OUTPUT_NAME skein_framework)
target_include_directories(skein_framework PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(skein_framework
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json TBB::tbb $<BUILD_INTERFACE:skein_warnings>)
install(TARGETS skein_framework EXPORT skeinTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
