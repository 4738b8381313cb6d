// Shooting (periodic/core/shooting.h) on an analytic forced system with a known periodic orbit
// and one trim parameter, and the whole core chain on it (flow -> shooting -> monodromy ->
// Floquet):
//   x = [c, q, v],  c' = q^2 - p,  q' = v,  v' = -w0^2 q - d v + F cos t,   T = 2 pi.
// c is cyclic (nothing depends on it); zero net drift of c over a period needs
// p = <q^2> = (A^2 + B^2) / 2 on the orbit q = A cos t + B sin t, with
//   A = F (w0^2 - 1) / ((w0^2 - 1)^2 + d^2),  B = F d / ((w0^2 - 1)^2 + d^2).
// Unknowns y = [q0, v0, p] (c excluded), residual [q(T) - q0, v(T) - v0, c(T) - c(0)].
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <unsupported/Eigen/MatrixFunctions>

#include "../support/constants.h"
#include "periodic/core/floquet.h"
#include "periodic/core/monodromy.h"
#include "periodic/core/shooting.h"
#include "periodic/core/switched_flow.h"

namespace {

using namespace flapbody::periodic;

using flapbody::test::kPi;
// RK4 at T/2000 on this system: ~1e-12; the orbit is solved to a residual of 1e-12.
constexpr double kOrbitTolerance = 1e-9;

struct ForcedOscillator {
  double w0 = 1.7, d = 0.3, F = 0.8;
  double T = 2 * kPi;
  double A() const { return F * (w0 * w0 - 1) / (std::pow(w0 * w0 - 1, 2) + d * d); }
  double B() const { return F * d / (std::pow(w0 * w0 - 1, 2) + d * d); }
  double p() const { return 0.5 * (A() * A() + B() * B()); }

  SwitchedOde ode(double p) const {
    SwitchedOde o;
    o.dimension = 3;
    o.derivative = [s = *this, p](double t, const Eigen::VectorXd& x, const std::vector<int>&,
                                  Eigen::VectorXd& xd) {
      xd << x(1) * x(1) - p, x(2), -s.w0 * s.w0 * x(1) - s.d * x(2) + s.F * std::cos(t);
    };
    return o;
  }
  Eigen::Vector3d endState(const Eigen::Vector3d& x0, double p) const {
    FixedStepOptions f;
    f.steps = 2000;
    return integrateFixedStep(ode(p), 0.0, T, x0, {}, f).x;
  }
  ShootingProblem problem() const {
    ShootingProblem s;
    // Residual order: [c(T) - c0, q(T) - q0, v(T) - v0].
    s.residual = [sys = *this](const Eigen::VectorXd& y) {
      const Eigen::Vector3d x0(0.0, y(0), y(1));
      return Eigen::VectorXd(sys.endState(x0, y(2)) - x0);
    };
    s.initial_guess = Eigen::Vector3d(0.0, 0.0, 0.0);
    s.unknown_names = {"q0", "v0", "p"};
    s.residual_names = {"c drift", "q(T) - q0", "v(T) - v0"};
    return s;
  }
};

TEST(Shooting, ForcedOscillatorConvergesToClosedForm) {
  const ForcedOscillator sys;
  ShootingProblem prob = sys.problem();
  int progress_calls = 0;
  ShootingOptions o;
  o.residual_tolerance = 1e-12;
  o.progress = [&](const ShootingIterate&) { ++progress_calls; };
  const ShootingResult r = solveShooting(prob, o);
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.stop_reason, "converged");
  EXPECT_NEAR(r.y(0), sys.A(), kOrbitTolerance);  // q(0) = A
  EXPECT_NEAR(r.y(1), sys.B(), kOrbitTolerance);  // v(0) = B
  EXPECT_NEAR(r.y(2), sys.p(), kOrbitTolerance);
  EXPECT_LE(r.scaled_residual, 1e-12);
  EXPECT_LE(r.iterations, 8);
  EXPECT_EQ(progress_calls, r.iterations + 1);
  EXPECT_EQ(static_cast<int>(r.history.size()), r.iterations + 1);
  EXPECT_EQ(r.jacobian_rank, 3);
  // Newton: the residual falls monotonically (line search) and fast at the end.
  for (std::size_t i = 1; i < r.history.size(); ++i)
    EXPECT_LT(r.history[i].scaled_residual, r.history[i - 1].scaled_residual);
}

