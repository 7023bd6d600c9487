# ctest ConfigReference.UpToDate: generates the configuration reference into a temp file
# and fails if it differs from the committed docs/config-reference.md, so a changed key,
# default or range cannot land without its documentation.
# Arguments: -DGENERATOR= -DSOURCE_DIR= -DOUTPUT= -DBUILD_DIR=
execute_process(
  COMMAND "${GENERATOR}" --source-dir "${SOURCE_DIR}" --out "${OUTPUT}"
  RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "sagmill_config_reference failed (${result})")
endif()
execute_process(
  COMMAND ${CMAKE_COMMAND} -E compare_files "${OUTPUT}" "${SOURCE_DIR}/docs/config-reference.md"
  RESULT_VARIABLE differs)
if(NOT differs EQUAL 0)
  message(FATAL_ERROR
    "docs/config-reference.md is out of date (a reader's keys, defaults or ranges changed).\n"
    "Regenerate it with:\n  cmake --build ${BUILD_DIR} --target config-reference\n"
    "and commit it. Generated: ${OUTPUT}")
endif()
