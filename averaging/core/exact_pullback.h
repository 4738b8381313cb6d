#pragma once
// First-order averaging after VOC by the exact pullback (docs/theory/AVERAGING.md
// §5.3; paper Sections III.C-D, eqs. 13-16):
//   Lambda_1^exact(x) = (1/T) integral_0^T F(x, t) dt,
//   F(x, t) = (D phi_s(x))^-1 Z_0(phi_s(x)),   s = s(t),
// s(t) the zero-mean primitive of the zero-mean part of the input (periodic_input.h), Z_0 =
// Z + tau_0 Y (the bias belongs to the drift) and phi_s the flow of the autonomous field Y for
// "time" s. No derivative of a non-smooth function is taken: Z_0 is used as simulated.
//
// The flow. For a mechanical system x = [q; u], Y = [0; b(q, sigma)] moves only u, and b
// depends on the branch sigma (one sign per switching velocity u_k, sigma_k = sign(u_k)). The
// flow is integrated as a switched flow: piecewise linear in s,
//   u(s) = u + s b^0            until the first crossing s_1 where some u_k reaches 0,
// then with the branch flipped in entry k, and so on. With b^j = b(q, sigma^j) on the j-th
// segment and the crossings s_1..s_J (ordered along the flow, |s_j| <= |s|),
//   U = u + s b^J + sum_j s_j (b^(j-1) - b^j),
//   u_(k_j) + s_j b^(j-1)_(k_j) + sum_(i<j) s_i (b^(i-1)_(k_j) - b^i_(k_j)) = 0.
// Each switching velocity moves monotonically (b_k keeps its sign across branches; a sign
// change would make the flow slide on the surface: std::domain_error), so it crosses at most
// once and J <= m.
//
// D phi_s in closed form (no finite differences of a non-smooth map). Differentiating the two
// lines above at a fixed crossing sequence gives, with g_j = d s_j / dx (a row of length n),
//   g_j = -( e_(u_k) + s_j Db^(j-1)_k dq
//            + sum_(i<j) [ (b^(i-1)_k - b^i_k) g_i + s_i (Db^(i-1)_k - Db^i_k) dq ] ) / b^(j-1)_k,
//   D_x U = [s Db^J, I] + sum_j [ (b^(j-1) - b^j) g_j + [s_j (Db^(j-1) - Db^j), 0] ],
// D phi_s = [[I, 0], [dU/dq, dU/du]], and F = [Z0_q; (dU/du)^-1 (Z0_u - dU/dq Z0_q)]. The terms
// with g_j are the extra terms from d s_j / dx. Db = d b / dq is taken per branch by Richardson
// central differences of the branch control field (smooth in q on a fixed branch; error
// estimate propagated into F), only where its coefficient (s or s_j) is nonzero, once per x
// (q does not move along the flow, so b and Db are shared by every t). This is the derivative of
// the closed-form piecewise flow map at a fixed crossing sequence, i.e. the one-sided limit of
// D phi_s from the side the sequence belongs to; test_exact_pullback checks it against finite
// differences of the flow map.
//
// On the switching surfaces (u_k == 0 exactly) F is the mean of its one-sided limits: the mean
// over all 2^m start branches of the m switches sitting on their surfaces (a start branch
// labels the side the limit comes from; a flow leaving that side crosses at s_j = 0 with its
// derivative terms). Where two crossings coincide (|s_a - s_b| <= tie_tolerance |s|: both wings
// reversing at once), D phi_s depends on their order (the flow map has a corner there), and F
// is the mean over the orders. Z_0 at phi_s(x) is taken on the final branch of the flow (the
// side where phi_s(x) is).
//
// Quadrature in t. For every start branch the switched flow is run to the extremes of s(t);
// its crossing values s* give the instants where s(t) = s* (kinks of F), which, with the
// extrema of s (where the crossing instants of a level near max s merge) and 0, T, split
// [0, T] into smooth pieces. F depends on t only through s(t): where s is mirror-symmetric
// about an extremum t_e (s(t_e + t) = s(t_e - t): the cosine input), only [t_e, t_e + T/2] is
// integrated and doubled (use_mirror_symmetry). Each piece is integrated by the tanh-sinh
// (double-exponential) rule (PullbackQuadrature::TanhSinh, the default): its nodes cluster
// doubly exponentially at the ends of the piece, where F has its kinks and, with the physical
// speed model, steep regions (near a flap reversal the strip speed |v_p| is set by the small body
// velocities: at the hawkmoth's trim a feature of width 5e-5 T next to each crossing instant).
// Levels k = 1, 2, ... halve the step and reuse every node. The error of level k is estimated
// per component from the differences d_k = |S_k - S_(k-1)|, d_(k-1), d_(k-2): where they fall
// fast (rho = max(d_k / d_(k-1), d_(k-1) / d_(k-2)) <= 0.1) by the geometric tail bound
// 2 d_k rho / (1 - rho), otherwise by d_k itself (the error of the coarser level); a piece is kept
// when that estimate meets its share of the tolerance, and past tanh_sinh_max_level it is bisected
// (max_depth). The older rule (PullbackQuadrature::GaussLegendre): G_N on the piece against G_N on
// its two halves, halves kept, bisection until the difference meets the tolerance, the difference
// as the estimate; it needs about 13 bisections for the hawkmoth's steep regions. Cost per x
// (tanh-sinh): pieces x 29-113 evaluations of Z_0 (51 at the hawkmoth's trim: level 3), plus 2
// branch-control evaluations per branch visited and, per final branch visited, nq Richardson
// derivatives of it (about 10-20 control evaluations each, shared by every x with the same q
// through control_cache).
//
// What the averaged state means (docs/theory/AVERAGING.md §4.3): x and the VOC variable z coincide
// at the zeros of s; report the flap excursion epsilon with every result; first-order averaging
// freezes every position at its mean. Where b differs between branches the mean of s(t) b over the
// cycle is not zero: the position rows of Lambda_1 are not just u. The exact pullback is then also
// discontinuous across the switching surface in the velocity rows (F picks up a factor
// b^+/b^- on the crossing half-cycle, see test_exact_pullback): its value there is the mean of
// the one-sided limits, and Jacobians across the surface see that jump (the Richardson error
// estimates show it).
#include <Eigen/Dense>
#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "averaging/core/estimate.h"
#include "averaging/core/numerical_derivative.h"
#include "averaging/core/periodic_input.h"
#include "averaging/core/switched_mechanical_system.h"
#include "averaging/core/time_varying_field.h"
#include "averaging/core/vector_field.h"

