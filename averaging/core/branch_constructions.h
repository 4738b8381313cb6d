#pragma once
// The series method's constructions at a switching point (docs/theory/AVERAGING.md
// §5.2), built from a SwitchedMechanicalSystem as VectorFields:
//
// Branch fields. Z_sigma(x) = f(x, sigma, tau = 0, Branch) and Y_sigma(x) = f(x, sigma, 1) -
// f(x, sigma, 0) with the branch sigma forced: smooth across the surfaces, and with the Branch
// speed model exactly quadratic in u (declared: every velocity index is a quadratic coordinate).
//
// `smoothed` with parameter n (the paper's construction), for Z and Y alike. One switch:
//   f = f_even + h(u_k) f_odd,  f_even/odd = (f_+ +- f_-)/2,  h(v) = (2/pi) atan(n v).
// Several switches (the generalization used here): the product of the per-switch
// interpolations,
//   f(x) = sum over the 2^m branches sigma of  prod_k w_k(sigma_k)  f_sigma(x),
//   w_k(+1) = (1 + h(u_k)) / 2,   w_k(-1) = (1 - h(u_k)) / 2,
// each switch with its own velocity u_k. It reduces to the one-switch formula for m = 1, the
// weights are positive and sum to 1, on a surface (u_k = 0) it is the mean of the two sides of
// that switch (the 2^m rule of the physical model), and away from every surface it tends to
// the branch field of the side x is on, with an error of order 1 / (n |u_k|). It is smooth but
// not quadratic in the switching velocities: only the other velocities are declared quadratic,
// and the scale of each switching velocity is lowered to at most 1/n so that finite-difference
// steps resolve h. Default n from the paper's rule (h reaches 0.99 within 1 % of the range
// [-ref, ref] around the origin): n = tan(0.99 pi/2) / (0.02 ref) (calcDefaultSmoothing).
// Expected (tested, not tuned away): the smoothed field is not quadratic in u, so the truncated
// series drops terms larger than those it keeps, and its entries grow with n.
//
// `one-sided` (no n): on each half-cycle the branch to whose side the flow of s(t) Y moves the
// switching velocities. With the switched flow of exact_pullback.h from x and its side sigma(t)
// (the final branch at s = s(t)),
//   Lambda_1^one-sided(x) = sum_sigma [ mu0_sigma Z0_sigma + mu1_sigma [Y_sigma, Z0_sigma]
//                                       + mu2_sigma [Y_sigma, [Y_sigma, Z0_sigma]] ](x),
//   mu_j,sigma(x) = (1/T) integral over {t : sigma(t) = sigma} of s(t)^j / j! dt,
// i.e. the series terms of each branch (the series terminates for a branch field quadratic in
// u with Y = [0; b(q)]) integrated over the sub-intervals where that branch applies; on a
// surface the weights are means over the start branches (exact_pullback.h). Note mu1 != 0 per
// branch even though <s> = 0: the single brackets contribute.
// This equals the exact pullback of the branch model (SpeedModel::Branch) where Y does not
// switch (b_+ = b_-). Where Y switches, the two differ in the velocity rows: the exact pullback
// carries the crossing terms d s*/dx of D phi_s (a factor b_+/b_- on the crossing half-cycle)
// that the branch series, evaluated at x with the branch field extended past the surface,
// does not (test_first_order shows the difference on a toy; the position rows agree).
#include <array>
#include <memory>
#include <vector>

#include "averaging/core/estimate.h"
#include "averaging/core/exact_pullback.h"
#include "averaging/core/periodic_input.h"
#include "averaging/core/series_averaging.h"
#include "averaging/core/switched_mechanical_system.h"
#include "averaging/core/vector_field.h"

