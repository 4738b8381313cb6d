// Fixed-step RK4 with located events (periodic/core/switched_flow.h) against closed forms:
// the relay oscillator (piecewise-quadratic motion, integrated exactly by RK4), the Coulomb-
// friction oscillator (sinusoidal halves joined at the stroke reversals v = 0: the flapping
// wing's switch), the measured order of convergence through events, branch choice on a
// surface, and the failures (chatter, sliding start, non-finite state).
#include <gtest/gtest.h>

#include <cmath>

#include "../support/constants.h"
#include "periodic/core/switched_flow.h"

namespace {

using flapbody::periodic::FixedStepOptions;
using flapbody::periodic::FlowResult;
using flapbody::periodic::initialBranches;
using flapbody::periodic::integrateFixedStep;
using flapbody::periodic::SwitchedFlowError;
using flapbody::periodic::SwitchedOde;

using flapbody::test::kPi;
// RK4 integrates a quadratic motion exactly: only rounding and the root tolerance remain.
constexpr double kExactSchemeTolerance = 1e-12;
// Event times are located to event_time_tolerance * h of the discrete crossing.
constexpr double kEventTimeTolerance = 1e-11;

/// x'' = -sigma, sigma = sign(x) (relay feedback): x = t - t^2/2 on [0, 2], then the mirror.
SwitchedOde relayOscillator() {
  SwitchedOde ode;
  ode.dimension = 2;
  ode.switches = 1;
  ode.derivative = [](double, const Eigen::VectorXd& x, const std::vector<int>& s,
                      Eigen::VectorXd& xd) { xd << x(1), -s[0]; };
  ode.switching_function = [](int, double, const Eigen::VectorXd& x) { return x(0); };
  return ode;
}

/// x'' = -x - mu sign(x') (Coulomb friction), switch g = x' (the stroke reversal).
SwitchedOde coulombOscillator(double mu) {
  SwitchedOde ode;
  ode.dimension = 2;
  ode.switches = 1;
  ode.derivative = [mu](double, const Eigen::VectorXd& x, const std::vector<int>& s,
                        Eigen::VectorXd& xd) { xd << x(1), -x(0) - mu * s[0]; };
  ode.switching_function = [](int, double, const Eigen::VectorXd& x) { return x(1); };
  return ode;
}

/// Closed form of the Coulomb oscillator from (3, 0) with mu = 0.5 for t in [0, 2 pi]:
/// x = mu + (3 - mu) cos t on [0, pi] (moving left), x = -mu - 1.5 cos(t - pi) on [pi, 2 pi].
Eigen::Vector2d coulombExact(double t) {
  const double mu = 0.5;
  if (t <= kPi) return {mu + (3 - mu) * std::cos(t), -(3 - mu) * std::sin(t)};
  return {-mu - 1.5 * std::cos(t - kPi), 1.5 * std::sin(t - kPi)};
}

TEST(SwitchedFlow, RelayOscillatorMatchesClosedFormAndLocatesEvents) {
  const SwitchedOde ode = relayOscillator();
  const Eigen::Vector2d x0(0.0, 1.0);
  // On the surface x = 0 the flow moves to x > 0: branch +1.
  const std::vector<int> sigma0 = initialBranches(ode, 0.0, x0);
  ASSERT_EQ(sigma0, std::vector<int>{1});
  FixedStepOptions o;
  o.steps = 37;  // the events at t = 2 and 4 fall inside steps
  const FlowResult r = integrateFixedStep(ode, 0.0, 5.3, x0, sigma0, o);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_NEAR(r.events[0].time, 2.0, kEventTimeTolerance);
  EXPECT_EQ(r.events[0].new_branch, -1);
  EXPECT_NEAR(r.events[1].time, 4.0, kEventTimeTolerance);
  EXPECT_EQ(r.events[1].new_branch, 1);
  const double s = 5.3 - 4.0;  // third arc: x = s - s^2/2 again
  EXPECT_NEAR(r.x(0), s - 0.5 * s * s, kExactSchemeTolerance);
  EXPECT_NEAR(r.x(1), 1.0 - s, kExactSchemeTolerance);
  EXPECT_EQ(r.sigma, std::vector<int>{1});
  // 37 steps of 4 stages, plus the partial steps (2 per event) and the root finder's trials.
  EXPECT_GE(r.evaluations, 4 * 37 + 2 * 4);
}

TEST(SwitchedFlow, CoulombOscillatorThroughStrokeReversal) {
  const SwitchedOde ode = coulombOscillator(0.5);
  const Eigen::Vector2d x0(3.0, 0.0);  // at rest, on the surface v = 0
  const std::vector<int> sigma0 = initialBranches(ode, 0.0, x0);
  ASSERT_EQ(sigma0, std::vector<int>{-1});  // the spring pulls it left
  FixedStepOptions o;
  o.steps = 2000;
  o.record_samples = true;
  o.sample_every = 100;
  const double t1 = 5.5;
  const FlowResult r = integrateFixedStep(ode, 0.0, t1, x0, sigma0, o);
  ASSERT_EQ(r.events.size(), 1u);
  // Accuracy at h = 2.75e-3: RK4 global error ~ h^4 ~ 6e-11, times the constant.
  constexpr double kRk4Tolerance = 1e-9;
  EXPECT_NEAR(r.events[0].time, kPi, kRk4Tolerance);
  EXPECT_NEAR((r.x - coulombExact(t1)).cwiseAbs().maxCoeff(), 0.0, kRk4Tolerance);
  ASSERT_EQ(r.samples.size(), 21u);  // t0, 20 grid samples (the last is t1)
  for (const auto& s : r.samples)
    EXPECT_NEAR((s.x - coulombExact(s.time)).cwiseAbs().maxCoeff(), 0.0, kRk4Tolerance)
        << "t = " << s.time;
}

TEST(SwitchedFlow, ConvergenceOrderThroughEventsIsFour) {
  const SwitchedOde ode = coulombOscillator(0.5);
  const Eigen::Vector2d x0(3.0, 0.0);
  const double t1 = 5.5;
  std::vector<double> errors;
  for (int steps : {25, 50, 100, 200}) {
    FixedStepOptions o;
    o.steps = steps;
    const FlowResult r = integrateFixedStep(ode, 0.0, t1, x0, {-1}, o);
    errors.push_back((r.x - coulombExact(t1)).norm());
  }
  // Slopes of log(error) against log(h) between successive halvings.
  constexpr double kOrderTolerance = 0.3;
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double slope = std::log2(errors[i - 1] / errors[i]);
    EXPECT_NEAR(slope, 4.0, kOrderTolerance)
        << "between steps " << (25 << (i - 1)) << " and " << (25 << i) << ": errors "
        << errors[i - 1] << ", " << errors[i];
  }
}

