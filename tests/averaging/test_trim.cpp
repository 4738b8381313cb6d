// Trim (averaging/core/trim.h): Newton with line search for the averaged equilibrium, on
// analytic toy fields with closed-form solutions (including a non-zero trim velocity),
// over- and under-determined systems, a case without solution, and badly scaled unknowns.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "averaging/core/trim.h"

namespace fa = flapbody::averaging;

namespace {

// Newton converges quadratically on these smooth toys: the solution is limited by the residual
// tolerance (1e-10 scaled) through a well-conditioned Jacobian, so 1e-9 relative is generous.
constexpr double kSolutionRelativeTolerance = 1e-9;
// A Newton method on a smooth square toy from a modest initial guess needs a handful of steps.
constexpr int kMaxNewtonIterations = 12;
constexpr double kGravity = 9.81;

std::string formatLikeTrim(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// The 1-DOF hover toy: x = [q; u], P = [U],
//   Lambda = [u - a U^2;  k U^2 - g - d u],
// zero at U*^2 = g / (k - d a), u* = a U*^2 (a != 0: the trim velocity is not zero).
struct HoverToy {
  double k = 2.0;
  double a = 0.01;
  double d = 0.5;
  double g = kGravity;
  fa::ParametricFunction function() const {
    const HoverToy t = *this;
    return [t](const Eigen::VectorXd& x, const Eigen::VectorXd& p) -> Eigen::VectorXd {
      const double u = x(1);
      const double uu = p(0) * p(0);
      return Eigen::Vector2d(u - t.a * uu, t.k * uu - t.g - t.d * u);
    };
  }
  double exactU() const { return std::sqrt(g / (k - d * a)); }
  double exactVelocity() const { return a * exactU() * exactU(); }
};

fa::TrimProblem makeHoverProblem(const HoverToy& toy, double u0, double U0) {
  fa::TrimProblem p;
  p.function = toy.function();
  p.position_count = 1;
  p.velocity_count = 1;
  p.operating_point = Eigen::Vector2d(0.0, u0);
  p.parameters = Eigen::VectorXd::Constant(1, U0);
  p.coordinate_names = {"z", "w"};
  p.parameter_names = {"U"};
  return p;
}

void expectDecreasing(const std::vector<double>& history) {
  // The line search decreases the 2-norm merit; the reported max-norm may stall, never grow by
  // more than the factor sqrt(n) between the two norms.
  for (std::size_t i = 1; i < history.size(); ++i) {
    EXPECT_LE(history[i], 2.0 * history[i - 1]) << "step " << i;
  }
  EXPECT_LT(history.back(), history.front());
}

}  // namespace

TEST(Trim, HoverToyWithNonZeroTrimVelocity) {
  const HoverToy toy;
  const fa::TrimProblem problem = makeHoverProblem(toy, 0.0, 1.0);
  const fa::TrimResult r = fa::solveTrim(problem);
  ASSERT_TRUE(r.converged) << fa::formatTrimResult(r);
  EXPECT_EQ(r.stop_reason, "converged");
  EXPECT_NEAR(r.parameters(0), toy.exactU(), kSolutionRelativeTolerance * toy.exactU());
  EXPECT_NEAR(r.state(1), toy.exactVelocity(), kSolutionRelativeTolerance * toy.exactU());
  EXPECT_GT(r.state(1), 0.0);         // the averaged equilibrium is not at rest
  EXPECT_EQ(r.state(0), 0.0);         // the position stays where it was given
  EXPECT_LE(r.residual_norm, 1e-10);  // the default residual tolerance
  EXPECT_LE(r.iterations, kMaxNewtonIterations);
  EXPECT_EQ(r.residual_history.size(), static_cast<std::size_t>(r.iterations + 1));
  EXPECT_EQ(r.rank, 2);
  ASSERT_EQ(r.unknown_names.size(), 2u);
  EXPECT_EQ(r.unknown_names[0], "w");
  EXPECT_EQ(r.unknown_names[1], "U");
  // The Jacobian at the solution: d/du = [1; -d], d/dU = [-2 a U; 2 k U].
  EXPECT_NEAR(r.jacobian(1, 0), -toy.d, 1e-8);
  EXPECT_NEAR(r.jacobian(1, 1), 2 * toy.k * toy.exactU(), 1e-7);
  expectDecreasing(r.residual_history);
  std::cout << "[measured] hover toy: U = " << r.parameters(0) << " (exact " << toy.exactU()
            << "), u = " << r.state(1) << " (exact " << toy.exactVelocity() << "), " << r.iterations
            << " iterations, " << r.field_evaluations << " evaluations, residual "
            << r.residual_norm << "\n"
            << fa::formatTrimResult(r) << "\n";
}

TEST(Trim, ZeroTrimVelocityWhenPositionRowsArePure) {
  HoverToy toy;
  toy.a = 0.0;  // Lambda_q = u: the paper's pattern [0 I], zero trim velocity
  const fa::TrimResult r = fa::solveTrimOrThrow(makeHoverProblem(toy, 0.3, 3.0));
  EXPECT_NEAR(r.parameters(0), std::sqrt(kGravity / toy.k), kSolutionRelativeTolerance * 3);
  EXPECT_NEAR(r.state(1), 0.0, 1e-10);
}

TEST(Trim, InitialGuessAlreadyTrimmedTakesNoIteration) {
  const HoverToy toy;
  const fa::TrimResult r = fa::solveTrim(makeHoverProblem(toy, toy.exactVelocity(), toy.exactU()));
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_EQ(r.residual_history.size(), 1u);
  EXPECT_EQ(r.rank, 2);  // the Jacobian is still computed at the solution
}

TEST(Trim, OverdeterminedConsistentSystem) {
  // x = [q; u1; u2], P = [U], velocities fixed at zero (solve_velocities = false):
  //   Lambda = [u1 + u2;  k U^2 - g + u1;  2 k U^2 - 2 g + u2]: 3 equations, 1 unknown, consistent.
  const double k = 3.0;
  fa::TrimProblem p;
  p.function = [k](const Eigen::VectorXd& x, const Eigen::VectorXd& P) -> Eigen::VectorXd {
    const double uu = P(0) * P(0);
    return Eigen::Vector3d(x(1) + x(2), k * uu - kGravity + x(1), 2 * k * uu - 2 * kGravity + x(2));
  };
  p.position_count = 1;
  p.velocity_count = 2;
  p.operating_point = Eigen::Vector3d::Zero();
  p.parameters = Eigen::VectorXd::Constant(1, 0.5);
  p.solve_velocities = false;
  const fa::TrimResult r = fa::solveTrimOrThrow(p);
  const double exact = std::sqrt(kGravity / k);
  EXPECT_NEAR(r.parameters(0), exact, kSolutionRelativeTolerance * exact);
  EXPECT_EQ(r.velocity_unknowns.size(), 0u);
  EXPECT_EQ(r.rank, 1);
  EXPECT_EQ(r.state, Eigen::Vector3d::Zero());

  // The same with one velocity as unknown (a caller-given subset): u2 = 0 at the solution.
  p.solve_velocities = true;
  p.velocity_unknowns = {2};
  p.operating_point(2) = 0.7;
  const fa::TrimResult s = fa::solveTrimOrThrow(p);
  EXPECT_NEAR(s.parameters(0), exact, kSolutionRelativeTolerance * exact);
  EXPECT_NEAR(s.state(2), 0.0, 1e-10);
  EXPECT_EQ(s.state(1), 0.0);  // not an unknown
  EXPECT_EQ(s.rank, 2);
  std::cout << "[measured] over-determined: U = " << r.parameters(0) << " (exact " << exact << "), "
            << r.iterations << " iterations; with u2 unknown " << s.iterations << " iterations\n";
}

TEST(Trim, OverdeterminedInconsistentSystemIsLeastSquaresNotConverged) {
  // Lambda = [u; k U^2 - g; k U^2 - 2 g]: U cannot balance both; the least-squares point is
  // k U^2 = 1.5 g with residual (0, -g/2, g/2): reported, not converged.
  const double k = 3.0;
  fa::TrimProblem p;
  p.function = [k](const Eigen::VectorXd& x, const Eigen::VectorXd& P) -> Eigen::VectorXd {
    const double uu = P(0) * P(0);
    return Eigen::Vector3d(x(1), k * uu - kGravity, k * uu - 2 * kGravity);
  };
  p.position_count = 1;
  p.velocity_count = 2;
  p.operating_point = Eigen::Vector3d::Zero();
  p.parameters = Eigen::VectorXd::Constant(1, 1.0);
  p.solve_velocities = false;
  const fa::TrimResult r = fa::solveTrim(p);
  EXPECT_FALSE(r.converged);
  EXPECT_NEAR(k * r.parameters(0) * r.parameters(0), 1.5 * kGravity, 1e-6);
  EXPECT_NEAR(r.residual_norm, kGravity / 2, 1e-6);
  EXPECT_THROW(fa::solveTrimOrThrow(p), fa::TrimError);
}

TEST(Trim, UnderdeterminedSystemConvergesAndReportsTheNeutralDirection) {
  // P = [U, b]: Lambda = [u;  k U^2 + c b - g - d u]: one condition for two parameters (U and a
  // bias b act alike on the balance): rank 2 of 3 unknowns; least-norm steps still converge.
  const double k = 2.0, c = 4.0, d = 0.5;
  fa::TrimProblem p;
  p.function = [=](const Eigen::VectorXd& x, const Eigen::VectorXd& P) -> Eigen::VectorXd {
    return Eigen::Vector2d(x(1), k * P(0) * P(0) + c * P(1) - kGravity - d * x(1));
  };
  p.position_count = 1;
  p.velocity_count = 1;
  p.operating_point = Eigen::Vector2d(0.0, 0.1);
  p.parameters = Eigen::Vector2d(1.0, 0.5);
  p.parameter_names = {"U", "b"};
  const fa::TrimResult r = fa::solveTrimOrThrow(p);
  EXPECT_NEAR(k * r.parameters(0) * r.parameters(0) + c * r.parameters(1), kGravity, 1e-9);
  EXPECT_NEAR(r.state(1), 0.0, 1e-10);
  EXPECT_EQ(r.rank, 2);
  EXPECT_EQ(r.singular_values.size(), 2);  // thin: min(n, unknowns)

  // A parameter that does not enter at all: a zero Jacobian column, least-norm leaves it alone.
  p.function = [=](const Eigen::VectorXd& x, const Eigen::VectorXd& P) -> Eigen::VectorXd {
    return Eigen::Vector2d(x(1), k * P(0) * P(0) - kGravity - d * x(1));
  };
  const fa::TrimResult s = fa::solveTrimOrThrow(p);
  EXPECT_EQ(s.parameters(1), 0.5);
  EXPECT_NEAR(s.parameters(0), std::sqrt(kGravity / k), 1e-9);
  EXPECT_EQ(s.rank, 2);
}

TEST(Trim, NoSolutionIsReportedAndThrowsWithTheResidual) {
  // Lambda_u = k U^2 + g with g > 0 can never vanish (the "lift" pushes the wrong way).
  const double k = 2.0, d = 0.5;
  fa::TrimProblem p;
  p.function = [=](const Eigen::VectorXd& x, const Eigen::VectorXd& P) -> Eigen::VectorXd {
    return Eigen::Vector2d(x(1), k * P(0) * P(0) + kGravity - d * x(1));
  };
  p.position_count = 1;
  p.velocity_count = 1;
  p.operating_point = Eigen::Vector2d(0.0, 0.0);
  p.parameters = Eigen::VectorXd::Constant(1, 1.0);
  p.coordinate_names = {"z", "w"};
  p.parameter_names = {"U"};
  const fa::TrimResult r = fa::solveTrim(p);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.stop_reason, "converged");
  // The best the merit can do: U = 0, u = d g / (1 + d^2), |r|_2 = g / sqrt(1 + d^2).
  EXPECT_GE(r.residual_norm2, kGravity / std::sqrt(1 + d * d) * (1 - 1e-6));
  EXPECT_GT(r.residual_norm, 1.0);
  try {
    fa::solveTrimOrThrow(p);
    FAIL() << "no TrimError";
  } catch (const fa::TrimError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("did not converge"), std::string::npos) << message;
    EXPECT_NE(message.find(formatLikeTrim(e.result().residual_norm)), std::string::npos) << message;
    EXPECT_NE(message.find("w = "), std::string::npos) << message;
    EXPECT_NE(message.find("iterations"), std::string::npos) << message;
    EXPECT_FALSE(e.result().converged);
    std::cout << "[measured] no solution: " << message << "\n";
  }
  // TrimError is a std::runtime_error.
  EXPECT_THROW(fa::solveTrimOrThrow(p), std::runtime_error);
}

