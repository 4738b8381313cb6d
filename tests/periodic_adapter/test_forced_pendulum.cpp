// The forced pendulum (tests/data/forced_pendulum.urdf) against an independent computation:
//   I_O theta'' = -m g l sin(theta) + U cos(omega t),
// integrated with Boost.Odeint (Runge-Kutta-Dopri5, tolerance 1e-13) together with its
// variational equation Phi' = [0 1; -(m g l / I_O) cos(theta) 0] Phi, and a Newton iteration
// with that exact Jacobian for the periodic orbit. flapbody's orbit (shooting on the Simbody
// period map) and multipliers (finite differences of fixed-step RK4 period runs) must match both
// the hanging orbit (theta ~ 0: elliptic, |mu| = 1) and the upright one (theta ~ pi, from
// --at swing=pi: hyperbolic, mu and 1/mu real), within their own error estimates; and on the
// upright orbit the growth of a small perturbation over many periods of a plain plugin
// simulation matches the leading multiplier.
#include <gtest/gtest.h>

#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <iostream>

#include "../support/coordinate_error.h"
#include "periodic/adapter/hover_floquet.h"
#include "periodic/adapter/hover_orbit.h"
#include "plugin/model_description.h"
#include "plugin/simulation.h"

namespace flapbody::periodic {
namespace {

constexpr double kMass = 0.3, kLength = 0.4, kIyy = 0.005, kU = 0.2, kFrequency = 5;
constexpr double kIo = kIyy + kMass * kLength * kLength;
// The independent integration: Dopri5 at 1e-13 absolute/relative; its error on a period is
// ~1e-12, and Newton on it converges to ~1e-13.
constexpr double kOdeintTol = 1e-13;
// Orbit: flapbody's RK4 at T/200 has a global error ~1e-10 on this smooth field (the step
// study reports it for Phi); with the shooting tolerance 1e-12 the orbit's state matches to
// 1e-8 of the scales.
constexpr double kOrbitTol = 1e-8;
// Multipliers: their error estimate (finite differences + step study) plus rounding.
constexpr double kMultiplierFloor = 1e-9;

std::string modelPath() {
  return std::string(FLAPBODY_SOURCE_DIR) + "/tests/data/forced_pendulum.urdf";
}

using State6 = std::array<double, 6>;  // theta, theta-dot, Phi (row-major 2x2)

struct Independent {
  double g = 9.81;
  double omega = 2 * M_PI * kFrequency;
  void operator()(const State6& y, State6& dy, double t) const {
    const double k = kMass * g * kLength / kIo;
    dy[0] = y[1];
    dy[1] = -k * std::sin(y[0]) + kU * std::cos(omega * t) / kIo;
    // Phi' = J Phi, J = [0 1; -k cos(theta) 0]
    const double j10 = -k * std::cos(y[0]);
    dy[2] = y[4];
    dy[3] = y[5];
    dy[4] = j10 * y[2];
    dy[5] = j10 * y[3];
  }
  State6 period(double theta, double rate) const {
    namespace ode = boost::numeric::odeint;
    State6 y{theta, rate, 1, 0, 0, 1};
    const double T = 2 * M_PI / omega;
    ode::integrate_adaptive(
        ode::make_controlled(kOdeintTol, kOdeintTol, ode::runge_kutta_dopri5<State6>()), *this, y,
        0.0, T, T / 1000);
    return y;
  }
  /// Newton with the exact Jacobian Phi - I.
  Eigen::Vector2d orbit(Eigen::Vector2d x) const {
    for (int it = 0; it < 30; ++it) {
      const State6 y = period(x[0], x[1]);
      const Eigen::Vector2d r(y[0] - x[0], y[1] - x[1]);
      Eigen::Matrix2d J;
      J << y[2] - 1, y[3], y[4], y[5] - 1;
      x -= J.partialPivLu().solve(r);
      if (r.norm() < 1e-14) break;
    }
    return x;
  }
  Eigen::Matrix2d monodromy(const Eigen::Vector2d& x) const {
    const State6 y = period(x[0], x[1]);
    Eigen::Matrix2d m;
    m << y[2], y[3], y[4], y[5];
    return m;
  }
};

struct PendulumCase {
  HoverOrbit orbit;
  HoverFloquet floquet;
  Eigen::Vector2d x_independent;
  Eigen::Vector2cd mu_independent;
};

PendulumCase solve(const FlapModel& model, std::vector<std::pair<std::string, double>> at) {
  FlapPeriodMap map{FlapVectorField(model), PeriodMapOptions{}};
  HoverOrbitOptions o;
  o.accuracy = 1e-12;
  o.initial = std::move(at);
  PendulumCase c;
  c.orbit = solveHoverOrbit(map, o);
  c.floquet = analyzeHoverFloquet(map, c.orbit, {});
  Independent ind;
  ind.g = model.getGravity();
  c.x_independent = ind.orbit(c.orbit.guess);
  Eigen::EigenSolver<Eigen::Matrix2d> es(ind.monodromy(c.x_independent));
  c.mu_independent = es.eigenvalues();
  return c;
}

void expectMultipliersMatch(const PendulumCase& c) {
  const auto& m = c.floquet.analysis.multipliers;
  ASSERT_EQ(m.size(), 2u);
  for (const auto& mu : m) {
    const double d =
        std::min(std::abs(mu.mu - c.mu_independent[0]), std::abs(mu.mu - c.mu_independent[1]));
    std::cout << "mu = " << mu.mu << " +- " << mu.error << ", independent: nearest at " << d
              << "\n";
    EXPECT_LE(d, 3 * mu.error + kMultiplierFloor);
  }
}

class ForcedPendulum : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new FlapModel(FlapModel::build(readModelFile(modelPath())));
  }
  static void TearDownTestSuite() { delete model_; }
  static FlapModel* model_;
};
FlapModel* ForcedPendulum::model_ = nullptr;

