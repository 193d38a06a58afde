# Installs the build tree into a scratch prefix, builds tests/consumer against it with
# find_package(skein CONFIG), and runs the result.
file(REMOVE_RECURSE ${WORK_DIR})
function(step description)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${description} failed (${status}):\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()
step("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
step("configure consumer" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${WORK_DIR}/build
     -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release
     -DSKEIN_EXAMPLE_SOURCE=${SOURCE_DIR}/examples/minimise_function.cpp)
step("build consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
step("run consumer" ${WORK_DIR}/build/consumer)
message(STATUS "consumer printed: ${last_output}")
if(NOT EXISTS ${WORK_DIR}/prefix/bin/skein OR NOT EXISTS ${WORK_DIR}/prefix/include/skein/framework/solver.hpp)
  message(FATAL_ERROR "install tree lacks the tool or the public headers")
endif()
if(EXISTS ${WORK_DIR}/prefix/include/skein/framework/src)
  message(FATAL_ERROR "private sources were installed")
endif()