TEST(Trim, TorquesOfMilliNewtonMetresAndVelocitiesOfHundredsRadPerSecond) {
  // x = [z, phi, w, phi-dot], P = [U (N m), tau_0 (N m)], hawkmoth-like sizes:
  //   Lambda_z      = w - a U^2                     (trim heave velocity a U^2 = 2 mm/s)
  //   Lambda_phi    = phi-dot - beta U              (phi-dot* = 100 rad/s)
  //   Lambda_w      = kappa U^2 - g - d w           (U* = 1e-3 N m)
  //   Lambda_phidot = (tau_0 - c phi-dot) / I_F     (tau_0* = c phi-dot* = 1e-4 N m)
  const double a = 2e3, beta = 1e5, d = 1.0, c = 1e-6, inertia = 1e-8;
  const double u_star = 1e-3;
  const double kappa = (kGravity + d * a * u_star * u_star) / (u_star * u_star);
  fa::TrimProblem p;
  p.function = [=](const Eigen::VectorXd& x, const Eigen::VectorXd& P) -> Eigen::VectorXd {
    const double uu = P(0) * P(0);
    Eigen::VectorXd r(4);
    r << x(2) - a * uu, x(3) - beta * P(0), kappa * uu - kGravity - d * x(2),
        (P(1) - c * x(3)) / inertia;
    return r;
  };
  p.position_count = 2;
  p.velocity_count = 2;
  p.operating_point = Eigen::Vector4d::Zero();
  p.parameters = Eigen::Vector2d(1.6e-3, 0.3e-4);
  p.coordinate_names = {"z", "phi", "w", "phi-dot"};
  p.parameter_names = {"U", "tau_0"};
  const double exact_w = a * u_star * u_star;
  const double exact_phidot = beta * u_star;
  const double exact_tau = c * exact_phidot;

  auto check = [&](const fa::TrimResult& r, const char* what) {
    ASSERT_TRUE(r.converged) << what << "\n" << fa::formatTrimResult(r);
    EXPECT_NEAR(r.parameters(0), u_star, kSolutionRelativeTolerance * u_star) << what;
    EXPECT_NEAR(r.parameters(1), exact_tau, kSolutionRelativeTolerance * exact_tau) << what;
    EXPECT_NEAR(r.state(2), exact_w, kSolutionRelativeTolerance * exact_phidot) << what;
    EXPECT_NEAR(r.state(3), exact_phidot, kSolutionRelativeTolerance * exact_phidot) << what;
    EXPECT_EQ(r.rank, 4) << what;
    std::cout << "[measured] scaled toy (" << what << "): U = " << r.parameters(0)
              << ", tau_0 = " << r.parameters(1) << ", w = " << r.state(2)
              << ", phi-dot = " << r.state(3) << ", " << r.iterations << " iterations, "
              << r.field_evaluations << " evaluations, scaled residual " << r.residual_norm << "\n";
  };
  // Defaults: parameter scales |P0|, state and residual scales 1.
  check(fa::solveTrim(p), "default scales");
  // Explicit physical scales: the residual tolerance now means 1e-10 of each typical size.
  p.state_scale = Eigen::Vector4d(1e-2, 1.0, 1e-2, 1e2);
  p.parameter_scale = Eigen::Vector2d(1e-3, 1e-4);
  p.residual_scale = Eigen::Vector4d(1e-2, 1e2, kGravity, 1e4);
  check(fa::solveTrim(p), "explicit scales");
}

