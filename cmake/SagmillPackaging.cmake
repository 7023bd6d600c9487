# Install tree and exported package: find_package(sagmill CONFIG REQUIRED) then
# target_link_libraries(app PRIVATE sagmill::sagmill).
include(CMakePackageConfigHelpers)
set(SAGMILL_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/sagmill")

install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/sagmill" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/data/" DESTINATION "${CMAKE_INSTALL_DATADIR}/sagmill/data")
install(EXPORT sagmillTargets NAMESPACE sagmill:: DESTINATION "${SAGMILL_CMAKE_DIR}")

configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/sagmillConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/sagmillConfig.cmake" INSTALL_DESTINATION "${SAGMILL_CMAKE_DIR}")
write_basic_package_version_file("${PROJECT_BINARY_DIR}/sagmillConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES
  "${PROJECT_BINARY_DIR}/sagmillConfig.cmake"
  "${PROJECT_BINARY_DIR}/sagmillConfigVersion.cmake"
  "${PROJECT_SOURCE_DIR}/cmake/FindBulletDouble.cmake"
  DESTINATION "${SAGMILL_CMAKE_DIR}")
