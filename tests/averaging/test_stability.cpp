// Stability of the averaged system (averaging/core/stability.h) and the symmetric/antisymmetric
// coordinates of two-wing models (averaging/core/symmetric_coordinates.h): eigenvalues of
// linear fields with known spectra (complex pairs, a neutral zero), eigenvalue error estimates
// against true errors of numerically differentiated nonlinear fields, mode labels, the term
// split A = sum of term Jacobians, and the block structure of a mirror-symmetric 8-state toy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <iostream>
#include <limits>
#include <random>

#include "averaging/core/analytic_fields.h"
#include "averaging/core/linear_combination.h"
#include "averaging/core/stability.h"
#include "averaging/core/symmetric_coordinates.h"
#include "averaging/core/trim.h"

namespace fa = flapbody::averaging;
using Complex = std::complex<double>;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// Eigenvalues of an exactly known matrix agree to rounding amplified by the eigenvector
// condition (the test matrices below have condition numbers of a few tens at most).
constexpr double kEigenvalueRoundingTolerance = 1e-11;
// Numerically differentiated smooth fields: Richardson Jacobians reach ~1e-12 relative, and
// eigenvalues inherit that times their condition number.
constexpr double kNumericEigenvalueTolerance = 1e-8;
// A mirror-symmetric matrix built exactly: the coupling blocks vanish up to rounding.
constexpr double kBlockDiagonalRoundingTolerance = 64 * kEps;

Eigen::MatrixXd randomMatrix(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m(i, j) = u(rng);
  return m;
}

// A real matrix with the spectrum of the real block-diagonal D, in a random well-conditioned
// basis S (identity plus a small random part).
Eigen::MatrixXd similar(const Eigen::MatrixXd& d, std::mt19937& rng) {
  const int n = static_cast<int>(d.rows());
  const Eigen::MatrixXd s = Eigen::MatrixXd::Identity(n, n) + 0.3 * randomMatrix(rng, n);
  return s * d * s.inverse();
}

// The field without its analytic Jacobian: a black box for the numerical derivatives.
fa::VectorField hide(const fa::VectorField& f) {
  return fa::VectorField(f.getDimension(), [f](const Eigen::VectorXd& x) { return f.calcValue(x); })
      .withScale(f.getScale());
}

// Index of the eigenvalue in `values` nearest to z.
int nearest(const Eigen::VectorXcd& values, Complex z) {
  int best = 0;
  for (int k = 1; k < values.size(); ++k) {
    if (std::abs(values(k) - z) < std::abs(values(best) - z)) best = k;
  }
  return best;
}

// V(x) = A x + 0.5 [sin(x_(i+1)) cos(x_i)]_i with its exact Jacobian.
fa::VectorField makeNonlinearField(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows());
  fa::VectorField f(n, [a, n](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    Eigen::VectorXd v = a * x;
    for (int i = 0; i < n; ++i) v(i) += 0.5 * std::sin(x((i + 1) % n)) * std::cos(x(i));
    return v;
  });
  return f.withJacobian([a, n](const Eigen::VectorXd& x) -> Eigen::MatrixXd {
    Eigen::MatrixXd j = a;
    for (int i = 0; i < n; ++i) {
      const int k = (i + 1) % n;
      j(i, i) += -0.5 * std::sin(x(k)) * std::sin(x(i));
      j(i, k) += 0.5 * std::cos(x(k)) * std::cos(x(i));
    }
    return j;
  });
}

}  // namespace

