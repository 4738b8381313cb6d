#pragma once
// Second- and third-order averaging by the exact pullback (paper Section III.B, eq. 11, applied
// to the pullback of eq. 17 without truncating its series; docs/theory/AVERAGING.md
// §6.4: higher orders of the exact method need D F(., t) at hover, where F has a kink).
//
//   F(x, t) = (D phi_s(x))^-1 Z_0(phi_s(x)),   s = s(t),   G(x, t) = int_0^t F(x, r) dr,
//   Lambda_1 = (1/T) int F,   Lambda_2 = 1/(2T) int [G, F],
//   Lambda_3 = -(T/2) [Lambda_1, Lambda_2] + 1/(3T) int [G, [G, F]]   (corrected sign),
// phi_s the switched flow of Y (exact_pullback.h): u moves by s b(q, sigma), b switching branch
// where a flap rate crosses zero.
//
// The fields. F is built from the branch fields Z_sigma, Y_sigma (small-perturbation speed
// model, exactly quadratic in u, Y independent of u; branch_jet_model.h fits them in q). With
// the physical speed |v_p| the drift is not quadratic in u (its second u-derivative, 1/|v_p|
// at the flowed states, is unbounded at stroke reversal), so a bracket of it would rest on
// nested finite differences; the branch fields are the model's own exact structure, and at
// first order their exact pullback agrees with the physical one to a few percent (docs/
// AVERAGING_HIGHER_ORDER.md gives the figures).
//
// How F(., t) is differentiated: as a Taylor jet in x (taylor_jet.h), composed exactly along
// the switched flow at a fixed crossing sequence (the one-sided choice, docs/theory/AVERAGING.md
// §6.4):
//   s_j(x) = -(u_k + sum_(i<j) s_i (b^i_k - b^(i+1)_k)) / b^j_k        (jet division),
//   U(x)   = u + s b^J + sum_j s_j (b^j - b^(j+1)),                      (0-based segments)
//   Z_0(q, U) = c(q) + L(q) (U - U*) + (U - U*)^T H(q) (U - U*) / 2     (exact: quadratic in u),
//   F = [Z_0,q; (dU/du)^-1 (Z_0,u - dU/dq Z_0,q)]                         (jet matrix inverse).
// No finite difference is nested anywhere. The crossing instants s_j depend on x (the g_j terms
// of exact_pullback.h are in the jets); brackets at a fixed t act on x with that crossing
// sequence frozen, G is integrated on the same frozen pieces ("differentiation under the
// integral" without boundary terms, like the side-frozen brackets of the one-sided series).
//
// The Jacobian A_k = D Lambda_k. Along every direction in which no crossing instant moves (at
// hover, where the switching velocities are exactly 0, all positions and the non-switching
// velocities: the crossings sit at s = 0 whatever q is) the jets' linear coefficients are the
// derivative exactly. Along a switching velocity on its surface the pieces of [0, T] move with x
// (the boundary terms), and the averaged field jumps across the surface (F picks up the branch
// jump of Z_0 on the crossing half-cycles): those columns are the mean of the one-sided
// derivatives (the convention on the surface), each by one-sided differences of the VALUES
// Lambda_k(x + t e) with Richardson extrapolation (one_sided_derivative.h), the values
// themselves from jets. Off the surfaces (a flap rate nonzero, e.g. the periodic orbit's t = 0
// state) the crossing instants s* = -u_k / b_k(q) move smoothly with q and u_k: those columns are
// central Richardson differences of the values, the branch fits re-expanded at the moved
// positions (BranchJetModel::makeQuadraticJets at q, inside the fitted box).
// Quadrature. F depends on t only through s(t) and is smooth between the instants where s(t)
// reaches a crossing level (calcPrimitiveBreakpoints); each smooth piece is split into
// `subdivisions` parts with `nodes` Gauss-Legendre nodes each, G at the nodes from the
// interpolatory integration matrix of the same nodes (exact for polynomials of degree nodes - 1)
// plus G at the part's start. The coarse rule on every other node (its own matrix) gives the
// quadrature error estimate |fine - coarse|.
// On a switching surface every start branch (exact_pullback.h) is averaged with equal weight
// (the mean of the one-sided limits); simultaneous crossings (both wings at once) are averaged
// over their orders in F at each t, as at first order.
// Errors: quadrature (above) + safety_factor |fit - check fit| (the branch fields fitted to
// degree fit_degree and check_degree) + the one-sided differences' estimates.
// Cost (hawkmoth, 2 wings): 4 branch fits (about 5300 system evaluations each; a series analysis
// of the same point fits its own), then jet algebra only: at x* 4 start branches x pieces x
// nodes pullback jets of degree order + 1, twice (check fit), plus 2 switching velocities x
// 2 sides x (levels + 1 + 4) value evaluations of degree order. Measured (docs/PERFORMANCE.md):
// about 1 s CPU at second order and 4.4 s at third, first-order trim and fits included.
#include <map>
#include <tuple>
#include <vector>