TEST_F(ForcedPendulum, ModelIsTheClosedForm) {
  FlapVectorField field(*model_);
  ASSERT_EQ(field.size(), 2);
  EXPECT_EQ(field.getNumSwitches(), 0);
  EXPECT_NEAR(field.getAmplitude(), kU, 1e-15);
  Independent ind;
  ind.g = model_->getGravity();
  for (double theta : {0.0, 0.7, 3.0}) {
    const double t = 0.013;
    const Eigen::VectorXd f = field.evaluate(t, Eigen::Vector2d(theta, 1.5), {});
    State6 y{theta, 1.5, 1, 0, 0, 1}, dy{};
    ind(y, dy, t);
    EXPECT_NEAR(f[0], dy[0], 1e-13);
    EXPECT_NEAR(f[1], dy[1], 1e-12 * std::abs(dy[1]) + 1e-13);
  }
  const OrbitStructure s = detectOrbitStructure(field);
  EXPECT_TRUE(s.cyclic.empty());
  EXPECT_FALSE(s.mirror_symmetric);
}

TEST_F(ForcedPendulum, HangingOrbitAndEllipticMultipliers) {
  const PendulumCase c = solve(*model_, {});
  EXPECT_FALSE(c.orbit.trimmed);
  EXPECT_LE(c.orbit.scaled_residual, 1e-12);
  const Eigen::VectorXd scale = FlapVectorField(*model_).getScale();
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(c.orbit.x0[i], c.x_independent[i], kOrbitTol * scale[i]) << i;
  // Undamped: det Phi = 1 (Liouville), multipliers on the unit circle.
  for (const auto& m : c.floquet.analysis.multipliers)
    EXPECT_NEAR(m.modulus, 1.0, 3 * m.error + kMultiplierFloor);
  expectMultipliersMatch(c);
}

