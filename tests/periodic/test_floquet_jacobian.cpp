// A_floquet's error estimate (periodic/core/floquet_jacobian.h) on a constructed step study:
// Phi(N) = exp((A + E / N^p) T) converges to exp(A T) at order p, so |A(N) - A(N/2)| must bound
// the true error |A(N) - A| of the reported logarithm for every p >= 1, and equal it times
// (2^p - 1) up to rounding.
#include <gtest/gtest.h>

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "periodic/core/floquet_jacobian.h"

namespace {

using namespace flapbody::periodic;

constexpr double kPeriod = 0.04;             // s
constexpr double kRelativeTolerance = 1e-8;  // of the log's rounding against the error

Eigen::MatrixXd exactJacobian() {
  Eigen::MatrixXd A(3, 3);
  A << -3.0, 40.0, 0.5, -40.0, -3.0, 0.0, 1.0, 2.0, -12.0;  // a damped oscillation and a decay
  return A;
}

Eigen::MatrixXd perturbation() {
  Eigen::MatrixXd E(3, 3);
  E << 5.0, -2.0, 1.0, 3.0, 4.0, -6.0, 0.5, 2.0, 8.0;
  return E;
}

StepStudy studyOf(const std::vector<int>& steps, double order) {
  StepStudy s;
  for (int n : steps) {
    StepStudyEntry e;
    e.steps = n;
    const Eigen::MatrixXd A_n = exactJacobian() + perturbation() * (1e2 / std::pow(n, order));
    e.monodromy.phi = (A_n * kPeriod).exp();
    s.entries.push_back(e);
  }
  return s;
}

TEST(FloquetJacobian, StepStudyErrorBoundsTheTrueErrorAtEveryOrder) {
  for (double order : {1.0, 1.5, 2.0, 4.0}) {
    const StepStudy s = studyOf({100, 200, 400}, order);
    const RealLogarithm reported = realLogarithm(s.entries.back().monodromy.phi, kPeriod);
    ASSERT_TRUE(reported.exists);
    const FloquetJacobian j = calcFloquetJacobian(reported, s, kPeriod);
    EXPECT_EQ(j.error_source, "step study");
    const Eigen::MatrixXd true_error = (j.logarithm.A - exactJacobian()).cwiseAbs();
    const double factor = std::pow(2.0, order) - 1;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        EXPECT_GE(j.error(r, c) * (1 + kRelativeTolerance), true_error(r, c)) << order;
        EXPECT_NEAR(j.error(r, c), factor * true_error(r, c),
                    kRelativeTolerance * (1 + j.error(r, c)) + 1e-9)
            << "order " << order << " entry " << r << "," << c;
      }
  }
}

TEST(FloquetJacobian, SingleStepCountHasNoErrorEstimate) {
  const StepStudy s = studyOf({400}, 2.0);
  const RealLogarithm reported = realLogarithm(s.entries.back().monodromy.phi, kPeriod);
  const FloquetJacobian j = calcFloquetJacobian(reported, s, kPeriod);
  EXPECT_EQ(j.error_source, "single step count");
  EXPECT_EQ(j.error.rows(), 3);
  EXPECT_EQ(j.error.cwiseAbs().maxCoeff(), 0.0);
}

TEST(FloquetJacobian, CoarserPhiWithoutRealLogarithmIsSaid) {
  StepStudy s = studyOf({200, 400}, 2.0);
  s.entries.front().monodromy.phi = -Eigen::MatrixXd::Identity(3, 3);  // on the negative axis
  const RealLogarithm reported = realLogarithm(s.entries.back().monodromy.phi, kPeriod);
  const FloquetJacobian j = calcFloquetJacobian(reported, s, kPeriod);
  EXPECT_EQ(j.error_source, "coarser Phi has no real logarithm");
  EXPECT_TRUE(j.logarithm.exists);
}

TEST(FloquetJacobian, NoLogarithmLeavesNoError) {
  RealLogarithm none;
  none.reason = "a real negative multiplier of odd multiplicity";
  const FloquetJacobian j = calcFloquetJacobian(none, studyOf({200, 400}, 2.0), kPeriod);
  EXPECT_FALSE(j.logarithm.exists);
  EXPECT_EQ(j.logarithm.reason, none.reason);
  EXPECT_EQ(j.error.size(), 0);
}

}  // namespace
