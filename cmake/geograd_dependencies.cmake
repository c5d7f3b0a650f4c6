# The one list of geograd's dependencies, all Debian bookworm packages
# (scripts/setup-debian.sh). Each entry is the argument list of a find_package call.
# The build finds them here; cmake/geograd_install.cmake writes the same list into
# the installed geograd-config.cmake, because a consumer of the static library
# also needs the PRIVATE ones at link time. A new dependency is one line here.
set(GEOGRAD_DEPENDENCIES
  "Eigen3 3.4 NO_MODULE"
  "OpenMP"
  "OpenMesh"
  "nlohmann_json 3.10"
  "Spectra 1.0"  # header-only: the sparse eigensolver of src/spectral/eigenbasis.cpp
  # Last: CGAL's config appends its own Find modules (FindOpenMesh among them)
  # to CMAKE_MODULE_PATH, which must not shadow the finds above.
  "CGAL 5.5")

foreach(dep IN LISTS GEOGRAD_DEPENDENCIES)
  separate_arguments(dep_args UNIX_COMMAND "${dep}")
  find_package(${dep_args} REQUIRED)
endforeach()

if(NOT TARGET OpenMeshCore)
  message(FATAL_ERROR "OpenMesh found but its OpenMeshCore target is missing")
endif()
