// The shared State driver of both adapters (plugin/state_derivative.h): which wings switch,
// the branch rule eta = alpha_m (sigma = +1) or pi - alpha_m (-1), q-dot = u for the
// hawkmoth's joints (closed form), the realization stages kept by unchanged writes, the input
// left to the caller (f(tau) - f(0) = tau M^-1 B on the flap rates only) and bad arguments.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/hawkmoth.h"
#include "plugin/state_derivative.h"

namespace flapbody {
namespace {

// eta is set from alpha_m by one subtraction at most: rounding of an O(1) angle.
constexpr double kPitchTol = 1e-12;

/// A state off hover: every coordinate moved, both flaps moving downward (phi-dot < 0).
Eigen::VectorXd offHover(const FlapModel& m) {
  Eigen::VectorXd x(m.getNumFreeQ() + m.getNumFreeU());
  for (int i = 0; i < x.size(); ++i) x[i] = 0.05 * (i + 1);
  x[m.findStateIndex("flap_left_dot")] = -80;
  x[m.findStateIndex("flap_right_dot")] = -60;
  return x;
}

TEST(StateDerivative, ReversalWingsAreTheFreeFlapsWithAReversalSchedule) {
  EXPECT_EQ(getReversalWings(test::buildHawkmothAtEq19()), (std::vector<int>{0, 1}));
  EXPECT_EQ(getReversalWings(test::buildHawkmothAtEq19({"flap_left"})), std::vector<int>{1});
}

TEST(StateDerivative, BranchesSetThePitchAndTheFieldIsQDotEqualsU) {
  const FlapModel m = test::buildHawkmothAtEq19();
  const double alpha = m.getDescription().stroke->alpha_m;
  const std::vector<int> wings = getReversalWings(m);
  SimTK::State s = m.getDefaultState();
  const Eigen::VectorXd x = offHover(m);
  const int nq = m.getNumFreeQ();
  for (const std::vector<int>& sigma :
       {std::vector<int>{1, 1}, std::vector<int>{-1, 1}, std::vector<int>{-1, -1}}) {
    setFreeState(m, s, x);
    setSwitchBranches(m, s, wings, sigma);
    const Eigen::VectorXd f = calcFreeStateDerivative(m, s);
    ASSERT_EQ(f.size(), x.size());
    ASSERT_TRUE(f.allFinite());
    for (size_t k = 0; k < wings.size(); ++k) {
      EXPECT_EQ(m.getStrokeSign(s, wings[k]), sigma[k]);
      EXPECT_NEAR(m.getWingPitch(s, wings[k]), sigma[k] > 0 ? alpha : M_PI - alpha, kPitchTol);
    }
    // Slider and pin joints: q-dot = u exactly (Simbody copies u).
    for (int i = 0; i < nq; ++i) EXPECT_EQ(f[i], x[nq + i]) << m.getStateNames()[i];
    // The State holds x.
    for (int i = 0; i < nq; ++i) EXPECT_EQ(s.getQ()[m.getFreeQIndices()[i]], x[i]);
    for (int i = 0; i < m.getNumFreeU(); ++i)
      EXPECT_EQ(s.getU()[m.getFreeUIndices()[i]], x[nq + i]);
  }
}

TEST(StateDerivative, UnchangedWritesKeepTheRealizedStages) {
  const FlapModel m = test::buildHawkmothAtEq19();
  const std::vector<int> wings = getReversalWings(m);
  SimTK::State s = m.getDefaultState();
  Eigen::VectorXd x = offHover(m);
  setFreeState(m, s, x);
  setSwitchBranches(m, s, wings, {-1, -1});
  const Eigen::VectorXd f0 = calcFreeStateDerivative(m, s);
  // The same x and branches: nothing is invalidated.
  setFreeState(m, s, x);
  setSwitchBranches(m, s, wings, {-1, -1});
  EXPECT_EQ(s.getSystemStage(), SimTK::Stage::Acceleration);
  // A new u at the same q: Stage::Position stays realized.
  x[m.findStateIndex("heave_dot")] += 0.1;
  setFreeState(m, s, x);
  EXPECT_EQ(s.getSystemStage(), SimTK::Stage::Position);
  const Eigen::VectorXd f1 = calcFreeStateDerivative(m, s);
  // The same as from a fresh State (no trace of the cached stages).
  SimTK::State fresh = m.getDefaultState();
  setFreeState(m, fresh, x);
  setSwitchBranches(m, fresh, wings, {-1, -1});
  EXPECT_EQ(calcFreeStateDerivative(m, fresh), f1);
  EXPECT_NE(f0, f1);
}

TEST(StateDerivative, TheInputIsTheCallers) {
  // The caller's constant override tau on the actuated flaps: f(tau) - f(0) leaves q-dot
  // exactly as it is and moves the flap accelerations.
  const FlapModel m = test::buildHawkmothAtEq19();
  const std::vector<int> wings = getReversalWings(m);
  SimTK::State s = m.getDefaultState();
  const Eigen::VectorXd x = offHover(m);
  auto at = [&](double tau) {
    InputSettings& in = m.updInput(s);
    in.override_active = true;
    in.override_value = tau;
    setFreeState(m, s, x);
    setSwitchBranches(m, s, wings, {-1, -1});
    return calcFreeStateDerivative(m, s);
  };
  const Eigen::VectorXd d = at(1e-3) - at(0.0);
  const int nq = m.getNumFreeQ();
  for (int i = 0; i < nq; ++i) EXPECT_EQ(d[i], 0.0);
  EXPECT_GT(std::abs(d[m.findStateIndex("flap_left_dot")]), 0.0);
  EXPECT_GT(std::abs(d[m.findStateIndex("flap_right_dot")]), 0.0);
}

TEST(StateDerivative, BadArgumentsAreRejected) {
  const FlapModel m = test::buildHawkmothAtEq19();
  const std::vector<int> wings = getReversalWings(m);
  SimTK::State s = m.getDefaultState();
  EXPECT_THROW(setFreeState(m, s, Eigen::VectorXd::Zero(3)), std::invalid_argument);
  EXPECT_THROW(setSwitchBranches(m, s, wings, {1}), std::invalid_argument);
  EXPECT_THROW(setSwitchBranches(m, s, wings, {1, 0}), std::invalid_argument);
  EXPECT_THROW(setSwitchBranches(m, s, wings, {2, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace flapbody