namespace flapbody::averaging {

/// The switched mechanical system as the exact pullback sees it: Y = [0; b(q, sigma)] and the
/// biased drift Z_0(x, sigma) on each branch.
struct MechanicalPullbackSystem {
  int nq = 0;
  int nu = 0;
  /// Switching velocities (indices into u): b and Z_0 change branch where u_k crosses 0.
  std::vector<int> switch_u;
  /// Velocities (indices into u) that do not switch any field but whose crossing of 0 along
  /// the flow marks a steep region of Z_0 (smoothed constructions): the quadrature splits there.
  std::vector<int> breakpoint_u;
  /// b(q, sigma), dimension nu: the velocity part of Y on branch sigma (x given whole; the
  /// velocities must not matter).
  std::function<Eigen::VectorXd(const Eigen::VectorXd& x, const std::vector<int>& sigma)>
      control_velocity;
  /// Z_0(x, sigma) = Z + tau_0 Y on branch sigma, dimension nq + nu.
  std::function<Eigen::VectorXd(const Eigen::VectorXd& x, const std::vector<int>& sigma)>
      biased_drift;
  /// Per-coordinate scales (nq + nu, > 0): steps of the Db derivatives.
  Eigen::VectorXd scale;
  /// Optional: b(q, sigma) and D b per branch and q (bitwise), shared by every SwitchedFlow of
  /// this system (b depends on q only, and q does not move along the flow): a trim moves only
  /// velocities and U, the velocity columns of a Jacobian keep q. makeControlCache() gives an
  /// empty one; copies of the system share it. Empty: nothing is cached across x.
  struct ControlCache;
  std::shared_ptr<ControlCache> control_cache;
  static std::shared_ptr<ControlCache> makeControlCache();

