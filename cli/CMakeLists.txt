add_executable(skein main.cpp run_command.cpp compare_command.cpp list_commands.cpp
  plot_command.cpp plotting.cpp progress.cpp)
target_link_libraries(skein PRIVATE skein_framework skein_solvers skein_plugins CLI11::CLI11 skein_warnings)
install(TARGETS skein EXPORT skeinTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The plotting script, beside the tool in the build tree and installed with it: skein
# looks for it at <bin>/../share/skein/skein_plot.py.
configure_file(skein_plot.py ${PROJECT_BINARY_DIR}/share/skein/skein_plot.py COPYONLY)
install(PROGRAMS skein_plot.py DESTINATION ${CMAKE_INSTALL_DATADIR}/skein)