TEST(SwitchedFlow, TwoSwitchesInOneStepAreHandledInOrder) {
  // Two independent relay oscillators with different amplitudes: their events at t = 2 a_k
  // (a_k = initial speed) fall into the same step, in either order.
  SwitchedOde ode;
  ode.dimension = 4;
  ode.switches = 2;
  ode.derivative = [](double, const Eigen::VectorXd& x, const std::vector<int>& s,
                      Eigen::VectorXd& xd) { xd << x(1), -s[0], x(3), -s[1]; };
  ode.switching_function = [](int k, double, const Eigen::VectorXd& x) { return x(2 * k); };
  Eigen::VectorXd x0(4);
  x0 << 0.0, 1.0, 0.0, 1.001;  // events at t = 2 and 2.002
  FixedStepOptions o;
  o.steps = 10;  // h = 0.3: both events inside [1.8, 2.1]
  const FlowResult r = integrateFixedStep(ode, 0.0, 3.0, x0, initialBranches(ode, 0.0, x0), o);
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_EQ(r.events[0].switch_index, 0);
  EXPECT_NEAR(r.events[0].time, 2.0, kEventTimeTolerance);
  EXPECT_EQ(r.events[1].switch_index, 1);
  EXPECT_NEAR(r.events[1].time, 2.002, kEventTimeTolerance);
  const double s0 = 1.0, s1 = 3.0 - 2.002;
  EXPECT_NEAR(r.x(0), -(s0 - 0.5 * s0 * s0), kExactSchemeTolerance);
  EXPECT_NEAR(r.x(2), -(1.001 * s1 - 0.5 * s1 * s1), kExactSchemeTolerance);
}

