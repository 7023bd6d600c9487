# Version and source revision, compiled into every output's provenance block.
set(SAGMILL_GIT_REVISION "unknown")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/.git")
  execute_process(
    COMMAND "${GIT_EXECUTABLE}" describe --always --dirty --abbrev=12
    WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
    OUTPUT_VARIABLE _rev OUTPUT_STRIP_TRAILING_WHITESPACE
    RESULT_VARIABLE _rc ERROR_QUIET)
  if(_rc EQUAL 0 AND _rev)
    set(SAGMILL_GIT_REVISION "${_rev}")
  endif()
endif()
set(SAGMILL_GENERATED_INCLUDE_DIR "${CMAKE_CURRENT_BINARY_DIR}/generated/include")
configure_file("${CMAKE_CURRENT_SOURCE_DIR}/cmake/version.hpp.in"
  "${SAGMILL_GENERATED_INCLUDE_DIR}/sagmill/version.hpp" @ONLY)
install(FILES "${SAGMILL_GENERATED_INCLUDE_DIR}/sagmill/version.hpp"
  DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/sagmill")
