#include "linalg/eigenvalue_bounds.h"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "linalg/assignment.h"

namespace flapbody::linalg {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();
using Complex = std::complex<double>;

void checkInput(const Eigen::MatrixXd& a, const Eigen::MatrixXd& e) {
  const auto shape = [](const Eigen::MatrixXd& m) {
    return std::to_string(m.rows()) + " x " + std::to_string(m.cols());
  };
  if (a.rows() == 0 || a.rows() != a.cols())
    throw std::invalid_argument("calcEigenvalueBounds: the matrix is " + shape(a));
  if (!a.allFinite()) throw std::invalid_argument("calcEigenvalueBounds: the matrix is not finite");
  if (e.size() != 0 && (e.rows() != a.rows() || e.cols() != a.cols()))
    throw std::invalid_argument("calcEigenvalueBounds: the error is " + shape(e) +
                                ", the matrix " + shape(a));
  if (e.size() != 0 && !e.allFinite())
    throw std::invalid_argument("calcEigenvalueBounds: the error is not finite");
}

// The left eigenvector of lambda: the right singular vector of (A - lambda I)^H that belongs to
// its smallest singular value.
Eigen::VectorXcd findLeftEigenvector(const Eigen::MatrixXd& a, Complex lambda) {
  const int n = static_cast<int>(a.rows());
  Eigen::MatrixXcd m = a.cast<Complex>();
  m.diagonal().array() -= lambda;
  Eigen::JacobiSVD<Eigen::MatrixXcd> svd(m.adjoint(), Eigen::ComputeFullV);
  return svd.matrixV().col(n - 1);
}

// First-order bound of one eigenvalue; sets left, condition and first_order.
void boundToFirstOrder(const Eigen::MatrixXd& a, const Eigen::MatrixXd& e,
                       const EigenvalueBoundOptions& o, EigenvalueBound& b) {
  const int n = static_cast<int>(a.rows());
  b.left = findLeftEigenvector(a, b.value);
  const Complex yx = b.left.dot(b.right);  // y^H x
  const double norms = b.left.norm() * b.right.norm();
  if (!(std::abs(yx) > kEps * norms)) {
    b.condition = kInf;
    b.first_order = kInf;
    return;
  }
  b.left /= std::conj(yx);  // now y^H x = 1
  b.condition = b.left.norm() * b.right.norm();
  const double linear = b.left.cwiseAbs().dot(e * b.right.cwiseAbs());
  b.first_order = o.safety_factor * linear + n * kEps * a.norm() * b.condition;
  if (!std::isfinite(b.first_order)) b.first_order = kInf;
}

// Largest displacement of each eigenvalue over sign-perturbed copies of A (see the header).
Eigen::VectorXd sampleDisplacements(const Eigen::MatrixXd& a, const Eigen::MatrixXd& e,
                                    const Eigen::VectorXcd& values,
                                    const EigenvalueBoundOptions& o) {
  const int n = static_cast<int>(a.rows());
  Eigen::VectorXd largest = Eigen::VectorXd::Zero(n);
  const Eigen::MatrixXd size = e.array() + kEps * a.norm();
  std::mt19937_64 bits(o.seed);  // raw bits only: the same signs on every platform
  for (int s = 0; s < o.samples; ++s) {
    Eigen::MatrixXd perturbed = a;
    for (int c = 0; c < n; ++c)
      for (int r = 0; r < n; ++r) perturbed(r, c) += ((bits() >> 63) ? 1.0 : -1.0) * size(r, c);
    Eigen::EigenSolver<Eigen::MatrixXd> solver(perturbed, false);
    if (solver.info() != Eigen::Success) {
      largest.setConstant(kInf);
      return largest;
    }
    const Eigen::VectorXcd moved = solver.eigenvalues();
    Eigen::MatrixXd cost(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) cost(i, j) = std::abs(values(i) - moved(j));
    const std::vector<int> pair = minimumCostAssignment(cost);
    for (int i = 0; i < n; ++i) largest(i) = std::max(largest(i), cost(i, pair[i]));
  }
  return largest;
}

}  // namespace

const char* toString(BoundKind kind) {
  return kind == BoundKind::FirstOrder ? "first order" : "sampled";
}

std::vector<EigenvalueBound> calcEigenvalueBounds(const Eigen::MatrixXd& a,
                                                  const Eigen::MatrixXd& a_error,
                                                  const EigenvalueBoundOptions& o) {
  checkInput(a, a_error);
  const int n = static_cast<int>(a.rows());
  const Eigen::MatrixXd e =
      a_error.size() ? Eigen::MatrixXd(a_error.cwiseAbs()) : Eigen::MatrixXd::Zero(n, n);
  Eigen::EigenSolver<Eigen::MatrixXd> solver(a, true);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error("calcEigenvalueBounds: the eigensolver did not converge");
  const Eigen::VectorXcd values = solver.eigenvalues();
  const Eigen::VectorXd sampled = sampleDisplacements(a, e, values, o);
  std::vector<EigenvalueBound> out(n);
  for (int k = 0; k < n; ++k) {
    EigenvalueBound& b = out[k];
    b.value = values(k);
    b.right = solver.eigenvectors().col(k).normalized();
    boundToFirstOrder(a, e, o, b);
    b.sampled = o.samples > 0 ? o.sample_safety_factor * sampled(k) : kInf;
    const bool trusted = b.condition <= o.ill_conditioned && std::isfinite(b.first_order);
    b.kind = trusted ? BoundKind::FirstOrder : BoundKind::Sampled;
    b.error = trusted ? b.first_order : b.sampled;
  }
  return out;
}

}  // namespace flapbody::linalg
