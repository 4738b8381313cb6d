// Hover consistency, body fixed (the foundation issue): at U_trim_eq19 the simulated
// flapping amplitude of the hawkmoth is within 3 deg of the predicted sqrt(2g/k_L)/omega =
// 59.6 deg, about a mean within 1 deg of 0, and the cycle-mean lift is within 5 % of m_v g.
// eq. 19 neglects the flap drag torque, so the simulation flaps and lifts slightly less.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/hawkmoth.h"
#include "plugin/simulation.h"

namespace flapbody {
namespace {

constexpr double kDeg = M_PI / 180;
constexpr double kAmplitudeTolDeg = 3;  // required: "within 3 degrees of the predicted 59.6 deg"
constexpr double kMeanTolDeg = 1;       // required: "about a mean within 1 degree of 0"
constexpr double kLiftRelTol = 0.05;    // required: "within 5 % of the weight"

TEST(Hover, TetheredHawkmothAtEq19Trim) {
  const FlapModel m = test::buildHawkmothAtEq19({"heave", "body_pitch"});
  const HoverFigures h = calcHoverFigures(m);
  EXPECT_NEAR(h.flap_amplitude / kDeg, 59.6, 0.05)
      << "docs/theory/MODEL.md §10: 59.6 deg at 26.3 Hz";
  SimulationOptions o;
  o.cycles = 8;
  const SimulationResult r = simulate(m, makeInitialState(m, InitialCondition::Harmonic), o);
  const CycleSummary& c = r.cycles.back();
  for (const auto& w : c.wings) {
    EXPECT_NEAR(w.amplitude / kDeg, h.flap_amplitude / kDeg, kAmplitudeTolDeg) << w.name;
    EXPECT_LT(w.amplitude, h.flap_amplitude) << "the flap drag torque lowers the amplitude";
    EXPECT_NEAR(w.mean / kDeg, 0, kMeanTolDeg) << w.name;
  }
  EXPECT_NEAR(c.mean_vertical_force / c.weight, 1.0, kLiftRelTol);
  EXPECT_EQ(c.climb, 0.0) << "body fixed";
  EXPECT_EQ(r.reversals, 2 * 2 * 8);
}

TEST(Hover, FreeHawkmothClimbsOrSinksSlowly) {
  // Not a trim (that is the averaging and orbit issues' job): the free model at eq.-19
  // torque starts in near balance, so over a few cycles the mass centre moves far less than
  // a free fall would (g t^2 / 2 = 0.7 mm after one cycle).
  const FlapModel m = test::buildHawkmothAtEq19();
  SimulationOptions o;
  o.cycles = 3;
  const SimulationResult r = simulate(m, makeInitialState(m, InitialCondition::Harmonic), o);
  const double fall = 0.5 * m.getGravity() * std::pow(r.period, 2);
  for (const auto& c : r.cycles) EXPECT_LT(std::abs(c.climb), 0.25 * fall) << "cycle " << c.cycle;
}

}  // namespace
}  // namespace flapbody
