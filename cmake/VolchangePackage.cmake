# The exported CMake package: find_package(volchange) then link volchange::filters and the rest. Everything a
# library user needs is in the install component Development (`cmake --install build --component Development`):
# the libraries, their headers, this package and the GeoTIFF module.
include(CMakePackageConfigHelpers)
install(EXPORT volchangeTargets NAMESPACE volchange:: DESTINATION lib/cmake/volchange COMPONENT Development)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/volchangeConfig.cmake.in
  ${CMAKE_BINARY_DIR}/volchangeConfig.cmake INSTALL_DESTINATION lib/cmake/volchange)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/volchangeConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/volchangeConfig.cmake ${CMAKE_BINARY_DIR}/volchangeConfigVersion.cmake
        DESTINATION lib/cmake/volchange COMPONENT Development)
