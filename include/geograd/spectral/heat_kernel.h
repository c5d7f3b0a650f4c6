#pragma once
// Heat kernel signatures from an eigenbasis, as DiffusionNet's reference computes
// them (unnormalised): hks(x, t) = sum_k exp(-lambda_k t) phi_k(x)^2, with M-orthonormal
// phi_k, at the times logspace(-2, 0, S) (compute_hks_autoscale) unless given.
#include <vector>

#include "geograd/spectral/eigenbasis.h"

namespace geograd::spectral {

// S times from 10^-2 to 10^0, log-spaced (one time: 10^-2).
std::vector<double> hks_times(int count);
// V x S.
Eigen::MatrixXd heat_kernel_signatures(const Eigenbasis& basis, const std::vector<double>& times);

}  // namespace geograd::spectral
