# The layers as the tree shows them (docs/guide.md, "The concepts"): a header or source
# includes only its own layer and those below it, and the core links no YAML.
#
#   framework:  optimization < mpc < loop, metrics beside loop (metrics may read the
#               loop's record); no framework file includes the scenario, experiment or
#               any higher library
#   scenario:   no experiment, solvers or plugin headers
#
# Run by ctest as layers.includes with -DSOURCE_DIR=... -DFRAMEWORK_LIBRARY=<the built
# libskein_framework> -DREADELF=<readelf, when there is one>.
set(failures "")

# Every skein header a file includes, as "skein/<...>.hpp".
function(included_headers file out)
  file(STRINGS ${file} lines REGEX "^#include [<\"]skein/")
  set(headers "")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^#include [<\"](skein/[^>\"]+)[>\"].*" "\\1" header "${line}")
    list(APPEND headers ${header})
  endforeach()
  set(${out} ${headers} PARENT_SCOPE)
endfunction()

# Fails every file under `dir` (globbed, relative to SOURCE_DIR) that includes a header
# matching `forbidden` (a regular expression), saying which layer it broke.
function(forbid dir forbidden why)
  file(GLOB_RECURSE files ${SOURCE_DIR}/${dir}/*.hpp ${SOURCE_DIR}/${dir}/*.cpp)
  foreach(file IN LISTS files)
    included_headers(${file} headers)
    foreach(header IN LISTS headers)
      if(header MATCHES "${forbidden}")
        file(RELATIVE_PATH shown ${SOURCE_DIR} ${file})
        string(APPEND failures "  ${shown} includes ${header}: ${why}\n")
      endif()
    endforeach()
  endforeach()
  set(failures "${failures}" PARENT_SCOPE)
endfunction()

set(core framework/include/skein/framework)
forbid(${core}/optimization "^skein/framework/(mpc|loop|metrics)/|^skein/(scenario|experiment|solvers|formation|rendezvous|plugins|mpi)/"
       "the optimization layer is the framework's lowest")
forbid(${core}/mpc "^skein/framework/(loop|metrics)/|^skein/(scenario|experiment|solvers|formation|rendezvous|plugins|mpi)/"
       "the MPC layer sits below the loop")
forbid(${core}/loop "^skein/framework/metrics/|^skein/(scenario|experiment|solvers|formation|rendezvous|plugins|mpi)/"
       "the loop layer is the framework's highest")
forbid(${core}/metrics "^skein/(scenario|experiment|solvers|formation|rendezvous|plugins|mpi)/"
       "metrics read a run record and nothing above the framework")
forbid(framework/src "^skein/(scenario|experiment|solvers|formation|rendezvous|plugins|mpi)/"
       "the framework's sources stay in the framework")
forbid(scenario "^skein/(experiment|solvers|formation|rendezvous|plugins|mpi)/"
       "the scenario layer sits below the experiment layer, the solvers and the plugins")

# The core reads no files: no YAML in its headers, sources or link line.
file(GLOB_RECURSE core_files ${SOURCE_DIR}/framework/*.hpp ${SOURCE_DIR}/framework/*.cpp)
foreach(file IN LISTS core_files)
  file(STRINGS ${file} yaml REGEX "#include [<\"]yaml-cpp/")
  if(yaml)
    file(RELATIVE_PATH shown ${SOURCE_DIR} ${file})
    string(APPEND failures "  ${shown} includes yaml-cpp: scenario files are the scenario layer's\n")
  endif()
endforeach()
if(READELF AND FRAMEWORK_LIBRARY)
  execute_process(COMMAND ${READELF} -d ${FRAMEWORK_LIBRARY} OUTPUT_VARIABLE dynamic)
  if(dynamic MATCHES "yaml")
    string(APPEND failures "  ${FRAMEWORK_LIBRARY} links yaml-cpp\n")
  endif()
endif()

if(failures)
  message(FATAL_ERROR "files that reach above their layer:\n${failures}")
endif()
message(STATUS "every file keeps to its layer; the core links no YAML")
