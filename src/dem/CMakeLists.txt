# The DEM engine. Sources are globbed so that parts of the engine (core, geometry,
# probes) can be added without touching this file.
file(GLOB_RECURSE SAGMILL_DEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(SAGMILL_DEM_SOURCES)
  sagmill_add_module(dem
    SOURCES ${SAGMILL_DEM_SOURCES}
    PUBLIC_DEPS sagmill::analytic sagmill::io OpenMP::OpenMP_CXX
    PRIVATE_DEPS BulletDouble::BulletCollision assimp::assimp tomlplusplus::tomlplusplus)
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