TEST_F(ForcedPendulum, UprightOrbitHyperbolicAndPerturbationGrowth) {
  const PendulumCase c = solve(*model_, {{"swing", M_PI}});
  EXPECT_LE(c.orbit.scaled_residual, 1e-12);
  EXPECT_NEAR(c.orbit.x0[0], M_PI, 0.05);
  const Eigen::VectorXd scale = FlapVectorField(*model_).getScale();
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(c.orbit.x0[i], c.x_independent[i], kOrbitTol * scale[i]) << i;
  expectMultipliersMatch(c);
  const FloquetAnalysis& a = c.floquet.analysis;
  EXPECT_EQ(a.verdict, FloquetVerdict::Unstable);
  const FloquetMultiplier& lead = a.multipliers[a.leading_index];
  EXPECT_NEAR(lead.mu.imag(), 0.0, 1e-12);
  EXPECT_NEAR(a.multipliers[0].modulus * a.multipliers[1].modulus, 1.0, 1e-7);

  // Plain simulation (RK-Merson, accuracy 1e-11) from the orbit and from the orbit displaced by
  // eps along the unstable eigenvector: the difference grows by mu per period (linear regime:
  // eps mu^N = 1e-8 * 2.6^8 ~ 2e-5 rad).
  constexpr double kEps = 1e-8;
  constexpr int kPeriods = 8;
  const Eigen::Vector2d v = lead.eigenvector.real().normalized();
  SimulationOptions so;
  so.cycles = kPeriods;
  so.accuracy = 1e-11;
  so.samples_per_cycle = 10;
  auto run = [&](const Eigen::Vector2d& x) {
    SimTK::State s = model_->getDefaultState();
    SimTK::Vector xs(2);
    xs[0] = x[0];
    xs[1] = x[1];
    model_->setStateVector(s, xs);
    return simulate(*model_, s, so);
  };
  const SimulationResult ref = run(c.orbit.x0), pert = run(c.orbit.x0 + kEps * v);
  auto distance = [&](int k) {
    const auto& a0 = ref.samples[k * so.samples_per_cycle].x;
    const auto& b0 = pert.samples[k * so.samples_per_cycle].x;
    return std::abs(v.dot(Eigen::Vector2d(b0[0] - a0[0], b0[1] - a0[1])));
  };
  // Project on the left eigenvector of the leading multiplier: exactly mu^k in the linear
  // regime (the stable component decays like mu^-k and is removed too).
  Eigen::EigenSolver<Eigen::MatrixXd> es(c.floquet.monodromy.phi);
  const Eigen::MatrixXcd left = es.eigenvectors().inverse();
  const int j = std::abs(es.eigenvalues()[0]) > std::abs(es.eigenvalues()[1]) ? 0 : 1;
  auto amplitude = [&](int k) {
    const auto& a0 = ref.samples[k * so.samples_per_cycle].x;
    const auto& b0 = pert.samples[k * so.samples_per_cycle].x;
    const Eigen::Vector2cd d(b0[0] - a0[0], b0[1] - a0[1]);
    return std::abs(left.row(j).dot(d));
  };
  const double growth = std::pow(amplitude(kPeriods) / amplitude(0), 1.0 / kPeriods);
  std::cout << "leading mu = " << lead.mu << " +- " << lead.error
            << ", growth per period in a plain simulation = " << growth
            << " (displacement along v: " << distance(0) << " -> " << distance(kPeriods) << ")\n";
  // Tolerance: nonlinearity eps mu^N ~ 2e-5 relative, simulation error 1e-11 / 1e-8 ~ 1e-3
  // relative in the amplitude, divided by N in the per-period rate.
  EXPECT_NEAR(growth, lead.modulus, 3 * lead.error + 5e-4 * lead.modulus);
}

// A guess for a coordinate the state does not have is refused by a CoordinateError that names
// it as the initial guess's and lists the state; so is a coordinate guessed twice.
TEST_F(ForcedPendulum, UnknownGuessCoordinateIsNamed) {
  FlapPeriodMap map{FlapVectorField(*model_), PeriodMapOptions{}};
  HoverOrbitOptions o;
  o.settle_periods = 0;
  o.initial = {{"swing", 0.1}, {"swng", 0.2}};
  const auto solve = [&] { solveHoverOrbit(map, o); };
  const std::string what =
      test::expectCoordinateError(solve, CoordinateError::Kind::Unknown, "swng");
  EXPECT_NE(what.find("initial guess coordinate 'swng'"), std::string::npos) << what;
  EXPECT_NE(what.find("swing_dot"), std::string::npos) << what;
  o.initial = {{"swing", 0.1}, {"swing", 0.2}};
  test::expectCoordinateError(solve, CoordinateError::Kind::GivenTwice, "swing");
}

}  // namespace
}  // namespace flapbody::periodic
