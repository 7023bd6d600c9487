include(GoogleTest)

# Helpers shared by the test programs (running an app, temporary folders).
add_library(sagmill_test_support STATIC common/test_support.cpp)
target_include_directories(sagmill_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(sagmill_test_support PUBLIC GTest::gtest sagmill::io PRIVATE sagmill_build_flags)
target_compile_definitions(sagmill_test_support PUBLIC
  SAGMILL_TEST_BIN_DIR="${PROJECT_BINARY_DIR}/apps"
  SAGMILL_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

foreach(module IN LISTS SAGMILL_PRESENT_MODULES)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(integration)
if(SAGMILL_WITH_PYTHON)
  add_subdirectory(python)
endif()
if(SAGMILL_SANITIZE)
  add_subdirectory(sanitizers)
endif()
if(SAGMILL_BUILD_BENCHMARKS AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()

# The committed docs/config-reference.md is what the validators say (apps/config_reference.cmake).
if(TARGET sagmill_config_reference)
  add_test(NAME ConfigReference.UpToDate
    COMMAND ${CMAKE_COMMAND}
            -DGENERATOR=$<TARGET_FILE:sagmill_config_reference>
            -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DOUTPUT=${PROJECT_BINARY_DIR}/config-reference.md
            -DBUILD_DIR=${PROJECT_BINARY_DIR}
            -P ${PROJECT_SOURCE_DIR}/cmake/CheckConfigReference.cmake)
  set_tests_properties(ConfigReference.UpToDate PROPERTIES
    LABELS unit
    ENVIRONMENT "SAGMILL_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endif()