TEST(Shooting, BroydenUpdatesReachTheSameOrbitWithFewerResidualEvaluations) {
  // Broyden's rank-one updates replace all but the first difference Jacobian; one-sided
  // differences halve that one. The orbit is the closed form either way.
  const ForcedOscillator sys;
  const ShootingProblem prob = sys.problem();
  ShootingOptions broyden;
  broyden.residual_tolerance = 1e-12;
  ShootingOptions newton = broyden;
  newton.broyden = false;
  newton.central_differences = true;
  const ShootingResult b = solveShooting(prob, broyden);
  const ShootingResult n = solveShooting(prob, newton);
  ASSERT_TRUE(b.converged);
  ASSERT_TRUE(n.converged);
  for (const ShootingResult* r : {&b, &n}) {
    EXPECT_NEAR(r->y(0), sys.A(), kOrbitTolerance);
    EXPECT_NEAR(r->y(1), sys.B(), kOrbitTolerance);
    EXPECT_NEAR(r->y(2), sys.p(), kOrbitTolerance);
  }
  // Newton: one central-difference Jacobian (2m = 6 residuals) per iteration.
  EXPECT_EQ(n.difference_jacobians, n.iterations);
  EXPECT_EQ(n.broyden_updates, 0);
  EXPECT_GE(b.broyden_updates, 1);
  EXPECT_LT(b.difference_jacobians, b.iterations);
  EXPECT_LT(b.residual_evaluations, n.residual_evaluations);
  EXPECT_TRUE(b.history[1].fresh_jacobian);
  std::cout << "Broyden: " << b.iterations << " iterations, " << b.residual_evaluations
            << " residuals, " << b.difference_jacobians
            << " difference Jacobians; Newton: " << n.iterations << " iterations, "
            << n.residual_evaluations << " residuals\n";
}

TEST(Shooting, LeastNormStepsWithARedundantParameter) {
  // p = p1 + p2: the Jacobian has rank 3 of 4 (a neutral direction p1 - p2). The least-norm
  // steps from p1 = p2 = 0 never move along it: p1 = p2 = p* / 2.
  const ForcedOscillator sys;
  ShootingProblem prob;
  prob.residual = [&sys](const Eigen::VectorXd& y) {
    const Eigen::Vector3d x0(0.0, y(0), y(1));
    return Eigen::VectorXd(sys.endState(x0, y(2) + y(3)) - x0);
  };
  prob.initial_guess = Eigen::Vector4d::Zero();
  ShootingOptions o;
  o.residual_tolerance = 1e-12;
  const ShootingResult r = solveShooting(prob, o);
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(r.jacobian_rank, 3);
  EXPECT_NEAR(r.y(2) + r.y(3), sys.p(), kOrbitTolerance);
  EXPECT_NEAR(r.y(2) - r.y(3), 0.0, kOrbitTolerance);
  // A 3 x 4 Jacobian has min(3, 4) = 3 singular values, all nonzero at rank 3; the neutral
  // direction is its kernel, not a small singular value.
  ASSERT_EQ(r.singular_values.size(), 3);
  EXPECT_LT((r.jacobian * Eigen::Vector4d(0.0, 0.0, 1.0, -1.0)).norm(), 1e-8 * r.jacobian.norm());
}

