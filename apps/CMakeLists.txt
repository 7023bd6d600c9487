# Thin command-line front ends. Each app is built when the modules it needs exist.
add_library(sagmill_app_common STATIC app_common.cpp)
target_link_libraries(sagmill_app_common PUBLIC sagmill::io CLI11::CLI11 PRIVATE sagmill_build_flags)

if(TARGET sagmill_analytic)
  sagmill_add_app(sag_theory SOURCES sag_theory.cpp DEPS sagmill::analytic sagmill_app_common)
endif()
foreach(app sag_dem sag_sweep sag_fit sag_control config_reference)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${app}.cmake")
    include("${CMAKE_CURRENT_SOURCE_DIR}/${app}.cmake")
  endif()
endforeach()
