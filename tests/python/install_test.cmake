# Installs the build tree into a private prefix and imports sagmill from it.
#   -DSAGMILL_BUILD_DIR= the build tree   -DWORK_DIR= scratch (removed first)
#   -DPYTHON= the interpreter   -DSITE_DIR= the package folder under the prefix
#   -DVERSION= the project version __version__ must print
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
execute_process(COMMAND ${CMAKE_COMMAND} --install "${SAGMILL_BUILD_DIR}" --prefix "${prefix}"
  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed (${rc}):\n${err}")
endif()
# Nothing of the build or source tree on the path: only the prefix.
set(ENV{PYTHONPATH} "${prefix}/${SITE_DIR}")
unset(ENV{SAGMILL_DATA_DIR})
# The package and the data it finds (share/sagmill/data) are the prefix's.
set(script "import os, pathlib, sagmill; print(sagmill.__version__); \
p = pathlib.Path('${prefix}').resolve(); \
print(pathlib.Path(sagmill.__file__).resolve().is_relative_to(p)); \
print(pathlib.Path(os.environ['SAGMILL_DATA_DIR']).resolve().is_relative_to(p)); \
print(sagmill.theory(3.0, 1.2)['radius_m'])")
execute_process(COMMAND ${PYTHON} -c "${script}" WORKING_DIRECTORY "${WORK_DIR}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "import from the install tree failed (${rc}):\n${out}\n${err}")
endif()
if(NOT out STREQUAL "${VERSION}\nTrue\nTrue\n3.0\n")
  message(FATAL_ERROR "unexpected output of the installed module:\n${out}")
endif()
message(STATUS "installed sagmill ${VERSION} imports from ${prefix}/${SITE_DIR}")
