#pragma once
// Point-cloud files into tensors.
//   PLY:     ascii / binary (the mesh reader's PLY parser): vertex x y z and, when
//            present, nx ny nz; other properties skipped. A PLY with faces is a mesh.
//   XYZ/TXT/PTS: one point per line, "x y z" or "x y z nx ny nz", separated by
//            whitespace and/or commas (ModelNet40 normal_resampled rows are
//            "x,y,z,nx,ny,nz"); blank lines and '#' comments skipped; every row
//            needs the column count of the first.
//   PCD:     v0.7, DATA ascii, binary or binary_compressed (LZF): fields x y z and,
//            when present, normal_x normal_y normal_z and rgb / rgba; other fields
//            skipped. Points with a NaN or infinite coordinate (an organized
//            cloud's missing returns) are skipped, and a warning says how many.
//   OBJ/OFF/STL (and PLY with faces): read as a mesh (polygons fan-triangulated);
//            the caller decides how to sample it (points/surface_sample.h).
// Every problem is an IoError naming the file and, for text, the line.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "geograd/io/mesh_io.h"
#include "geograd/tensor/tensor.h"

namespace geograd::io {

struct PointCloud {
  std::string source;
  Tensor xyz;         // (N, 3) float32; for a mesh file: its vertices
  Tensor normals;     // (N, 3) float32, or undefined when the file has none
  Tensor colors;      // (N, 3) float32 in [0, 1] (PCD rgb), or undefined
  TriangleSoup mesh;  // a mesh file's triangles; empty for a point cloud
  std::vector<std::string> warnings;  // what reading skipped (a mesh's repairs are in mesh.warnings)
  bool is_mesh() const { return !mesh.faces.empty(); }
};

// True for .ply .pcd .xyz .txt .pts and the mesh extensions (.obj .off .stl), any case.
bool is_point_cloud_file(const std::string& path);

PointCloud read_point_cloud(const std::string& path);
// read_point_cloud on bytes already in memory; `name` stands for the file.
PointCloud parse_point_cloud(std::string_view bytes, const std::string& name);

// The input check of the point-model data loaders, on (N, 3) float32
// coordinates: at least min_points points, all finite, and not all in one place
// ("all 1024 points of chair_0001.txt coincide"). Throws IoError naming source.
void validate_point_cloud(const Tensor& xyz, int64_t min_points, const std::string& source);

}  // namespace geograd::io
