# Installs the built tree into a private prefix, then configures, builds and runs an
# outside project that uses find_package(sagmill CONFIG REQUIRED).
#
#   -DSAGMILL_BUILD_DIR=   the sagmill build tree to install
#   -DCONSUMER_SOURCE_DIR= the outside project
#   -DWORK_DIR=            scratch (removed first): prefix/ and build/
#   -DCXX_FLAGS=           CMAKE_CXX_FLAGS of the outside project (default: none)
#   -DEXECUTABLE=          the program to run in build/ (default: consumer)
#   -DEXPECT=              regexes (a list) its output must all match (default: the
#                          critical speed of tests/integration/consumer)
# The program runs with SAGMILL_DATA_DIR set to the prefix's share/sagmill/data, so the
# shipped data it reads is the installed copy.
file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
if(NOT DEFINED EXECUTABLE)
  set(EXECUTABLE consumer)
endif()
if(NOT DEFINED EXPECT)
  set(EXPECT "critical speed 1\\.80[0-9]+ rad/s")
endif()

function(run_step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "step failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run_step(${CMAKE_COMMAND} --install "${SAGMILL_BUILD_DIR}" --prefix "${prefix}")
run_step(${CMAKE_COMMAND} -S "${CONSUMER_SOURCE_DIR}" -B "${WORK_DIR}/build"
  -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}")
run_step(${CMAKE_COMMAND} --build "${WORK_DIR}/build" -j2)
set(ENV{SAGMILL_DATA_DIR} "${prefix}/share/sagmill/data")
run_step("${WORK_DIR}/build/${EXECUTABLE}")
message(STATUS "${EXECUTABLE} printed:\n${last_output}")
foreach(re IN LISTS EXPECT)
  if(NOT last_output MATCHES "${re}")
    message(FATAL_ERROR "${EXECUTABLE}'s output does not match '${re}':\n${last_output}")
  endif()
endforeach()
