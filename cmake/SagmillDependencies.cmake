# Every dependency comes from Debian 12 packages. A missing one stops configure
# with the package to install (scripts/install-deps.sh installs them all).

macro(sagmill_require package debian_package)
  find_package(${package} ${ARGN} QUIET)
  if(NOT ${package}_FOUND)
    message(FATAL_ERROR
      "sagmill needs ${package}. On Debian 12: apt-get install ${debian_package} "
      "(or run scripts/install-deps.sh, which installs every dependency).")
  endif()
endmacro()

sagmill_require(Eigen3 libeigen3-dev 3.3 CONFIG)
sagmill_require(SUNDIALS libsundials-dev CONFIG)
sagmill_require(NLopt libnlopt-dev CONFIG)
sagmill_require(assimp libassimp-dev CONFIG)
sagmill_require(OpenMP "g++ (libgomp1)")
sagmill_require(tomlplusplus libtomlplusplus-dev CONFIG)
sagmill_require(nlohmann_json nlohmann-json3-dev CONFIG)
sagmill_require(CLI11 libcli11-dev CONFIG)
sagmill_require(Boost libboost-math-dev 1.74)
find_package(BulletDouble MODULE)
if(NOT BulletDouble_FOUND)
  message(FATAL_ERROR "sagmill needs Bullet (double precision). On Debian 12: apt-get install libbullet-dev")
endif()

if(SAGMILL_BUILD_TESTS)
  sagmill_require(GTest "libgtest-dev libgmock-dev" CONFIG)
endif()
if(SAGMILL_BUILD_BENCHMARKS)
  sagmill_require(benchmark libbenchmark-dev CONFIG)
endif()
if(SAGMILL_WITH_MPI)
  sagmill_require(MPI "libopenmpi-dev openmpi-bin" COMPONENTS CXX)
endif()

# CVODE with the serial vector and the dense matrix / linear solver it uses.
add_library(sagmill_sundials INTERFACE)
target_link_libraries(sagmill_sundials INTERFACE
  SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
install(TARGETS sagmill_sundials EXPORT sagmillTargets)

# The Python module (python/, docs/python.md): on by default when pybind11 is found. Debian's
# /usr/bin/python3 is the interpreter with Debian's python3-dev, python3-numpy and pybind11
# (a python3 earlier in PATH, e.g. pyenv's, has none of them), unless Python_EXECUTABLE says.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 QUIET COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
# Not in a sanitizer or fuzz build: an instrumented extension needs the sanitizer runtime
# loaded before the interpreter starts (LD_PRELOAD), which nothing here sets up.
if(pybind11_FOUND AND NOT SAGMILL_SANITIZE AND NOT SAGMILL_FUZZ)
  set(_sagmill_python_default ON)
else()
  set(_sagmill_python_default OFF)
endif()
option(SAGMILL_WITH_PYTHON "Build the sagmill Python module (needs pybind11-dev, python3-dev)"
       ${_sagmill_python_default})
if(SAGMILL_WITH_PYTHON AND NOT pybind11_FOUND)
  message(FATAL_ERROR
    "SAGMILL_WITH_PYTHON=ON needs pybind11 and Python's headers. On Debian 12: apt-get install "
    "pybind11-dev python3-dev python3-numpy (or run scripts/install-deps.sh)")
endif()
if(SAGMILL_WITH_PYTHON AND (SAGMILL_SANITIZE OR SAGMILL_FUZZ))
  message(FATAL_ERROR "SAGMILL_WITH_PYTHON=ON with SAGMILL_SANITIZE or SAGMILL_FUZZ: the "
                      "Python module is not built instrumented; configure it in a plain build")
endif()
