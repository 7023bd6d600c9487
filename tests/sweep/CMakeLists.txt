file(GLOB SAGMILL_SWEEP_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
if(SAGMILL_SWEEP_TESTS)
  sagmill_add_gtest(test_sweep SOURCES ${SAGMILL_SWEEP_TESTS} DEPS sagmill::sweep LABELS unit)
endif()
if(TARGET test_sweep)
  target_compile_definitions(test_sweep PRIVATE
    SAGMILL_TEST_INTEGRATION_DATA="${PROJECT_SOURCE_DIR}/tests/integration/data"
    SAGMILL_TEST_SOURCE_DATA="${PROJECT_SOURCE_DIR}/data")
endif()
