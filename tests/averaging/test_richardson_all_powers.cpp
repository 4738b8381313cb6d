// The all-powers Richardson tableau (RichardsonExpansion::AllPowers, richardson_derivative.h) and
// its use by the numerical derivatives on a switching surface (DerivativeOptions::
// surface_coordinates, numerical_derivative.h): on paths that are smooth on each side of 0 but
// not across, with known one-sided derivatives D+ and D-, the result is their mean (the
// convention on a switching surface, docs/theory/AVERAGING.md §2.2) with an error estimate that
// bounds the true error, in fewer rows than the even tableau, whose O(h) convergence runs every
// row. Also the constant stop (RichardsonOptions::constant_stop_levels): a component that does not
// change along the path is detected from its values and stops early with derivative 0.
#include <gtest/gtest.h>

#include <cmath>

#include "averaging/core/numerical_derivative.h"
#include "averaging/core/richardson_derivative.h"

namespace fa = flapbody::averaging;

namespace {

// g(t) = [exp(t) - 1 (t >= 0), sin(2 t) + t^2 (t < 0);  t + t |t|;  3 t]:
// D+ = [1, 1, 3], D- = [2, 1, 3]; the means are [1.5, 1, 3]. The first component has a jump of
// g' at 0, the second one of g'' (D+ = D-), the third is smooth.
Eigen::Vector3d kinked(double t) {
  const double first = t >= 0 ? std::expm1(t) : std::sin(2 * t) + t * t;
  return Eigen::Vector3d(first, t + t * std::abs(t), 3 * t);
}
const Eigen::Vector3d kMeanOfOneSided(1.5, 1.0, 3.0);

fa::FieldValue kinkedPath(double t) { return {kinked(t), Eigen::Vector3d::Zero()}; }

// The tableau's estimates are meant to bound the true error; the all-powers tableau reaches
// about 1e-9 relative on these paths from a step of 0.1 (rounding amplified by its gains).
constexpr double kAllPowersAccuracy = 1e-8;

}  // namespace

TEST(RichardsonAllPowers, MeanOfOneSidedDerivativesWithAnHonestEstimate) {
  fa::RichardsonOptions all;
  all.expansion = fa::RichardsonExpansion::AllPowers;
  const fa::VectorEstimate r = fa::calcRichardsonDerivative(kinkedPath, 0.1, 0.0, all);
  for (int k = 0; k < 3; ++k) {
    const double error = std::abs(r.value(k) - kMeanOfOneSided(k));
    EXPECT_LE(error, r.error(k)) << "component " << k;
    EXPECT_LE(r.error(k), kAllPowersAccuracy) << "component " << k;
  }
  EXPECT_EQ(r.low_order_entries, 0);
  EXPECT_LT(r.field_evaluations, 2 * all.max_levels);  // stopped before the last row

  // The even tableau on the same path: O(h), every row, a low-order flag and a wide estimate.
  const fa::RichardsonOptions even;
  const fa::VectorEstimate e = fa::calcRichardsonDerivative(kinkedPath, 0.1, 0.0, even);
  EXPECT_EQ(e.field_evaluations, 2 * even.max_levels);
  EXPECT_GE(e.low_order_entries, 1);
  EXPECT_GT(std::abs(e.value(0) - kMeanOfOneSided(0)), 1e3 * r.error(0));
}

TEST(RichardsonAllPowers, SmoothPathsGiveTheirDerivative) {
  // A smooth path is a special case (a_k+ = a_k-): the odd-power terms vanish.
  fa::RichardsonOptions all;
  all.expansion = fa::RichardsonExpansion::AllPowers;
  const fa::Path path = [](double t) {
    return fa::FieldValue{Eigen::Vector2d(std::sin(t), std::exp(2 * t)), Eigen::Vector2d::Zero()};
  };
  const fa::VectorEstimate r = fa::calcRichardsonDerivative(path, 0.1, 0.0, all);
  EXPECT_LE(std::abs(r.value(0) - 1.0), r.error(0));
  EXPECT_LE(std::abs(r.value(1) - 2.0), r.error(1));
  EXPECT_LE(r.error(0), kAllPowersAccuracy);
  EXPECT_LE(r.error(1), kAllPowersAccuracy);
}

