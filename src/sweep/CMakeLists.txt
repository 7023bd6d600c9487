# The cross-over sweep: case plans, per-case optimal speed, journal and resume, strategies
# over the dem run protocol, distribution (array shards; MPI ranks when SAGMILL_WITH_MPI).
file(GLOB SAGMILL_SWEEP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER SAGMILL_SWEEP_SOURCES EXCLUDE REGEX "mpi_(runner|stub)\\.cpp$")
if(SAGMILL_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  list(APPEND SAGMILL_SWEEP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mpi_runner.cpp)
  set(_sweep_mpi MPI::MPI_CXX)
else()
  list(APPEND SAGMILL_SWEEP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mpi_stub.cpp)
  set(_sweep_mpi "")
endif()
sagmill_add_module(sweep
  SOURCES ${SAGMILL_SWEEP_SOURCES}
  PUBLIC_DEPS sagmill::dem sagmill::io
  PRIVATE_DEPS tomlplusplus::tomlplusplus Eigen3::Eigen ${_sweep_mpi})
