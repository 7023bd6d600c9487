# The DEM engine, in four wings: contact/ (the law), engine/ (particles, neighbour list,
# integrator, simulation), drum/ (mesh, walls, motion, the mill), measure/ (probes,
# statistics, the run protocol). Sources are globbed so that a wing can grow without
# touching this file.
#
# Private headers live beside the sources and are included from the src/ root
# ("dem/engine/pair_kernel.hpp"): sagmill_dem_internal carries that include folder, for
# dem's own sources and for the unit tests that test private code. Nothing installed
# includes it.
add_library(sagmill_dem_internal INTERFACE)
target_include_directories(sagmill_dem_internal INTERFACE ${PROJECT_SOURCE_DIR}/src)
file(GLOB_RECURSE SAGMILL_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SAGMILL_DEM_SOURCES)
  sagmill_add_module(dem
    SOURCES ${SAGMILL_DEM_SOURCES}
    PUBLIC_DEPS sagmill::analytic sagmill::io OpenMP::OpenMP_CXX
    PRIVATE_DEPS BulletDouble::BulletCollision assimp::assimp tomlplusplus::tomlplusplus
                 $<BUILD_INTERFACE:sagmill_dem_internal>)
  # The engine never reads errno and traps no floating-point exception: without these
  # every sqrt carries a compare and a branch to the libm call that would set errno.
  # Neither flag changes a single result (no reassociation, no contraction).
  target_compile_options(sagmill_dem PRIVATE -fno-math-errno -fno-trapping-math
                                             -ffp-contract=off)
else()
  # Header-only until the engine's sources land.
  add_library(sagmill_dem INTERFACE)
  add_library(sagmill::dem ALIAS sagmill_dem)
  set_target_properties(sagmill_dem PROPERTIES EXPORT_NAME dem)
  target_include_directories(sagmill_dem INTERFACE
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(sagmill_dem INTERFACE sagmill::analytic)
  install(TARGETS sagmill_dem EXPORT sagmillTargets)
endif()
