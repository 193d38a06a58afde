add_executable(skein main.cpp run_command.cpp compare_command.cpp list_commands.cpp
  command_line.cpp registries.cpp
  plot_command.cpp plotting.cpp progress.cpp output_flags.cpp processes.cpp)
target_link_libraries(skein PRIVATE skein_framework skein_scenario skein_experiment skein_solvers skein_plugins CLI11::CLI11 skein_warnings)
if(SKEIN_WITH_MPI)
  target_link_libraries(skein PRIVATE skein_mpi)
  target_compile_definitions(skein PRIVATE SKEIN_WITH_MPI=1)
endif()
install(TARGETS skein EXPORT skeinTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The plotting script, installed with the tool; skein finds it by its path relative to
# the tool's own directory, which the build tree mirrors.
file(RELATIVE_PATH skein_plot_from_bin /prefix/${CMAKE_INSTALL_BINDIR}
     /prefix/${CMAKE_INSTALL_DATADIR}/skein/skein_plot.py)
target_compile_definitions(skein PRIVATE SKEIN_PLOT_SCRIPT_FROM_BIN="${skein_plot_from_bin}")
configure_file(skein_plot.py ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${skein_plot_from_bin} COPYONLY)
install(PROGRAMS skein_plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/skein)
