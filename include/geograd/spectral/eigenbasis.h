#pragma once
// The k smallest eigenpairs of the generalised problem L phi = lambda M phi (L the
// PSD Laplacian, M = diag(mass)), as DiffusionNet's reference computes them:
// Spectra's shift-invert Lanczos solver over a sparse LDLT factorisation of
// (L + eps I) - sigma M, eps = sigma = 1e-8. When the factorisation or the solve
// fails (a singular matrix, no convergence, non-finite results) it retries with
// eps * 10^n more on the diagonal, n = 1..4, as the reference does, then throws
// geograd::Error naming the mesh. Eigenvalues come out ascending, clipped at 0;
// eigenvectors M-orthonormal (Phi^T M Phi = I), each with its largest-magnitude
// entry positive so the result does not depend on the solver's start vector.
#include <string>

#include "geograd/spectral/laplacian.h"

namespace geograd::spectral {

struct Eigenbasis {
  Eigen::VectorXd values;   // k, ascending
  Eigen::MatrixXd vectors;  // V x k
};

// `name` stands for the mesh in messages. Needs 0 < k < V (k = 0 gives an empty basis).
Eigenbasis smallest_eigenpairs(const SparseMatrix& laplacian, const Eigen::VectorXd& mass, int k,
                               const std::string& name);

}  // namespace geograd::spectral