TEST(Stability, LinearFieldWithKnownSpectrumSortedWithNeutralZero) {
  // Spectrum {0.5, 0, -1, -2 +- 3i, -4}: sorted by real part descending, +i before -i.
  std::mt19937 rng(21);
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(6, 6);
  d(0, 0) = -1;
  d(1, 1) = -2;
  d(1, 2) = 3;
  d(2, 1) = -3;
  d(2, 2) = -2;
  d(3, 3) = 0.5;
  d(4, 4) = 0;
  d(5, 5) = -4;
  const Eigen::MatrixXd a = similar(d, rng);
  const std::vector<Complex> expected = {0.5, 0.0, -1.0, {-2, 3}, {-2, -3}, -4.0};

  for (bool analytic : {true, false}) {
    const fa::VectorField field = analytic ? fa::makeLinearField(a) : hide(fa::makeLinearField(a));
    const fa::StabilityResult r = fa::analyzeStability(field, Eigen::VectorXd::Zero(6));
    ASSERT_EQ(r.modes.size(), 6u);
    const double tolerance = analytic ? kEigenvalueRoundingTolerance : kNumericEigenvalueTolerance;
    for (int k = 0; k < 6; ++k) {
      EXPECT_NEAR(std::abs(r.modes[k].eigenvalue - expected[k]), 0.0, tolerance)
          << "mode " << k << " analytic " << analytic;
      EXPECT_LE(std::abs(r.modes[k].eigenvalue - expected[k]), r.modes[k].error + 1e-14)
          << "mode " << k << " analytic " << analytic;
      // A x = lambda x for the returned eigenvector, y^H A = lambda y^H for the left one.
      const Eigen::VectorXcd v = r.modes[k].eigenvector;
      const Eigen::VectorXcd y = r.modes[k].left_eigenvector;
      EXPECT_LE((a.cast<Complex>() * v - r.modes[k].eigenvalue * v).norm(), 1e-7);
      EXPECT_LE((y.adjoint() * a.cast<Complex>() - r.modes[k].eigenvalue * y.adjoint()).norm(),
                1e-7);
      EXPECT_NEAR(std::abs(y.dot(v) - 1.0), 0.0, 1e-12);
    }
    ASSERT_EQ(r.neutral_modes.size(), 1u);
    EXPECT_EQ(r.neutral_modes[0], 1);
    EXPECT_TRUE(r.modes[1].neutral);
    EXPECT_EQ(r.verdict, fa::StabilityVerdict::Unstable);
    EXPECT_EQ(r.unstable_count, 1);
    if (!analytic) std::cout << "[measured] numeric A:\n" << fa::formatStability(r) << "\n";
  }

  // Without the 0.5: stable apart from the neutral zero (reported, not hidden).
  d(3, 3) = -0.5;
  const fa::StabilityResult s =
      fa::analyzeStability(fa::makeLinearField(similar(d, rng)), Eigen::VectorXd::Zero(6));
  EXPECT_EQ(s.verdict, fa::StabilityVerdict::Stable);
  ASSERT_EQ(s.neutral_modes.size(), 1u);
  EXPECT_NEAR(std::abs(s.modes[s.neutral_modes[0]].eigenvalue), 0.0, 1e-12);
  EXPECT_TRUE(s.verdict_resolved);
  EXPECT_NE(fa::formatStability(s).find("neutral"), std::string::npos);

  // A pure rotation: Re = 0 exactly, not neutral (|lambda| = 1): marginal.
  Eigen::Matrix2d rotation;
  rotation << 0, 1, -1, 0;
  const fa::StabilityResult m =
      fa::analyzeStability(fa::makeLinearField(rotation), Eigen::Vector2d::Zero());
  EXPECT_EQ(m.verdict, fa::StabilityVerdict::Marginal);
  EXPECT_TRUE(m.neutral_modes.empty());
}