  int size() const { return nq + nu; }
};

/// The pullback system of a SwitchedMechanicalSystem: b from calcBranchControl, Z_0 =
/// f(x, sigma, tau = bias, model) (the dynamics is affine in tau: one evaluation per Z_0).
/// SpeedModel::Physical is the model as simulated; SpeedModel::Branch gives the exact pullback
/// of the branch (small-perturbation speed) model.
MechanicalPullbackSystem makePullbackSystem(const SwitchedMechanicalSystem& sys, SpeedModel model,
                                            double bias);

/// The rule on each smooth piece of [0, T] (see the file comment).
enum class PullbackQuadrature { TanhSinh, GaussLegendre };

struct ExactPullbackOptions {
  /// The rule on each piece. TanhSinh: levels tanh_sinh_min_level .. tanh_sinh_max_level, then
  /// bisection (max_depth). GaussLegendre: `nodes` per (sub)piece and bisection (max_depth).
  PullbackQuadrature quadrature = PullbackQuadrature::TanhSinh;
  /// Gauss-Legendre nodes per (sub)piece (PullbackQuadrature::GaussLegendre).
  int nodes = 8;
  /// Bisection depth limit of the adaptive quadrature (Gauss-Legendre, 0: G_N on the piece
  /// against its halves; tanh-sinh: halvings of a piece that has not converged at its last
  /// level).
  int max_depth = 8;
  /// Tanh-sinh levels (step 2^-k; cumulative nodes per piece 15, 29, 57, 113, 225, 449 at
  /// k = 1..6): the first level whose difference to the previous one is tested, and the last
  /// before a piece is bisected.
  int tanh_sinh_min_level = 2;
  int tanh_sinh_max_level = 6;
  /// Integrate half a period and double it where s(t) is mirror-symmetric about an extremum
  /// (exact: F depends on t only through s).
  bool use_mirror_symmetry = true;
  /// A piece [a, b] is accepted when, componentwise, |G(piece) - G(halves)| <= (b - a) / T *
  /// (absolute + relative <|F|>), <|F|> the period mean of |F|: the summed estimate then stays
  /// below absolute + relative <|F|> in the units of Lambda_1.
  double relative_tolerance = 1e-11;
  double absolute_tolerance = 0.0;
  /// Crossings closer than this times |s| count as simultaneous (mean over their orders).
  double tie_tolerance = 1e-12;
  /// Samples per period and harmonic used to bracket the extrema of s(t).
  int samples_per_harmonic = 64;
  /// Steps of the Richardson derivatives d b / dq.
  DerivativeOptions derivative;
};

/// Gauss-Legendre rule on [-1, 1].
struct GaussLegendreRule {
  Eigen::VectorXd nodes;
  Eigen::VectorXd weights;
};
/// The n-point rule (n >= 1), nodes ascending, exact for polynomials of degree 2n - 1.
GaussLegendreRule makeGaussLegendreRule(int n);

/// The sorted instants in [0, T] that split the quadrature for the given levels of s: 0, T,
/// the extrema of s(t) and every t with s(t) == level.
std::vector<double> calcPrimitiveBreakpoints(const PeriodicInput& input,
                                             const std::vector<double>& levels,
                                             int samples_per_harmonic = 64);
/// min and max of s(t) over a period.
std::pair<double, double> calcPrimitiveRange(const PeriodicInput& input,
                                             int samples_per_harmonic = 64);

/// One way of flowing from x for time s: the flowed state, its final branch, the crossings,
/// and (optionally) D phi_s with an error bound. weight: its share in the mean over start
/// branches (on surfaces) and crossing orders (ties).
struct FlowEvaluation {
  double weight = 1.0;
  std::vector<int> start_branch;
  std::vector<int> final_branch;
  Eigen::VectorXd state;           ///< phi_s(x)
  std::vector<double> crossing_s;  ///< s_1..s_J along the flow
  std::vector<int> crossing_k;     ///< which switch (index into switch_u) crossed
  Eigen::MatrixXd jacobian;        ///< D phi_s(x), n x n (empty without with_jacobian)
  Eigen::MatrixXd jacobian_error;  ///< entrywise bound from the Db errors
};

/// The switched flow of Y from one state x (q fixed), with b and Db cached per branch. Not
/// re-entrant (it calls the system's functions).
class SwitchedFlow {
 public:
  SwitchedFlow(MechanicalPullbackSystem sys, Eigen::VectorXd x, ExactPullbackOptions options);

