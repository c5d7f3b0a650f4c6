#include "geograd/spectral/eigenbasis.h"

#include <Eigen/SparseCholesky>
#include <Spectra/SymGEigsShiftSolver.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "geograd/core/error.h"

namespace geograd::spectral {

namespace {

// The reference's constants (diffusion_net.geometry.compute_operators).
constexpr double kEps = 1e-8;  // diagonal added to L, and the shift sigma
constexpr int kRetries = 4;    // then eps * 10^n more on the diagonal, n = 1..kRetries
// Spectra's: relative residual of each Ritz pair, and restarts.
constexpr double kTolerance = 1e-10;
constexpr int kMaxIterations = 1000;

using Ldlt = Eigen::SimplicialLDLT<SparseMatrix>;

struct SolveFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Factorises A - sigma M (A's diagonal is stored: it carries the eps I).
void factorise_shifted(const SparseMatrix& a, const Eigen::VectorXd& mass, double sigma, Ldlt& ldlt) {
  SparseMatrix shifted = a;
  shifted.diagonal() -= sigma * mass;
  ldlt.compute(shifted);
  if (ldlt.info() != Eigen::Success) throw SolveFailure("the sparse LDLT factorisation failed (singular matrix)");
}

// Spectra's shift-invert operation y = (A - sigma M)^{-1} x through a sparse LDLT
// (Spectra's own SymShiftInvert would use SparseLU).
class ShiftInvertLdlt {
 public:
  using Scalar = double;
  ShiftInvertLdlt(const SparseMatrix& a, const Eigen::VectorXd& mass) : a_(a), mass_(mass) {}
  Eigen::Index rows() const { return a_.rows(); }
  Eigen::Index cols() const { return a_.cols(); }
  void set_shift(double sigma) { factorise_shifted(a_, mass_, sigma, ldlt_); }
  void perform_op(const double* in, double* out) const {
    Eigen::Map<Eigen::VectorXd>(out, rows()) = ldlt_.solve(Eigen::Map<const Eigen::VectorXd>(in, rows()));
  }

 private:
  const SparseMatrix& a_;
  const Eigen::VectorXd& mass_;
  Ldlt ldlt_;
};

// y = M x, M = diag(mass).
struct DiagonalProduct {
  using Scalar = double;
  const Eigen::VectorXd& mass;
  Eigen::Index rows() const { return mass.size(); }
  Eigen::Index cols() const { return mass.size(); }
  void perform_op(const double* in, double* out) const {
    Eigen::Map<Eigen::VectorXd>(out, rows()) = mass.cwiseProduct(Eigen::Map<const Eigen::VectorXd>(in, rows()));
  }
};

Eigenbasis lanczos(const SparseMatrix& a, const Eigen::VectorXd& mass, int k, Eigen::Index ncv) {
  ShiftInvertLdlt op(a, mass);
  DiagonalProduct mass_product{mass};
  Spectra::SymGEigsShiftSolver<ShiftInvertLdlt, DiagonalProduct, Spectra::GEigsMode::ShiftInvert> solver(
      op, mass_product, k, ncv, kEps);
  solver.init();
  solver.compute(Spectra::SortRule::LargestMagn, kMaxIterations, kTolerance, Spectra::SortRule::SmallestAlge);
  if (solver.info() != Spectra::CompInfo::Successful)
    throw SolveFailure("the shift-invert Lanczos iteration did not converge in " + std::to_string(kMaxIterations) +
                       " restarts");
  Eigenbasis basis{solver.eigenvalues(), solver.eigenvectors()};
  if (!basis.values.allFinite() || !basis.vectors.allFinite()) throw SolveFailure("the eigenpairs are not finite");
  return basis;
}

// How many eigenvalues of (A, M) lie below sigma: by Sylvester's law of inertia, the
// negative pivots of an LDLT factorisation of A - sigma M.
Eigen::Index eigenvalues_below(const SparseMatrix& a, const Eigen::VectorXd& mass, double sigma) {
  Ldlt ldlt;
  factorise_shifted(a, mass, sigma, ldlt);
  return (ldlt.vectorD().array() < 0).count();
}

// Lanczos can converge before it has found every copy of a repeated eigenvalue (a
// symmetric mesh's are exact), returning a later one instead. The inertia count just
// below the largest eigenvalue found catches that (a copy of that largest one itself
// may be missing: any copy is as good), and a larger Krylov space is tried.
Eigenbasis solve_once(const SparseMatrix& a, const Eigen::VectorXd& mass, int k) {
  const Eigen::Index n = a.rows();
  Eigen::Index ncv = std::min<Eigen::Index>(n, std::max(2 * k + 1, 20));  // scipy eigsh's default
  for (;;) {
    Eigenbasis basis = lanczos(a, mass, k, ncv);
    const double top = basis.values.maxCoeff();
    const double below_top = top - 1e-6 * std::abs(top);
    if (eigenvalues_below(a, mass, below_top) == (basis.values.array() < below_top).count()) return basis;
    if (ncv == n) throw SolveFailure("the Lanczos iteration missed eigenvalues below the largest one it found");
    ncv = std::min(n, 2 * ncv);
  }
}

// Ascending, clipped at 0, each vector's largest-magnitude entry positive.
void canonicalise(Eigenbasis& basis) {
  const Eigen::Index k = basis.values.size();
  std::vector<Eigen::Index> order(static_cast<size_t>(k));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return basis.values[a] < basis.values[b]; });
  Eigenbasis sorted{Eigen::VectorXd(k), Eigen::MatrixXd(basis.vectors.rows(), k)};
  for (Eigen::Index j = 0; j < k; ++j) {
    sorted.values[j] = std::max(0.0, basis.values[order[j]]);
    Eigen::Index top = 0;
    basis.vectors.col(order[j]).cwiseAbs().maxCoeff(&top);
    const double sign = basis.vectors(top, order[j]) < 0 ? -1 : 1;
    sorted.vectors.col(j) = sign * basis.vectors.col(order[j]);
  }
  basis = std::move(sorted);
}

}  // namespace

