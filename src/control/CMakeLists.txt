file(GLOB SAGMILL_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# sweep (and through it dem): the mill's drum and charge for the inertia, the DEM load's
# sweep config (mill_charge.cpp is the one place that runs the engine).
sagmill_add_module(control
  SOURCES ${SAGMILL_CONTROL_SOURCES}
  PUBLIC_DEPS sagmill::rsm sagmill::sweep sagmill::io
  PRIVATE_DEPS sagmill_sundials NLopt::nlopt tomlplusplus::tomlplusplus)
