cmake_minimum_required(VERSION 3.25)

project(sagmill
  VERSION 0.1.0
  DESCRIPTION "Optimal rotation speed of a SAG mill: DEM, response surface, sliding mode control"
  LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(SagmillOptions)
include(SagmillDependencies)
include(SagmillHelpers)
include(SagmillVersion)

# Library modules. Each src/<module>/CMakeLists.txt defines sagmill::<module>;
# the order is the dependency order (io first, apps last).
set(SAGMILL_MODULES io analytic dem sweep rsm control)
set(SAGMILL_PRESENT_MODULES "")
foreach(module IN LISTS SAGMILL_MODULES)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/src/${module}/CMakeLists.txt")
    add_subdirectory(src/${module})
    list(APPEND SAGMILL_PRESENT_MODULES ${module})
  endif()
endforeach()

# sagmill::sagmill links every module.
add_library(sagmill_all INTERFACE)
set_target_properties(sagmill_all PROPERTIES EXPORT_NAME sagmill)
foreach(module IN LISTS SAGMILL_PRESENT_MODULES)
  target_link_libraries(sagmill_all INTERFACE sagmill_${module})
endforeach()
add_library(sagmill::sagmill ALIAS sagmill_all)
install(TARGETS sagmill_all EXPORT sagmillTargets)

add_subdirectory(apps)
if(SAGMILL_WITH_PYTHON)
  add_subdirectory(python)
endif()

if(SAGMILL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SAGMILL_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()

include(SagmillPackaging)
include(SagmillDocs)
