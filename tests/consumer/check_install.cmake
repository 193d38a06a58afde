# Installs the build tree into a scratch prefix, builds tests/consumer against it with
# find_package(skein CONFIG), and runs the result.
file(REMOVE_RECURSE ${WORK_DIR})
include(${CMAKE_CURRENT_LIST_DIR}/step.cmake)
step("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
step("configure consumer" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${WORK_DIR}/build
     -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release
     -DSKEIN_EXAMPLE_SOURCE=${SOURCE_DIR}/examples/minimise_function.cpp)
step("build consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
step("run consumer" ${WORK_DIR}/build/consumer)
message(STATUS "consumer printed: ${last_output}")
if(NOT EXISTS ${WORK_DIR}/prefix/bin/skein OR NOT EXISTS ${WORK_DIR}/prefix/include/skein/framework/optimization/solver.hpp)
  message(FATAL_ERROR "install tree lacks the tool or the public headers")
endif()
if(NOT EXISTS ${WORK_DIR}/prefix/share/skein/skein_plot.py)
  message(FATAL_ERROR "install tree lacks the plotting script share/skein/skein_plot.py")
endif()
if(EXISTS ${WORK_DIR}/prefix/include/skein/framework/src)
  message(FATAL_ERROR "private sources were installed")
endif()
