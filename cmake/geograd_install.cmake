# cmake --install makes `find_package(geograd CONFIG)` work: geograd::core plus
# the headers. The config file finds the same dependencies the library links
# (GEOGRAD_DEPENDENCIES, from cmake/geograd_dependencies.cmake).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS geograd_core EXPORT geograd_targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/geograd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT geograd_targets NAMESPACE geograd:: FILE geograd-targets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/geograd)

set(GEOGRAD_FIND_DEPENDENCIES "")
foreach(dep IN LISTS GEOGRAD_DEPENDENCIES)
  string(APPEND GEOGRAD_FIND_DEPENDENCIES "find_dependency(${dep})\n")
endforeach()
configure_package_config_file(cmake/geograd-config.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/geograd-config.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/geograd)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/geograd-config-version.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/geograd-config.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/geograd-config-version.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/geograd)
