# The Python module's tests (pytest, Debian's python3-pytest), run by ctest against the
# build tree's package (build/python) and this build's apps (docs/python.md).
set(_env
  "PYTHONPATH=${SAGMILL_PYTHON_BUILD_DIR}"
  "SAGMILL_BIN_DIR=${PROJECT_BINARY_DIR}/apps"
  "SAGMILL_DATA_DIR=${PROJECT_SOURCE_DIR}/data"
  "SAGMILL_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest, numpy"
  RESULT_VARIABLE _sagmill_no_pytest OUTPUT_QUIET ERROR_QUIET)
if(_sagmill_no_pytest)
  message(WARNING "${Python_EXECUTABLE} has no pytest or numpy: the Python module's tests are "
                  "not registered (apt-get install python3-pytest python3-numpy)")
  set(_sagmill_python_tests "")
else()
  set(_sagmill_python_tests theory:unit fit:unit dem:integration control:integration
                            sweep:integration)
endif()
foreach(t IN LISTS _sagmill_python_tests)
  string(REPLACE ":" ";" _t "${t}")
  list(GET _t 0 name)
  list(GET _t 1 label)
  add_test(NAME python.${name}
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
            ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(python.${name} PROPERTIES LABELS "${label};python" TIMEOUT 600
                       ENVIRONMENT "${_env}")
endforeach()

# `import sagmill` from an install tree: installed into a private prefix, imported from
# there with PYTHONPATH at its site-packages folder, outside the build and source trees.
add_test(NAME python.install
  COMMAND ${CMAKE_COMMAND}
    -DSAGMILL_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
    -DPYTHON=${Python_EXECUTABLE}
    -DSITE_DIR=${SAGMILL_PYTHON_INSTALL_DIR}
    -DVERSION=${PROJECT_VERSION}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(python.install PROPERTIES LABELS "integration;python" TIMEOUT 600)
