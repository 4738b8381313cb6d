// Monodromy by finite differences of the fixed-step flow (periodic/core/monodromy.h) against
// closed forms and an independent integration:
//  - Meissner equation x'' + (a + b sq(t)) x = 0 (piecewise-constant Hill equation, square
//    wave switched at t = T/2 by a time-dependent switching function): Phi is the product of
//    the two pieces' matrix exponentials;
//  - damped Mathieu equation x'' + c x' + (a - 2 q cos 2t) x = 0 against Boost.Odeint's
//    runge_kutta_dopri5 (tolerance 1e-13) integrating the fundamental matrix;
//  - a state-dependent switch between two affine fields: Phi = Phi_2 S Phi_1 with the closed-
//    form saltation matrix S, and Phi_2 Phi_1 (without S) is far from the result;
//  - the difference error estimate on a smooth nonlinear map with a known Jacobian;
//  - the step study's observed order (RK4: 4).
#include <gtest/gtest.h>

#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "../support/constants.h"
#include "periodic/core/floquet.h"
#include "periodic/core/monodromy.h"
#include "periodic/core/switched_flow.h"

namespace {

using namespace flapbody::periodic;

using flapbody::test::kPi;
// The acceptance figure: multipliers (and Phi entries) to 1e-8.
constexpr double kMultiplierTolerance = 1e-8;

/// Multipliers sorted by (real, imag) for comparison.
std::vector<std::complex<double>> sortedEigenvalues(const Eigen::MatrixXd& m) {
  const Eigen::VectorXcd e = Eigen::EigenSolver<Eigen::MatrixXd>(m, false).eigenvalues();
  std::vector<std::complex<double>> v(e.data(), e.data() + e.size());
  std::sort(v.begin(), v.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return v;
}

void expectSameMultipliers(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double tol) {
  const auto ea = sortedEigenvalues(a), eb = sortedEigenvalues(b);
  ASSERT_EQ(ea.size(), eb.size());
  for (std::size_t i = 0; i < ea.size(); ++i)
    EXPECT_LT(std::abs(ea[i] - eb[i]), tol)
        << "multiplier " << i << ": " << ea[i] << " vs " << eb[i];
}

/// The period map of an ODE: its fixed-step RK4 flow over [0, period] in `steps` steps.
VectorMap periodMap(const SwitchedOde& ode, double period, int steps) {
  FixedStepOptions f;
  f.steps = steps;
  return flowMap(ode, 0.0, period, f);
}

/// A smooth nonlinear map P(x) = (sin(3 x_0) x_1, exp(x_0) + x_1^3), a point and its Jacobian
/// there by hand.
struct SmoothMap {
  VectorMap map = [](const Eigen::VectorXd& x) {
    Eigen::VectorXd y(2);
    y << std::sin(3 * x(0)) * x(1), std::exp(x(0)) + x(1) * x(1) * x(1);
    return y;
  };
  Eigen::Vector2d x{0.4, 1.3};
  Eigen::Matrix2d jacobian() const {
    Eigen::Matrix2d j;
    j << 3 * std::cos(3 * x(0)) * x(1), std::sin(3 * x(0)), std::exp(x(0)), 3 * x(1) * x(1);
    return j;
  }
};

SwitchedOde meissner(double a, double b, double period) {
  SwitchedOde ode;
  ode.dimension = 2;
  ode.switches = 1;
  ode.derivative = [a, b](double, const Eigen::VectorXd& x, const std::vector<int>& s,
                          Eigen::VectorXd& xd) { xd << x(1), -(a + b * s[0]) * x(0); };
  // sq(t) = sign(sin(2 pi t / T)): +1 on (0, T/2), -1 on (T/2, T).
  ode.switching_function = [period](int, double t, const Eigen::VectorXd&) {
    return std::sin(2.0 * kPi * t / period);
  };
  return ode;
}

Eigen::Matrix2d meissnerClosedForm(double a, double b, double period) {
  Eigen::Matrix2d A1, A2;
  A1 << 0, 1, -(a + b), 0;
  A2 << 0, 1, -(a - b), 0;
  const Eigen::Matrix2d P1 = (A1 * (0.5 * period)).exp();
  const Eigen::Matrix2d P2 = (A2 * (0.5 * period)).exp();
  return P2 * P1;
}

TEST(Monodromy, MeissnerEquationMatchesProductOfExponentials) {
  const double period = kPi;
  // (a, b): a stable case (complex multipliers on the unit circle) and an unstable one in a
  // resonance tongue (a real pair mu, 1/mu).
  for (const auto& [a, b] : std::vector<std::pair<double, double>>{{2.0, 0.6}, {1.0, 0.8}}) {
    MonodromyOptions o;
    o.relative_step = 1e-3;
    const MonodromyResult m = monodromyByDifferences(
        periodMap(meissner(a, b, period), period, 2000), Eigen::Vector2d(0.3, -0.2), o);
    const Eigen::Matrix2d exact = meissnerClosedForm(a, b, period);
    EXPECT_LT((m.phi - exact).cwiseAbs().maxCoeff(), kMultiplierTolerance)
        << "a = " << a << ", b = " << b << "\n"
        << m.phi << "\nvs\n"
        << exact;
    expectSameMultipliers(m.phi, exact, kMultiplierTolerance);
    EXPECT_NEAR(m.phi.determinant(), 1.0, kMultiplierTolerance);  // Liouville: no damping
    EXPECT_EQ(m.map_evaluations, 4 * 2 + 1);
  }
  // The two cases really are of both kinds.
  EXPECT_NEAR(std::abs(sortedEigenvalues(meissnerClosedForm(2.0, 0.6, period))[0]), 1.0, 1e-12);
  const auto unstable = sortedEigenvalues(meissnerClosedForm(1.0, 0.8, period));
  EXPECT_GT(std::max(std::abs(unstable[0]), std::abs(unstable[1])), 1.01);
  EXPECT_NEAR(unstable[0].imag(), 0.0, 1e-12);  // a real pair mu, 1/mu
}

/// The damped Mathieu equation and its fundamental matrix by Boost.Odeint dopri5.
struct Mathieu {
  double c = 0.1, a = 1.3, q = 0.4;
  SwitchedOde ode() const {
    SwitchedOde o;
    o.dimension = 2;
    o.derivative = [m = *this](double t, const Eigen::VectorXd& x, const std::vector<int>&,
                               Eigen::VectorXd& xd) {
      xd << x(1), -m.c * x(1) - (m.a - 2 * m.q * std::cos(2 * t)) * x(0);
    };
    return o;
  }
  Eigen::Matrix2d referenceMonodromy(double period) const {
    using State = std::array<double, 4>;  // columns of Phi: (x, v) for e_1, then for e_2
    State s{1, 0, 0, 1};
    const auto rhs = [this](const State& y, State& dy, double t) {
      const double k = a - 2 * q * std::cos(2 * t);
      for (int j = 0; j < 2; ++j) {
        dy[2 * j] = y[2 * j + 1];
        dy[2 * j + 1] = -c * y[2 * j + 1] - k * y[2 * j];
      }
    };
    namespace odeint = boost::numeric::odeint;
    odeint::integrate_adaptive(
        odeint::make_controlled(1e-13, 1e-13, odeint::runge_kutta_dopri5<State>()), rhs, s, 0.0,
        period, 1e-3);
    Eigen::Matrix2d phi;
    phi << s[0], s[2], s[1], s[3];
    return phi;
  }
};

TEST(Monodromy, DampedMathieuMatchesIndependentDopri5) {
  const Mathieu m;
  const double period = kPi;
  const MonodromyResult r =
      monodromyByDifferences(periodMap(m.ode(), period, 2000), Eigen::Vector2d(0.0, 0.0));
  const Eigen::Matrix2d ref = m.referenceMonodromy(period);
  EXPECT_LT((r.phi - ref).cwiseAbs().maxCoeff(), kMultiplierTolerance) << r.phi << "\nvs\n" << ref;
  expectSameMultipliers(r.phi, ref, kMultiplierTolerance);
  // Liouville: det Phi = exp(-c T).
  EXPECT_NEAR(r.phi.determinant(), std::exp(-m.c * period), kMultiplierTolerance);
  // The estimate covers the actual error of the differences (the map is linear: only rounding).
  EXPECT_TRUE(((r.phi - ref).cwiseAbs().array() <=
               r.error.array() + 1e-9 /* RK4 error at T/2000, not in r.error */)
                  .all());
}

TEST(Monodromy, StepStudyShowsFourthOrder) {
  const Mathieu m;
  const double period = kPi;
  const auto map_for = [&](int steps) { return periodMap(m.ode(), period, steps); };
  const StepStudy s =
      monodromyStepStudy(map_for, Eigen::Vector2d(0.1, 0.0), {20, 40, 80, 160}, {}, 4.0);
  ASSERT_EQ(s.entries.size(), 4u);
  ASSERT_EQ(s.observed_orders.size(), 2u);
  constexpr double kOrderTolerance = 0.3;
  for (double p : s.observed_orders) EXPECT_NEAR(p, 4.0, kOrderTolerance);
  // The integration-error estimate of the finest Phi against the true error, within a factor 3
  // either way (asymptotic regime).
  const double actual =
      (s.entries.back().monodromy.phi - m.referenceMonodromy(period)).cwiseAbs().maxCoeff();
  EXPECT_GT(s.integration_error, actual / 3.0);
  EXPECT_LT(s.integration_error, actual * 3.0);
  EXPECT_GE(s.total_error, actual);
}

/// Two affine fields f-(x) = A1 x + b1 (g < 0) and f+(x) = A2 x + b2 (g > 0), g(x) = c.x - d.
struct AffineSwitch {
  Eigen::Matrix2d A1, A2;
  Eigen::Vector2d b1, b2, c;
  double d = 0.5;
  AffineSwitch() {
    A1 << -0.2, 1.0, -1.0, -0.1;
    b1 << 0.3, 1.0;
    A2 << 0.1, 2.0, -0.5, -0.3;
    b2 << 1.0, -0.5;
    c << 1.0, 0.2;
  }
  SwitchedOde ode() const {
    SwitchedOde o;
    o.dimension = 2;
    o.switches = 1;
    o.derivative = [s = *this](double, const Eigen::VectorXd& x, const std::vector<int>& sg,
                               Eigen::VectorXd& xd) {
      xd = sg[0] > 0 ? Eigen::VectorXd(s.A2 * x + s.b2) : Eigen::VectorXd(s.A1 * x + s.b1);
    };
    o.switching_function = [s = *this](int, double, const Eigen::VectorXd& x) {
      return s.c.dot(x) - s.d;
    };
    return o;
  }
  /// Exact flow of x' = A x + b over time t: exp of the augmented matrix [[A, b], [0, 0]].
  static Eigen::Vector2d flow(const Eigen::Matrix2d& A, const Eigen::Vector2d& b,
                              const Eigen::Vector2d& x, double t) {
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    M.topLeftCorner<2, 2>() = A * t;
    M.topRightCorner<2, 1>() = b * t;
    const Eigen::Matrix3d E = M.exp();
    return E.topLeftCorner<2, 2>() * x + E.topRightCorner<2, 1>();
  }
  /// First crossing time of g = 0 on the f- flow from x0 (bisection after a scan, exact flow).
  double crossingTime(const Eigen::Vector2d& x0) const {
    double lo = 0.0, hi = 0.0;
    for (int i = 1; i <= 4000; ++i) {
      hi = i * 1e-3;
      if (c.dot(flow(A1, b1, x0, hi)) - d > 0) break;
      lo = hi;
    }
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (c.dot(flow(A1, b1, x0, mid)) - d > 0 ? hi : lo) = mid;
    }
    return 0.5 * (lo + hi);
  }
};

TEST(Monodromy, StateDependentSwitchCarriesSaltationMatrix) {
  const AffineSwitch sw;
  const Eigen::Vector2d x0(0.0, 0.0);  // g = -0.5: branch -1
  const double T = 2.0;
  const double ts = sw.crossingTime(x0);
  ASSERT_GT(ts, 0.1);
  ASSERT_LT(ts, T - 0.1);
  const Eigen::Vector2d xs = AffineSwitch::flow(sw.A1, sw.b1, x0, ts);
  const Eigen::Vector2d fm = sw.A1 * xs + sw.b1, fp = sw.A2 * xs + sw.b2;
  ASSERT_GT(sw.c.dot(fm), 0.1);  // transversal crossing
  // Saltation matrix S = I + (f+ - f-) grad g^T / (grad g . f-).
  const Eigen::Matrix2d S =
      Eigen::Matrix2d::Identity() + (fp - fm) * sw.c.transpose() / sw.c.dot(fm);
  const Eigen::Matrix2d Phi1 = (sw.A1 * ts).exp(), Phi2 = (sw.A2 * (T - ts)).exp();
  const Eigen::Matrix2d exact = Phi2 * S * Phi1;

  constexpr int kSteps = 1000;
  MonodromyOptions o;
  o.relative_step = 1e-4;  // small enough that no perturbed run loses the event
  const MonodromyResult m = monodromyByDifferences(periodMap(sw.ode(), T, kSteps), x0, o);
  // Only one event: the crossing of g = 0.
  FixedStepOptions f;
  f.steps = kSteps;
  const FlowResult run = integrateFixedStep(sw.ode(), 0.0, T, x0, {-1}, f);
  ASSERT_EQ(run.events.size(), 1u);
  EXPECT_NEAR(run.events[0].time, ts, 1e-10);
  EXPECT_LT((m.phi - exact).cwiseAbs().maxCoeff(), kMultiplierTolerance) << m.phi << "\nvs\n"
                                                                         << exact;
  expectSameMultipliers(m.phi, exact, kMultiplierTolerance);
  // The saltation term matters: without it the monodromy is wrong by orders of magnitude more
  // than the tolerance.
  const double without = (m.phi - Phi2 * Phi1).cwiseAbs().maxCoeff();
  EXPECT_GT(without, 1e-2) << "Phi2 Phi1 would pass too: the test would not be meaningful";
  // The finite-difference error estimate reflects the accuracy (no noise from the event).
  EXPECT_LT(m.error.maxCoeff(), 1e-8);
}

TEST(Monodromy, ErrorEstimateBoundsTheErrorOnASmoothMap) {
  const SmoothMap smooth;
  const VectorMap& P = smooth.map;
  const Eigen::Vector2d& x = smooth.x;
  const Eigen::Matrix2d exact = smooth.jacobian();
  for (double step : {1e-2, 1e-3}) {
    for (bool richardson : {true, false}) {
      MonodromyOptions o;
      o.relative_step = step;
      o.richardson = richardson;
      const MonodromyResult m = monodromyByDifferences(P, x, o);
      const Eigen::Matrix2d actual = (m.phi - exact).cwiseAbs();
      EXPECT_TRUE((actual.array() <= m.error.array()).all())
          << "step " << step << " richardson " << richardson << "\nerror\n"
          << actual << "\nestimate\n"
          << m.error;
      // And not absurdly pessimistic. Without Richardson: within 3 times the true error (plus
      // noise). With it, the estimate is the error of the plain difference at h/2 (the
      // extrapolated value is far better than it claims): at most 1.5 times that error.
      if (!richardson) {
        EXPECT_LT(m.error.maxCoeff(), 3.0 * actual.maxCoeff() + 1e-9);
      } else {
        MonodromyOptions half;
        half.relative_step = 0.5 * step;
        half.richardson = false;
        const double plain = (monodromyByDifferences(P, x, half).phi - exact).cwiseAbs().maxCoeff();
        EXPECT_LT(m.error.maxCoeff(), 1.5 * plain + 1e-9);
      }
    }
  }
  MonodromyOptions bad;
  bad.scales = Eigen::Vector3d::Ones();
  EXPECT_THROW(monodromyByDifferences(P, x, bad), std::invalid_argument);
  bad.scales = Eigen::Vector2d(1.0, -1.0);
  EXPECT_THROW(monodromyByDifferences(P, x, bad), std::invalid_argument);
}

TEST(Monodromy, UnitColumnsAndCentralDifferencesAloneCostFewerRuns) {
  // P commutes with shifts of x_0 (x_0 enters nothing else): its column is e_0 exactly.
  const VectorMap P = [](const Eigen::VectorXd& x) {
    Eigen::VectorXd y(3);
    y << x(0) + std::sin(x(1)), std::exp(x(1)) * x(2), x(2) * x(2);
    return y;
  };
  const Eigen::Vector3d x(5.0, 0.4, 1.3);
  Eigen::Matrix3d exact;
  exact << 1, std::cos(x(1)), 0, 0, std::exp(x(1)) * x(2), std::exp(x(1)), 0, 0, 2 * x(2);
  MonodromyOptions o;
  o.relative_step = 1e-3;
  o.unit_columns = {0};
  const MonodromyResult m = monodromyByDifferences(P, x, o);
  EXPECT_EQ(m.map_evaluations, 4 * 2 + 1);
  EXPECT_EQ(m.phi.col(0), Eigen::Vector3d::UnitX());
  EXPECT_TRUE(((m.phi - exact).cwiseAbs().array() <= m.error.array() + 1e-15).all());
  o.half_steps = false;
  const MonodromyResult c = monodromyByDifferences(P, x, o);
  EXPECT_EQ(c.map_evaluations, 2 * 2 + 1);
  EXPECT_LT((c.phi - exact).cwiseAbs().maxCoeff(), 1e-6);  // D(h): h^2 P''' / 6
  o.unit_columns = {3};
  EXPECT_THROW(monodromyByDifferences(P, x, o), std::invalid_argument);
}

TEST(Monodromy, TruncationFromTheCoarsestLevelBoundsTheFinestDifference) {
  // A map that does not depend on the step count: the levels differ by nothing, and the
  // finest Phi = D(h) must carry the coarsest level's truncation estimate.
  const SmoothMap smooth;
  const VectorMap& P = smooth.map;
  const Eigen::Vector2d& x = smooth.x;
  const Eigen::Matrix2d exact = smooth.jacobian();
  MonodromyOptions o;
  o.relative_step = 1e-2;
  o.truncation_from_coarsest = true;
  const StepStudy s = monodromyStepStudy([&](int) { return P; }, x, {100, 200}, o, 1.0);
  const MonodromyResult& fine = s.entries.back().monodromy;
  EXPECT_EQ(s.entries.front().monodromy.map_evaluations, 4 * 2 + 1);
  EXPECT_EQ(fine.map_evaluations, 2 * 2 + 1);
  EXPECT_TRUE(((fine.phi - exact).cwiseAbs().array() <= fine.error.array()).all())
      << (fine.phi - exact) << "\n"
      << fine.error;
  EXPECT_LT(fine.error.maxCoeff(), 3.0 * (fine.phi - exact).cwiseAbs().maxCoeff() + 1e-9);
}

TEST(Monodromy, BatchEvaluatorSeesAllPointsAtOnce) {
  const VectorMap P = [](const Eigen::VectorXd& x) { return Eigen::VectorXd(2.0 * x); };
  std::size_t batch_size = 0;
  const VectorMapBatch batch = [&](const std::vector<Eigen::VectorXd>& pts) {
    batch_size = pts.size();
    return serialBatch(P)(pts);
  };
  const MonodromyResult m = monodromyByDifferencesBatch(batch, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(batch_size, 13u);
  EXPECT_LT((m.phi - 2.0 * Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
