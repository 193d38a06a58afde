add_executable(skein main.cpp run_command.cpp compare_command.cpp list_commands.cpp)
target_link_libraries(skein PRIVATE skein_framework skein_solvers skein_plugins CLI11::CLI11 skein_warnings)
install(TARGETS skein EXPORT skeinTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
