#pragma once
// Vector fields with hand-derived Jacobians, for testing the numerical derivatives and Lie
// brackets against known answers (docs/theory/AVERAGING.md §3.2), and linear fields for the
// Magnus-expansion check of the averaging series (x' = A(t) x). Every field here carries its
// exact Jacobian (VectorField::withJacobian) or affine form, so numerical results can be
// compared with exact ones: pass DerivativeOptions::use_analytic_jacobian = false to force the
// numerics on these fields.
//   Linear:      V(x) = A x,  DV = A,  [A x, B x] = (B A - A B) x.
//   Quadratic:   V_i(x) = c_i + (A x)_i + x^T Q_i x,  DV_ij = A_ij + ((Q_i + Q_i^T) x)_j;
//                declared quadratic in every coordinate (exact central differences).
//   Cubic test field on R^3 (makeCubicTestField):
//     V = [x1 x2 - x3^2,  x1^2 x3 + 2 x2,  x1 x2 x3 - x2^3 / 3]
//     DV = [[x2, x1, -2 x3], [2 x1 x3, 2, x1^2], [x2 x3, x1 x3 - x2^2, x1 x2]]
//   Trigonometric test field on R^3 (makeTrigonometricTestField):
//     V = [sin x2 cos x3,  cos(x1 + 2 x3),  sin(x1 x2) + cos x3]
//     DV = [[0, cos x2 cos x3, -sin x2 sin x3],
//           [-sin(x1 + 2 x3), 0, -2 sin(x1 + 2 x3)],
//           [x2 cos(x1 x2), x1 cos(x1 x2), -sin x3]]
#include <vector>

#include "averaging/core/vector_field.h"

namespace flapbody::averaging {

/// V(x) = A x. A: n x n.
VectorField makeLinearField(const Eigen::MatrixXd& a);
/// V(x) = A x + c. A: n x n, c: dimension n.
VectorField makeAffineField(const Eigen::MatrixXd& a, const Eigen::VectorXd& c);
/// V(x) = c. c: dimension n.
VectorField makeConstantField(const Eigen::VectorXd& c);
/// V_i(x) = c_i + (A x)_i + x^T Q_i x. c: dimension n, A: n x n, q: n matrices n x n.
VectorField makeQuadraticField(const Eigen::VectorXd& c, const Eigen::MatrixXd& a,
                               const std::vector<Eigen::MatrixXd>& q);
/// The cubic polynomial field on R^3 above, with its Jacobian.
VectorField makeCubicTestField();
/// The trigonometric field on R^3 above, with its Jacobian.
VectorField makeTrigonometricTestField();

}  // namespace flapbody::averaging
