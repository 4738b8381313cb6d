// The wingless Kapitza slider-pendulum (urdf/examples/kapitza_slider_pendulum.urdf) against an
// independent integration of its variational equations.
//
// The model: a cart of mass m_c on a vertical slider (height y) carries a pendulum (mass m,
// centre of mass l from the pivot, I_o about it) on a pin; the slider force is
// F(t) = tau_0 + U cos(omega t). With theta = 0 hanging down, the Lagrangian
//   T = (m_c + m) y'^2 / 2 + m l sin(theta) y' theta' + I_o theta'^2 / 2,
//   V = (m_c + m) g y - m g l cos(theta)
// gives
//   (m_c + m) y'' + m l (sin(theta) theta'' + cos(theta) theta'^2) = F - (m_c + m) g,
//   m l sin(theta) y'' + I_o theta'' + m g l sin(theta) = 0.
// The upright orbit theta = pi, theta' = 0 is exact for any constant mean y'. Along it
// y'' = a(t) = (F(t) - (m_c + m) g) / (m_c + m), and every coupling between the slider and the
// pendulum vanishes to first order (sin(pi) = 0, theta' = theta'' = 0), so the monodromy is
// block-diagonal:
//   slider (y, y'):            [1 T; 0 1]   (y cyclic, y' conserved: a Jordan block at 1),
//   pendulum (delta, delta'):  the Mathieu equation delta'' = (m l / I_o) (g + a(t)) delta,
// integrated here with Boost.Odeint's Dopri5 at 1e-13. flapbody's monodromy (finite differences
// of Simbody period runs) must match it entry by entry and multiplier by multiplier within its
// own error estimates.
#include <gtest/gtest.h>

#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <complex>
#include <iostream>

#include "../support/constants.h"
#include "periodic/adapter/hover_floquet.h"
#include "periodic/adapter/hover_orbit.h"
#include "plugin/model_description.h"

namespace flapbody::periodic {
namespace {

using flapbody::test::kPi;
// The parameters as written in urdf/examples/kapitza_slider_pendulum.urdf.
constexpr double kCartMass = 0.7, kArmMass = 0.3, kArmLength = 0.4, kArmIyy = 0.005;
constexpr double kAmplitude = 150, kBias = 9.81, kFrequency = 5;
// Dopri5 at 1e-13 absolute and relative: its error on one period is ~1e-12.
constexpr double kOdeintTol = 1e-13;
// Beside flapbody's own error estimates: the independent integration's error and rounding.
constexpr double kPhiFloor = 1e-9;
// The orbit: shooting converges to 1e-12 of the scales; the pendulum stays upright to that.
constexpr double kOrbitTol = 1e-8;

using Mathieu = std::array<double, 4>;  // the pendulum block of Phi, row-major 2x2

/// The pendulum block of the monodromy: Phi' = [0 1; k(t) 0] Phi from Phi(0) = I over one period.
Eigen::Matrix2d mathieuMonodromy(double gravity) {
  const double M_t = kCartMass + kArmMass, m = kArmMass, l = kArmLength;
  const double I_o = kArmIyy + m * l * l, omega = 2 * kPi * kFrequency;
  auto rhs = [&](const Mathieu& p, Mathieu& dp, double t) {
    const double a = (kBias + kAmplitude * std::cos(omega * t) - M_t * gravity) / M_t;
    const double k = m * l / I_o * (gravity + a);
    dp = {p[2], p[3], k * p[0], k * p[1]};
  };
  namespace ode = boost::numeric::odeint;
  Mathieu p{1, 0, 0, 1};
  const double T = 1 / kFrequency;
  ode::integrate_adaptive(
      ode::make_controlled(kOdeintTol, kOdeintTol, ode::runge_kutta_dopri5<Mathieu>()), rhs, p, 0.0,
      T, T / 1000);
  Eigen::Matrix2d phi;
  phi << p[0], p[1], p[2], p[3];
  return phi;
}

struct KapitzaCase {
  HoverOrbit orbit;
  HoverFloquet floquet;
  Eigen::MatrixXd phi_independent;  ///< in flapbody's state order
  int y, theta, y_dot, theta_dot;   ///< state indices
};

KapitzaCase solveUpright() {
  const FlapModel model = FlapModel::build(readModelFile(
      std::string(FLAPBODY_SOURCE_DIR) + "/urdf/examples/kapitza_slider_pendulum.urdf"));
  FlapPeriodMap map{FlapVectorField(model), PeriodMapOptions{}};
  HoverOrbitOptions o;
  o.accuracy = 1e-12;
  o.initial = {{"swing", kPi}};
  KapitzaCase c;
  c.orbit = solveHoverOrbit(map, o);
  c.floquet = analyzeHoverFloquet(map, c.orbit, {});
  c.y = model.findStateIndex("lift");
  c.theta = model.findStateIndex("swing");
  c.y_dot = model.findStateIndex("lift_dot");
  c.theta_dot = model.findStateIndex("swing_dot");
  const Eigen::Matrix2d pendulum = mathieuMonodromy(model.getGravity());
  c.phi_independent = Eigen::MatrixXd::Zero(4, 4);
  c.phi_independent(c.y, c.y) = c.phi_independent(c.y_dot, c.y_dot) = 1;
  c.phi_independent(c.y, c.y_dot) = 1 / kFrequency;
  const int p[2] = {c.theta, c.theta_dot};
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 2; ++k) c.phi_independent(p[i], p[k]) = pendulum(i, k);
  return c;
}

class KapitzaFloquet : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { case_ = new KapitzaCase(solveUpright()); }
  static void TearDownTestSuite() { delete case_; }
  static KapitzaCase* case_;
};
KapitzaCase* KapitzaFloquet::case_ = nullptr;

