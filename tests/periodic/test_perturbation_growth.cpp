// The check that cannot be faked (docs/theory/AVERAGING.md §9.6): a small perturbation of the
// periodic orbit, followed by a plain long simulation, evolves as Phi^k predicts. System: a forced
// Duffing oscillator with Coulomb friction (a switch at every velocity reversal, two per period,
// the flapping wing's stroke reversals in miniature):
//   q'' + d q' + w0^2 q + beta q^3 + mu sign(q') = F cos t,   T = 2 pi,   g = q'.
// The orbit by shooting, Phi by differences through the events, then 8 periods of a
// perturbed simulation (integrated in one go, not period by period).
#include <gtest/gtest.h>

#include <cmath>

#include "../support/constants.h"
#include "periodic/core/floquet.h"
#include "periodic/core/monodromy.h"
#include "periodic/core/shooting.h"
#include "periodic/core/switched_flow.h"

namespace {

using namespace flapbody::periodic;

using flapbody::test::kPi;

SwitchedOde duffingCoulomb() {
  const double d = 0.15, w0 = 1.3, beta = 0.1, mu = 0.05, F = 2.0;
  SwitchedOde o;
  o.dimension = 2;
  o.switches = 1;
  o.derivative = [=](double t, const Eigen::VectorXd& x, const std::vector<int>& s,
                     Eigen::VectorXd& xd) {
    xd << x(1),
        -d * x(1) - w0 * w0 * x(0) - beta * x(0) * x(0) * x(0) - mu * s[0] + F * std::cos(t);
  };
  o.switching_function = [](int, double, const Eigen::VectorXd& x) { return x(1); };
  return o;
}

TEST(PerturbationGrowth, LongSimulationFollowsTheMonodromy) {
  const SwitchedOde ode = duffingCoulomb();
  const double T = 2 * kPi;
  FixedStepOptions f;
  f.steps = 1000;
  const auto P = flowMap(ode, 0.0, T, f);
  ShootingProblem prob;
  prob.residual = [&](const Eigen::VectorXd& y) { return Eigen::VectorXd(P(y) - y); };
  prob.initial_guess = Eigen::Vector2d(2.0, 0.3);
  ShootingOptions so;
  so.residual_tolerance = 1e-12;
  const ShootingResult orbit = solveShooting(prob, so);
  const Eigen::VectorXd x_star = orbit.y;
  // The orbit crosses q' = 0 twice per period (the switch is exercised).
  const FlowResult one =
      integrateFixedStep(ode, 0.0, T, x_star, initialBranches(ode, 0, x_star), f);
  ASSERT_EQ(one.events.size(), 2u);

  MonodromyOptions mo;
  mo.relative_step = 1e-5;
  const MonodromyResult m = monodromyByDifferences(P, x_star, mo);
  FloquetOptions fo;
  fo.period = T;
  fo.phi_error = m.error;
  const FloquetAnalysis fl = analyzeFloquet(m.phi, fo);
  ASSERT_EQ(fl.verdict, FloquetVerdict::Stable);
  // Liouville across the switches: det Phi = exp(-d T) times, per event, det S =
  // (grad g . f_after) / (grad g . f_before) = q''_after / q''_before at the event state.
  FixedStepOptions ef = f;
  ef.record_samples = true;
  ef.record_event_samples = true;
  ef.sample_every = f.steps;
  const FlowResult rec =
      integrateFixedStep(ode, 0.0, T, x_star, initialBranches(ode, 0, x_star), ef);
  double det = std::exp(-0.15 * T);
  int events = 0;
  for (const FlowSample& s : rec.samples) {
    if (!s.event) continue;
    ++events;
    Eigen::VectorXd after(2), before(2);
    ode.derivative(s.time, s.x, s.sigma, after);
    ode.derivative(s.time, s.x, {-s.sigma[0]}, before);
    det *= after(1) / before(1);
  }
  ASSERT_EQ(events, 2);
  EXPECT_NEAR(m.phi.determinant(), det, 1e-8 * std::abs(det));
  EXPECT_GT(std::abs(det - std::exp(-0.15 * T)), 1e-3);  // the saltation factors matter

  // A perturbation of size 1e-6, 8 periods of one plain simulation.
  const int K = 8;  // |mu|^8 ~ 0.02: far from 1, far above rounding
  const Eigen::Vector2d delta0(1e-6, -0.7e-6);
  FixedStepOptions lf;
  lf.steps = K * f.steps;  // the same grid as K period maps
  const Eigen::VectorXd x_end = integrateFixedStep(ode, 0.0, K * T, x_star + delta0,
                                                   initialBranches(ode, 0.0, x_star + delta0), lf)
                                    .x;
  const Eigen::VectorXd x_orbit =
      integrateFixedStep(ode, 0.0, K * T, x_star, initialBranches(ode, 0.0, x_star), lf).x;
  const Eigen::VectorXd delta_k = x_end - x_orbit;
  Eigen::MatrixXd phik = Eigen::MatrixXd::Identity(2, 2);
  for (int k = 0; k < K; ++k) phik = m.phi * phik;
  const Eigen::VectorXd predicted = phik * delta0;
  // Linearization error O(|delta0|^2) per period and Phi's error amplified K times: 1e-3
  // relative is far above both and far below the size of delta_k's change (|mu|^K).
  constexpr double kLinearTolerance = 1e-3;
  EXPECT_LT((delta_k - predicted).norm(), kLinearTolerance * predicted.norm())
      << "simulated " << delta_k.transpose() << " predicted " << predicted.transpose();
  // And the decay rate is the leading multiplier's: |delta_K| <= C |mu_1|^K |delta_0| with C
  // the eigenvector condition (two multipliers: a complex pair of equal modulus or two reals).
  const double rate = std::pow(delta_k.norm() / delta0.norm(), 1.0 / K);
  EXPECT_LT(rate, fl.leading_modulus * std::pow(10.0 * fl.multipliers[0].condition, 1.0 / K));
  EXPECT_GT(rate,
            fl.multipliers.back().modulus / std::pow(10.0 * fl.multipliers[0].condition, 1.0 / K));
  // The perturbation really changed: |mu|^8 is far from 1.
  EXPECT_LT(fl.leading_modulus, 0.9);
}

}  // namespace
