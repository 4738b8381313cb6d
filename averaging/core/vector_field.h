#pragma once
// Autonomous vector fields x -> V(x) in R^n: the drift Z, the control field Y, the biased drift
// Z_0 = Z + tau_0 Y of the control-affine system x-dot = Z(x) + Y(x) tau(t) (paper eq. 6), and
// everything built from them (Lie brackets, eqs. 10-11 and 17; averaged fields, eq. 18).
//
// A VectorField is a cheap handle (a shared pointer) around a callable, so wrapping an expensive
// black box (one Simbody realize per call) costs nothing to copy; brackets capture their
// operands by handle. Besides the callable a field carries hints that the numerical
// derivatives use:
//   - scale (dimension n, all > 0, default ones): the size of a change in x_i that matters.
//     Finite-difference steps are relative to it (h_i = step * scale_i), so a state with metres,
//     radians and m/s of very different sizes is differentiated with sensible steps.
//   - quadratic coordinates: a set S of coordinates along which the field is EXACTLY a
//     polynomial of total degree <= 2 (jointly in the coordinates of S, the others held fixed).
//     Mechanical fields x = [q; u] are quadratic in the velocities u (Coriolis terms,
//     quasi-steady aerodynamics on one stroke branch): a central difference along any direction
//     inside S is then exact up to rounding for every step, so a large step is used.
//   - an analytic Jacobian (optional): DV(x) supplied by hand; derivatives use it instead of
//     differences (analytic test fields, linearized systems).
//   - an affine form (optional, only through makeAffine): V(x) = A x + c. Brackets of affine
//     fields are affine and computed exactly: [A x + a, B x + b] = (B A - A B) x + (B a - A b).
// Worked example, Kapitza's pendulum with theta from the upright position, x = [theta; v]:
//   VectorField z(2, [](const Eigen::VectorXd& x) -> Eigen::VectorXd {
//     return Eigen::Vector2d(x(1), g / l * std::sin(x(0)));
//   });
//   z = z.withQuadraticCoordinates({1}).withScale(Eigen::Vector2d(1.0, v_ref));
// (z is linear, hence quadratic, in v; steps in v are relative to v_ref.)
// A field may also report a bound of the absolute error of its own values (numerical fields do:
// a Lie bracket evaluated by finite differences); derivatives of it use that as their noise floor.
#include <Eigen/Dense>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

namespace flapbody::averaging {

/// One evaluation of a field at x: the value V(x) (dimension n) and a componentwise bound of
/// its absolute error (dimension n; zeros for a field exact up to rounding).
struct FieldValue {
  Eigen::VectorXd value;
  Eigen::VectorXd error;
};

/// V(x) = matrix x + offset (matrix n x n, offset dimension n).
struct AffineForm {
  Eigen::MatrixXd matrix;
  Eigen::VectorXd offset;
};

class VectorField {
 public:
  /// x (dimension n) -> V(x) (dimension n).
  using Function = std::function<Eigen::VectorXd(const Eigen::VectorXd& x)>;
  /// x (dimension n) -> V(x) and its error bound (both dimension n).
  using FunctionWithError = std::function<FieldValue(const Eigen::VectorXd& x)>;
  /// x (dimension n) -> DV(x) (n x n).
  using JacobianFunction = std::function<Eigen::MatrixXd(const Eigen::VectorXd& x)>;

  /// An empty field (dimension 0); isEmpty() is true. Only for default-constructed members.
  VectorField() = default;
  /// A field exact up to rounding. dimension >= 1.
  VectorField(int dimension, Function function);
  /// A field whose values carry their own error bound (numerical fields).
  static VectorField fromFunctionWithError(int dimension, FunctionWithError function);
  /// V(x) = matrix x + offset, with its exact Jacobian and affine form.
  static VectorField makeAffine(Eigen::MatrixXd matrix, Eigen::VectorXd offset);

  bool isEmpty() const { return data_ == nullptr; }
  int getDimension() const;

  /// V(x). x: dimension n. Throws std::invalid_argument on a dimension mismatch.
  Eigen::VectorXd calcValue(const Eigen::VectorXd& x) const;
  /// V(x) and its error bound. x: dimension n.
  FieldValue calcValueWithError(const Eigen::VectorXd& x) const;

  /// Per-coordinate scale, dimension n.
  const Eigen::VectorXd& getScale() const;
  /// A copy with a new scale (dimension n, every entry > 0 and finite).
  VectorField withScale(const Eigen::VectorXd& scale) const;

  /// True when coordinate i belongs to the declared quadratic set S.
  bool isQuadraticAlong(int i) const;
  bool hasQuadraticCoordinates() const;
  /// The indices of S, ascending.
  std::vector<int> getQuadraticCoordinates() const;
  /// A copy declaring S = indices (each in [0, n)); replaces any earlier declaration.
  VectorField withQuadraticCoordinates(const std::vector<int>& indices) const;

  bool hasJacobian() const;
  /// The analytic Jacobian DV(x), n x n. Throws std::logic_error when there is none.
  Eigen::MatrixXd calcJacobian(const Eigen::VectorXd& x) const;
  /// A copy with an analytic Jacobian (the caller guarantees it is DV).
  VectorField withJacobian(JacobianFunction jacobian) const;

  /// The affine form when the field was made by makeAffine (or a bracket/sum of such fields).
  const std::optional<AffineForm>& getAffineForm() const;

 private:
  struct Data;
  explicit VectorField(std::shared_ptr<const Data> data) : data_(std::move(data)) {}
  const Data& getData() const;
  std::shared_ptr<const Data> data_;
};

/// Elementwise minimum of the scales of two fields of the same dimension: the scale given to a
/// field built from both (a bracket, a sum), so that steps stay safe for either operand.
Eigen::VectorXd calcCombinedScale(const VectorField& a, const VectorField& b);

}  // namespace flapbody::averaging