TEST_F(KapitzaFloquet, OrbitIsTheUprightPendulum) {
  const KapitzaCase& c = *case_;
  EXPECT_FALSE(c.orbit.trimmed) << "no lift: U is the model's amplitude";
  EXPECT_DOUBLE_EQ(c.orbit.U, kAmplitude);
  EXPECT_NEAR(c.orbit.x0[c.theta], kPi, kOrbitTol);
  EXPECT_NEAR(c.orbit.x0[c.theta_dot], 0, kOrbitTol * 2 * kPi * kFrequency);
}

TEST_F(KapitzaFloquet, MonodromyIsTheVariationalIntegration) {
  const KapitzaCase& c = *case_;
  const Eigen::MatrixXd& phi = c.floquet.monodromy.phi;
  ASSERT_EQ(phi.rows(), 4);
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(phi(i, k), c.phi_independent(i, k),
                  3 * c.floquet.phi_error(i, k) + kPhiFloor * (1 + std::abs(phi(i, k))))
          << "Phi(" << i << ", " << k << ")";
}

TEST_F(KapitzaFloquet, PendulumMultipliersAreTheMathieuPair) {
  const KapitzaCase& c = *case_;
  const Eigen::Matrix2d pendulum =
      c.phi_independent({c.theta, c.theta_dot}, {c.theta, c.theta_dot});
  const Eigen::Vector2cd mu_independent =
      Eigen::EigenSolver<Eigen::Matrix2d>(pendulum).eigenvalues();
  // Above Kapitza's threshold the upright pendulum is elliptic: |trace| < 2, a pair on the
  // unit circle (det = 1: no damping).
  ASSERT_LT(std::abs(pendulum.trace()), 2.0);
  int matched = 0;
  for (const FloquetMultiplier& mu : c.floquet.analysis.multipliers) {
    if (mu.neutral) continue;
    const double d =
        std::min(std::abs(mu.mu - mu_independent[0]), std::abs(mu.mu - mu_independent[1]));
    std::cout << "mu = " << mu.mu << " +- " << mu.error << ", Mathieu pair " << mu_independent[0]
              << ", " << mu_independent[1] << ": nearest at " << d << "\n";
    EXPECT_LE(d, 3 * mu.error + kPhiFloor) << "mu = " << mu.mu;
    EXPECT_NEAR(mu.modulus, 1.0, 3 * mu.error + kPhiFloor);
    ++matched;
  }
  EXPECT_EQ(matched, 2) << "the slider's multipliers are neutral (cyclic height, conserved rate)";
  EXPECT_EQ(c.floquet.analysis.verdict, FloquetVerdict::Marginal)
      << "a pair on the unit circle is neither growing nor decaying";
}

}  // namespace
}  // namespace flapbody::periodic
