#pragma once
// Second- and third-order averaging of a SwitchedMechanicalSystem by the series method (paper
// Section IV.B, eqs. 21-23; docs/theory/AVERAGING.md §6.4, §5.2): eq. 11 applied to the truncated
// pullback of the construction's fields,
//   F(x, t) = sum_a f_a(t) V_a(x),
//   smoothed(n):  V = (Z_0, [Y, Z_0], [Y, [Y, Z_0]]) of the atan-smoothed Z and Y, f = (1, s,
//   s^2/2)
//                 (the paper's eqs. 21-22 for the cosine input);
//   one-sided:    per branch sigma V_sigma = (Z0_sigma, [Y_sigma, Z0_sigma], [Y_sigma, [Y_sigma,
//                 Z0_sigma]]), f_sigma,j = chi_sigma(t) s^j / j!, chi_sigma = 1 while the flow of
//                 s(t) Y from x is on the side of branch sigma (branch_constructions.h; means over
//                 the start branches on a switching surface, as for Lambda_1).
// The coefficients come from higher_order_averaging.h (calcAveragingCoefficients), the brackets
// from jets of the branch fields (branch_jet_model.h): no nested finite differences anywhere.
// The one-sided coefficients depend on x through the instants where the flow crosses a switching
// surface: their derivative (a Richardson tableau of scalar integrals, along the switching
// velocities only, where they change) adds the term sum_a [V_a terms] x grad c to the Jacobian,
// as the weights mu(x) do at first order; at the switching surface it is the mean of the
// one-sided derivatives, like every quantity there.
// Brackets at a fixed t act on x with the branch side frozen: the one-sided derivatives of the
// branch fields (docs/theory/AVERAGING.md §6.4: at hover F has a kink, and the one-sided
// derivatives of the branch fields are used).
// Error estimates: every value and Jacobian is computed from the fit_degree and the
// check_degree fits of the branch fields; their difference (times safety_factor), plus the
// coefficient quadrature and the Richardson error of the coefficient derivatives, is reported.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "averaging/core/branch_constructions.h"
#include "averaging/core/branch_jet_model.h"
#include "averaging/core/estimate.h"
#include "averaging/core/exact_pullback.h"
#include "averaging/core/first_order_averaging.h"
#include "averaging/core/higher_order_averaging.h"
#include "averaging/core/periodic_input.h"
#include "averaging/core/switched_mechanical_system.h"

namespace flapbody::averaging {

struct HigherOrderSeriesOptions {
  SeriesConstruction construction = SeriesConstruction::OneSided;
  double smoothing = 0;  ///< n [s] of the smoothed construction (> 0)
  BranchJetModelOptions fit;
  CoefficientQuadrature quadrature;
  ExactPullbackOptions flow;  ///< tie tolerance and sampling of s(t) for the one-sided sides
  double safety_factor = 2.0;
};

/// One named contribution to the averaged field and its Jacobian at x.
struct HigherOrderTerm {
  std::string name;
  int order = 1;
  Eigen::VectorXd value;
  Eigen::MatrixXd jacobian;
};

struct HigherOrderAnalysis {
  int order = 1;
  /// lambda[k-1] = Lambda_k(x), k = 1..order, with errors.
  std::vector<VectorEstimate> lambda;
  /// jacobian[k-1] = D Lambda_k(x) (n x n), with errors.
  std::vector<MatrixEstimate> jacobian;
  /// Sum over k <= order of the above: the averaged field of that order and its A.
  VectorEstimate total;
  MatrixEstimate total_jacobian;
  std::vector<HigherOrderTerm> terms;
  /// int_0^T ||S^-1 D_x F(x, t) S||_2 dt, S = diag(scale) (< pi: Magnus convergence).
  double magnus_condition = 0;
  double coefficient_error = 0;            ///< relative quadrature error of the coefficients
  std::vector<std::vector<int>> branches;  ///< branch fields used (one-sided), or all (smoothed)
};

class HigherOrderSeriesAveraging {
 public:
  /// Fits the branch fields at x_fit's positions (lazily, per branch needed). Every x given
  /// later must have those positions.
  HigherOrderSeriesAveraging(const SwitchedMechanicalSystem& sys, const Eigen::VectorXd& x_fit,
                             const HigherOrderSeriesOptions& options);

  /// (Lambda_1 + .. + Lambda_order)(x) (jets of degree order + 1). For a trim. with_error: also
  /// the check fit, its difference (times safety_factor) as the error; otherwise error = 0.
  FieldValue calcValue(const Eigen::VectorXd& x, const PeriodicInput& input, int order,
                       bool with_error = true);
  /// Every Lambda_k, its Jacobian and the terms at x (jets of degree order + 2).
  HigherOrderAnalysis analyze(const Eigen::VectorXd& x, const PeriodicInput& input, int order);

  long getSystemEvaluations() const;
  /// Fit diagnostics over the branches fitted so far.
  double getQuadraticDeviation() const;
  double getFitResidual() const;

 private:
  struct Basis {
    std::vector<JetField> fields;
    std::vector<std::string> groups;
  };
  // Coefficients and the basis' branch list at x (one-sided: the sides of the flow).
  AveragingCoefficients calcCoefficients(const Eigen::VectorXd& x, const PeriodicInput& input,
                                         int order, std::vector<std::vector<int>>& branches);
  Basis makeBasis(const JetSpace& space, const Eigen::VectorXd& x, const PeriodicInput& input,
                  const std::vector<std::vector<int>>& branches, bool check_fit);

  SwitchedMechanicalSystem sys_;
  HigherOrderSeriesOptions options_;
  BranchJetModelSet fits_;
  long flow_evaluations_ = 0;
};

}  // namespace flapbody::averaging
