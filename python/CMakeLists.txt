# The sagmill Python module (docs/python.md): the compiled extension sagmill._sagmill over
# the library and the apps' own run objects (apps/dem_session.hpp), and the pure-Python
# package sagmill around it. Built into build/python/sagmill, so that PYTHONPATH=build/python
# imports it from the build tree; installed under SAGMILL_PYTHON_INSTALL_DIR of the prefix.
set(SAGMILL_PYTHON_INSTALL_DIR
    "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Where the sagmill Python package is installed, relative to the prefix")
set(SAGMILL_PYTHON_BUILD_DIR "${PROJECT_BINARY_DIR}/python" CACHE INTERNAL "")
set(_pkg "${SAGMILL_PYTHON_BUILD_DIR}/sagmill")

# The apps' static helper goes into a shared object here.
set_target_properties(sagmill_app_common PROPERTIES POSITION_INDEPENDENT_CODE ON)

# NO_EXTRAS: no LTO re-optimising the library inside the module (the apps link it plain).
pybind11_add_module(_sagmill MODULE NO_EXTRAS
  src/module.cpp src/theory.cpp src/dem.cpp src/rsm.cpp src/control.cpp src/sweep.cpp src/convert.cpp)
target_include_directories(_sagmill PRIVATE "${PROJECT_SOURCE_DIR}/apps" src)
target_link_libraries(_sagmill PRIVATE sagmill::sagmill sagmill_app_common OpenMP::OpenMP_CXX
                      sagmill_build_flags)
target_compile_definitions(_sagmill PRIVATE SAGMILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(_sagmill PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${_pkg}")

set(SAGMILL_PYTHON_VERSION "${PROJECT_VERSION}")
configure_file(sagmill/__init__.py.in "${_pkg}/__init__.py" @ONLY)
foreach(f _sagmill.pyi __init__.pyi py.typed)
  configure_file(sagmill/${f} "${_pkg}/${f}" COPYONLY)
endforeach()

install(TARGETS _sagmill LIBRARY DESTINATION "${SAGMILL_PYTHON_INSTALL_DIR}/sagmill")
install(FILES "${_pkg}/__init__.py" sagmill/_sagmill.pyi sagmill/__init__.pyi sagmill/py.typed
        DESTINATION "${SAGMILL_PYTHON_INSTALL_DIR}/sagmill")