TEST(Stability, EigenvalueErrorEstimateBoundsTheTrueErrorOfNumericalJacobians) {
  // Nonlinear fields with known Jacobians, differentiated numerically: |lambda_numeric -
  // lambda_exact| <= error for every eigenvalue, with the default (accurate) derivative options
  // and with deliberately coarse ones (few tableau rows, large steps), where errors are large.
  std::mt19937 rng(22);
  fa::DerivativeOptions accurate;
  accurate.use_analytic_jacobian = false;
  fa::DerivativeOptions coarse = accurate;
  coarse.initial_step = 0.5;
  coarse.richardson.max_levels = 3;
  coarse.richardson.min_levels = 3;
  int checked = 0;
  double worst_ratio = 0;
  double coarse_largest_error = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 3 + trial % 4;
    const fa::VectorField field = trial % 5 == 0 ? fa::makeTrigonometricTestField()
                                                 : makeNonlinearField(randomMatrix(rng, n));
    const int dim = field.getDimension();
    Eigen::VectorXd x = 0.8 * Eigen::VectorXd::Random(dim);
    const Eigen::MatrixXd exact = field.calcJacobian(x);
    Eigen::EigenSolver<Eigen::MatrixXd> solver(exact);
    const Eigen::VectorXcd exact_values = solver.eigenvalues();
    for (const fa::DerivativeOptions* o : {&accurate, &coarse}) {
      fa::StabilityOptions so;
      so.derivative = *o;
      const fa::StabilityResult r = fa::analyzeStability(field, x, so);
      for (const fa::StabilityMode& m : r.modes) {
        const double truth =
            std::abs(exact_values(nearest(exact_values, m.eigenvalue)) - m.eigenvalue);
        EXPECT_LE(truth, m.error) << "trial " << trial << (o == &coarse ? " coarse" : " accurate")
                                  << " lambda " << m.eigenvalue;
        if (o == &accurate) {
          EXPECT_LE(truth, kNumericEigenvalueTolerance * m.condition);
        }
        if (o == &coarse) coarse_largest_error = std::max(coarse_largest_error, truth);
        if (m.error > 0) worst_ratio = std::max(worst_ratio, truth / m.error);
        ++checked;
      }
    }
  }
  EXPECT_GT(coarse_largest_error, 1e-8);  // the coarse case really tests the bound
  std::cout << "[measured] eigenvalue error bound: " << checked
            << " eigenvalues, worst true error / estimate " << worst_ratio
            << ", largest true error (coarse) " << coarse_largest_error << "\n";
}

TEST(Stability, ModeLabelsPickTheDominantScaledCoordinate) {
  // Decoupled: each eigenvector is one coordinate.
  Eigen::Matrix3d a = Eigen::Vector3d(-1, -2, -3).asDiagonal();
  fa::StabilityOptions o;
  o.coordinate_names = {"heave (z)", "heave (w)", "pitch"};
  const fa::StabilityResult r =
      fa::analyzeStability(fa::makeLinearField(a), Eigen::Vector3d::Zero(), o);
  EXPECT_EQ(r.modes[0].label, "heave (z)");
  EXPECT_EQ(r.modes[1].label, "heave (w)");
  EXPECT_EQ(r.modes[2].label, "pitch");
  EXPECT_EQ(r.modes[1].dominant, std::vector<int>{1});

  // theta'' = -4 theta - theta': eigenvector [1, lambda], |lambda| = 2. With unit scales the
  // rate dominates and the angle, at participation 1/2, is named second; with a rate scale of 10
  // (10 rad/s matters as much as 1 rad) the angle dominates alone.
  Eigen::Matrix2d osc;
  osc << 0, 1, -4, -1;
  fa::StabilityOptions p;
  p.coordinate_names = {"theta", "theta-dot"};
  const fa::StabilityResult s =
      fa::analyzeStability(fa::makeLinearField(osc), Eigen::Vector2d::Zero(), p);
  EXPECT_EQ(s.modes[0].label, "theta-dot + theta");
  EXPECT_NEAR(s.modes[0].participation(0), 0.5, 1e-12);
  EXPECT_EQ(s.modes[0].eigenvector(1), Complex(1.0, 0.0));  // largest scaled component = 1
  p.label_scale = Eigen::Vector2d(1.0, 10.0);
  const fa::StabilityResult t =
      fa::analyzeStability(fa::makeLinearField(osc), Eigen::Vector2d::Zero(), p);
  EXPECT_EQ(t.modes[0].label, "theta");
  EXPECT_EQ(t.modes[1].label, "theta");  // the complex pair shares its label
  p.max_label_names = 1;
  p.label_scale.resize(0);
  const fa::StabilityResult u =
      fa::analyzeStability(fa::makeLinearField(osc), Eigen::Vector2d::Zero(), p);
  EXPECT_EQ(u.modes[0].label, "theta-dot");
}