#include "averaging/core/branch_jet_model.h"
#include "averaging/core/estimate.h"
#include "averaging/core/exact_pullback.h"
#include "averaging/core/higher_order_series.h"
#include "averaging/core/one_sided_derivative.h"
#include "averaging/core/periodic_input.h"
#include "averaging/core/switched_mechanical_system.h"
#include "averaging/core/taylor_jet.h"

namespace flapbody::averaging {

struct ExactHigherOrderOptions {
  BranchJetModelOptions fit;
  /// Gauss-Legendre nodes per part of a smooth piece (even, >= 4; the coarse rule uses half).
  int nodes = 16;
  /// Equal parts per smooth piece of [0, T].
  int subdivisions = 1;
  /// Tie tolerance and sampling of s(t) (the switched flow's options).
  ExactPullbackOptions flow;
  double safety_factor = 2.0;
  /// First step of the one-sided differences along a switching velocity, in units of its scale.
  double derivative_step = 0.02;
  /// The one-sided differences (levels + 1 value evaluations per side, main fit; the check fit's
  /// share from two more per side).
  OneSidedDerivativeOptions derivative{4};
};

class ExactHigherOrderAveraging {
 public:
  /// Fits the branch fields at x_fit's positions (lazily, per branch the flows visit). Every x
  /// given later must have those positions.
  ExactHigherOrderAveraging(const SwitchedMechanicalSystem& sys, const Eigen::VectorXd& x_fit,
                            const ExactHigherOrderOptions& options = {});

  /// (Lambda_1 + .. + Lambda_order)(x) (dimension n) for the input; with_error: the error
  /// estimate (quadrature and check fit; otherwise error = 0).
  FieldValue calcValue(const Eigen::VectorXd& x, const PeriodicInput& input, int order,
                       bool with_error = true);
  /// Every Lambda_k, its Jacobian, the terms (Lambda_1, Lambda_2, the two parts of Lambda_3) and
  /// the Magnus figure at x.
  HigherOrderAnalysis analyze(const Eigen::VectorXd& x, const PeriodicInput& input, int order);

  /// The pullback F(., t) at x as a jet of the given degree (getJetSpace), valid to degree
  /// degree - 1 (the flow's derivative costs one degree), for one start branch
  /// (SwitchedFlow::getStartBranches of x), mean over tied crossing orders.
  JetField calcPullbackJet(int degree, const Eigen::VectorXd& x, const PeriodicInput& input,
                           double t, const std::vector<int>& start_branch, bool check_fit = false);
  /// The jet space (n variables) of the given degree that every jet of this object uses.
  const JetSpace& getJetSpace(int degree);

  long getSystemEvaluations() const;
  double getQuadraticDeviation() const;
  double getFitResidual() const;
  /// Pullback jets computed so far (one per node, start branch and crossing order).
  long getPullbackEvaluations() const { return pullback_evaluations_; }

 private:
  struct Averages;
  struct Workspace;
  const BranchJetModel::QuadraticJets& getQuadraticJets(const std::vector<int>& sigma, int degree,
                                                        bool check_fit, const Eigen::VectorXd& q);
  MechanicalPullbackSystem makeFittedPullbackSystem();
  Workspace makeWorkspace(int degree, const Eigen::VectorXd& x, bool check_fit, double bias);
  JetField calcFlowJet(Workspace& w, const FlowEvaluation& flow, double s);
  Averages calcAverages(const Eigen::VectorXd& x, const PeriodicInput& input, int order, int degree,
                        bool check_fit, bool with_magnus, bool with_coarse);
  Eigen::VectorXd calcStackedValue(const Eigen::VectorXd& x, const PeriodicInput& input, int order,
                                   bool check_fit, Eigen::VectorXd* quadrature_error);

  SwitchedMechanicalSystem sys_;
  ExactHigherOrderOptions options_;
  BranchJetModelSet fits_;
  std::map<int, JetSpace> spaces_;
  std::map<std::tuple<std::vector<int>, int, bool>, BranchJetModel::QuadraticJets> quadratic_;
  std::map<std::tuple<std::vector<int>, int, bool>, BranchJetModel::QuadraticJets> moved_quadratic_;
  Eigen::VectorXd moved_q_;
  long pullback_evaluations_ = 0;
};

}  // namespace flapbody::averaging