TEST(SwitchedFlow, ARootHitExactlyClosesTheBracketAtOnce) {
  // g = t - 0.3 (linear in the step): regula falsi lands on the root at its first trial, where
  // G is 0 or a rounding away from it. The bracket must close in a trial or two more, not by
  // bisection down to the tolerance (about 40 halvings).
  SwitchedOde ode;
  ode.dimension = 1;
  ode.switches = 1;
  ode.derivative = [](double, const Eigen::VectorXd&, const std::vector<int>& s,
                      Eigen::VectorXd& xd) { xd << s[0]; };
  ode.switching_function = [](int, double t, const Eigen::VectorXd&) { return t - 0.3; };
  FixedStepOptions o;
  o.steps = 7;
  const FlowResult r = integrateFixedStep(ode, 0.0, 1.0, Eigen::VectorXd::Zero(1), {-1}, o);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_NEAR(r.events[0].time, 0.3, kEventTimeTolerance);
  EXPECT_NEAR(r.x(0), -0.3 + 0.7, kExactSchemeTolerance);
  // Each step: g at its start and end (14), plus the root's trials, one RK4 step each.
  EXPECT_LE(r.switching_evaluations, 14 + 2 + 4);
  EXPECT_LE(r.evaluations, 4 * 7 + 4 + 4 * 4);
}

TEST(SwitchedFlow, ChatterThrowsWithTimeAndSwitch) {
  // x' = sigma with sigma = sign(x)... reversed: x' = -sigma drives x to 0 from both sides.
  SwitchedOde ode;
  ode.dimension = 1;
  ode.switches = 1;
  ode.derivative = [](double, const Eigen::VectorXd&, const std::vector<int>& s,
                      Eigen::VectorXd& xd) { xd << -s[0]; };
  ode.switching_function = [](int, double, const Eigen::VectorXd& x) { return x(0); };
  FixedStepOptions o;
  o.steps = 10;
  try {
    integrateFixedStep(ode, 0.0, 2.0, Eigen::VectorXd::Constant(1, 1.0), {1}, o);
    FAIL() << "chatter not detected";
  } catch (const SwitchedFlowError& e) {
    EXPECT_EQ(e.switchIndex(), 0);
    EXPECT_NEAR(e.time(), 1.0, 1e-9);
    EXPECT_NE(std::string(e.what()).find("chatter"), std::string::npos) << e.what();
  }
  // Starting on the surface of this sliding flow: no branch leaves it.
  EXPECT_THROW(initialBranches(ode, 0.0, Eigen::VectorXd::Zero(1)), SwitchedFlowError);
}

TEST(SwitchedFlow, AmbiguousStartAndBadInputAreReported) {
  SwitchedOde ode;  // x' = sigma: the flow leaves x = 0 to both sides
  ode.dimension = 1;
  ode.switches = 1;
  ode.derivative = [](double, const Eigen::VectorXd&, const std::vector<int>& s,
                      Eigen::VectorXd& xd) { xd << s[0]; };
  ode.switching_function = [](int, double, const Eigen::VectorXd& x) { return x(0); };
  try {
    initialBranches(ode, 0.0, Eigen::VectorXd::Zero(1));
    FAIL() << "ambiguity not detected";
  } catch (const SwitchedFlowError& e) {
    EXPECT_NE(std::string(e.what()).find("ambiguous"), std::string::npos) << e.what();
  }
  FixedStepOptions o;
  // sigma0 disagreeing with g.
  EXPECT_THROW(integrateFixedStep(ode, 0.0, 1.0, Eigen::VectorXd::Constant(1, -1.0), {1}, o),
               std::invalid_argument);
  // Wrong dimension, bad interval.
  EXPECT_THROW(integrateFixedStep(ode, 0.0, 1.0, Eigen::VectorXd::Zero(2), {1}, o),
               std::invalid_argument);
  EXPECT_THROW(integrateFixedStep(ode, 1.0, 1.0, Eigen::VectorXd::Constant(1, 1.0), {1}, o),
               std::invalid_argument);
}

TEST(SwitchedFlow, NonFiniteStateThrowsWithTime) {
  SwitchedOde ode;  // x' = x^2 from x = 1 blows up at t = 1
  ode.dimension = 1;
  ode.derivative = [](double, const Eigen::VectorXd& x, const std::vector<int>&,
                      Eigen::VectorXd& xd) { xd << x(0) * x(0); };
  FixedStepOptions o;
  o.steps = 100;
  try {
    integrateFixedStep(ode, 0.0, 3.0, Eigen::VectorXd::Ones(1), {}, o);
    FAIL() << "blow-up not detected";
  } catch (const SwitchedFlowError& e) {
    EXPECT_GT(e.time(), 0.9);
    EXPECT_LT(e.time(), 3.0);
    EXPECT_EQ(e.switchIndex(), -1);
  }
}

}  // namespace
