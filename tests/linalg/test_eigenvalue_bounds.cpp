// Eigenvalue error bounds (linalg/eigenvalue_bounds.h) against closed forms: perturbations whose
// effect on the spectrum is known exactly, a Jordan block whose eigenvalues move by sqrt(d), and
// a simple pair next to a Jordan block (a cyclic coordinate) that must keep a finite first-order
// bound.
#include "linalg/eigenvalue_bounds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>

namespace {

using flapbody::linalg::BoundKind;
using flapbody::linalg::calcEigenvalueBounds;
using flapbody::linalg::EigenvalueBound;

// The bound must contain the true displacement and exceed it by no more than this factor
// (safety factors 2 and 3 plus the rounding term).
constexpr double kMaxOverestimate = 10.0;

const EigenvalueBound& nearest(const std::vector<EigenvalueBound>& b, std::complex<double> z) {
  size_t best = 0;
  for (size_t k = 1; k < b.size(); ++k)
    if (std::abs(b[k].value - z) < std::abs(b[best].value - z)) best = k;
  return b[best];
}

TEST(EigenvalueBounds, DiagonalMatrixWithDiagonalErrorMovesByExactlyTheError) {
  const Eigen::MatrixXd a = Eigen::Vector3d(1.0, 2.0, -5.0).asDiagonal();
  const Eigen::MatrixXd e = Eigen::Vector3d(0.1, 0.01, 0.3).asDiagonal();
  const auto b = calcEigenvalueBounds(a, e);
  ASSERT_EQ(b.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const EigenvalueBound& m = nearest(b, a(i, i));
    EXPECT_EQ(m.kind, BoundKind::FirstOrder);
    EXPECT_NEAR(m.condition, 1.0, 1e-12);
    EXPECT_GE(m.error, e(i, i));  // a + e(i,i) is a matrix within the error
    EXPECT_LE(m.error, kMaxOverestimate * e(i, i));
  }
}

TEST(EigenvalueBounds, JordanBlockGetsTheSquareRootOfItsPerturbation) {
  Eigen::MatrixXd a(2, 2);
  a << 0.0, 1.0, 0.0, 0.0;
  const double d = 1e-8;
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(2, 2);
  e(1, 0) = d;  // [[0, 1], [d, 0]] has eigenvalues +-sqrt(d)
  const auto b = calcEigenvalueBounds(a, e);
  for (const EigenvalueBound& m : b) {
    EXPECT_EQ(m.kind, BoundKind::Sampled);
    EXPECT_TRUE(std::isinf(m.first_order));
    EXPECT_GE(m.error, std::sqrt(d));
    EXPECT_LE(m.error, kMaxOverestimate * std::sqrt(d));
  }
}

// A slider-pendulum-like spectrum: a cyclic position with its velocity (a Jordan block at 0)
// beside an oscillator +-omega i; V is singular, the oscillator's bound must stay first-order.
TEST(EigenvalueBounds, SimplePairNextToAJordanBlockKeepsAFiniteFirstOrderBound) {
  const double omega = 6.96;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(4, 4);
  a(0, 2) = 1.0;  // s' = s_dot, nothing depends on s or s_dot
  a(1, 3) = 1.0;
  a(3, 1) = -omega * omega;  // theta'' = -omega^2 theta
  const double d = 1e-6;
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(4, 4);
  e(3, 1) = d;
  const auto b = calcEigenvalueBounds(a, e);
  const EigenvalueBound& pair = nearest(b, {0.0, omega});
  EXPECT_EQ(pair.kind, BoundKind::FirstOrder);
  EXPECT_TRUE(std::isfinite(pair.error));
  // Closed form: omega' = sqrt(omega^2 + d), so the root moves by d / (2 omega).
  const double moved = std::sqrt(omega * omega + d) - omega;
  EXPECT_GE(pair.error, moved);
  EXPECT_LE(pair.error, kMaxOverestimate * moved);
  // The structural zeros have no error and stay exactly zero under it; only rounding is left.
  const EigenvalueBound& zero = nearest(b, 0.0);
  EXPECT_EQ(zero.kind, BoundKind::Sampled);
  EXPECT_LT(zero.error, 1e-6);
}

// Random perturbations within E never move a simple eigenvalue outside its bound.
TEST(EigenvalueBounds, RandomPerturbationsStayInsideTheBounds) {
  std::mt19937_64 bits(42);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd a(5, 5);
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 5; ++c) a(r, c) = uniform(bits);
  const Eigen::MatrixXd e = 1e-6 * a.cwiseAbs();
  const auto b = calcEigenvalueBounds(a, e);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::MatrixXd p = a;
    for (int r = 0; r < 5; ++r)
      for (int c = 0; c < 5; ++c) p(r, c) += uniform(bits) * e(r, c);
    const Eigen::VectorXcd moved = Eigen::EigenSolver<Eigen::MatrixXd>(p, false).eigenvalues();
    for (const EigenvalueBound& m : b) {
      double closest = INFINITY;
      for (int k = 0; k < 5; ++k) closest = std::min(closest, std::abs(moved(k) - m.value));
      EXPECT_LE(closest, m.error);
    }
  }
}

TEST(EigenvalueBounds, LeftEigenvectorsAreNormalizedAgainstTheRightOnes) {
  Eigen::MatrixXd a(3, 3);
  a << 1, 2, 0, -1, 0.5, 3, 0, 1, -2;
  for (const EigenvalueBound& m : calcEigenvalueBounds(a, Eigen::MatrixXd())) {
    EXPECT_NEAR(std::abs(m.left.dot(m.right) - 1.0), 0.0, 1e-10);
    const Eigen::VectorXcd residual = m.left.adjoint() * a - m.value * m.left.adjoint();
    EXPECT_LT(residual.norm(), 1e-10 * m.left.norm());
  }
}

TEST(EigenvalueBounds, AreDeterministic) {
  Eigen::MatrixXd a(3, 3);
  a << 0, 1, 0, 0, 0, 1, 0, 0, 0;  // a Jordan block of size 3: the sampled bound decides
  const Eigen::MatrixXd e = Eigen::MatrixXd::Constant(3, 3, 1e-9);
  const auto first = calcEigenvalueBounds(a, e);
  const auto second = calcEigenvalueBounds(a, e);
  for (size_t k = 0; k < first.size(); ++k) EXPECT_EQ(first[k].error, second[k].error);
  for (const EigenvalueBound& m : first) EXPECT_GE(m.error, std::cbrt(1e-9));
}

TEST(EigenvalueBounds, RefusesBadShapes) {
  EXPECT_THROW(calcEigenvalueBounds(Eigen::MatrixXd(2, 3), Eigen::MatrixXd()),
               std::invalid_argument);
  EXPECT_THROW(calcEigenvalueBounds(Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Zero(3, 3)),
               std::invalid_argument);
  Eigen::MatrixXd nan = Eigen::MatrixXd::Identity(2, 2);
  nan(0, 1) = NAN;
  EXPECT_THROW(calcEigenvalueBounds(nan, Eigen::MatrixXd()), std::invalid_argument);
}

}  // namespace
