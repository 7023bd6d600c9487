# The cross-over sweep: case plans, per-case optimal speed, journal and resume, strategies
# over the dem run protocol, distribution (array shards; MPI ranks when SAGMILL_WITH_MPI).
file(GLOB SAGMILL_SWEEP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
sagmill_add_module(sweep
  SOURCES ${SAGMILL_SWEEP_SOURCES}
  PUBLIC_DEPS sagmill::dem sagmill::io
  PRIVATE_DEPS tomlplusplus::tomlplusplus Eigen3::Eigen)
