#include "averaging/core/lie_bracket.h"

#include <limits>
#include <stdexcept>

namespace flapbody::averaging {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// [A x + a, B x + b] = (B A - A B) x + (B a - A b).
AffineForm calcAffineBracket(const AffineForm& f1, const AffineForm& f2) {
  return AffineForm{f2.matrix * f1.matrix - f1.matrix * f2.matrix,
                    f2.matrix * f1.offset - f1.matrix * f2.offset};
}

// Estimate of |DV(x)| e for a direction error e >= 0 (componentwise).
Eigen::VectorXd calcPropagatedError(const VectorField& field, const Eigen::VectorXd& x,
                                    const Eigen::VectorXd& e, const LieBracketOptions& o,
                                    int& evaluations) {
  const int n = field.getDimension();
  if (calcScaledNorm(e, field.getScale()) == 0) return Eigen::VectorXd::Zero(n);
  const DerivativeOptions& d = o.derivative;
  if (d.use_analytic_jacobian && field.getAffineForm()) {
    return field.getAffineForm()->matrix.cwiseAbs() * e.cwiseAbs();
  }
  if (d.use_analytic_jacobian && field.hasJacobian()) {
    return field.calcJacobian(x).cwiseAbs() * e.cwiseAbs();
  }
  // A rough probe: two tableau rows are enough for the size of DV e.
  DerivativeOptions probe = d;
  probe.richardson.max_levels = 2;
  probe.richardson.min_levels = 2;
  probe.check_quadratic = false;
  const VectorEstimate estimate = calcDirectionalDerivative(field, x, e.cwiseAbs(), probe);
  evaluations += estimate.field_evaluations;
  return 2.0 * (estimate.value.cwiseAbs() + estimate.error);
}

}  // namespace

VectorEstimate calcLieBracket(const VectorField& v1, const VectorField& v2,
                              const Eigen::VectorXd& x, const LieBracketOptions& o) {
  const int n = v1.getDimension();
  if (v2.getDimension() != n || x.size() != n) {
    throw std::invalid_argument("calcLieBracket: dimensions of V1, V2 and x differ");
  }
  if (o.derivative.use_analytic_jacobian && v1.getAffineForm() && v2.getAffineForm()) {
    const AffineForm form = calcAffineBracket(*v1.getAffineForm(), *v2.getAffineForm());
    VectorEstimate out;
    out.value = form.matrix * x + form.offset;
    out.error =
        (2 * n + 2) * kEps * (form.matrix.cwiseAbs() * x.cwiseAbs() + form.offset.cwiseAbs());
    return out;
  }
  const FieldValue a = v1.calcValueWithError(x);
  const FieldValue b = v2.calcValueWithError(x);
  const VectorEstimate d2_v1 = calcDirectionalDerivative(v2, x, a.value, o.derivative);
  const VectorEstimate d1_v2 = calcDirectionalDerivative(v1, x, b.value, o.derivative);

  VectorEstimate out;
  out.value = d2_v1.value - d1_v2.value;
  out.error =
      d2_v1.error + d1_v2.error + 2 * kEps * (d2_v1.value.cwiseAbs() + d1_v2.value.cwiseAbs());
  out.field_evaluations = 2 + d2_v1.field_evaluations + d1_v2.field_evaluations;
  out.low_order_entries = d2_v1.low_order_entries + d1_v2.low_order_entries;
  out.nonquadratic_entries = d2_v1.nonquadratic_entries + d1_v2.nonquadratic_entries;
  if (o.propagate_operand_error) {
    out.error += calcPropagatedError(v2, x, a.error, o, out.field_evaluations);
    out.error += calcPropagatedError(v1, x, b.error, o, out.field_evaluations);
  }
  return out;
}

VectorField makeLieBracketField(const VectorField& v1, const VectorField& v2,
                                const LieBracketOptions& o) {
  const Eigen::VectorXd scale = calcCombinedScale(v1, v2);
  if (o.derivative.use_analytic_jacobian && v1.getAffineForm() && v2.getAffineForm()) {
    AffineForm form = calcAffineBracket(*v1.getAffineForm(), *v2.getAffineForm());
    return VectorField::makeAffine(std::move(form.matrix), std::move(form.offset)).withScale(scale);
  }
  return VectorField::fromFunctionWithError(v1.getDimension(),
                                            [v1, v2, o](const Eigen::VectorXd& x) {
                                              const VectorEstimate e = calcLieBracket(v1, v2, x, o);
                                              return FieldValue{e.value, e.error};
                                            })
      .withScale(scale);
}

}  // namespace flapbody::averaging
