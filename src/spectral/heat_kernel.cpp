#include "geograd/spectral/heat_kernel.h"

#include <cmath>

#include "geograd/core/error.h"

namespace geograd::spectral {

std::vector<double> hks_times(int count) {
  GEOGRAD_CHECK(count >= 1, "hks_times: ", count, " times asked (at least 1)");
  std::vector<double> times(static_cast<size_t>(count));
  for (int s = 0; s < count; ++s) times[s] = std::pow(10.0, count == 1 ? -2.0 : -2.0 + 2.0 * s / (count - 1));
  return times;
}

Eigen::MatrixXd heat_kernel_signatures(const Eigenbasis& basis, const std::vector<double>& times) {
  GEOGRAD_CHECK(basis.vectors.cols() == basis.values.size(), "heat_kernel_signatures: ", basis.values.size(),
                " eigenvalues and ", basis.vectors.cols(), " eigenvectors");
  Eigen::MatrixXd decay(basis.values.size(), static_cast<Eigen::Index>(times.size()));  // K x S
  for (size_t s = 0; s < times.size(); ++s) {
    GEOGRAD_CHECK(times[s] >= 0 && std::isfinite(times[s]), "heat_kernel_signatures: time ", times[s],
                  " (needs a finite t >= 0)");
    decay.col(static_cast<Eigen::Index>(s)) = (-times[s] * basis.values.array()).exp().matrix();
  }
  return basis.vectors.cwiseAbs2() * decay;
}

}  // namespace geograd::spectral
