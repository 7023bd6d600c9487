# Unit tests (test_*.cpp) and physics validation tests (validate_*.cpp) of the DEM
# engine, globbed so that parts of the engine can add theirs without editing this file.
file(GLOB SAGMILL_DEM_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
file(GLOB SAGMILL_DEM_VALIDATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/validate_*.cpp)
if(SAGMILL_DEM_UNIT_TESTS)
  sagmill_add_gtest(test_dem SOURCES ${SAGMILL_DEM_UNIT_TESTS} DEPS sagmill::dem sagmill_dem_internal
                    LABELS unit)
endif()
if(SAGMILL_DEM_VALIDATION_TESTS)
  sagmill_add_gtest(validate_dem SOURCES ${SAGMILL_DEM_VALIDATION_TESTS} DEPS sagmill::dem
                    LABELS validation)
endif()
# Long studies of the drum (label slow: `ctest -L slow`, kept out of CI).
file(GLOB SAGMILL_DEM_SLOW_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/slow_*.cpp)
if(SAGMILL_DEM_SLOW_TESTS)
  sagmill_add_gtest(slow_dem SOURCES ${SAGMILL_DEM_SLOW_TESTS} DEPS sagmill::dem LABELS slow)
endif()