TEST(Stability, TermJacobiansSumToTheJacobianOfTheWhole) {
  // Lambda = Z + c W (A = A_d + A_c of the series method): Z, W nonlinear black boxes.
  std::mt19937 rng(23);
  const int n = 4;
  const fa::VectorField z = hide(makeNonlinearField(randomMatrix(rng, n)));
  const fa::VectorField w = hide(makeNonlinearField(5.0 * randomMatrix(rng, n)));
  const double c = 0.25;
  const fa::VectorField lambda = fa::makeLinearCombination({{1.0, z}, {c, w}});
  const Eigen::VectorXd x = Eigen::VectorXd::Random(n);
  const fa::TermJacobians terms = fa::calcTermJacobians({{"A_d", 1.0, z}, {"A_c", c, w}}, x);
  const fa::MatrixEstimate a = fa::calcJacobian(lambda, x);
  const fa::TermSplitCheck check = fa::checkTermSplit(terms, a);
  EXPECT_TRUE(check.within_error) << check.max_mismatch;
  EXPECT_LE(check.relative_mismatch, 1e-10);
  ASSERT_EQ(terms.jacobians.size(), 2u);
  EXPECT_EQ(terms.names[1], "A_c");
  // Each term against its own Jacobian, the coefficient applied.
  fa::DerivativeOptions o;
  const fa::MatrixEstimate jw = fa::calcJacobian(w, x, o);
  EXPECT_LE((terms.jacobians[1].value - c * jw.value).cwiseAbs().maxCoeff(), 1e-14);
  // Dominant term per entry.
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const int expected =
          std::abs(terms.jacobians[1].value(i, j)) > std::abs(terms.jacobians[0].value(i, j)) ? 1
                                                                                              : 0;
      EXPECT_EQ(terms.dominant_term(i, j), expected);
    }
  }
  const std::string text =
      fa::formatEntryContributions(terms, 1, 2, {"z", "theta", "w", "theta-dot"});
  EXPECT_NE(text.find("A(theta, w)"), std::string::npos) << text;
  EXPECT_NE(text.find("A_d: "), std::string::npos) << text;
  EXPECT_NE(text.find("A_c: "), std::string::npos) << text;
  std::cout << "[measured] term split: max |sum - A| = " << check.max_mismatch << " ("
            << check.relative_mismatch << " relative); " << text << "\n";
  // A wrong split is caught.
  fa::TermJacobians wrong = terms;
  wrong.total.value(0, 0) += 1e-3;
  EXPECT_FALSE(fa::checkTermSplit(wrong, a).within_error);
}

TEST(Stability, SeriesSplitIntoDriftAndControlContributions) {
  // Z = A x, Y = B x, tau = tau_0 + U cos(omega t): A_d = A + tau_0 B,
  // A_c = <s^2/2> (C B - B C), C = A B - B A (series_averaging.h), <s^2/2> = U^2 / (4 omega^2).
  std::mt19937 rng(24);
  const int n = 4;
  const Eigen::MatrixXd a = randomMatrix(rng, n);
  const Eigen::MatrixXd b = randomMatrix(rng, n);
  const double amplitude = 30.0, omega = 10.0, tau0 = 0.2;
  const fa::PeriodicInput input = fa::PeriodicInput::makeCosine(amplitude, omega, tau0);
  const fa::FirstOrderSeriesFields fields =
      fa::makeFirstOrderSeriesFields(fa::makeLinearField(a), fa::makeLinearField(b), input);
  const std::vector<fa::StabilityTerm> terms = fa::makeSeriesStabilityTerms(fields);
  ASSERT_EQ(terms.size(), 2u);
  const Eigen::VectorXd x = Eigen::VectorXd::Random(n);
  const fa::TermJacobians j = fa::calcTermJacobians(terms, x);
  const Eigen::MatrixXd c = a * b - b * a;
  const double k2 = amplitude * amplitude / (4 * omega * omega);
  const double size = (a.norm() + tau0 * b.norm() + k2 * (c * b - b * c).norm());
  EXPECT_LE((j.jacobians[0].value - (a + tau0 * b)).cwiseAbs().maxCoeff(), 1e-13 * size);
  EXPECT_LE((j.jacobians[1].value - k2 * (c * b - b * c)).cwiseAbs().maxCoeff(), 1e-13 * size);
  const fa::MatrixEstimate whole = fa::calcJacobian(fields.average, x);
  EXPECT_TRUE(fa::checkTermSplit(j, whole).within_error);
}

