#include "geograd/core/build_info.h"

#include <Eigen/Core>

// Only the version headers: each defines macros and includes nothing heavy.
#if __has_include(<OpenMesh/Core/System/config.h>)
#include <OpenMesh/Core/System/config.h>
#endif
#if __has_include(<CGAL/version.h>)
#include <CGAL/version.h>
#endif
#if __has_include(<flann/config.h>)
#include <flann/config.h>
#endif

#define GEOGRAD_STR_(x) #x
#define GEOGRAD_STR(x) GEOGRAD_STR_(x)

namespace geograd {

std::string geograd_version() { return GEOGRAD_VERSION; }

std::vector<std::pair<std::string, std::string>> build_info() {
  const std::string absent = "not available";
  auto dotted = [](int a, int b, int c) {
    return std::to_string(a) + "." + std::to_string(b) + "." + std::to_string(c);
  };
  std::vector<std::pair<std::string, std::string>> info;
  info.emplace_back("geograd", geograd_version());
  info.emplace_back("Eigen", dotted(EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION));
#ifdef OM_VERSION
  info.emplace_back("OpenMesh", dotted(OM_GET_VER, OM_GET_MAJ, OM_GET_MIN));
#else
  info.emplace_back("OpenMesh", absent);
#endif
#ifdef CGAL_VERSION_NR
  info.emplace_back("CGAL", dotted(CGAL_VERSION_MAJOR, CGAL_VERSION_MINOR, CGAL_VERSION_PATCH));
#else
  info.emplace_back("CGAL", absent);
#endif
#ifdef FLANN_VERSION_
  info.emplace_back("FLANN", FLANN_VERSION_);
#else
  info.emplace_back("FLANN", absent);
#endif
#if defined(__clang__)
  info.emplace_back("compiler", "Clang " __clang_version__);
#elif defined(__GNUC__)
  info.emplace_back("compiler", "GCC " __VERSION__);
#else
  info.emplace_back("compiler", "unknown");
#endif
#ifdef _OPENMP
  info.emplace_back("OpenMP", GEOGRAD_STR(_OPENMP));
#else
  info.emplace_back("OpenMP", "off");
#endif
  info.emplace_back("SIMD", Eigen::SimdInstructionSetsInUse());
  return info;
}

}  // namespace geograd