  /// The start branches: sign(u_k) off the surfaces, both signs for the switches on them
  /// (each with weight 1 / their number).
  const std::vector<std::vector<int>>& getStartBranches() const { return start_branches_; }

  /// phi_s(x) from the given start branch; several entries (weights summing to 1) where
  /// crossings tie. Throws std::domain_error where b_k changes sign across a crossing.
  std::vector<FlowEvaluation> calcFlow(double s, const std::vector<int>& start_branch,
                                       bool with_jacobian);
  /// Every start branch, weights multiplied by 1 / (number of start branches).
  std::vector<FlowEvaluation> calcFlowAllStarts(double s, bool with_jacobian);

  /// The values s* in [s_min, s_max] at which some flow from x (any start branch) crosses a
  /// switching surface or a breakpoint velocity: the levels for calcPrimitiveBreakpoints.
  std::vector<double> calcCrossingLevels(double s_min, double s_max);

  /// b(q, sigma) (dimension nu), cached.
  const Eigen::VectorXd& getControlVelocity(const std::vector<int>& sigma);

  /// Calls of control_velocity made so far (values and derivatives).
  int getControlEvaluations() const { return control_evaluations_; }
  const Eigen::VectorXd& getState() const { return x_; }
  const MechanicalPullbackSystem& getSystem() const { return sys_; }

 private:
  struct Branch {
    Eigen::VectorXd b;
    bool has_derivative = false;
    Eigen::MatrixXd db;        // nu x nq
    Eigen::MatrixXd db_error;  // nu x nq
  };
  Branch& getBranch(const std::vector<int>& sigma, bool with_derivative);
  void addJacobian(FlowEvaluation& flow, double s);

  MechanicalPullbackSystem sys_;
  Eigen::VectorXd x_;
  ExactPullbackOptions options_;
  std::vector<std::vector<int>> start_branches_;
  std::map<std::vector<int>, Branch> branches_;
  int control_evaluations_ = 0;
};

/// F(x, t) at one point, and Z_0(phi_s(x)) (both dimension n), means over start branches and
/// crossing orders, with error bounds from the Db errors.
struct PullbackIntegrand {
  FieldValue pullback;     ///< F(x, t)
  FieldValue flown_drift;  ///< Z_0(phi_s(x)) on the final branch
  int drift_evaluations = 0;
};
PullbackIntegrand calcPullbackIntegrand(SwitchedFlow& flow, const PeriodicInput& input, double t);

struct ExactPullbackResult {
  VectorEstimate average;                ///< Lambda_1^exact(x) = (1/T) int F dt
  VectorEstimate mean_drift_along_flow;  ///< (1/T) int Z_0(phi_s(t)(x)) dt
  VectorEstimate pullback_correction;    ///< average - mean_drift_along_flow (the D phi^-1 part)
  std::vector<double> breakpoints;       ///< the instants splitting [0, T]
  int pieces = 0;                        ///< smooth pieces integrated (half a period's when
                                         ///< s is mirror-symmetric)
  int quadrature_nodes = 0;              ///< instants t at which F was evaluated
  int drift_evaluations = 0;             ///< calls of biased_drift
  int control_evaluations = 0;           ///< calls of control_velocity
  int unconverged_pieces = 0;            ///< (sub)pieces that hit max_depth before the tolerance
};

/// Lambda_1^exact(x) with an error estimate (quadrature + propagated Db errors).
ExactPullbackResult calcExactPullbackAverage(const MechanicalPullbackSystem& sys,
                                             const PeriodicInput& input, const Eigen::VectorXd& x,
                                             const ExactPullbackOptions& options = {});

/// The integrand F(x, t) as a time-varying field (for G = int F of the second-order average).
/// Keeps the b, Db of the last x it saw (one state at a time; not re-entrant).
TimeVaryingVectorField makeExactPullbackField(const MechanicalPullbackSystem& sys,
                                              const PeriodicInput& input,
                                              const ExactPullbackOptions& options = {});

/// x -> Lambda_1^exact(x), values with their error estimates, scale sys.scale (for Jacobians
/// by calcJacobian). No quadratic coordinates are declared.
VectorField makeExactAverageField(const MechanicalPullbackSystem& sys, const PeriodicInput& input,
                                  const ExactPullbackOptions& options = {});

}  // namespace flapbody::averaging
