# Developer tools, not installed.
#
# sagmill_config_reference runs every config reader with schema recording on and writes
# docs/config-reference.md; the target config-reference regenerates the committed file and
# the test ConfigReference.UpToDate fails when it is stale.
if(NOT (TARGET sagmill_sweep AND TARGET sagmill_control))
  return()
endif()

add_executable(sagmill_config_reference config_reference.cpp)
target_link_libraries(sagmill_config_reference PRIVATE sagmill::sweep sagmill::control
                      sagmill::dem sagmill::analytic sagmill::io sagmill_build_flags)

# SAGMILL_DATA_DIR: the readers' fallbacks (the default materials file, a scenario's model)
# resolve against this tree's data/, not an installed copy.
add_custom_target(config-reference
  COMMAND ${CMAKE_COMMAND} -E env SAGMILL_DATA_DIR=${PROJECT_SOURCE_DIR}/data
          $<TARGET_FILE:sagmill_config_reference> --source-dir ${PROJECT_SOURCE_DIR}
          --out ${PROJECT_SOURCE_DIR}/docs/config-reference.md
  DEPENDS sagmill_config_reference
  COMMENT "Regenerating docs/config-reference.md"
  VERBATIM)

if(SAGMILL_BUILD_TESTS)
  add_test(NAME ConfigReference.UpToDate
    COMMAND ${CMAKE_COMMAND}
            -DGENERATOR=$<TARGET_FILE:sagmill_config_reference>
            -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/config-reference.md
            -DBUILD_DIR=${PROJECT_BINARY_DIR}
            -P ${PROJECT_SOURCE_DIR}/cmake/CheckConfigReference.cmake)
  set_tests_properties(ConfigReference.UpToDate PROPERTIES
    LABELS unit
    ENVIRONMENT "SAGMILL_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endif()