TEST(Trim, FieldErrorBoundsLoosenTheConvergenceTest) {
  // A numerical field: values carry a "noise" of 1e-9 that alternates in sign from call to
  // call (no smooth function Newton could solve exactly), with an error bound of 1e-8. The
  // tolerance 1e-10 alone cannot be met; with the bound it is (error_factor = 1).
  const HoverToy toy;
  fa::TrimProblem p = makeHoverProblem(toy, 0.0, 1.0);
  const fa::ParametricFunction exact = toy.function();
  p.function = nullptr;
  auto calls = std::make_shared<int>(0);
  p.function_with_error = [exact, calls](const Eigen::VectorXd& x, const Eigen::VectorXd& P) {
    fa::FieldValue v;
    const double noise = (++*calls % 2 == 0) ? 1e-9 : -1e-9;
    v.value = exact(x, P) + Eigen::Vector2d(noise, -noise);
    v.error = Eigen::Vector2d::Constant(1e-8);
    return v;
  };
  const fa::TrimResult r = fa::solveTrim(p);
  ASSERT_TRUE(r.converged) << fa::formatTrimResult(r);
  EXPECT_NEAR(r.parameters(0), toy.exactU(), 1e-7);
  EXPECT_EQ(r.residual_error(1), 1e-8);
  fa::TrimOptions strict;
  strict.error_factor = 0.0;
  strict.max_iterations = 8;
  EXPECT_FALSE(fa::solveTrim(p, strict).converged);
}

