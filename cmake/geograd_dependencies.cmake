# Every dependency comes from a Debian bookworm package (scripts/setup-debian.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
if(NOT TARGET OpenMeshCore)
  message(FATAL_ERROR "OpenMesh found but its OpenMeshCore target is missing")
endif()
