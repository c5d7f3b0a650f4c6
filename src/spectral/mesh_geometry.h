#pragma once
// Positions and face cross products of an io::TriangleSoup, for spectral's sources.
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross

#include "geograd/io/mesh_io.h"

namespace geograd::spectral::mesh_geometry {

inline Eigen::Vector3d position(const io::TriangleSoup& mesh, int32_t v) {
  return Eigen::Vector3d(mesh.vertices[3 * v], mesh.vertices[3 * v + 1], mesh.vertices[3 * v + 2]);
}

// (p1 - p0) x (p2 - p0) of face f: twice its area times its unit normal.
inline Eigen::Vector3d face_cross(const io::TriangleSoup& mesh, int64_t f) {
  const int32_t* c = &mesh.faces[3 * f];
  const Eigen::Vector3d p0 = position(mesh, c[0]);
  return (position(mesh, c[1]) - p0).cross(position(mesh, c[2]) - p0);
}

}  // namespace geograd::spectral::mesh_geometry