TEST(Stability, TrimThenStabilityOfTheHoverToy) {
  // Lambda(x; U) = [u - a U^2; k U^2 - g - d u]: trim, then A = D_x Lambda(x*; U*) =
  // [[0, 1], [0, -d]]: the height is neutral (zero eigenvalue), heave decays at -d.
  const double k = 2.0, a = 0.01, d = 0.5, g = 9.81;
  const fa::ParametricFunction lambda = [=](const Eigen::VectorXd& x,
                                            const Eigen::VectorXd& p) -> Eigen::VectorXd {
    return Eigen::Vector2d(x(1) - a * p(0) * p(0), k * p(0) * p(0) - g - d * x(1));
  };
  fa::TrimProblem problem;
  problem.function = lambda;
  problem.position_count = 1;
  problem.velocity_count = 1;
  problem.operating_point = Eigen::Vector2d::Zero();
  problem.parameters = Eigen::VectorXd::Constant(1, 1.0);
  const fa::TrimResult trim = fa::solveTrimOrThrow(problem);
  const Eigen::VectorXd p_star = trim.parameters;
  const fa::VectorField at_trim(
      2, [lambda, p_star](const Eigen::VectorXd& x) { return lambda(x, p_star); });
  fa::StabilityOptions o;
  o.coordinate_names = {"z", "w"};
  const fa::StabilityResult r = fa::analyzeStability(at_trim, trim.state, o);
  ASSERT_EQ(r.modes.size(), 2u);
  EXPECT_NEAR(r.modes[0].eigenvalue.real(), 0.0, 1e-12);
  EXPECT_NEAR(r.modes[1].eigenvalue.real(), -d, 1e-10);
  EXPECT_EQ(r.modes[0].label, "z");
  EXPECT_EQ(r.neutral_modes, std::vector<int>{0});
  EXPECT_EQ(r.verdict, fa::StabilityVerdict::Stable);
  std::cout << "[measured] hover toy at trim U = " << p_star(0) << ":\n"
            << fa::formatStability(r) << "\n";
}

namespace {

// The mirror-symmetric 8-state toy, x = [z, phi_L, phi_R, theta, w, phi-dot_L, phi-dot_R,
// theta-dot], with entries of the sizes of the hawkmoth's averaged A:
//   z' = w, phi_L' = phi-dot_L, phi_R' = phi-dot_R, theta' = theta-dot,
//   w'         = A43 theta + A44 w + A4p (phi-dot_L + phi-dot_R)
//   phi-dot_L' = A52 (phi_L + phi_R) + A53 theta + A54 w + A55 phi-dot_L + A5x phi-dot_R
//                + A56 theta-dot,  phi-dot_R' the mirror image,
//   theta-dot' = A62 (phi_L + phi_R) + A63 theta + A64 w + A65 (phi-dot_L + phi-dot_R)
//                + A66 theta-dot.
// The flaps enter only through phi_L + phi_R: the flap offset phi_L - phi_R is neutral.
struct MirrorToy {
  double a43 = -2.0, a44 = -3.87, a4p = 0.02;
  double a52 = -1.5, a53 = -40.0, a54 = 0.3, a55 = -39.0, a5x = 4.0, a56 = -2.5;
  double a62 = 3.0e3, a63 = -21.0, a64 = 0.7, a65 = -12.0, a66 = -8.0;
  Eigen::MatrixXd matrix() const {
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(8, 8);
    m(0, 4) = 1;
    m(1, 5) = 1;
    m(2, 6) = 1;
    m(3, 7) = 1;
    m(4, 3) = a43;
    m(4, 4) = a44;
    m(4, 5) = m(4, 6) = a4p;
    for (int row : {5, 6}) {
      m(row, 1) = m(row, 2) = a52;
      m(row, 3) = a53;
      m(row, 4) = a54;
      m(row, 7) = a56;
    }
    m(5, 5) = m(6, 6) = a55;
    m(5, 6) = m(6, 5) = a5x;
    m(7, 1) = m(7, 2) = a62;
    m(7, 3) = a63;
    m(7, 4) = a64;
    m(7, 5) = m(7, 6) = a65;
    m(7, 7) = a66;
    return m;
  }
  // By hand, in (z, phi, theta, w, phi-dot, theta-dot), phi = (phi_L + phi_R)/2:
  // phi_L + phi_R = 2 phi, phi-dot_L + phi-dot_R = 2 phi-dot, phi-dot' = (phi-dot_L' +
  // phi-dot_R')/2.
  Eigen::MatrixXd symmetricByHand() const {
    Eigen::MatrixXd s(6, 6);
    s << 0, 0, 0, 1, 0, 0,                     // z'
        0, 0, 0, 0, 1, 0,                      // phi'
        0, 0, 0, 0, 0, 1,                      // theta'
        0, 0, a43, a44, 2 * a4p, 0,            // w'
        0, 2 * a52, a53, a54, a55 + a5x, a56,  // phi-dot'
        0, 2 * a62, a63, a64, 2 * a65, a66;    // theta-dot'
    return s;
  }
  // phi_a' = phi-dot_a, phi-dot_a' = (A55 - A5x) phi-dot_a.
  Eigen::MatrixXd antisymmetricByHand() const {
    Eigen::MatrixXd s(2, 2);
    s << 0, 1, 0, a55 - a5x;
    return s;
  }
};

}  // namespace

