# A developer tool, not installed.
#
# sagmill_config_reference runs every config reader with schema recording on and writes
# docs/config-reference.md; the target config-reference regenerates the committed file and
# the test ConfigReference.UpToDate fails when it is stale.
if(TARGET sagmill_sweep AND TARGET sagmill_control)
  add_executable(sagmill_config_reference config_reference.cpp)
  target_link_libraries(sagmill_config_reference PRIVATE sagmill::sweep sagmill::control
                        sagmill::dem sagmill::analytic sagmill::io sagmill_build_flags)
  # SAGMILL_DATA_DIR: the readers' fallbacks (the default materials file, a scenario's
  # model) resolve against this tree's data/, not an installed copy.
  add_custom_target(config-reference
    COMMAND ${CMAKE_COMMAND} -E env SAGMILL_DATA_DIR=${PROJECT_SOURCE_DIR}/data
            $<TARGET_FILE:sagmill_config_reference> --source-dir ${PROJECT_SOURCE_DIR}
            --out ${PROJECT_SOURCE_DIR}/docs/config-reference.md
    DEPENDS sagmill_config_reference
    COMMENT "Regenerating docs/config-reference.md"
    VERBATIM)
endif()
