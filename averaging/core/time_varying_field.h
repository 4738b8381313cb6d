#pragma once
// Time-varying vector fields (x, t) -> V(x, t) in R^n: the pullback F(x, t) of eq. 17,
//   F(x, t) = Z_0(x) + s(t) [Y, Z_0](x) + (s(t)^2 / 2) [Y, [Y, Z_0]](x) + ...,
// and its running integral G(x, t) = integral_0^t F(x, sigma) d sigma of eq. 11, which the
// second- and third-order averages Lambda_2, Lambda_3 bracket against F.
// The same hints as VectorField (scale, quadratic coordinates; see vector_field.h) apply to
// the x-dependence at every fixed t. makeFrozenField(t) gives the autonomous field x -> V(x, t),
// so Lie brackets and derivatives of V at a fixed time use the autonomous machinery unchanged.
#include "averaging/core/vector_field.h"

namespace flapbody::averaging {

class TimeVaryingVectorField {
 public:
  /// (x: dimension n, t: time) -> V(x, t) (dimension n).
  using Function = std::function<Eigen::VectorXd(const Eigen::VectorXd& x, double t)>;
  /// (x, t) -> V(x, t) with a componentwise error bound (both dimension n).
  using FunctionWithError = std::function<FieldValue(const Eigen::VectorXd& x, double t)>;

  TimeVaryingVectorField() = default;
  TimeVaryingVectorField(int dimension, Function function);
  static TimeVaryingVectorField fromFunctionWithError(int dimension, FunctionWithError function);
  /// V(x, t) = field(x) for all t.
  static TimeVaryingVectorField fromAutonomous(const VectorField& field);

  bool isEmpty() const { return prototype_.isEmpty(); }
  int getDimension() const { return prototype_.getDimension(); }
  /// V(x, t); x: dimension n.
  Eigen::VectorXd calcValue(const Eigen::VectorXd& x, double t) const;
  FieldValue calcValueWithError(const Eigen::VectorXd& x, double t) const;

  const Eigen::VectorXd& getScale() const { return prototype_.getScale(); }
  TimeVaryingVectorField withScale(const Eigen::VectorXd& scale) const;
  std::vector<int> getQuadraticCoordinates() const { return prototype_.getQuadraticCoordinates(); }
  TimeVaryingVectorField withQuadraticCoordinates(const std::vector<int>& indices) const;

  /// The autonomous field x -> V(x, t) at the fixed time t, with the same hints.
  VectorField makeFrozenField(double t) const;

 private:
  FunctionWithError function_;
  // Holds dimension and hints; its own function is never called.
  VectorField prototype_;
};

}  // namespace flapbody::averaging
