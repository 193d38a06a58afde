# Installs the build tree into a scratch prefix, builds examples/plugin-unicycle against
# it with find_package(skein CONFIG), as a user writing a plugin would, and drives the
# plugin with the *installed* `skein`: `plugins` and `solvers` list what it adds, and
# `run` flies the hexagon scenario with three solvers chosen by name — the plugin's
# own, an evolutionary one of skein's and a gradient one (which needs the plugin's exact
# derivatives, checked first against central differences) — each judged by the
# plugin's metrics in summary.json.
#
# Bounds, from the measured runs (seed 3; pre-dmpc-de also seeds 1-6): formed at
# 7.4-8.4 s, final largest slot error 2e-5-0.072 m, closest pair 1.60-1.67 m. Without
# the separation term the closest pair is 0.11 m, so the closest-pair bound has teeth.
file(REMOVE_RECURSE ${WORK_DIR})
include(${CMAKE_CURRENT_LIST_DIR}/step.cmake)

set(prefix ${WORK_DIR}/prefix)
set(skein ${prefix}/bin/skein)
set(example ${SOURCE_DIR}/examples/plugin-unicycle)
set(plugin ${WORK_DIR}/build/libskein_unicycle.so)

step("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
set(configure_args -S ${example} -B ${WORK_DIR}/build -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_BUILD_TYPE=Release)
if(CXX_COMPILER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
endif()
if(CXX_COMPILER_LAUNCHER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER_LAUNCHER=${CXX_COMPILER_LAUNCHER})
endif()
step("configure plugin" ${CMAKE_COMMAND} ${configure_args})
step("build plugin" ${CMAKE_COMMAND} --build ${WORK_DIR}/build --parallel 2)
if(NOT EXISTS ${plugin})
  message(FATAL_ERROR "the plugin's build made no ${plugin}")
endif()
# The dynamics' and terms' derivatives, which the gradient solver below relies on,
# against central differences.
step("check the plugin's derivatives" ${WORK_DIR}/build/check_unicycle_derivatives)
message(STATUS "${last_output}")

# expect_in(<what> <text> <fragment>...): every fragment occurs in the text.
function(expect_in what text)
  foreach(fragment IN LISTS ARGN)
    string(FIND "${text}" "${fragment}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "${what} lacks '${fragment}':\n${text}")
    endif()
  endforeach()
endfunction()

step("skein plugins --plugin" ${skein} plugins --plugin ${plugin})
expect_in("skein plugins --plugin" "${last_output}"
  "unicycle — ground robots" "formation.radius_m" "reference.velocity_mps"
  "robots[].position_m" "unicycle.slot" "unicycle.separation" "unicycle.effort"
  "unicycle.heading"
  # the built-in ones are still there
  "rendezvous")
step("skein solvers --plugin" ${skein} solvers --plugin ${plugin})
expect_in("skein solvers --plugin" "${last_output}"
  "unicycle:coordinate-search — compass search" "max_evaluations" "pre-dmpc-de" "nlopt:slsqp")

# metric(<out-var> <summary.json text> <name>): the metric's value; fails on null.
function(metric out json name)
  string(JSON type TYPE "${json}" metrics ${name})
  if(NOT type STREQUAL "NUMBER")
    message(FATAL_ERROR "summary.json: metric ${name} is ${type}, not a number")
  endif()
  string(JSON value GET "${json}" metrics ${name})
  set(${out} ${value} PARENT_SCOPE)
endfunction()

# check_run(<run directory> <solver>): the run's summary meets the bounds above.
function(check_run dir solver)
  file(READ ${dir}/summary.json json)
  string(JSON ran GET "${json}" solver)
  if(NOT ran STREQUAL solver)
    message(FATAL_ERROR "${dir}: summary.json names solver '${ran}', not '${solver}'")
  endif()
  metric(formed_at "${json}" formed_at_s)
  metric(final_error "${json}" final_max_slot_error_m)
  metric(closest "${json}" min_separation_m)
  metric(too_close "${json}" ticks_below_separation)
  message(STATUS "${solver}: formed at ${formed_at} s, final largest slot error "
                 "${final_error} m, closest pair ${closest} m")
  if(NOT formed_at LESS 12 OR NOT final_error LESS 0.2 OR NOT closest GREATER 1.0
     OR NOT too_close EQUAL 0)
    message(FATAL_ERROR "${solver}: the hexagon is not held as expected (formed at < 12 s, "
                        "final error < 0.2 m, closest pair > separation_m = 1 m, no tick "
                        "below it): formed at ${formed_at} s, final error ${final_error} m, "
                        "closest pair ${closest} m, ${too_close} ticks below")
  endif()
endfunction()

foreach(solver unicycle:coordinate-search pre-dmpc-de nlopt:slsqp)
  string(REPLACE ":" "-" dir ${solver})
  step("skein run --plugin --solver ${solver}" ${skein} run ${example}/hexagon.yaml
       --plugin ${plugin} --solver ${solver} --out ${WORK_DIR}/runs/${dir} --quiet)
  check_run(${WORK_DIR}/runs/${dir} ${solver})
endforeach()

# The same scenario naming the plugin itself, relative to the scenario file.
file(READ ${example}/hexagon.yaml scenario)
file(WRITE ${WORK_DIR}/hexagon-with-plugin.yaml
     "${scenario}plugins: [build/libskein_unicycle.so]\n")
step("skein run with plugins: in the scenario" ${skein} run ${WORK_DIR}/hexagon-with-plugin.yaml
     --out ${WORK_DIR}/runs/from-scenario --quiet)
check_run(${WORK_DIR}/runs/from-scenario unicycle:coordinate-search)
