#pragma once
// The Lie bracket of two vector fields, in the paper's convention (Section III.B, eq. 11):
//   [V1, V2](x) = DV2(x) V1(x) - DV1(x) V2(x)        (V1, V2: R^n -> R^n).
// It is the first-order change of V2 pulled back along the flow of V1: with phi_s the flow of Y,
// (D phi_s)^-1 Z(phi_s) = Z + s [Y, Z] + (s^2/2) [Y, [Y, Z]] + ...  (eq. 17). For linear fields
// [A x, B x] = (B A - A B) x.
//
// calcLieBracket evaluates it at one point as two directional derivatives (numerical_derivative.h),
// never through full Jacobians: cost about two tableaus (2 x 10-20 field calls) or, along
// exactly-quadratic coordinates, 2 x 4 calls. makeLieBracketField returns the bracket as a
// VectorField whose values carry their error estimate, so brackets nest:
//   VectorField yz = makeLieBracketField(y, z);      // [Y, Z]
//   VectorField yyz = makeLieBracketField(y, yz);    // [Y, [Y, Z]]      (eq. 18)
//   VectorField zyz = makeLieBracketField(z, yz);    // [Z, [Y, Z]]      (eq. 21)
//   VectorField top = makeLieBracketField(yz, yyz);  // [[Y, Z], [Y, [Y, Z]]]  (eq. 21)
// Accuracy of nesting. A nested bracket differentiates values that are themselves finite
// differences; their noise is divided by the outer step at every level. Nested brackets of
// order 4-6 by plain (fixed-step) nested finite differences are noise: do not rely on them.
// Here every level is Richardson-extrapolated and carries its error into the next level's
// rounding floor, so on smooth, well-scaled fields even order 5-6 stays near 1e-11 relative
// (tests: [[Y,Z],[Y,[Y,Z]]] of Kapitza's pendulum and its Jacobian); on ill-conditioned or
// piecewise-smooth fields (Simbody near stroke reversal) the noise compounds: read the error
// estimates, which grow with it. Exact structure is always better: analytic Jacobians
// (VectorField::withJacobian), affine forms (brackets of affine fields are computed exactly),
// declared quadratic coordinates (exact central differences with large steps).
// Error estimate of a bracket value: the two derivative estimates, plus the propagation of the
// operands' own value errors e1, e2 through the derivatives (|DV2| e1 + |DV1| e2: exact with an
// analytic Jacobian, otherwise a cheap probe DV e, doubled), plus the rounding of the subtraction.
// Hints of the bracket field: scale = elementwise min of the operands' scales; no quadratic
// coordinates (degrees add under brackets; declare them yourself where the structure guarantees
// it: for x = [q; u], Y = [0; b(q)] and Z = [u; a(q, u)] with a quadratic in u, [Y, Z] is of
// degree 1 and [Y, [Y, Z]] of degree 0 in u, so both are quadratic in u).
#include "averaging/core/estimate.h"
#include "averaging/core/numerical_derivative.h"
#include "averaging/core/vector_field.h"

namespace flapbody::averaging {

struct LieBracketOptions {
  DerivativeOptions derivative;
  /// Add |DV2| e1 + |DV1| e2 for operands whose values carry errors e1, e2 (nested brackets).
  bool propagate_operand_error = true;
};

/// [V1, V2](x) = DV2(x) V1(x) - DV1(x) V2(x) with an error estimate. x: dimension n.
/// field_evaluations counts calls of V1 and V2.
VectorEstimate calcLieBracket(const VectorField& v1, const VectorField& v2,
                              const Eigen::VectorXd& x, const LieBracketOptions& options = {});

/// The field x -> [V1, V2](x), values with error estimates. Exact (affine) for affine operands.
VectorField makeLieBracketField(const VectorField& v1, const VectorField& v2,
                                const LieBracketOptions& options = {});

}  // namespace flapbody::averaging
