cmake_minimum_required(VERSION 3.25)
project(skein VERSION 0.2.0 LANGUAGES CXX
        DESCRIPTION "Distributed model predictive control for multi-agent systems")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SKEIN_WITH_NLOPT "Build the NLopt gradient backends" ON)
option(SKEIN_WITH_IPOPT "Build the Ipopt backend" ON)
option(SKEIN_WITH_PAGMO "Build the pagmo2 backends (pagmo:<algorithm>)" ON)
option(SKEIN_WITH_MPI "Build the MPI transport (Boost.MPI over Open MPI)" ON)
option(SKEIN_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SKEIN_BUILD_EXAMPLES "Build the documented examples (run by ctest)" ON)
option(SKEIN_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(SKEIN_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
set(SKEIN_SANITIZE "" CACHE STRING
    "Sanitizers for every target, as -fsanitize= takes them: \"address,undefined\" or \"thread\"")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
# skein's libraries are shared (cmake/SkeinLibrary.cmake); installed binaries find them
# beside themselves.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(SkeinLibrary)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost 1.74 REQUIRED)  # Boost.DLL, header-only, for run-time plugins
# Batch evaluation in SIMD lanes (framework/include/skein/framework/lanes/): Highway's
# vectors and run-time dispatch, SLEEF's sin, cos and atan2 (the same bits on every target).
find_package(hwy REQUIRED)
find_library(SLEEF_LIBRARY sleef REQUIRED)
find_path(SLEEF_INCLUDE_DIR sleef.h REQUIRED)

# The MPI transport (mpi/): Boost.MPI over Open MPI. Off, `skein run` under mpirun says
# that this build cannot share a run between ranks.
if(SKEIN_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  find_package(Boost 1.74 COMPONENTS mpi)
  if(NOT MPI_CXX_FOUND OR NOT Boost_MPI_FOUND)
    message(FATAL_ERROR "SKEIN_WITH_MPI is ON but Open MPI or Boost.MPI was not found: run "
                        "scripts/setup (it installs libopenmpi-dev, openmpi-bin and "
                        "libboost-mpi-dev) or configure with -DSKEIN_WITH_MPI=OFF")
  endif()
  find_program(SKEIN_MPIEXEC NAMES mpiexec mpirun HINTS ${MPIEXEC_EXECUTABLE})
endif()

# Warnings are part of the build, not an afterthought.
add_library(skein_warnings INTERFACE)
target_compile_options(skein_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
# GCC 12 reports a false -Wrestrict inside libstdc++ for `"literal" + std::string&&`
# (GCC bug 105329, fixed in GCC 13); it says nothing about skein's code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(skein_warnings INTERFACE -Wno-restrict)
endif()

# Sanitizers apply to every target so that a report can point at any of skein's code;
# prebuilt dependencies (yaml-cpp, oneTBB, GoogleTest) stay uninstrumented. Every
# report halts the program (except ThreadSanitizer's, which halt via TSAN_OPTIONS), so
# a sanitizer finding fails its test instead of scrolling past.
if(SKEIN_SANITIZE)
  add_compile_options(-fsanitize=${SKEIN_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${SKEIN_SANITIZE})
  if(NOT SKEIN_SANITIZE MATCHES "thread")
    add_compile_options(-fno-sanitize-recover=all)
  endif()
endif()
if(SKEIN_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SKEIN_BUILD_FUZZERS needs clang (libFuzzer): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage feedback from every library the fuzz targets link; the targets add
  # -fsanitize=fuzzer (libFuzzer's main) themselves.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

add_subdirectory(framework)
add_subdirectory(scenario)
if(SKEIN_WITH_MPI)
  add_subdirectory(mpi)
endif()
add_subdirectory(experiment)
add_subdirectory(solvers)
add_subdirectory(formation)
add_subdirectory(plugins)
add_subdirectory(cli)

if(SKEIN_BUILD_EXAMPLES OR SKEIN_BUILD_TESTS)
  enable_testing()
endif()
if(SKEIN_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(SKEIN_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(SKEIN_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
if(SKEIN_SANITIZE)
  add_subdirectory(tests/sanitizers)
endif()
if(SKEIN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  # pagmo2 (Debian's libpagmo-dev) is optional: only the side-by-side DE benchmark
  # needs it, and a build without it skips that one program.
  find_package(pagmo CONFIG QUIET)
  add_subdirectory(bench)
endif()

# ---- install and export: find_package(skein CONFIG) ----
install(EXPORT skeinTargets
        NAMESPACE skein::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/skein)
configure_package_config_file(cmake/skeinConfig.cmake.in
        ${PROJECT_BINARY_DIR}/skeinConfig.cmake
        INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/skein)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/skeinConfigVersion.cmake
        COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/skeinConfig.cmake ${PROJECT_BINARY_DIR}/skeinConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/skein)
install(DIRECTORY scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/skein/scenarios)