TEST(RichardsonAllPowers, StagnationStopKeepsTheResult) {
  fa::RichardsonOptions stop;
  stop.expansion = fa::RichardsonExpansion::AllPowers;
  fa::RichardsonOptions every_row = stop;
  every_row.stagnation_rows = 0;
  const fa::VectorEstimate a = fa::calcRichardsonDerivative(kinkedPath, 0.1, 0.0, stop);
  const fa::VectorEstimate b = fa::calcRichardsonDerivative(kinkedPath, 0.1, 0.0, every_row);
  EXPECT_LE(a.field_evaluations, b.field_evaluations);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(std::abs(a.value(k) - b.value(k)), a.error(k) + b.error(k)) << "component " << k;
  }
}

TEST(SurfaceCoordinates, JacobianOnTheSurfaceIsTheMeanOfOneSidedDerivatives) {
  // V(x) = [kinked(x_1)_0 + x_0^2, x_0 x_1]: smooth in x_0, kinked in x_1 at x_1 = 0.
  const fa::VectorField field(2, [](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    return Eigen::Vector2d(kinked(x(1))(0) + x(0) * x(0), x(0) * x(1));
  });
  fa::DerivativeOptions o;
  o.surface_coordinates = {1};
  const Eigen::Vector2d on_surface(0.5, 0.0);
  const fa::MatrixEstimate j = fa::calcJacobian(field, on_surface, o);
  // d/dx_1 of the first component: mean of 1 and 2; of the second: x_0.
  EXPECT_LE(std::abs(j.value(0, 1) - 1.5), j.error(0, 1));
  EXPECT_LE(j.error(0, 1), kAllPowersAccuracy);
  EXPECT_LE(std::abs(j.value(1, 1) - 0.5), j.error(1, 1));
  // Off the surface nothing changes: bitwise the same as without the declaration.
  const Eigen::Vector2d off_surface(0.5, 0.3);
  const fa::MatrixEstimate with = fa::calcJacobian(field, off_surface, o);
  const fa::MatrixEstimate without = fa::calcJacobian(field, off_surface);
  EXPECT_EQ(with.value, without.value);
  EXPECT_EQ(with.error, without.error);
  EXPECT_EQ(with.field_evaluations, without.field_evaluations);
  // A bad index is reported.
  fa::DerivativeOptions bad;
  bad.surface_coordinates = {2};
  EXPECT_THROW(fa::calcJacobian(field, on_surface, bad), std::invalid_argument);
}

TEST(RichardsonConstantStop, ConstantComponentsStopEarlyOthersDoNot) {
  const fa::Path flat = [](double) {
    return fa::FieldValue{Eigen::Vector2d(2.0, -0.5), Eigen::Vector2d::Zero()};
  };
  fa::RichardsonOptions o;
  o.constant_stop_levels = 2;
  const fa::VectorEstimate r = fa::calcRichardsonDerivative(flat, 0.1, 0.0, o);
  EXPECT_EQ(r.value, Eigen::Vector2d::Zero());
  EXPECT_EQ(r.field_evaluations, 2 * o.constant_stop_levels);
  // Off: the floor stop after min_levels rows, the same result.
  const fa::VectorEstimate off = fa::calcRichardsonDerivative(flat, 0.1, 0.0, {});
  EXPECT_EQ(off.value, r.value);
  EXPECT_EQ(off.field_evaluations, 2 * fa::RichardsonOptions().min_levels);
  // One component that changes (only beyond the first step) keeps the tableau going: the
  // constant one alone does not stop it, and the changing one gets its derivative.
  const fa::Path mixed = [](double t) {
    return fa::FieldValue{Eigen::Vector2d(2.0, std::sin(t)), Eigen::Vector2d::Zero()};
  };
  const fa::VectorEstimate m = fa::calcRichardsonDerivative(mixed, 0.1, 0.0, o);
  EXPECT_EQ(m.value(0), 0.0);
  EXPECT_LE(std::abs(m.value(1) - 1.0), m.error(1));
  EXPECT_GE(m.field_evaluations, 2 * o.min_levels);
}
