#include "averaging/core/series_averaging.h"

#include <cmath>
#include <stdexcept>

#include "averaging/core/linear_combination.h"

namespace flapbody::averaging {

namespace {

VectorEstimate toEstimate(const FieldValue& v) {
  VectorEstimate out;
  out.value = v.value;
  out.error = v.error;
  out.field_evaluations = 1;
  return out;
}

VectorField declareQuadratic(const VectorField& field, const std::vector<int>& indices) {
  if (indices.empty() || field.getAffineForm()) return field;
  return field.withQuadraticCoordinates(indices);
}

}  // namespace

VectorField makeBiasedDrift(const VectorField& drift, const VectorField& control, double bias) {
  return makeLinearCombination({{1.0, drift}, {bias, control}});
}

FirstOrderSeriesFields makeFirstOrderSeriesFields(const VectorField& drift,
                                                  const VectorField& control,
                                                  const PeriodicInput& input,
                                                  const SeriesOptions& options) {
  if (drift.getDimension() != control.getDimension()) {
    throw std::invalid_argument("makeFirstOrderSeriesFields: Z and Y differ in dimension");
  }
  FirstOrderSeriesFields f;
  f.biased_drift = makeBiasedDrift(drift, control, input.getMean());
  f.control = control;
  f.single_bracket = declareQuadratic(makeLieBracketField(control, f.biased_drift, options.bracket),
                                      options.bracket_quadratic_coordinates);
  f.double_bracket =
      declareQuadratic(makeLieBracketField(control, f.single_bracket, options.bracket),
                       options.bracket_quadratic_coordinates);
  f.mean_primitive = input.getMeanOfPrimitive();
  f.mean_half_square_primitive = input.getMeanHalfSquareOfPrimitive();
  f.average = makeLinearCombination({{1.0, f.biased_drift},
                                     {f.mean_primitive, f.single_bracket},
                                     {f.mean_half_square_primitive, f.double_bracket}});
  return f;
}

FirstOrderSeriesTerms calcFirstOrderSeriesTerms(const FirstOrderSeriesFields& fields,
                                                const Eigen::VectorXd& x) {
  FirstOrderSeriesTerms t;
  t.biased_drift = toEstimate(fields.biased_drift.calcValueWithError(x));
  t.single_bracket = toEstimate(fields.single_bracket.calcValueWithError(x));
  t.double_bracket = toEstimate(fields.double_bracket.calcValueWithError(x));
  t.mean_primitive = fields.mean_primitive;
  t.mean_half_square_primitive = fields.mean_half_square_primitive;
  const double c1 = t.mean_primitive;
  const double c2 = t.mean_half_square_primitive;
  t.average.value =
      t.biased_drift.value + c1 * t.single_bracket.value + c2 * t.double_bracket.value;
  t.average.error = t.biased_drift.error + std::abs(c1) * t.single_bracket.error +
                    std::abs(c2) * t.double_bracket.error;
  t.average.field_evaluations = 3;
  return t;
}

TimeVaryingVectorField makeTruncatedPullbackField(const FirstOrderSeriesFields& fields,
                                                  const PeriodicInput& input) {
  const int n = fields.biased_drift.getDimension();
  return TimeVaryingVectorField::fromFunctionWithError(
             n,
             [fields, input](const Eigen::VectorXd& x, double t) {
               const double s = input.calcZeroMeanPrimitive(t);
               const FieldValue z0 = fields.biased_drift.calcValueWithError(x);
               const FieldValue yz = fields.single_bracket.calcValueWithError(x);
               const FieldValue yyz = fields.double_bracket.calcValueWithError(x);
               return FieldValue{z0.value + s * yz.value + 0.5 * s * s * yyz.value,
                                 z0.error + std::abs(s) * yz.error + 0.5 * s * s * yyz.error};
             })
      .withScale(fields.average.getScale())
      .withQuadraticCoordinates(fields.average.getQuadraticCoordinates());
}

}  // namespace flapbody::averaging
