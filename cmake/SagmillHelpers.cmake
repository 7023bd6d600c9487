# sagmill_add_module(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Defines the library target sagmill_<name>, exported and aliased as sagmill::<name>.
function(sagmill_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target sagmill_${name})
  add_library(${target} ${ARG_SOURCES})
  add_library(sagmill::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES
    EXPORT_NAME ${name}
    OUTPUT_NAME sagmill_${name}
    POSITION_INDEPENDENT_CODE ON
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${SAGMILL_GENERATED_INCLUDE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target}
    PUBLIC ${ARG_PUBLIC_DEPS}
    PRIVATE ${ARG_PRIVATE_DEPS} $<BUILD_INTERFACE:sagmill_build_flags>)
  if(SAGMILL_CONSUMER_LINK_OPTIONS)
    target_link_options(${target} INTERFACE ${SAGMILL_CONSUMER_LINK_OPTIONS})
    # An outside project must also compile with them: header code (Eigen's allocator among
    # it) is built one way under a sanitizer and another without, and a library object and a
    # consumer object that disagree free each other's memory wrongly (the build tree's own
    # targets have them already, from sagmill_build_flags).
    foreach(option IN LISTS SAGMILL_CONSUMER_LINK_OPTIONS)
      target_compile_options(${target} INTERFACE $<INSTALL_INTERFACE:${option}>)
    endforeach()
  endif()
  install(TARGETS ${target} EXPORT sagmillTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# sagmill_add_app(<name> SOURCES ... DEPS ...): a thin command-line front end.
function(sagmill_add_app name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} CLI11::CLI11 sagmill_build_flags)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# sagmill_add_gtest(<name> SOURCES ... DEPS ... LABELS ...): a GoogleTest program whose
# test cases are registered one by one with ctest, labelled (unit, validation,
# integration, slow).
function(sagmill_add_gtest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} sagmill_test_support GTest::gtest_main
                        sagmill_build_flags)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  gtest_discover_tests(${name}
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
    ENVIRONMENT "SAGMILL_DATA_DIR=${PROJECT_SOURCE_DIR}/data;SAGMILL_BIN_DIR=${PROJECT_BINARY_DIR}/apps")
endfunction()
