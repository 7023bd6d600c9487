# Integration tests: the apps run as a user runs them, and the installed package is
# consumed by an outside CMake project.
set(SAGMILL_INTEGRATION_SOURCES test_sag_theory.cpp test_faults.cpp)
foreach(extra test_sag_dem.cpp test_sag_sweep.cpp test_sag_fit.cpp test_sag_control.cpp
              test_pipeline.cpp)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${extra}")
    list(APPEND SAGMILL_INTEGRATION_SOURCES ${extra})
  endif()
endforeach()
sagmill_add_gtest(test_integration
  SOURCES ${SAGMILL_INTEGRATION_SOURCES}
  DEPS sagmill::io sagmill::analytic nlohmann_json::nlohmann_json
  LABELS integration)
# Test inputs of the integration tests, the source tree (scripts), and mpiexec for the MPI
# sweep test (an MPI build has it: CI builds with SAGMILL_WITH_MPI=ON).
target_compile_definitions(test_integration PRIVATE
  SAGMILL_TEST_INTEGRATION_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SAGMILL_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(SAGMILL_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_compile_definitions(test_integration PRIVATE SAGMILL_TEST_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
# The apps must be built before their tests run.
foreach(app sag_theory sag_dem sag_sweep sag_fit sag_control)
  if(TARGET ${app})
    add_dependencies(test_integration ${app})
  endif()
endforeach()

add_test(NAME consumer_project
  COMMAND ${CMAKE_COMMAND}
    -DSAGMILL_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-test
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(consumer_project PROPERTIES LABELS integration TIMEOUT 900)

# examples/consumer, the documented example of the library (DEM run, response surface,
# control scenario), built and run against a fresh install the same way. Each regex is
# one stage's result line. It is documentation, so it compiles without a warning too.
set(_example_expect
  "DEM: NZ [0-9.]+ [+]- [0-9.]+ particles, power -?[0-9.]+ [+]- [0-9.]+ W"
  "RSM: R.2 0[.]9[0-9]+"
  "control: improved +settling time [0-9.]+ s, overshoot -?[0-9.]+ %")
list(JOIN _example_expect "$<SEMICOLON>" _example_expect)
add_test(NAME example_consumer
  COMMAND ${CMAKE_COMMAND}
    -DSAGMILL_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/example-consumer-test
    -DEXECUTABLE=sagmill_example
    "-DCXX_FLAGS=-Wall -Wextra -Wpedantic -Werror"
    "-DEXPECT=${_example_expect}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(example_consumer PROPERTIES LABELS integration TIMEOUT 900)
