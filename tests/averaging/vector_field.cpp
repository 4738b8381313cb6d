// The field abstraction (vector_field.h, linear_combination.h, time_varying_field.h): dimension
// checks, hints, analytic hooks, combination rules, frozen time-varying fields.
#include "averaging/core/vector_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "averaging/core/analytic_fields.h"
#include "averaging/core/linear_combination.h"
#include "averaging/core/time_varying_field.h"

namespace fa = flapbody::averaging;

TEST(VectorField, ValuesAndDimensionChecks) {
  const fa::VectorField field(2, [](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    return Eigen::Vector2d(x(0) * x(1), -x(0));
  });
  EXPECT_FALSE(field.isEmpty());
  EXPECT_EQ(field.getDimension(), 2);
  EXPECT_EQ(field.calcValue(Eigen::Vector2d(2, 3)), Eigen::Vector2d(6, -2));
  const fa::FieldValue v = field.calcValueWithError(Eigen::Vector2d(2, 3));
  EXPECT_EQ(v.error, Eigen::Vector2d::Zero());
  EXPECT_THROW(field.calcValue(Eigen::Vector3d::Zero()), std::invalid_argument);
  const fa::VectorField wrong(
      3, [](const Eigen::VectorXd&) -> Eigen::VectorXd { return Eigen::Vector2d::Zero(); });
  EXPECT_THROW(wrong.calcValue(Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(fa::VectorField(0, [](const Eigen::VectorXd& x) { return x; }),
               std::invalid_argument);
  const fa::VectorField empty;
  EXPECT_TRUE(empty.isEmpty());
  EXPECT_EQ(empty.getDimension(), 0);
  EXPECT_THROW(empty.calcValue(Eigen::VectorXd()), std::logic_error);
}

TEST(VectorField, HintsAreCopiedNotShared) {
  const fa::VectorField base = fa::makeCubicTestField();
  EXPECT_EQ(base.getScale(), Eigen::Vector3d::Ones());
  const fa::VectorField scaled = base.withScale(Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(scaled.getScale(), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(base.getScale(), Eigen::Vector3d::Ones());
  EXPECT_THROW(base.withScale(Eigen::Vector3d(1, 0, 1)), std::invalid_argument);
  EXPECT_THROW(base.withScale(Eigen::Vector3d(1, -1, 1)), std::invalid_argument);
  EXPECT_THROW(base.withScale(Eigen::Vector3d(1, std::numeric_limits<double>::quiet_NaN(), 1)),
               std::invalid_argument);
  EXPECT_THROW(base.withScale(Eigen::Vector2d(1, 1)), std::invalid_argument);

  const fa::VectorField quadratic = base.withQuadraticCoordinates({2, 0});
  EXPECT_TRUE(quadratic.hasQuadraticCoordinates());
  EXPECT_TRUE(quadratic.isQuadraticAlong(0));
  EXPECT_FALSE(quadratic.isQuadraticAlong(1));
  EXPECT_FALSE(quadratic.isQuadraticAlong(7));
  EXPECT_EQ(quadratic.getQuadraticCoordinates(), (std::vector<int>{0, 2}));
  EXPECT_FALSE(base.hasQuadraticCoordinates());
  EXPECT_THROW(base.withQuadraticCoordinates({3}), std::invalid_argument);
  // Hints survive each other.
  EXPECT_EQ(quadratic.withScale(Eigen::Vector3d(4, 5, 6)).getQuadraticCoordinates(),
            (std::vector<int>{0, 2}));
  EXPECT_TRUE(quadratic.hasJacobian());
}

TEST(VectorField, JacobianHookAndAffineForm) {
  const fa::VectorField plain(1, [](const Eigen::VectorXd& x) { return x; });
  EXPECT_FALSE(plain.hasJacobian());
  EXPECT_THROW(plain.calcJacobian(Eigen::VectorXd::Zero(1)), std::logic_error);
  EXPECT_FALSE(plain.getAffineForm().has_value());
  const fa::VectorField hooked =
      plain.withJacobian([](const Eigen::VectorXd&) { return Eigen::MatrixXd::Identity(1, 1); });
  EXPECT_TRUE(hooked.hasJacobian());
  EXPECT_EQ(hooked.calcJacobian(Eigen::VectorXd::Zero(1))(0, 0), 1.0);

  Eigen::Matrix2d a;
  a << 1, 2, 3, 4;
  const fa::VectorField affine = fa::makeAffineField(a, Eigen::Vector2d(5, 6));
  ASSERT_TRUE(affine.getAffineForm().has_value());
  EXPECT_EQ(affine.getAffineForm()->matrix, a);
  EXPECT_EQ(affine.calcValue(Eigen::Vector2d(1, 1)), Eigen::Vector2d(8, 13));
  EXPECT_EQ(affine.calcJacobian(Eigen::Vector2d(9, 9)), a);
  EXPECT_THROW(fa::VectorField::makeAffine(Eigen::MatrixXd::Zero(2, 3), Eigen::Vector2d::Zero()),
               std::invalid_argument);
}

TEST(VectorField, FieldsWithErrorReportTheirError) {
  const fa::VectorField field =
      fa::VectorField::fromFunctionWithError(2, [](const Eigen::VectorXd& x) {
        return fa::FieldValue{x, Eigen::Vector2d(1e-9, 2e-9)};
      });
  const fa::FieldValue v = field.calcValueWithError(Eigen::Vector2d(1, 2));
  EXPECT_EQ(v.error, Eigen::Vector2d(1e-9, 2e-9));
  const fa::VectorField no_error =
      fa::VectorField::fromFunctionWithError(2, [](const Eigen::VectorXd& x) {
        return fa::FieldValue{x, Eigen::VectorXd()};
      });
  EXPECT_EQ(no_error.calcValueWithError(Eigen::Vector2d(1, 2)).error, Eigen::Vector2d::Zero());
}

TEST(LinearCombination, ValuesErrorsAndHints) {
  auto calls = std::make_shared<int>(0);
  const fa::VectorField counted =
      fa::VectorField::fromFunctionWithError(
          3,
          [calls](const Eigen::VectorXd& x) {
            ++*calls;
            return fa::FieldValue{2 * x, Eigen::Vector3d::Constant(1e-10)};
          })
          .withScale(Eigen::Vector3d(1, 0.5, 1))
          .withQuadraticCoordinates({0, 1});
  const fa::VectorField cubic = fa::makeCubicTestField()
                                    .withScale(Eigen::Vector3d(0.2, 1, 1))
                                    .withQuadraticCoordinates({1, 2});
  const fa::VectorField sum = fa::makeLinearCombination({{1.5, counted}, {-2.0, cubic}});
  const Eigen::Vector3d x(0.3, -0.4, 0.5);
  const fa::FieldValue v = sum.calcValueWithError(x);
  EXPECT_LE((v.value - (3.0 * x - 2.0 * cubic.calcValue(x))).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_TRUE((v.error.array() >= 1.5e-10).all());
  EXPECT_TRUE((v.error.array() <= 1.5e-10 + 1e-14).all());
  EXPECT_EQ(sum.getScale(), Eigen::Vector3d(0.2, 0.5, 1));
  EXPECT_EQ(sum.getQuadraticCoordinates(), (std::vector<int>{1}));
  EXPECT_FALSE(sum.hasJacobian());  // one term has none

  // A zero coefficient drops the term: never evaluated, and it no longer restricts the hints.
  *calls = 0;
  const fa::VectorField dropped = fa::makeLinearCombination({{0.0, counted}, {1.0, cubic}});
  EXPECT_EQ(dropped.calcValue(x), cubic.calcValue(x));
  EXPECT_EQ(*calls, 0);
  EXPECT_TRUE(dropped.hasJacobian());
  EXPECT_EQ(dropped.getQuadraticCoordinates(), (std::vector<int>{1, 2}));

  // Affine terms combine exactly.
  const fa::VectorField affine =
      fa::makeLinearCombination({{2.0, fa::makeLinearField(Eigen::Matrix3d::Identity())},
                                 {1.0, fa::makeConstantField(Eigen::Vector3d(1, 2, 3))}});
  ASSERT_TRUE(affine.getAffineForm().has_value());
  EXPECT_EQ(affine.getAffineForm()->matrix, Eigen::Matrix3d(2 * Eigen::Matrix3d::Identity()));
  EXPECT_EQ(affine.getAffineForm()->offset, Eigen::Vector3d(1, 2, 3));

  EXPECT_THROW(fa::makeLinearCombination({}), std::invalid_argument);
  EXPECT_THROW(fa::makeLinearCombination(
                   {{1.0, cubic}, {1.0, fa::makeLinearField(Eigen::Matrix2d::Identity())}}),
               std::invalid_argument);
}

TEST(TimeVaryingVectorField, ValuesFrozenFieldsAndHints) {
  const fa::TimeVaryingVectorField field(
      2, [](const Eigen::VectorXd& x, double t) -> Eigen::VectorXd {
        return Eigen::Vector2d(std::cos(t) * x(0), std::sin(t) * x(1) * x(1));
      });
  const fa::TimeVaryingVectorField hinted =
      field.withScale(Eigen::Vector2d(1, 3)).withQuadraticCoordinates({1});
  const Eigen::Vector2d x(2, 3);
  EXPECT_EQ(field.calcValue(x, 0.0), Eigen::Vector2d(2, 0));
  const fa::VectorField frozen = hinted.makeFrozenField(0.5);
  EXPECT_EQ(frozen.calcValue(x), hinted.calcValue(x, 0.5));
  EXPECT_EQ(frozen.getScale(), Eigen::Vector2d(1, 3));
  EXPECT_EQ(frozen.getQuadraticCoordinates(), (std::vector<int>{1}));
  EXPECT_THROW(field.calcValue(Eigen::Vector3d::Zero(), 0.0), std::invalid_argument);

  const fa::TimeVaryingVectorField autonomous = fa::TimeVaryingVectorField::fromAutonomous(
      fa::makeCubicTestField().withQuadraticCoordinates({0}));
  EXPECT_EQ(autonomous.calcValue(Eigen::Vector3d(1, 2, 3), 7.0),
            fa::makeCubicTestField().calcValue(Eigen::Vector3d(1, 2, 3)));
  EXPECT_EQ(autonomous.getQuadraticCoordinates(), (std::vector<int>{0}));
  EXPECT_TRUE(fa::TimeVaryingVectorField().isEmpty());
}