TEST(SymmetricCoordinates, MirrorSymmetricToyIsBlockDiagonalWithNeutralFlapOffset) {
  const MirrorToy toy;
  fa::MatrixEstimate a;
  a.value = toy.matrix();
  a.error = Eigen::MatrixXd::Constant(8, 8, 1e-9);
  const fa::SymmetricCoordinateSpec spec =
      fa::makePaperSymmetricCoordinates(8, 0, 1, 2, 3, 4, 5, 6, 7);
  const fa::SymmetricDecomposition d = fa::decomposeSymmetric(a, spec);
  ASSERT_EQ(d.symmetric_count, 6);
  ASSERT_EQ(d.antisymmetric_count, 2);
  EXPECT_EQ(d.names, (std::vector<std::string>{"z", "phi", "theta", "w", "phi-dot", "theta-dot",
                                               "phi_a", "phi-dot_a"}));
  // T T^-1 = I, block diagonal, the 6 x 6 block as computed by hand.
  EXPECT_LE((d.transform * d.inverse_transform - Eigen::MatrixXd::Identity(8, 8)).norm(), 0.0);
  EXPECT_LE(d.coupling_norm, kBlockDiagonalRoundingTolerance * a.value.norm());
  EXPECT_LE(d.coupling_relative, kBlockDiagonalRoundingTolerance);
  EXPECT_TRUE(d.coupling_within_error);
  EXPECT_LE((d.symmetric_block.value - toy.symmetricByHand()).cwiseAbs().maxCoeff(),
            kBlockDiagonalRoundingTolerance * toy.a62);
  EXPECT_LE((d.antisymmetric_block.value - toy.antisymmetricByHand()).cwiseAbs().maxCoeff(),
            kBlockDiagonalRoundingTolerance * toy.a62);
  // Errors propagate: phi row of A_ss mixes two rows of A and (in the z column of phi_s) is
  // halved; the z row's phi column adds two entries.
  EXPECT_NEAR(d.symmetric_block.error(0, 1), 2e-9, 1e-15);
  EXPECT_NEAR(d.symmetric_block.error(4, 0), 1e-9, 1e-15);

  // The antisymmetric flap offset: a zero eigenvalue, flagged neutral, labelled phi_a.
  const fa::StabilityResult& anti = d.antisymmetric_stability;
  ASSERT_EQ(anti.modes.size(), 2u);
  ASSERT_EQ(anti.neutral_modes.size(), 1u);
  const fa::StabilityMode& offset = anti.modes[anti.neutral_modes[0]];
  EXPECT_NEAR(std::abs(offset.eigenvalue), 0.0, 1e-12);
  EXPECT_EQ(offset.label, "phi_a");
  EXPECT_NEAR(anti.modes[1].eigenvalue.real(), toy.a55 - toy.a5x, 1e-10);

  // The eigenvalues of the blocks together are those of A; the full A has two neutral zeros
  // (z and the flap offset), the symmetric block one (z).
  const fa::StabilityResult full = fa::analyzeJacobian(a);
  EXPECT_EQ(full.neutral_modes.size(), 2u);
  EXPECT_EQ(d.symmetric_stability.neutral_modes.size(), 1u);
  EXPECT_EQ(d.symmetric_stability.modes[d.symmetric_stability.neutral_modes[0]].label, "z");
  Eigen::VectorXcd blocks(8);
  blocks << d.symmetric_stability.eigenvalues, d.antisymmetric_stability.eigenvalues;
  for (int k = 0; k < 8; ++k) {
    const Complex z = full.eigenvalues(k);
    EXPECT_LE(std::abs(blocks(nearest(blocks, z)) - z), 1e-9 * std::max(1.0, std::abs(z)));
  }
  Eigen::EigenSolver<Eigen::MatrixXd> hand(toy.symmetricByHand());
  for (int k = 0; k < 6; ++k) {
    const Complex z = hand.eigenvalues()(k);
    const Eigen::VectorXcd& got = d.symmetric_stability.eigenvalues;
    EXPECT_LE(std::abs(got(nearest(got, z)) - z), 1e-9 * std::max(1.0, std::abs(z)));
  }
  std::cout << "[measured] mirror toy:\n" << fa::formatSymmetricDecomposition(d) << "\n";

  // Breaking the mirror symmetry (one wing's heave coupling changed) shows in the coupling.
  fa::MatrixEstimate broken = a;
  broken.value(5, 4) += 1e-2;
  const fa::SymmetricDecomposition b = fa::decomposeSymmetric(broken, spec);
  EXPECT_FALSE(b.coupling_within_error);
  EXPECT_NEAR(b.coupling_norm, 0.5e-2, 1e-12);  // (phi-dot_a row, w column) = 1e-2 / 2
  EXPECT_GT(b.coupling_relative, 1e-7);
}

