#pragma once
// Everything DiffusionNet precomputes for one triangle mesh
// (diffusion_net.geometry.compute_operators), in float64: the cotan Laplacian,
// the lumped mass plus 1e-8 of its mean (so that no vertex has zero mass), the k
// smallest eigenpairs of L phi = lambda M phi, the tangent frames and the gradient
// operators. The mesh is used as given: DiffusionNet's datasets centre it and
// scale it to unit radius first, which sets the units of the eigenvalues.
#include <string>

#include "geograd/spectral/eigenbasis.h"
#include "geograd/spectral/gradient.h"

namespace geograd::spectral {

struct OperatorOptions {
  int eigenpairs = 128;  // the reference's k_eig
};

struct Operators {
  Eigen::VectorXd mass;  // V
  SparseMatrix laplacian;
  Eigenbasis basis;
  TangentFrames frames;
  GradientOperators gradient;
};

Operators compute_operators(const io::TriangleSoup& mesh, const OperatorOptions& options = {});

}  // namespace geograd::spectral