Eigenbasis smallest_eigenpairs(const SparseMatrix& laplacian, const Eigen::VectorXd& mass, int k,
                               const std::string& name) {
  const Eigen::Index n = laplacian.rows();
  GEOGRAD_CHECK(laplacian.cols() == n && mass.size() == n, "eigenbasis: ", name, ": the Laplacian is ", n, " x ",
                laplacian.cols(), " and the mass has ", mass.size(), " entries");
  GEOGRAD_CHECK(k >= 0 && k < n, "eigenbasis: ", name, ": ", k, " eigenpairs asked of a mesh with ", n,
                " vertices (at most ", n - 1, ")");
  GEOGRAD_CHECK(mass.allFinite() && (mass.array() > 0).all(), "eigenbasis: ", name,
                ": every vertex needs a positive finite mass");
  if (k == 0) return {Eigen::VectorXd(0), Eigen::MatrixXd(n, 0)};
  SparseMatrix a = laplacian + kEps * SparseMatrix(Eigen::VectorXd::Ones(n).asDiagonal());
  std::string reason;
  for (int attempt = 0; attempt <= kRetries; ++attempt) {
    if (attempt > 0) a.diagonal().array() += kEps * std::pow(10.0, attempt);
    try {
      Eigenbasis basis = solve_once(a, mass, k);
      canonicalise(basis);
      return basis;
    } catch (const std::exception& e) {  // ours, or Spectra's (a failed tridiagonal solve)
      reason = e.what();
    }
  }
  throw Error(detail::concat("eigenbasis: ", name, ": the eigensolve for ", k, " eigenpairs failed ", kRetries + 1,
                             " times, with up to ", kEps * (1 + 1e1 + 1e2 + 1e3 + 1e4),
                             " added to the Laplacian's diagonal (the mesh may be badly degenerate): ", reason));
}

}  // namespace geograd::spectral
