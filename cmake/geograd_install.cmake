# cmake --install makes `find_package(geograd CONFIG)` work: geograd::core plus
# the headers. The config file finds the same dependencies the library links.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS geograd_core geograd_build_flags EXPORT geograd_targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/geograd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT geograd_targets NAMESPACE geograd:: FILE geograd-targets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/geograd)
configure_package_config_file(cmake/geograd-config.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/geograd-config.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/geograd)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/geograd-config-version.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/geograd-config.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/geograd-config-version.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/geograd)
