// Trim with Broyden updates of the Jacobian (TrimJacobianUpdate::Broyden, averaging/core/trim.h):
// on analytic toys with closed-form solutions it reaches the same solution as Gauss-Newton with a
// fresh Jacobian every iteration, within the same residual tolerance, with fewer evaluations of
// the field; a step that falls short triggers a fresh numerical Jacobian, and a failure is never
// reported from a secant Jacobian.
#include <gtest/gtest.h>

#include <cmath>

#include "averaging/core/trim.h"

namespace fa = flapbody::averaging;

namespace {

// Both methods stop at a scaled residual below 1e-10 of a well-conditioned smooth toy: the
// solutions agree with the closed form to this relative tolerance.
constexpr double kSolutionRelativeTolerance = 1e-9;
constexpr double kGravity = 9.81;

// The hover toy of test_trim.cpp with two velocities: x = [q; u1; u2], P = [U],
//   Lambda = [u1 + u2 - a U^2;  k U^2 - g - d u1;  u2 - c u1^2],
// zero at the closed form below (u2 = c u1^2).
struct Toy {
  double k = 2.0, a = 0.01, d = 0.5, c = 3.0, g = kGravity;
  fa::ParametricFunction function() const {
    const Toy t = *this;
    return [t](const Eigen::VectorXd& x, const Eigen::VectorXd& p) -> Eigen::VectorXd {
      const double u1 = x(1), u2 = x(2), uu = p(0) * p(0);
      return Eigen::Vector3d(u1 + u2 - t.a * uu, t.k * uu - t.g - t.d * u1, u2 - t.c * u1 * u1);
    };
  }
  // Lambda_2 = 0: U^2 = (g + d u1) / k; then Lambda_1 + Lambda_3 = 0:
  // c u1^2 + (1 - a d / k) u1 - a g / k = 0, the positive root (u1 ~ a g / k).
  double exactVelocity() const {
    const double p = 1 - a * d / k;
    return (-p + std::sqrt(p * p + 4 * c * a * g / k)) / (2 * c);
  }
  double exactU() const { return std::sqrt((g + d * exactVelocity()) / k); }
};

fa::TrimProblem makeProblem(const Toy& toy, double U0) {
  fa::TrimProblem p;
  p.function = toy.function();
  p.position_count = 1;
  p.velocity_count = 2;
  p.operating_point = Eigen::Vector3d::Zero();
  p.parameters = Eigen::VectorXd::Constant(1, U0);
  return p;
}

}  // namespace

TEST(TrimBroyden, SameSolutionAsNewtonWithFewerEvaluations) {
  const Toy toy;
  const fa::TrimProblem problem = makeProblem(toy, 1.05 * std::sqrt(toy.g / toy.k));
  fa::TrimOptions newton;
  fa::TrimOptions broyden;
  broyden.jacobian_update = fa::TrimJacobianUpdate::Broyden;
  const fa::TrimResult rn = fa::solveTrim(problem, newton);
  const fa::TrimResult rb = fa::solveTrim(problem, broyden);
  ASSERT_TRUE(rn.converged) << fa::formatTrimResult(rn);
  ASSERT_TRUE(rb.converged) << fa::formatTrimResult(rb);
  const double U = toy.exactU();
  EXPECT_NEAR(rb.parameters(0), U, kSolutionRelativeTolerance * U);
  EXPECT_NEAR(rn.parameters(0), U, kSolutionRelativeTolerance * U);
  const double u1 = toy.exactVelocity();
  EXPECT_NEAR(rb.state(1), u1, kSolutionRelativeTolerance * U);
  EXPECT_NEAR(rb.state(2), toy.c * u1 * u1, kSolutionRelativeTolerance * U);
  EXPECT_LE(rb.residual_norm, newton.residual_tolerance);
  EXPECT_EQ(rb.residual_history.size(), static_cast<std::size_t>(rb.iterations + 1));
  // Newton: one Jacobian per iteration (+1 at the solution); Broyden: fewer, and fewer calls.
  EXPECT_EQ(rn.jacobian_evaluations, rn.iterations + 1);
  EXPECT_LT(rb.jacobian_evaluations, rn.jacobian_evaluations);
  EXPECT_LT(rb.field_evaluations, rn.field_evaluations);
  // The reported Jacobian is a numerical one at the solution (jacobian_at_solution): the exact
  // d Lambda_2 / d U = 2 k U.
  EXPECT_NEAR(rb.jacobian(1, 2), 2 * toy.k * rb.parameters(0), 1e-6);
}

TEST(TrimBroyden, ShortStepsTriggerAFreshJacobian) {
  // Far from the solution the secant model is poor: with a refresh ratio that no step can meet
  // (0: |r| must vanish in one step), every iteration takes a fresh Jacobian, i.e. Newton.
  const Toy toy;
  const fa::TrimProblem problem = makeProblem(toy, 1.3 * std::sqrt(toy.g / toy.k));
  fa::TrimOptions always_fresh;
  always_fresh.jacobian_update = fa::TrimJacobianUpdate::Broyden;
  always_fresh.broyden_refresh_ratio = 0.0;
  always_fresh.jacobian_at_solution = false;
  const fa::TrimResult r = fa::solveTrim(problem, always_fresh);
  ASSERT_TRUE(r.converged) << fa::formatTrimResult(r);
  EXPECT_EQ(r.jacobian_evaluations, r.iterations);
  fa::TrimOptions newton;
  newton.jacobian_at_solution = false;
  const fa::TrimResult rn = fa::solveTrim(problem, newton);
  ASSERT_TRUE(rn.converged);
  EXPECT_EQ(r.iterations, rn.iterations);
  EXPECT_EQ(r.parameters(0), rn.parameters(0));
}

TEST(TrimBroyden, NoSolutionIsReportedFromAFreshJacobian) {
  // Lambda = [u; U^2 + 1]: no real U balances it; the stop is "stationary" or a failed line
  // search, decided with a numerical Jacobian, never with a stale secant one.
  fa::TrimProblem p;
  p.function = [](const Eigen::VectorXd& x, const Eigen::VectorXd& P) -> Eigen::VectorXd {
    return Eigen::Vector2d(x(1), P(0) * P(0) + 1.0);
  };
  p.position_count = 1;
  p.velocity_count = 1;
  p.operating_point = Eigen::Vector2d(0.0, 0.3);
  p.parameters = Eigen::VectorXd::Constant(1, 0.7);
  fa::TrimOptions o;
  o.jacobian_update = fa::TrimJacobianUpdate::Broyden;
  const fa::TrimResult r = fa::solveTrim(p, o);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.stop_reason, "converged");
  EXPECT_NE(r.stop_reason, "max_iterations") << fa::formatTrimResult(r);
  EXPECT_GE(r.jacobian_evaluations, 1);
}
