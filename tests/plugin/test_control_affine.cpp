// eq. 6: x-dot = Z(x) + Y(x) tau. The applied generalized force enters Simbody's dynamics
// linearly, so u-dot(tau) - u-dot(0) = tau (u-dot(1) - u-dot(0)) for every tau, at any state.
#include <gtest/gtest.h>

#include <random>

#include "../support/hawkmoth.h"

namespace flapbody {
namespace {

// Only rounding separates the two sides: u-dot ~ 1e5 1/s^2 at these states, M^-1 is
// well conditioned, so differences agree to ~1e-11 relative.
constexpr double kAffineRelTol = 1e-9;

SimTK::Vector udotAt(const FlapModel& m, SimTK::State s, double tau) {
  m.updInput(s).override_active = true;
  m.updInput(s).override_value = tau;
  m.getSystem().realize(s, SimTK::Stage::Acceleration);
  return s.getUDot();
}

TEST(ControlAffine, InputResponseIndependentOfTorque) {
  const FlapModel m = test::buildHawkmothAtEq19();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> q(-0.8, 0.8), u(-150, 150);
  for (int trial = 0; trial < 5; ++trial) {
    SimTK::State s = m.getDefaultState();
    SimTK::Vector x = m.getStateVector(s);
    for (int i = 0; i < m.getNumFreeQ(); ++i) x[i] = q(rng);
    for (int i = m.getNumFreeQ(); i < x.size(); ++i)
      x[i] = u(rng) * (i >= m.getNumFreeQ() + 2 ? 1 : 0.01);
    m.setStateVector(s, x);
    for (int w = 0; w < m.getNumWings(); ++w) m.setStrokeSign(s, w, trial % 2 ? 1 : -1);
    const SimTK::Vector z = udotAt(m, s, 0.0);
    const SimTK::Vector y = udotAt(m, s, 1.0) - z;
    ASSERT_GT(y.normInf(), 0);
    for (double tau : {-3e-3, 2.1e-3, 5.0, -40.0}) {
      const SimTK::Vector dy = (udotAt(m, s, tau) - z) / tau;
      for (int i = 0; i < y.size(); ++i)
        EXPECT_NEAR(dy[i], y[i], kAffineRelTol * y.normInf())
            << "trial " << trial << " tau " << tau;
    }
  }
}

TEST(ControlAffine, OverrideReplacesSchedule) {
  const FlapModel m = test::buildHawkmothAtEq19();
  SimTK::State s = m.getDefaultState();
  const InputSettings& in = m.getInput(s);
  EXPECT_GT(in.amplitude, 0);
  EXPECT_DOUBLE_EQ(in.calcTorque(0.0), in.amplitude);
  m.updInput(s).override_active = true;
  m.updInput(s).override_value = 0.25;
  EXPECT_DOUBLE_EQ(m.getInput(s).calcTorque(0.01), 0.25);
}

}  // namespace
}  // namespace flapbody