namespace flapbody::averaging {

/// All 2^m branches (entries +1/-1), sigma = (+1, ..., +1) first.
std::vector<std::vector<int>> enumerateBranches(int switch_count);

/// The velocity indices nq .. nq + nu - 1 (as state indices).
std::vector<int> getVelocityIndices(const SwitchedMechanicalSystem& sys);
/// The velocity state indices that are not switching velocities.
std::vector<int> getNonSwitchingVelocityIndices(const SwitchedMechanicalSystem& sys);

/// Z_sigma as a field, scale sys.scale; quadratic in every velocity for SpeedModel::Branch.
VectorField makeBranchDriftField(const SwitchedMechanicalSystem& sys, const std::vector<int>& sigma,
                                 SpeedModel model = SpeedModel::Branch);
/// Y_sigma as a field (independent of u: every velocity declared quadratic).
VectorField makeBranchControlField(const SwitchedMechanicalSystem& sys,
                                   const std::vector<int>& sigma);
/// The physical model's Z (sign rule, means on the surfaces; calcDrift) as a field.
VectorField makeSwitchedDriftField(const SwitchedMechanicalSystem& sys,
                                   SpeedModel model = SpeedModel::Physical);
/// The physical model's Y (calcControl) as a field.
VectorField makeSwitchedControlField(const SwitchedMechanicalSystem& sys);

/// h(v) = (2/pi) atan(n v).
double calcSmoothedSign(double v, double n);
/// The paper's rule: n = tan(0.99 pi / 2) / (0.02 reference_rate) [s], reference_rate the
/// switching-velocity range phi-dot_ref = sqrt(2 g / k_L) [rad/s] (> 0).
double calcDefaultSmoothing(double reference_rate);
/// The weights prod_k w_k(sigma_k) of the 2^m branches (order of enumerateBranches) at x.
std::vector<double> calcSmoothingWeights(const SwitchedMechanicalSystem& sys,
                                         const Eigen::VectorXd& x, double n);

/// The smoothed drift sum_sigma prod_k w_k f_sigma (f = Z_sigma with the given speed model).
VectorField makeSmoothedDriftField(const SwitchedMechanicalSystem& sys, double n,
                                   SpeedModel model = SpeedModel::Branch);
/// The smoothed control field (Y_sigma smoothed the same way; depends on u_k through h).
VectorField makeSmoothedControlField(const SwitchedMechanicalSystem& sys, double n);

/// The series fields of the smoothed construction: makeFirstOrderSeriesFields of the smoothed
/// Z and Y with the non-switching velocities as quadratic coordinates of the brackets.
struct SmoothedSeriesFields {
  double n = 0;
  VectorField drift;    ///< smoothed Z (no bias)
  VectorField control;  ///< smoothed Y
  FirstOrderSeriesFields series;
};
SmoothedSeriesFields makeSmoothedSeriesFields(const SwitchedMechanicalSystem& sys,
                                              const PeriodicInput& input, double n,
                                              const SeriesOptions& options = {});

/// The exact pullback of the smoothed field (a smooth system without switches): only for
/// systems whose Y does not switch (b_+ == b_-; the smoothed Y would otherwise depend on u and
/// its flow would not be a shift in u): std::domain_error when the branch controls differ by
/// more than 1e-12 relative. The switching velocities become breakpoint velocities (the
/// quadrature splits where the flow passes the steep region of h).
MechanicalPullbackSystem makeSmoothedPullbackSystem(const SwitchedMechanicalSystem& sys, double n,
                                                    double bias,
                                                    SpeedModel model = SpeedModel::Branch);

/// The one-sided construction: per branch the series fields of (Z_sigma, Y_sigma) (Branch
/// speed model, quadratic in u), and the switched flow that tells which branch applies when.
struct OneSidedSeriesFields {
  std::vector<std::vector<int>> branches;      ///< all 2^m branches
  std::vector<FirstOrderSeriesFields> series;  ///< per branch
  MechanicalPullbackSystem flow_system;        ///< b per branch (for the sides)
  PeriodicInput input = PeriodicInput::makeCosine(0.0, 1.0);
  ExactPullbackOptions flow_options;  ///< tie tolerance, sampling of s(t)
  int weight_nodes = 24;              ///< Gauss nodes per piece for the mu integrals
  Eigen::VectorXd scale;
  std::vector<int> quadratic_coordinates;  ///< of the averaged field
  /// The brackets of each branch from the structure x = [q; u], Y = [0; b(q)], Z_0 = [N(q) u;
  /// a(q, u)] quadratic in u (see calcOneSidedSeriesTerms) instead of nested finite differences.
  bool structured_brackets = true;
  int nq = 0;
  /// D b(q) per branch and q (all nq columns, Richardson): shared by every x with that q (the
  /// trim moves only velocities and U; the u-columns of a Jacobian keep q). Filled lazily.
  struct ControlDerivativeCache;
  std::shared_ptr<ControlDerivativeCache> control_derivatives;
  /// A new, empty cache (to share between fields of one system, see FirstOrderOptions).
  /// full_at empty: the full D b at every q (cached). Otherwise only at these q (each reused by
  /// many x: a trim's q, the operating point of a Jacobian); at any other q D b is taken along
  /// the two directions needed only (two tableaus instead of nq, not cached): a Jacobian's
  /// q-columns visit every q once.
  static std::shared_ptr<ControlDerivativeCache> makeControlDerivativeCache(
      const std::vector<Eigen::VectorXd>& full_at = {});
  LieBracketOptions bracket;  ///< steps of the brackets (and of D b in the structured form)
};
OneSidedSeriesFields makeOneSidedSeriesFields(const SwitchedMechanicalSystem& sys,
                                              const PeriodicInput& input,
                                              const SeriesOptions& options = {},
                                              const ExactPullbackOptions& flow_options = {});

/// mu_j,sigma(x) for j = 0, 1, 2 (s^0, s^1, s^2 / 2) per branch (order of fields.branches).
std::vector<std::array<double, 3>> calcOneSidedWeights(const OneSidedSeriesFields& fields,
                                                       const Eigen::VectorXd& x);

/// The terms of a first-order series average at x: Lambda_1 = drift_term +
/// single_bracket_term + double_bracket_term (each already multiplied by its coefficient).
struct SeriesAverageTerms {
  VectorEstimate drift_term;           ///< Z_0 (smoothed) or sum mu0 Z0_sigma (one-sided)
  VectorEstimate single_bracket_term;  ///< <s> [Y, Z_0] or sum mu1 [Y_sigma, Z0_sigma]
  VectorEstimate double_bracket_term;  ///< <s^2/2> [Y,[Y,Z_0]] or sum mu2 [...]
  VectorEstimate average;              ///< their sum
};
/// One-sided terms at x. With fields.structured_brackets (the default) each branch's brackets
/// come from the mechanical structure (docs/theory/AVERAGING.md §3.2: along u every branch field
/// is exactly quadratic), with d1 = D_u Z_0 b and d2 = D_u^2 Z_0 (b, b) taken exactly by a
/// central first and second difference along [0; b] with a large step (checked against the
/// half step), and D b (a q-derivative) by the Richardson tableau along two directions only:
///   [Y, Z_0]      = d1 - [0; D b (N u)],        N u = the q rows of Z_0,
///   [Y, [Y, Z_0]] = d2 - 2 [0; D b (N b)],      N b = the q rows of d1,
/// the same fields as the nested brackets of the generic form, at about 1/6 of its cost.
SeriesAverageTerms calcOneSidedSeriesTerms(const OneSidedSeriesFields& fields,
                                           const Eigen::VectorXd& x);
SeriesAverageTerms calcSmoothedSeriesTerms(const SmoothedSeriesFields& fields,
                                           const Eigen::VectorXd& x);

/// x -> Lambda_1^one-sided(x), values with error estimates (for calcJacobian). Quadratic in the
/// non-switching velocities.
VectorField makeOneSidedAverageField(const OneSidedSeriesFields& fields);

}  // namespace flapbody::averaging