TEST(SymmetricCoordinates, SpecificationsMustCoverEveryCoordinateOnce) {
  fa::MatrixEstimate a;
  a.value = MirrorToy().matrix();
  fa::SymmetricCoordinateSpec spec = fa::makePaperSymmetricCoordinates(8, 0, 1, 2, 3, 4, 5, 6, 7);
  spec.symmetric.pop_back();  // theta-dot missing
  EXPECT_THROW(fa::decomposeSymmetric(a, spec), std::invalid_argument);
  spec = fa::makePaperSymmetricCoordinates(8, 0, 1, 2, 3, 4, 5, 6, 6);  // theta-dot = phi-dot_R
  EXPECT_THROW(fa::decomposeSymmetric(a, spec), std::invalid_argument);
  // A 10-state model with a roll angle and rate (antisymmetric singles) beside the 8.
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(10, 10);
  big.topLeftCorner(8, 8) = MirrorToy().matrix();
  big(8, 9) = 1;
  big(9, 9) = -5;
  big(9, 8) = -1;
  fa::MatrixEstimate b;
  b.value = big;
  spec = fa::makePaperSymmetricCoordinates(10, 0, 1, 2, 3, 4, 5, 6, 7);
  spec.antisymmetric = {{"roll", 8, -1, ""}, {"roll-rate", 9, -1, ""}};
  const fa::SymmetricDecomposition d = fa::decomposeSymmetric(b, spec);
  EXPECT_EQ(d.antisymmetric_count, 4);
  EXPECT_EQ(d.names.back(), "roll-rate");
  EXPECT_TRUE(d.coupling_within_error);
  EXPECT_EQ(d.antisymmetric_stability.neutral_modes.size(), 1u);
}
