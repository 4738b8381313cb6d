#include "averaging/core/time_varying_field.h"

#include <stdexcept>
#include <utility>

namespace flapbody::averaging {

namespace {

VectorField makePrototype(int dimension) {
  return VectorField::fromFunctionWithError(dimension, [](const Eigen::VectorXd&) -> FieldValue {
    throw std::logic_error("TimeVaryingVectorField: prototype called");
  });
}

}  // namespace

TimeVaryingVectorField::TimeVaryingVectorField(int dimension, Function function) {
  if (!function) throw std::invalid_argument("TimeVaryingVectorField: empty function");
  prototype_ = makePrototype(dimension);
  function_ = [f = std::move(function)](const Eigen::VectorXd& x, double t) {
    FieldValue out;
    out.value = f(x, t);
    out.error = Eigen::VectorXd::Zero(out.value.size());
    return out;
  };
}

TimeVaryingVectorField TimeVaryingVectorField::fromFunctionWithError(int dimension,
                                                                     FunctionWithError function) {
  if (!function) throw std::invalid_argument("TimeVaryingVectorField: empty function");
  TimeVaryingVectorField out;
  out.prototype_ = makePrototype(dimension);
  out.function_ = std::move(function);
  return out;
}

TimeVaryingVectorField TimeVaryingVectorField::fromAutonomous(const VectorField& field) {
  TimeVaryingVectorField out = fromFunctionWithError(
      field.getDimension(),
      [field](const Eigen::VectorXd& x, double) { return field.calcValueWithError(x); });
  out.prototype_ = out.prototype_.withScale(field.getScale())
                       .withQuadraticCoordinates(field.getQuadraticCoordinates());
  return out;
}

Eigen::VectorXd TimeVaryingVectorField::calcValue(const Eigen::VectorXd& x, double t) const {
  return calcValueWithError(x, t).value;
}

FieldValue TimeVaryingVectorField::calcValueWithError(const Eigen::VectorXd& x, double t) const {
  if (isEmpty()) throw std::logic_error("TimeVaryingVectorField: use of an empty field");
  const int n = getDimension();
  if (x.size() != n)
    throw std::invalid_argument("TimeVaryingVectorField: argument x has wrong size");
  FieldValue out = function_(x, t);
  if (out.value.size() != n)
    throw std::invalid_argument("TimeVaryingVectorField: value has wrong size");
  if (out.error.size() == 0) out.error = Eigen::VectorXd::Zero(n);
  if (out.error.size() != n)
    throw std::invalid_argument("TimeVaryingVectorField: error has wrong size");
  return out;
}

TimeVaryingVectorField TimeVaryingVectorField::withScale(const Eigen::VectorXd& scale) const {
  TimeVaryingVectorField out = *this;
  out.prototype_ = prototype_.withScale(scale);
  return out;
}

TimeVaryingVectorField TimeVaryingVectorField::withQuadraticCoordinates(
    const std::vector<int>& indices) const {
  TimeVaryingVectorField out = *this;
  out.prototype_ = prototype_.withQuadraticCoordinates(indices);
  return out;
}

VectorField TimeVaryingVectorField::makeFrozenField(double t) const {
  if (isEmpty()) throw std::logic_error("TimeVaryingVectorField: use of an empty field");
  return VectorField::fromFunctionWithError(
             getDimension(), [f = function_, t](const Eigen::VectorXd& x) { return f(x, t); })
      .withScale(getScale())
      .withQuadraticCoordinates(getQuadraticCoordinates());
}

}  // namespace flapbody::averaging
