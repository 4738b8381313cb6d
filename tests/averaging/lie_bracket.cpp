// Lie brackets [V1, V2] = DV2 V1 - DV1 V2 (averaging/core/lie_bracket.h): linear fields,
// hand-derived brackets of polynomial and trigonometric fields, antisymmetry, the Jacobi
// identity, nesting, and the error estimate against the true error.
#include "averaging/core/lie_bracket.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <random>

#include "averaging/core/analytic_fields.h"

namespace fa = flapbody::averaging;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// The task's accuracy demand for numerical brackets of smooth fields (relative to the size of
// the two products DV2 V1 and DV1 V2). Measured values are printed; they are near 1e-12.
constexpr double kBracketRelativeAccuracy = 1e-8;
// Rounding of the reference itself (hand-derived formulas evaluated in double): a small
// multiple of eps times the size of the terms.
constexpr double kReferenceRounding = 64 * kEps;

Eigen::VectorXd randomPoint(std::mt19937& rng, int n, double half_width) {
  std::uniform_real_distribution<double> u(-half_width, half_width);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x(i) = u(rng);
  return x;
}

Eigen::MatrixXd randomMatrix(std::mt19937& rng, int n) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) m(i, j) = normal(rng);
  }
  return m;
}

fa::LieBracketOptions numericOnly() {
  fa::LieBracketOptions o;
  o.derivative.use_analytic_jacobian = false;
  return o;
}

// A black box around a field: same values, no Jacobian, no affine form.
fa::VectorField hideStructure(const fa::VectorField& field) {
  return fa::VectorField(field.getDimension(),
                         [field](const Eigen::VectorXd& x) { return field.calcValue(x); });
}

// Exact bracket from analytic Jacobians: J2 V1 - J1 V2, and the size of its terms.
Eigen::VectorXd exactBracket(const fa::VectorField& v1, const fa::VectorField& v2,
                             const Eigen::VectorXd& x, double* term_size = nullptr) {
  const Eigen::VectorXd a = v2.calcJacobian(x) * v1.calcValue(x);
  const Eigen::VectorXd b = v1.calcJacobian(x) * v2.calcValue(x);
  if (term_size) *term_size = a.cwiseAbs().maxCoeff() + b.cwiseAbs().maxCoeff();
  return a - b;
}

struct Tally {
  double worst_relative = 0;
  double worst_ratio = 0;
  int violations = 0;
  void add(const fa::VectorEstimate& est, const Eigen::VectorXd& exact, double term_size) {
    for (Eigen::Index k = 0; k < exact.size(); ++k) {
      const double truth = std::abs(est.value(k) - exact(k));
      const double allowed = est.error(k) + kReferenceRounding * term_size;
      if (truth > allowed) ++violations;
      worst_ratio = std::max(worst_ratio, truth / allowed);
      worst_relative = std::max(worst_relative, truth / term_size);
    }
  }
};

}  // namespace

