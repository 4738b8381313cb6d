#pragma once
// Linear combinations of vector fields, sum_k c_k V_k(x): the biased drift Z_0 = Z + tau_0 Y
// (docs/theory/AVERAGING.md §2.3: a bias tau_0 belongs to the drift) and the first-order average
// Lambda_1 = Z_0 + <s> [Y, Z_0] + <s^2/2> [Y, [Y, Z_0]] (eqs. 17-18).
// Values carry the error bound sum_k |c_k| e_k plus the rounding of the sum. Hints combine
// safely: scale = elementwise min of the terms' scales; quadratic coordinates = those shared by
// every term; an analytic Jacobian (sum c_k DV_k) when every term has one; an exact affine form
// when every term is affine. Terms with c_k == 0 are dropped (never evaluated), so a
// coefficient that is zero by construction (<s> = 0) costs nothing.
#include <utility>
#include <vector>

#include "averaging/core/vector_field.h"

namespace flapbody::averaging {

/// One term c * V of a linear combination.
struct FieldTerm {
  double coefficient = 1.0;
  VectorField field;
};

/// sum_k c_k V_k. All fields of one dimension n; at least one term (a single zero coefficient
/// gives the zero field of dimension n).
VectorField makeLinearCombination(const std::vector<FieldTerm>& terms);

}  // namespace flapbody::averaging