TEST(Shooting, OrbitMonodromyAndMultipliersMatchClosedForm) {
  const ForcedOscillator sys;
  ShootingProblem prob = sys.problem();
  ShootingOptions o;
  o.residual_tolerance = 1e-12;
  const ShootingResult r = solveShooting(prob, o);
  const Eigen::Vector3d x_star(0.0, r.y(0), r.y(1));
  FixedStepOptions f;
  f.steps = 2000;
  MonodromyOptions mo;
  mo.relative_step = 1e-3;
  const MonodromyResult m =
      monodromyByDifferences(flowMap(sys.ode(r.y(2)), 0, sys.T, f), x_star, mo);
  // Closed form of the (q, v) block: exp(J T), J = [[0, 1], [-w0^2, -d]].
  Eigen::Matrix2d J;
  J << 0, 1, -sys.w0 * sys.w0, -sys.d;
  const Eigen::Matrix2d block = (J * sys.T).exp();
  EXPECT_LT((m.phi.bottomRightCorner<2, 2>() - block).cwiseAbs().maxCoeff(), 1e-8);
  // The cyclic column: Phi e_c = e_c.
  EXPECT_LT((m.phi.col(0) - Eigen::Vector3d::UnitX()).cwiseAbs().maxCoeff(), 1e-8);
  FloquetOptions fo;
  fo.period = sys.T;
  fo.phi_error = m.error;
  fo.known_neutral = {{"c (cyclic)", Eigen::Vector3d::UnitX()}};
  const FloquetAnalysis fl = analyzeFloquet(m.phi, fo);
  ASSERT_EQ(fl.neutral.size(), 1u);
  EXPECT_LT(fl.neutral[0].multiplier_error, 1e-10);
  EXPECT_EQ(fl.verdict, FloquetVerdict::Stable);
  // Exponents of the damped oscillator: -d/2 +- i sqrt(w0^2 - d^2/4), imaginary part mod 1.
  const double re = -0.5 * sys.d;
  for (const FloquetMultiplier& mu : fl.multipliers) {
    if (mu.neutral) continue;
    EXPECT_NEAR(mu.exponent.real(), re, 1e-8);
    const double im = std::sqrt(sys.w0 * sys.w0 - 0.25 * sys.d * sys.d);
    const double wrapped = im - std::round(im);  // 2 pi / T = 1
    EXPECT_NEAR(std::abs(mu.exponent.imag()), std::abs(wrapped), 1e-8);
  }
}

TEST(Shooting, NoSolutionThrowsWithTheLastResidual) {
  // r(y) = [y0^2 + 1, y1]: no root; Gauss-Newton stalls at y0 = 0 with r0 = 1.
  ShootingProblem prob;
  prob.residual = [](const Eigen::VectorXd& y) {
    return Eigen::Vector2d(y(0) * y(0) + 1.0, y(1)).eval();
  };
  prob.initial_guess = Eigen::Vector2d(0.7, 0.3);
  prob.residual_names = {"lift - weight", "drift"};
  try {
    solveShooting(prob);
    FAIL() << "no root, but converged";
  } catch (const ShootingError& e) {
    EXPECT_NEAR(e.residual()(0), 1.0, 1e-3);  // y0 -> 0 where r0 = 1 + y0^2 is least
    EXPECT_GE(e.iterations(), 1);
    EXPECT_FALSE(e.last().converged);
    EXPECT_NE(std::string(e.what()).find("lift - weight"), std::string::npos) << e.what();
  }
}

TEST(Shooting, IterationLimitThrowsWithTheLastIterate) {
  const ForcedOscillator sys;
  ShootingProblem prob = sys.problem();
  prob.initial_guess = Eigen::Vector3d(3.0, -2.0, 1.0);
  ShootingOptions o;
  o.max_iterations = 1;
  try {
    solveShooting(prob, o);
    FAIL() << "converged in one iteration from far away";
  } catch (const ShootingError& e) {
    EXPECT_EQ(e.iterations(), 1);
    EXPECT_EQ(e.last().stop_reason, "max_iterations");
    // The residual carried is the residual of the last iterate.
    const Eigen::VectorXd again = prob.residual(e.last().y);
    EXPECT_LT((again - e.residual()).cwiseAbs().maxCoeff(), 1e-15);
  }
  ShootingProblem bad = prob;
  bad.unknown_scales = Eigen::Vector2d::Ones();
  EXPECT_THROW(solveShooting(bad), std::invalid_argument);
}

}  // namespace
