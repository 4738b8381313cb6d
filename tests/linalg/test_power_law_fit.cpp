// fitPowerLaw against closed forms: exact power laws give their exponent with no error, a
// power law that changes exponent shows it in the successive slopes, and a known perturbation
// gives the standard error of ordinary least squares.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "linalg/power_law_fit.h"

namespace {

using flapbody::linalg::fitPowerLaw;

// Rounding of a few logarithms and sums of O(1) numbers.
constexpr double kRoundingTol = 1e-12;

TEST(PowerLawFit, ExactPowerLawGivesItsExponent) {
  for (double p : {-3.0, -1.0, 0.5, 2.0}) {
    std::vector<double> x{2, 4, 8, 16, 32}, y;
    for (double v : x) y.push_back(0.04 * std::pow(v, p));
    const auto f = fitPowerLaw(x, y);
    EXPECT_EQ(f.points, 5);
    EXPECT_NEAR(f.slope, p, kRoundingTol);
    EXPECT_NEAR(f.log_constant, std::log(0.04), kRoundingTol);
    EXPECT_NEAR(f.standard_error, 0, kRoundingTol);
    ASSERT_EQ(f.successive.size(), 4u);
    for (double s : f.successive) EXPECT_NEAR(s, p, kRoundingTol);
  }
}

TEST(PowerLawFit, LevellingOffShowsInTheSuccessiveSlopes) {
  // y = x^-2 + 1e-3: slope -2 where x^-2 dominates, 0 where the floor does.
  std::vector<double> x{1, 2, 4, 8, 16, 32, 64}, y;
  for (double v : x) y.push_back(1 / (v * v) + 1e-3);
  const auto f = fitPowerLaw(x, y);
  ASSERT_EQ(f.successive.size(), x.size() - 1);
  for (size_t i = 0; i + 1 < x.size(); ++i)
    EXPECT_NEAR(f.successive[i], std::log(y[i + 1] / y[i]) / std::log(2.0), kRoundingTol);
  EXPECT_LT(f.successive.front(), -1.9);
  EXPECT_GT(f.successive.back(), -1.0) << "the floor flattens the last slopes";
  EXPECT_GT(f.standard_error, 0.05) << "one line does not fit a curve";
}

TEST(PowerLawFit, StandardErrorIsOrdinaryLeastSquares) {
  // log y = -x' + e with residuals e = (+d, -2d, +d) at log x = (0, 1, 2) (mean 0, orthogonal to
  // log x): the slope stays -1 and its standard error is sqrt(6 d^2 / 1 / 2) = sqrt(3) d.
  const double d = 0.01;
  const std::vector<double> x{1, std::exp(1.0), std::exp(2.0)};
  const std::vector<double> y{std::exp(d), std::exp(-1 - 2 * d), std::exp(-2 + d)};
  const auto f = fitPowerLaw(x, y);
  EXPECT_NEAR(f.slope, -1, kRoundingTol);
  EXPECT_NEAR(f.standard_error, std::sqrt(3.0) * d, kRoundingTol);
}

TEST(PowerLawFit, SkipsUnusablePairsAndSortsByX) {
  const auto f = fitPowerLaw({8, 2, -1, 4, 16}, {1.0 / 64, 0.25, 1, 0, 1.0 / 256});
  EXPECT_EQ(f.points, 3) << "x = -1 and y = 0 are skipped";
  EXPECT_NEAR(f.slope, -2, kRoundingTol);
  ASSERT_EQ(f.successive.size(), 2u);
}

TEST(PowerLawFit, RefusesTooFewPointsAndEqualX) {
  EXPECT_THROW(fitPowerLaw({1, 2}, {1}), std::invalid_argument);
  EXPECT_THROW(fitPowerLaw({1, 2}, {1, 0}), std::invalid_argument);
  EXPECT_THROW(fitPowerLaw({3, 3}, {1, 2}), std::invalid_argument);
}

}  // namespace