TEST(LieBracket, LinearFieldsGiveTheCommutator) {
  std::mt19937 rng(1);
  const int n = 5;
  const Eigen::MatrixXd a = randomMatrix(rng, n);
  const Eigen::MatrixXd b = randomMatrix(rng, n);
  const fa::VectorField va = fa::makeLinearField(a);
  const fa::VectorField vb = fa::makeLinearField(b);
  Tally numeric;
  for (int p = 0; p < 50; ++p) {
    const Eigen::VectorXd x = randomPoint(rng, n, 2.0);
    const Eigen::VectorXd exact = (b * a - a * b) * x;  // [A x, B x] = (B A - A B) x
    const double size = ((b * a).cwiseAbs() + (a * b).cwiseAbs()).rowwise().sum().maxCoeff() *
                        x.cwiseAbs().maxCoeff();
    // Exact path (affine forms).
    const fa::VectorEstimate exact_path = fa::calcLieBracket(va, vb, x);
    EXPECT_EQ(exact_path.field_evaluations, 0);
    EXPECT_LE((exact_path.value - exact).cwiseAbs().maxCoeff(), kReferenceRounding * size);
    // Numerical path (black boxes).
    numeric.add(fa::calcLieBracket(hideStructure(va), hideStructure(vb), x), exact, size);
  }
  EXPECT_EQ(numeric.violations, 0);
  EXPECT_LE(numeric.worst_relative, kBracketRelativeAccuracy);
  std::cout << "[measured] linear brackets, numerical: worst relative error "
            << numeric.worst_relative << ", worst true/estimate " << numeric.worst_ratio << "\n";

  // The bracket field of affine fields is affine, with the commutator as its matrix.
  const fa::VectorField bracket = fa::makeLieBracketField(va, vb);
  ASSERT_TRUE(bracket.getAffineForm().has_value());
  EXPECT_LE((bracket.getAffineForm()->matrix - (b * a - a * b)).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(LieBracket, HandDerivedClosedForms) {
  // V1 = [x2, -x1], V2 = [x1^2, 0]: DV2 V1 = [2 x1 x2, 0], DV1 V2 = [0, -x1^2],
  // [V1, V2] = [2 x1 x2, x1^2].
  const fa::VectorField v1(
      2, [](const Eigen::VectorXd& x) -> Eigen::VectorXd { return Eigen::Vector2d(x(1), -x(0)); });
  const fa::VectorField v2(2, [](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    return Eigen::Vector2d(x(0) * x(0), 0);
  });
  // W1 = [sin x2, x1^2], W2 = [x1 x2, cos x1]:
  // DW2 W1 = [x2 sin x2 + x1^3, -sin x1 sin x2], DW1 W2 = [cos x2 cos x1, 2 x1^2 x2],
  // [W1, W2] = [x2 sin x2 + x1^3 - cos x1 cos x2, -sin x1 sin x2 - 2 x1^2 x2].
  const fa::VectorField w1(2, [](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    return Eigen::Vector2d(std::sin(x(1)), x(0) * x(0));
  });
  const fa::VectorField w2(2, [](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    return Eigen::Vector2d(x(0) * x(1), std::cos(x(0)));
  });
  std::mt19937 rng(2);
  Tally tally;
  for (int p = 0; p < 100; ++p) {
    const Eigen::VectorXd x = randomPoint(rng, 2, 2.0);
    const double x1 = x(0), x2 = x(1);
    const Eigen::Vector2d exact_v(2 * x1 * x2, x1 * x1);
    tally.add(fa::calcLieBracket(v1, v2, x), exact_v, 2 * (x1 * x1 + x2 * x2) + 1e-3);
    const Eigen::Vector2d exact_w(x2 * std::sin(x2) + x1 * x1 * x1 - std::cos(x1) * std::cos(x2),
                                  -std::sin(x1) * std::sin(x2) - 2 * x1 * x1 * x2);
    const double size_w = std::abs(x2) + std::abs(x1 * x1 * x1) + 1 + 2 * x1 * x1 * std::abs(x2);
    tally.add(fa::calcLieBracket(w1, w2, x), exact_w, size_w);
  }
  EXPECT_EQ(tally.violations, 0);
  EXPECT_LE(tally.worst_relative, kBracketRelativeAccuracy);
  std::cout << "[measured] hand-derived 2-D brackets: worst relative error " << tally.worst_relative
            << ", worst true/estimate " << tally.worst_ratio << "\n";
}

TEST(LieBracket, PolynomialAndTrigonometricFieldsAgainstHandDerivedJacobians) {
  const fa::VectorField cubic = fa::makeCubicTestField();
  const fa::VectorField trig = fa::makeTrigonometricTestField();
  std::mt19937 rng(3);
  Eigen::VectorXd c = randomPoint(rng, 3, 1.0);
  std::vector<Eigen::MatrixXd> q;
  for (int i = 0; i < 3; ++i) q.push_back(randomMatrix(rng, 3));
  const fa::VectorField quadratic = fa::makeQuadraticField(c, randomMatrix(rng, 3), q);
  const std::vector<std::pair<fa::VectorField, fa::VectorField>> pairs = {
      {cubic, trig}, {trig, quadratic}, {quadratic, cubic}, {trig, trig}};
  Tally tally;
  int evaluations = 0, count = 0;
  for (const auto& [v1, v2] : pairs) {
    for (int p = 0; p < 100; ++p) {
      const Eigen::VectorXd x = randomPoint(rng, 3, 1.5);
      double size = 0;
      const Eigen::VectorXd exact = exactBracket(v1, v2, x, &size);
      const fa::VectorEstimate est = fa::calcLieBracket(v1, v2, x, numericOnly());
      tally.add(est, exact, size);
      evaluations += est.field_evaluations;
      ++count;
    }
  }
  EXPECT_EQ(tally.violations, 0);
  EXPECT_LE(tally.worst_relative, kBracketRelativeAccuracy);
  std::cout << "[measured] polynomial/trigonometric brackets: worst relative error "
            << tally.worst_relative << ", worst true/estimate " << tally.worst_ratio
            << ", mean field evaluations " << evaluations / count << "\n";
}

TEST(LieBracket, Antisymmetry) {
  const fa::VectorField cubic = fa::makeCubicTestField();
  const fa::VectorField trig = fa::makeTrigonometricTestField();
  std::mt19937 rng(4);
  double worst = 0;
  for (int p = 0; p < 100; ++p) {
    const Eigen::VectorXd x = randomPoint(rng, 3, 1.5);
    // Different step sequences, so that the two evaluations are independent (with equal
    // options [V2, V1] would reuse the same two derivatives and cancel exactly).
    fa::LieBracketOptions other = numericOnly();
    other.derivative.initial_step = 0.07;
    other.derivative.richardson.step_ratio = 1.6;
    const fa::VectorEstimate ab = fa::calcLieBracket(cubic, trig, x, numericOnly());
    const fa::VectorEstimate ba = fa::calcLieBracket(trig, cubic, x, other);
    const Eigen::VectorXd sum = ab.value + ba.value;
    // Tolerance from the estimates: each bracket is within its error of the exact one.
    const Eigen::VectorXd tolerance = ab.error + ba.error;
    for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(sum(k)), tolerance(k)) << x.transpose();
    worst = std::max(worst, sum.cwiseAbs().maxCoeff());
  }
  std::cout << "[measured] antisymmetry: worst |[V1,V2] + [V2,V1]| " << worst << "\n";
}

TEST(LieBracket, JacobiIdentityWithNestedBrackets) {
  // [X, [Y, Z]] + [Y, [Z, X]] + [Z, [X, Y]] = 0, nested brackets evaluated by the library.
  const fa::VectorField x_field = fa::makeTrigonometricTestField();
  const fa::VectorField y_field = fa::makeCubicTestField();
  std::mt19937 rng(5);
  Eigen::VectorXd c = randomPoint(rng, 3, 1.0);
  std::vector<Eigen::MatrixXd> q;
  for (int i = 0; i < 3; ++i) q.push_back(randomMatrix(rng, 3));
  const fa::VectorField z_field = fa::makeQuadraticField(c, randomMatrix(rng, 3), q);

  for (const bool analytic_operands : {true, false}) {
    fa::LieBracketOptions o;
    o.derivative.use_analytic_jacobian = analytic_operands;
    const fa::VectorField yz = fa::makeLieBracketField(y_field, z_field, o);
    const fa::VectorField zx = fa::makeLieBracketField(z_field, x_field, o);
    const fa::VectorField xy = fa::makeLieBracketField(x_field, y_field, o);
    double worst = 0, worst_tolerance = 0;
    for (int p = 0; p < 20; ++p) {
      const Eigen::VectorXd x = randomPoint(rng, 3, 1.0);
      const fa::VectorEstimate t1 = fa::calcLieBracket(x_field, yz, x, o);
      const fa::VectorEstimate t2 = fa::calcLieBracket(y_field, zx, x, o);
      const fa::VectorEstimate t3 = fa::calcLieBracket(z_field, xy, x, o);
      const Eigen::VectorXd sum = t1.value + t2.value + t3.value;
      const Eigen::VectorXd tolerance = t1.error + t2.error + t3.error;
      for (int k = 0; k < 3; ++k) EXPECT_LE(std::abs(sum(k)), tolerance(k)) << x.transpose();
      worst = std::max(worst, sum.cwiseAbs().maxCoeff());
      worst_tolerance = std::max(worst_tolerance, tolerance.maxCoeff());
    }
    std::cout << "[measured] Jacobi identity (" << (analytic_operands ? "analytic" : "numerical")
              << " inner Jacobians): worst residual " << worst << ", worst tolerance "
              << worst_tolerance << "\n";
  }
}

TEST(LieBracket, NestedBracketsOfLinearBlackBoxesMatchCommutators) {
  // [Y, [Y, Z]] for Y = B x, Z = A x: with C = A B - B A ([Bx, Ax] = (A B - B A) x),
  // [Bx, Cx] = (C B - B C) x. Black boxes force nested finite differences.
  std::mt19937 rng(6);
  const int n = 4;
  const Eigen::MatrixXd a = randomMatrix(rng, n);
  const Eigen::MatrixXd b = randomMatrix(rng, n);
  const Eigen::MatrixXd c = a * b - b * a;
  const Eigen::MatrixXd yyz = c * b - b * c;
  const fa::VectorField y = hideStructure(fa::makeLinearField(b));
  const fa::VectorField z = hideStructure(fa::makeLinearField(a));
  const fa::VectorField yz = fa::makeLieBracketField(y, z);
  Tally tally;
  for (int p = 0; p < 20; ++p) {
    const Eigen::VectorXd x = randomPoint(rng, n, 2.0);
    const double size = (c * b).cwiseAbs().maxCoeff() * n * x.cwiseAbs().maxCoeff() * 2 + 1e-300;
    tally.add(fa::calcLieBracket(y, yz, x), yyz * x, size);
  }
  EXPECT_EQ(tally.violations, 0);
  EXPECT_LE(tally.worst_relative, kBracketRelativeAccuracy);
  std::cout << "[measured] nested [Y,[Y,Z]] of linear black boxes: worst relative error "
            << tally.worst_relative << ", worst true/estimate " << tally.worst_ratio << "\n";
}

TEST(LieBracket, ExactQuadraticVelocitiesMakeNestedBracketsCheap) {
  // Mechanical structure x = [q; u]: Y = [0; b(q)], Z = [u; a(q, u)] with a quadratic in u.
  // b(q) = 1 + 0.5 sin q, a = -sin q - 0.3 u^2 + 0.1 cos(q) u.
  // [Y, Z] = [b; a_u b - b_q u], [Y, [Y, Z]] = [0; a_uu b^2 - 2 b_q b] (degree 0 in u).
  auto b = [](double q) { return 1 + 0.5 * std::sin(q); };
  auto b_q = [](double q) { return 0.5 * std::cos(q); };
  const fa::VectorField y = fa::VectorField(2, [b](const Eigen::VectorXd& x) -> Eigen::VectorXd {
                              return Eigen::Vector2d(0, b(x(0)));
                            }).withQuadraticCoordinates({1});
  const fa::VectorField z =
      fa::VectorField(2, [](const Eigen::VectorXd& x) -> Eigen::VectorXd {
        const double q = x(0), u = x(1);
        return Eigen::Vector2d(u, -std::sin(q) - 0.3 * u * u + 0.1 * std::cos(q) * u);
      }).withQuadraticCoordinates({1});
  const fa::VectorField yz = fa::makeLieBracketField(y, z).withQuadraticCoordinates({1});
  const fa::VectorField yz_plain = fa::makeLieBracketField(y, z);
  std::mt19937 rng(7);
  for (int p = 0; p < 20; ++p) {
    const Eigen::VectorXd x = randomPoint(rng, 2, 1.5);
    const double q = x(0), u = x(1);
    const double a_u = -0.6 * u + 0.1 * std::cos(q);
    const Eigen::Vector2d exact_yz(b(q), a_u * b(q) - b_q(q) * u);
    const Eigen::Vector2d exact_yyz(0, -0.6 * b(q) * b(q) - 2 * b_q(q) * b(q));
    const fa::VectorEstimate e1 = fa::calcLieBracket(y, z, x);
    EXPECT_LE((e1.value - exact_yz).cwiseAbs().maxCoeff(), 1e-10);
    const fa::VectorEstimate fast = fa::calcLieBracket(y, yz, x);
    const fa::VectorEstimate slow = fa::calcLieBracket(y, yz_plain, x);
    for (int k = 0; k < 2; ++k) {
      EXPECT_LE(std::abs(fast.value(k) - exact_yyz(k)), fast.error(k) + 1e-14);
      EXPECT_LE(std::abs(slow.value(k) - exact_yyz(k)), slow.error(k) + 1e-14);
    }
    EXPECT_LE((fast.value - exact_yyz).cwiseAbs().maxCoeff(), 1e-12);
    if (p == 0) {
      std::cout << "[measured] [Y,[Y,Z]] mechanical: with u-quadratic declaration error "
                << (fast.value - exact_yyz).cwiseAbs().maxCoeff() << " (" << fast.field_evaluations
                << " field calls), without " << (slow.value - exact_yyz).cwiseAbs().maxCoeff()
                << " (" << slow.field_evaluations << " calls)\n";
    }
  }
}

TEST(LieBracket, BracketFieldHints) {
  const fa::VectorField v1 = fa::makeCubicTestField().withScale(Eigen::Vector3d(1.0, 0.1, 2.0));
  const fa::VectorField v2 =
      fa::makeTrigonometricTestField().withScale(Eigen::Vector3d(0.5, 1.0, 3.0));
  const fa::VectorField bracket = fa::makeLieBracketField(v1, v2);
  EXPECT_EQ(bracket.getScale(), Eigen::Vector3d(0.5, 0.1, 2.0));
  EXPECT_FALSE(bracket.hasQuadraticCoordinates());
  EXPECT_FALSE(bracket.hasJacobian());
  EXPECT_THROW(fa::calcLieBracket(v1, fa::makeLinearField(Eigen::Matrix2d::Identity()),
                                  Eigen::Vector3d::Zero()),
               std::invalid_argument);
}