TEST(Trim, InvalidProblemsThrowInvalidArgument) {
  const HoverToy toy;
  fa::TrimProblem p = makeHoverProblem(toy, 0.0, 1.0);
  fa::TrimProblem q = p;
  q.operating_point = Eigen::Vector3d::Zero();
  EXPECT_THROW(fa::solveTrim(q), std::invalid_argument);
  q = p;
  q.velocity_unknowns = {0};  // a position is not a velocity unknown
  EXPECT_THROW(fa::solveTrim(q), std::invalid_argument);
  q = p;
  q.parameter_scale = Eigen::VectorXd::Constant(1, -1.0);
  EXPECT_THROW(fa::solveTrim(q), std::invalid_argument);
  q = p;
  q.function_with_error = [](const Eigen::VectorXd&, const Eigen::VectorXd&) {
    return fa::FieldValue{};
  };
  EXPECT_THROW(fa::solveTrim(q), std::invalid_argument);  // both set
  q = p;
  q.function = [](const Eigen::VectorXd&, const Eigen::VectorXd&) -> Eigen::VectorXd {
    return Eigen::Vector3d::Zero();
  };
  EXPECT_THROW(fa::solveTrim(q), std::invalid_argument);  // wrong output dimension
}

// A position among the unknowns: a bias b holds the second coordinate at the angle where a
// restoring moment c sin q2 balances it and the U-dependent moment h U^2, while U carries the
// weight. x = [q1, q2; u1, u2], P = [U, b] (b given):
//   Lambda = [u1; u2; k U^2 - g - d u1; b + h U^2 - c sin q2 - e u2]
// is zero at u = 0, U*^2 = g / k, sin q2* = (b + h g / k) / c.
TEST(Trim, PositionUnknownHeldByABias) {
  constexpr double k = 2.0, d = 0.3, b = 0.2, h = 0.01, c = 1.5, e = 0.7;
  fa::TrimProblem p;
  p.function = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& P) -> Eigen::VectorXd {
    Eigen::VectorXd r(4);
    r << x(2), x(3), k * P(0) * P(0) - kGravity - d * x(2),
        P(1) + h * P(0) * P(0) - c * std::sin(x(1)) - e * x(3);
    return r;
  };
  p.position_count = 2;
  p.velocity_count = 2;
  p.operating_point = Eigen::Vector4d(0.4, 0.0, 0.0, 0.0);
  p.parameters = Eigen::Vector2d(1.0, b);
  p.parameter_unknowns = {0};
  p.position_unknowns = {1};
  p.parameter_names = {"U", "b"};
  const fa::TrimResult r = fa::solveTrimOrThrow(p);
  const double U = std::sqrt(kGravity / k), q2 = std::asin((b + h * kGravity / k) / c);
  EXPECT_NEAR(r.parameters(0), U, kSolutionRelativeTolerance * U);
  EXPECT_NEAR(r.state(1), q2, kSolutionRelativeTolerance * q2);
  EXPECT_EQ(r.state(0), 0.4) << "a position that is not an unknown stays as given";
  EXPECT_DOUBLE_EQ(r.parameters(1), b) << "a parameter that is not an unknown stays as given";
  EXPECT_EQ(r.position_unknowns, std::vector<int>{1});
  EXPECT_NEAR(r.state(2), 0.0, kSolutionRelativeTolerance);
}

TEST(Trim, PositionUnknownOutsideThePositionsIsRefused) {
  fa::TrimProblem p;
  p.function = [](const Eigen::VectorXd& x, const Eigen::VectorXd&) -> Eigen::VectorXd {
    return x;
  };
  p.position_count = 1;
  p.velocity_count = 1;
  p.operating_point = Eigen::Vector2d(0, 0);
  p.position_unknowns = {1};  // a velocity
  EXPECT_THROW(fa::solveTrim(p), std::invalid_argument);
}
