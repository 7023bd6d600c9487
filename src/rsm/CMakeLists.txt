file(GLOB SAGMILL_RSM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
sagmill_add_module(rsm
  SOURCES ${SAGMILL_RSM_SOURCES}
  PUBLIC_DEPS sagmill::io Eigen3::Eigen
  PRIVATE_DEPS NLopt::nlopt Boost::headers)
