# Configures and builds the tool with SKEIN_WITH_NLOPT=OFF, SKEIN_WITH_IPOPT=OFF and
# SKEIN_WITH_MPI=OFF, then checks that the gradient backends stay listed, answer "not
# compiled in" and that asking for one is bad input (exit 2) that writes nothing; and
# that under mpirun (when there is one) it says it cannot share a run, and writes nothing.
#
# Only the `skein` target is built, and without optimisation or debug information: the
# checks list solvers and read error messages, which no run's speed touches, and an
# unoptimised build of the tree compiles several times faster; as a unity build
# (CMAKE_UNITY_BUILD), each library's sources compile as a few files, which parse the
# shared headers once each instead of once a source. CXX_COMPILER and
# CXX_COMPILER_LAUNCHER (e.g. ccache), when given, are passed on.
file(REMOVE_RECURSE ${WORK_DIR})
include(${CMAKE_CURRENT_LIST_DIR}/step.cmake)
set(configure_args -S ${SOURCE_DIR} -B ${WORK_DIR} -DCMAKE_BUILD_TYPE=Debug
    -DCMAKE_CXX_FLAGS_DEBUG=-O0 -DCMAKE_UNITY_BUILD=ON -DSKEIN_WITH_NLOPT=OFF -DSKEIN_WITH_IPOPT=OFF
    -DSKEIN_WITH_MPI=OFF -DSKEIN_BUILD_TESTS=OFF -DSKEIN_BUILD_EXAMPLES=OFF
    -DSKEIN_BUILD_BENCHMARKS=OFF -DSKEIN_BUILD_FUZZERS=OFF)
if(CXX_COMPILER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
endif()
if(CXX_COMPILER_LAUNCHER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_COMPILER_LAUNCHER})
endif()
step("configure" ${CMAKE_COMMAND} ${configure_args})
step("build" ${CMAKE_COMMAND} --build ${WORK_DIR} --target skein -j2)
step("list" ${WORK_DIR}/bin/skein solvers)
foreach(expected "ipopt — .*\\[not compiled in \\(SKEIN_WITH_IPOPT=OFF\\)\\]"
                 "nlopt:slsqp — .*\\[not compiled in \\(SKEIN_WITH_NLOPT=OFF\\)\\]")
  if(NOT last_output MATCHES "${expected}")
    message(FATAL_ERROR "skein solvers does not show '${expected}':\n${last_output}")
  endif()
endforeach()
execute_process(COMMAND ${WORK_DIR}/bin/skein run ${SOURCE_DIR}/scenarios/rendezvous-4.yaml
                        --solver nlopt:lbfgs --out ${WORK_DIR}/never
                RESULT_VARIABLE status ERROR_VARIABLE err)
if(NOT status EQUAL 2 OR NOT err MATCHES "solver 'nlopt:lbfgs' is not compiled in" OR
   EXISTS ${WORK_DIR}/never)
  message(FATAL_ERROR "asking for a compiled-out backend gave status ${status}: ${err}")
endif()

find_program(mpiexec NAMES mpiexec mpirun)
if(mpiexec)
  execute_process(COMMAND ${mpiexec} --allow-run-as-root --oversubscribe -np 2
                          ${WORK_DIR}/bin/skein run ${SOURCE_DIR}/scenarios/rendezvous-4.yaml
                          --out ${WORK_DIR}/never_shared
                  RESULT_VARIABLE status ERROR_VARIABLE err OUTPUT_VARIABLE out)
  if(status EQUAL 0 OR NOT err MATCHES "this skein was built without MPI \\(SKEIN_WITH_MPI=OFF\\)" OR
     EXISTS ${WORK_DIR}/never_shared)
    message(FATAL_ERROR "a build without MPI under mpirun gave status ${status}: ${err}${out}")
  endif()
endif()
