// Floquet analysis (periodic/core/floquet.h) on constructed monodromy matrices: the real
// logarithm against the matrix it came from, no real logarithm on the negative real axis,
// exponents modulo 2 pi / T, multiplier error bounds under perturbation, neutral directions
// (known, Jordan, detected) and the verdict, mode matching by the Hungarian method against
// brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "../support/constants.h"
#include "periodic/core/floquet.h"

namespace {

using namespace flapbody::periodic;

using flapbody::test::kPi;
constexpr double kLogTolerance = 1e-10;  // relative, A recovered from exp(A T)

/// A = V D V^-1 with D real-block-diagonal: eigenvalues a_k +- i b_k and reals.
Eigen::MatrixXd constructed(const std::vector<std::pair<double, double>>& pairs,
                            const std::vector<double>& reals, unsigned seed) {
  const int n = static_cast<int>(2 * pairs.size() + reals.size());
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
  int i = 0;
  for (const auto& [a, b] : pairs) {
    D(i, i) = a;
    D(i + 1, i + 1) = a;
    D(i, i + 1) = b;
    D(i + 1, i) = -b;
    i += 2;
  }
  for (double r : reals) D(i, i) = r, ++i;
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd V = Eigen::MatrixXd::Identity(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) V(r, c) += 0.4 * u(gen);
  return V * D * V.inverse();
}

TEST(Floquet, RealLogarithmRecoversGenerator) {
  const double T = 0.04;  // a 25 Hz flapping period
  // Eigenvalues inside the strip |Im| < pi / T = 78.5 rad/s.
  const Eigen::MatrixXd A = constructed({{-3.0, 40.0}, {2.0, 10.0}}, {-50.0, 0.5}, 7);
  const Eigen::MatrixXd phi = (A * T).exp();
  const RealLogarithm L = realLogarithm(phi, T);
  ASSERT_TRUE(L.exists) << L.reason;
  EXPECT_LT((L.A - A).norm() / A.norm(), kLogTolerance);
  EXPECT_LT(L.residual, kLogTolerance);
  EXPECT_LT(L.imaginary_part, 1e-12);
}

TEST(Floquet, NoRealLogarithmOnTheNegativeAxis) {
  const double T = 1.0;
  // A real negative multiplier (period-doubling type).
  const Eigen::MatrixXd phi1 = constructed({}, {-0.5, 2.0, 0.3}, 3);
  const RealLogarithm L1 = realLogarithm(phi1, T);
  EXPECT_FALSE(L1.exists);
  EXPECT_NE(L1.reason.find("negative real axis"), std::string::npos) << L1.reason;
  EXPECT_EQ(L1.A.size(), 0);
  // A rotation by pi: multipliers -1, -1.
  const Eigen::Matrix2d rot = (Eigen::Matrix2d() << -1, 0, 0, -1).finished();
  EXPECT_FALSE(realLogarithm(rot, T).exists);
  // A singular Phi.
  EXPECT_FALSE(realLogarithm(Eigen::Matrix2d(Eigen::Vector2d(1.0, 0.0).asDiagonal()), T).exists);
  // The analysis says so too.
  FloquetOptions o;
  o.period = T;
  EXPECT_FALSE(analyzeFloquet(phi1, o).logarithm.exists);
}

TEST(Floquet, ExponentsAreTakenModuloTwoPiOverT) {
  const double T = 0.5;
  const double b = 9.0;  // > pi / T = 6.28: outside the strip
  const Eigen::MatrixXd A = constructed({{-1.0, b}}, {}, 11);
  const Eigen::MatrixXd phi = (A * T).exp();
  FloquetOptions o;
  o.period = T;
  const FloquetAnalysis f = analyzeFloquet(phi, o);
  ASSERT_EQ(f.multipliers.size(), 2u);
  for (const FloquetMultiplier& m : f.multipliers) {
    EXPECT_NEAR(m.exponent.real(), -1.0, 1e-12);
    EXPECT_NEAR(std::abs(m.exponent.imag()), 2 * kPi / T - b, 1e-12);  // wrapped into the strip
    EXPECT_LE(std::abs(m.exponent.imag()), kPi / T);
    EXPECT_NEAR(std::abs(std::exp(m.exponent * T) - m.mu), 0.0, 1e-14);
  }
  // Sorted by modulus then imaginary part: +i first.
  EXPECT_GT(f.multipliers[0].mu.imag(), 0.0);
  // The real logarithm exists but is the principal one, not A.
  ASSERT_TRUE(f.logarithm.exists);
  EXPECT_GT((f.logarithm.A - A).norm(), 1.0);
  EXPECT_LT(f.logarithm.residual, kLogTolerance);
  EXPECT_NEAR(floquetExponent({-2.0, 0.0}, 1.0).imag(), kPi, 1e-15);
  EXPECT_NEAR(floquetExponent({-2.0, -0.0}, 1.0).imag(), kPi, 1e-15);
}

TEST(Floquet, MultiplierErrorBoundsPerturbations) {
  const Eigen::MatrixXd phi = constructed({{0.2, 0.6}}, {0.9, -0.4, 0.05}, 5);
  const int n = static_cast<int>(phi.rows());
  const Eigen::MatrixXd E = Eigen::MatrixXd::Constant(n, n, 1e-7);
  FloquetOptions o;
  o.period = 1.0;
  o.phi_error = E;
  o.detect_unlisted = false;
  const FloquetAnalysis f = analyzeFloquet(phi, o);
  std::mt19937 gen(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::MatrixXd dphi(n, n);
    for (int i = 0; i < n * n; ++i) dphi.data()[i] = 1e-7 * u(gen);
    const Eigen::VectorXcd mu2 =
        Eigen::EigenSolver<Eigen::MatrixXd>(phi + dphi, false).eigenvalues();
    for (const FloquetMultiplier& m : f.multipliers) {
      double nearest = 1e300;
      for (int j = 0; j < n; ++j) nearest = std::min(nearest, std::abs(mu2(j) - m.mu));
      EXPECT_LE(nearest, m.error) << "multiplier " << m.mu;
    }
  }
  for (const FloquetMultiplier& m : f.multipliers) EXPECT_LT(m.error, 1e-4);
}

TEST(Floquet, NeutralDirectionsAreReportedAndExcludedFromTheVerdict) {
  // x = [c, u, z, w]: c cyclic (Phi e_c = e_c, velocity u feeds it: a Jordan-free neutral
  // direction since u decays), z a neutral family with multiplier 1 + 3e-9 (numerical error),
  // and w an unlisted neutral with 1 - 2e-8; the rest stable at 0.8.
  Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(5, 5);
  phi(0, 0) = 1.0;
  phi(0, 1) = 0.3;
  phi(1, 1) = 0.8;
  phi(2, 2) = 1.0 + 3e-9;
  phi(3, 3) = 1.0 - 2e-8;
  phi(4, 4) = -0.5;
  phi(1, 4) = 0.2;
  FloquetOptions o;
  o.period = 0.04;
  o.known_neutral = {{"c (cyclic)", Eigen::VectorXd::Unit(5, 0)},
                     {"z offset", Eigen::VectorXd::Unit(5, 2)}};
  const FloquetAnalysis f = analyzeFloquet(phi, o);
  ASSERT_EQ(f.neutral.size(), 3u);
  EXPECT_EQ(f.neutral[0].name, "c (cyclic)");
  EXPECT_NEAR(f.neutral[0].multiplier_error, 0.0, 1e-15);
  EXPECT_NEAR(f.neutral[0].alignment, 1.0, 1e-12);
  EXPECT_NEAR(f.neutral[0].direction_residual, 0.0, 1e-15);
  EXPECT_NEAR(f.neutral[1].multiplier_error, 3e-9, 1e-15);
  EXPECT_NEAR(f.neutral[1].alignment, 1.0, 1e-12);
  EXPECT_FALSE(f.neutral[2].known);
  EXPECT_NEAR(f.neutral[2].multiplier_error, 2e-8, 1e-15);
  EXPECT_NEAR(std::abs(f.neutral[2].direction(3)), 1.0, 1e-12);
  EXPECT_NEAR(f.trivial_multiplier_error, 2e-8, 1e-15);
  for (const NeutralReport& r : f.neutral) {
    EXPECT_TRUE(r.assigned_within_tolerance);
    EXPECT_TRUE(f.multipliers[r.multiplier_index].neutral);
  }
  EXPECT_EQ(f.verdict, FloquetVerdict::Stable);
  EXPECT_NEAR(f.leading_modulus, 0.8, 1e-14);
  EXPECT_NEAR(f.margin, 0.2, 1e-14);

  // The same with an unstable mode; and a leading multiplier within its error of 1: marginal.
  Eigen::MatrixXd phi_u = phi;
  phi_u(4, 4) = -1.3;
  EXPECT_EQ(analyzeFloquet(phi_u, o).verdict, FloquetVerdict::Unstable);
  Eigen::MatrixXd phi_m = phi;
  phi_m(1, 1) = 0.9999;
  FloquetOptions om = o;
  om.phi_error = Eigen::MatrixXd::Constant(5, 5, 1e-4);
  om.detection_tolerance = 1e-9;
  const FloquetAnalysis fm = analyzeFloquet(phi_m, om);
  EXPECT_EQ(fm.verdict, FloquetVerdict::Marginal);
  EXPECT_STREQ(toString(fm.verdict), "marginal");
}

TEST(Floquet, JordanPairNeutralKeepsSmallDirectionResidual) {
  // Undamped cyclic coordinate and its velocity: Phi = [[1, T], [0, 1]] + a small error.
  // The multiplier error grows like sqrt(error) (defective), the direction residual does not.
  Eigen::Matrix3d phi;
  phi << 1.0, 0.04, 0.0, 1e-12, 1.0, 0.0, 0.0, 0.0, 0.3;
  FloquetOptions o;
  o.period = 0.04;
  o.known_neutral = {{"x", Eigen::Vector3d::UnitX()}, {"u", Eigen::Vector3d::UnitY()}};
  const FloquetAnalysis f = analyzeFloquet(phi, o);
  ASSERT_EQ(f.neutral.size(), 2u);
  EXPECT_NEAR(f.neutral[0].multiplier_error, std::sqrt(0.04e-12), 1e-9);  // sqrt(T * 1e-12)
  EXPECT_LT(f.neutral[0].direction_residual, 1e-11);
  EXPECT_EQ(f.verdict, FloquetVerdict::Stable);
  EXPECT_NEAR(f.leading_modulus, 0.3, 1e-14);
}

/// Minimum total cost over all injective row -> column maps (rows <= columns).
double bruteForceCost(const Eigen::MatrixXd& cost) {
  const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
  std::vector<int> cols(m);
  std::iota(cols.begin(), cols.end(), 0);
  double best = 1e300;
  do {
    double s = 0;
    for (int i = 0; i < n; ++i) s += cost(i, cols[i]);
    best = std::min(best, s);
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}

TEST(Floquet, HungarianAssignmentIsOptimal) {
  std::mt19937 gen(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto& [n, m] : std::vector<std::pair<int, int>>{{5, 5}, {3, 6}, {6, 3}, {1, 1}}) {
    for (int trial = 0; trial < 10; ++trial) {
      Eigen::MatrixXd cost(n, m);
      for (int i = 0; i < n * m; ++i) cost.data()[i] = u(gen);
      const std::vector<int> a = minimumCostAssignment(cost);
      ASSERT_EQ(static_cast<int>(a.size()), n);
      double total = 0;
      std::vector<bool> used(m, false);
      int assigned = 0;
      for (int i = 0; i < n; ++i) {
        if (a[i] < 0) continue;
        ASSERT_FALSE(used[a[i]]);
        used[a[i]] = true;
        total += cost(i, a[i]);
        ++assigned;
      }
      EXPECT_EQ(assigned, std::min(n, m));
      const double best = n <= m ? bruteForceCost(cost) : bruteForceCost(cost.transpose());
      EXPECT_NEAR(total, best, 1e-12) << n << " x " << m << " trial " << trial;
    }
  }
}

TEST(Floquet, ModesMatchByMultiplierAndByEigenvector) {
  const double T = 0.04;
  const Eigen::MatrixXd A = constructed({{-3.0, 40.0}}, {-50.0, 0.5, -8.0}, 9);
  Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  const Eigen::VectorXcd lambda = es.eigenvalues();
  // Multipliers of a slightly different system (the Floquet truth vs an averaged A): the
  // exponentials of lambda, perturbed by 1e-3, in reversed order.
  const int n = static_cast<int>(lambda.size());
  Eigen::VectorXcd mu(n);
  for (int i = 0; i < n; ++i) mu(i) = std::exp(lambda(n - 1 - i) * T) * (1.0 + 1e-3);
  const std::vector<ModeMatch> matches = matchModes(mu, lambda, T);
  ASSERT_EQ(static_cast<int>(matches.size()), n);
  for (const ModeMatch& mm : matches) {
    EXPECT_EQ(mm.eigenvalue_index, n - 1 - mm.multiplier_index);
    EXPECT_LT(mm.distance, 2e-3);
  }

  // Two eigenvalues 2 pi i / T apart have the same multiplier: only eigenvectors tell them
  // apart. lambda_1 = -5 (eigenvector e_1), lambda_2 = -5 + 2 pi i / T (eigenvector e_2).
  Eigen::VectorXcd lam(2), mus(2);
  lam << std::complex<double>(-5.0, 0.0), std::complex<double>(-5.0, 2 * kPi / T);
  mus << std::exp(lam(1) * T), std::exp(lam(0) * T);
  Eigen::MatrixXcd vl = Eigen::MatrixXcd::Identity(2, 2);
  Eigen::MatrixXcd vm(2, 2);
  vm << 0.1, 1.0, 1.0, 0.05;  // mu_0 looks like e_2, mu_1 like e_1
  ModeMatchOptions mo;
  mo.eigenvector_weight = 1.0;
  const std::vector<ModeMatch> by_vector = matchModes(mus, lam, T, mo, vm, vl);
  ASSERT_EQ(by_vector.size(), 2u);
  EXPECT_EQ(by_vector[0].eigenvalue_index, 1);
  EXPECT_EQ(by_vector[1].eigenvalue_index, 0);
  EXPECT_GT(by_vector[0].alignment, 0.99);
  EXPECT_THROW(matchModes(mus, lam, T, mo), std::invalid_argument);  // weight without vectors
}

TEST(Floquet, BadInputIsRejected) {
  FloquetOptions o;
  o.period = 0.0;
  EXPECT_THROW(analyzeFloquet(Eigen::Matrix2d::Identity(), o), std::invalid_argument);
  o.period = 1.0;
  EXPECT_THROW(analyzeFloquet(Eigen::MatrixXd::Identity(2, 3), o), std::invalid_argument);
  o.known_neutral = {{"bad", Eigen::Vector3d::UnitX()}};
  EXPECT_THROW(analyzeFloquet(Eigen::Matrix2d::Identity(), o), std::invalid_argument);
  o.known_neutral = {{"zero", Eigen::Vector2d::Zero()}};
  EXPECT_THROW(analyzeFloquet(Eigen::Matrix2d::Identity(), o), std::invalid_argument);
}

}  // namespace
