#include "geograd/spectral/features.h"

#include <sstream>

#include "geograd/core/error.h"
#include "geograd/spectral/heat_kernel.h"

namespace geograd::spectral {

io::TriangleSoup unit_radius(io::TriangleSoup mesh) {
  check_triangle_mesh(mesh, "unit_radius");
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>> p(mesh.vertices.data(), mesh.num_vertices(), 3);
  p.rowwise() -= p.colwise().mean();
  const double radius = p.rowwise().norm().maxCoeff();
  GEOGRAD_CHECK(radius > 0, "unit_radius: ", mesh.source, ": all vertices are at one point");
  p /= radius;
  return mesh;
}

io::TensorFile mesh_features(const io::TriangleSoup& mesh, const FeatureOptions& options) {
  GEOGRAD_CHECK(options.hks_times >= 0, "mesh_features: ", options.hks_times, " HKS times asked");
  const io::TriangleSoup input = options.normalize ? unit_radius(mesh) : mesh;
  const Operators ops = compute_operators(input, options.operators);
  io::TensorFile file = operators_file(input, ops);
  file.metadata["normalized"] = options.normalize ? "true" : "false";
  if (options.hks_times == 0) return file;
  const std::vector<double> times = hks_times(options.hks_times);
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> hks =
      heat_kernel_signatures(ops.basis, times);
  file.tensors["hks"] = Tensor::from_vector(std::vector<double>(hks.data(), hks.data() + hks.size()),
                                            Shape{hks.rows(), hks.cols()});
  std::ostringstream joined;
  joined.precision(17);
  for (size_t s = 0; s < times.size(); ++s) joined << (s ? "," : "") << times[s];
  file.metadata["hks_times"] = joined.str();
  return file;
}

}  // namespace geograd::spectral
