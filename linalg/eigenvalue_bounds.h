#pragma once
// Error bounds for the eigenvalues of a matrix known only to within an entrywise error.
//
// A (n x n) is computed (an averaged Jacobian, a monodromy matrix) with |dA_ij| <= E_ij. How far
// can each eigenvalue lie from the eigenvalue of the exact matrix?
//
// Simple, well-conditioned eigenvalue (first-order perturbation theory). With right eigenvector
// x and left eigenvector y (y^H A = lambda y^H),
//   d lambda = y^H dA x / (y^H x) + O(|dA|^2),  so  |d lambda| <= |y|^T E |x| / |y^H x|,
// reported times safety_factor for the second-order terms, plus the eigensolver's own rounding
// n eps ||A||_F kappa, with kappa = ||y|| ||x|| / |y^H x| the eigenvalue's condition number.
// The left eigenvector of each eigenvalue is found on its own, as the null vector of
// (A - lambda I)^H (the last right singular vector), not as a row of V^-1: a defective
// eigenvalue elsewhere in the spectrum (a cyclic coordinate's Jordan block at 0) makes V
// singular but leaves the simple eigenvalues' y, and so their bounds, intact.
//
// Defective or clustered eigenvalue. For a Jordan block of size m the perturbation is
// O(|dA|^(1/m)), y is orthogonal to x and kappa is infinite: first-order theory says nothing.
// Such an eigenvalue (kappa > ill_conditioned) gets a sampled bound instead: the matrix is
// perturbed `samples` times by dA_ij = s_ij (E_ij + eps ||A||_F), s_ij = +-1 from a fixed-seed
// generator (the result is deterministic), the perturbed eigenvalues are paired with the
// unperturbed ones by minimum-cost assignment (so a cluster of m eigenvalues is matched to m
// perturbed ones), and the largest displacement of each eigenvalue, times sample_safety_factor,
// is its bound. The sampled bound is computed for every eigenvalue (a cross-check); a
// well-conditioned one reports its first-order bound, which at first order is the largest
// displacement over all sign patterns, not over 16 of them.
// Worked example: A = [[0, 1], [0, 0]] with E = [[0, 0], [d, 0]] has eigenvalues +-sqrt(d) under
// the perturbation; the first-order bound is infinite, the sampled one sqrt(d) times the factor.
// A = diag(1, 2) with E = 0.1 I: first-order bounds 0.1 (times the factor), exact.
#include <Eigen/Dense>
#include <complex>
#include <cstdint>
#include <vector>

namespace flapbody::linalg {

struct EigenvalueBoundOptions {
  double safety_factor = 2.0;         ///< multiplies the first-order bound
  double ill_conditioned = 1e8;       ///< kappa above which only the sampled bound is used
  int samples = 16;                   ///< perturbed eigen-decompositions (0: none)
  double sample_safety_factor = 3.0;  ///< multiplies the largest sampled displacement
  std::uint64_t seed = 0x5eed5eedULL;
};

enum class BoundKind { FirstOrder, Sampled };
/// "first order", "sampled".
const char* toString(BoundKind kind);

struct EigenvalueBound {
  std::complex<double> value;
  Eigen::VectorXcd right;  ///< x, dimension n, unit 2-norm
  /// y with y^H x = 1 where kappa is finite; otherwise the unit null vector of (A - lambda I)^H.
  Eigen::VectorXcd left;
  double condition = 1.0;    ///< kappa = ||y|| ||x|| / |y^H x| (infinite when y is orthogonal to x)
  double first_order = 0.0;  ///< safety * |y|^T E |x| / |y^H x| + rounding (infinite likewise)
  double sampled = 0.0;      ///< sample_safety * largest assigned displacement
  double error = 0.0;        ///< the bound reported (see the file comment)
  BoundKind kind = BoundKind::FirstOrder;
};

/// The eigenvalues of a (n x n, finite) in Eigen::EigenSolver's order, each with its bound.
/// a_error: n x n entrywise errors (>= 0), or empty for zero. Throws std::invalid_argument on a
/// non-square, empty or non-finite matrix or an error of the wrong shape; std::runtime_error
/// when the eigensolver does not converge.
std::vector<EigenvalueBound> calcEigenvalueBounds(const Eigen::MatrixXd& a,
                                                  const Eigen::MatrixXd& a_error,
                                                  const EigenvalueBoundOptions& options = {});

}  // namespace flapbody::linalg
