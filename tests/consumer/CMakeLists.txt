# A separate project that uses an installed skein through find_package, as a user
# embedding the library would. Built and run by the install.find_package test.
cmake_minimum_required(VERSION 3.25)
project(skein_consumer LANGUAGES CXX)
find_package(skein 0.2 CONFIG REQUIRED)
add_executable(consumer ${SKEIN_EXAMPLE_SOURCE})
target_link_libraries(consumer PRIVATE skein::solvers skein::framework)
