#include "averaging/core/linear_combination.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace flapbody::averaging {

VectorField makeLinearCombination(const std::vector<FieldTerm>& terms) {
  if (terms.empty()) throw std::invalid_argument("makeLinearCombination: no terms");
  const int n = terms.front().field.getDimension();
  Eigen::VectorXd scale = terms.front().field.getScale();
  std::vector<FieldTerm> kept;
  for (const FieldTerm& term : terms) {
    if (term.field.getDimension() != n) {
      throw std::invalid_argument("makeLinearCombination: fields differ in dimension");
    }
    scale = scale.cwiseMin(term.field.getScale());
    if (term.coefficient != 0.0) kept.push_back(term);
  }
  if (kept.empty()) {
    return VectorField::makeAffine(Eigen::MatrixXd::Zero(n, n), Eigen::VectorXd::Zero(n))
        .withScale(scale);
  }

  bool all_affine = true;
  bool all_jacobian = true;
  for (const FieldTerm& term : kept) {
    all_affine = all_affine && term.field.getAffineForm().has_value();
    all_jacobian = all_jacobian && term.field.hasJacobian();
  }
  if (all_affine) {
    Eigen::MatrixXd matrix = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd offset = Eigen::VectorXd::Zero(n);
    for (const FieldTerm& term : kept) {
      matrix += term.coefficient * term.field.getAffineForm()->matrix;
      offset += term.coefficient * term.field.getAffineForm()->offset;
    }
    return VectorField::makeAffine(std::move(matrix), std::move(offset)).withScale(scale);
  }

  std::vector<int> quadratic;
  for (int i = 0; i < n; ++i) {
    bool shared = true;
    for (const FieldTerm& term : kept) shared = shared && term.field.isQuadraticAlong(i);
    if (shared) quadratic.push_back(i);
  }

  VectorField out = VectorField::fromFunctionWithError(
                        n,
                        [kept, n](const Eigen::VectorXd& x) {
                          FieldValue sum{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
                          Eigen::VectorXd magnitude = Eigen::VectorXd::Zero(n);
                          for (const FieldTerm& term : kept) {
                            const FieldValue v = term.field.calcValueWithError(x);
                            sum.value += term.coefficient * v.value;
                            sum.error += std::abs(term.coefficient) * v.error;
                            magnitude += std::abs(term.coefficient) * v.value.cwiseAbs();
                          }
                          sum.error += static_cast<double>(kept.size() + 1) *
                                       std::numeric_limits<double>::epsilon() * magnitude;
                          return sum;
                        })
                        .withScale(scale)
                        .withQuadraticCoordinates(quadratic);
  if (all_jacobian) {
    out = out.withJacobian([kept, n](const Eigen::VectorXd& x) {
      Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(n, n);
      for (const FieldTerm& term : kept) sum += term.coefficient * term.field.calcJacobian(x);
      return sum;
    });
  }
  return out;
}

}  // namespace flapbody::averaging
