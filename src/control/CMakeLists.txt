file(GLOB SAGMILL_CONTROL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
sagmill_add_module(control
  SOURCES ${SAGMILL_CONTROL_SOURCES}
  PUBLIC_DEPS sagmill::rsm sagmill::io
  PRIVATE_DEPS sagmill_sundials NLopt::nlopt tomlplusplus::tomlplusplus)
