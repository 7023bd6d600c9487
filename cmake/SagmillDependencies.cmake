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
