#pragma once
// Trim: the averaged equilibrium (paper Section IV.A, eq. 19; docs/theory/AVERAGING.md
// §7 and §5.3).
//
// What is solved. Lambda(x; P) is an averaged field (Lambda_1, Lambda_1 + Lambda_2, ...) of the
// state x = [q; u] (dimension n = nq + nu) that depends on named input parameters P (dimension
// np: the per-wing amplitude U by default; a bias torque, alpha_m, ... if the caller names them).
// The positions q of the operating point are GIVEN (all zero by default: the paper's choice; any
// coordinate settable by the caller), except those the caller names in position_unknowns (a
// mean flap angle that a bias torque holds). The unknowns are
//   y = [u_S; P_S]:  the velocities u_S (all nu, or a caller-given subset S) and the parameters
//                    P_S (all np, or a subset),
// and trim solves the n equations Lambda(x*; P*) = 0 for them, in the least-squares sense:
//   min_y ||W Lambda(x(y); P(y))||_2^2,   W = diag(1 / residual_scale).
// Why the velocities are unknowns: wherever b = M^-1 B switches with the wing pitch (the exact
// plate's product of inertia couples the flap torque into heave and pitch), the cycle mean of
// s(t) b is not zero, the position rows of Lambda are not just q-dot = u, and zero net drift
// needs small non-zero mean velocities (about 2 mm/s of heave for the hawkmoth). Fixing u = 0
// and solving for U alone leaves those rows unbalanced; trim therefore solves for the velocities
// and the parameters together, with the positions fixed (docs/theory/AVERAGING.md §7.1).
//
// Method. Gauss-Newton with a backtracking (Armijo) line search on the merit
// phi = ||r_s||_2^2, r_s = W Lambda. Each iteration:
//  1. J = d Lambda / d y by the core's numerical derivatives: one Ridders-Richardson tableau
//     (richardson_derivative.h) per unknown, step h_j = initial_step * scale_j, with an error
//     estimate per entry (the field's own error bound is its noise floor). Cost: 6 to 16
//     evaluations of Lambda per unknown and iteration (fewer rows: TrimOptions::richardson).
//     With TrimJacobianUpdate::Broyden only the first iteration (and any refresh) does this; the
//     others update J by Broyden's rank-one formula from the step they took.
//  2. The scaled step dz = -J_s^+ r_s, J_s = W J D (D = diag(unknown scales)), by the SVD
//     (Eigen::JacobiSVD, least-norm pseudo-inverse) with a relative rank tolerance: singular values
//     below rank_tolerance * sigma_max are treated as zero. So the step is least-squares when the
//     system is over-determined (more equations than unknowns), least-norm when it is
//     under-determined or has neutral directions (a parameter that does not enter, two
//     parameters that act alike), and Newton's step when J is square and regular.
//     dy = D dz, optionally shortened to max_step in the scaled max-norm.
//  3. Backtracking: alpha = 1, 1/2, ... until phi(y + alpha dy) <= phi(y) + c alpha phi'(0),
//     phi'(0) = 2 r_s^T J_s dz (<= 0; = -2 ||projection of r_s on range(J_s)||^2).
// Convergence: every component |Lambda_i| <= residual_tolerance * residual_scale_i +
// error_factor * e_i (e_i the field's own error bound of Lambda_i, zero for an exact field).
// Stops without convergence when: max_iterations is reached; the line search fails; the
// scaled step falls below step_tolerance; or the gradient J_s^T r_s vanishes relative to
// ||J_s|| ||r_s|| (a stationary point of the merit with a non-zero residual: no solution
// nearby, e.g. a lift k U^2 + g that can never balance weight). converged is then false and
// stop_reason says which; solveTrimOrThrow turns that into a TrimError with the last residual.
//
// Scaling. Every quantity has a scale: state_scale (the unknown velocities' steps and the step
// norm), parameter_scale (a torque amplitude of 1e-3 N m gets scale 1e-3), residual_scale (the
// size of a component of Lambda that matters: g for a vertical acceleration, say). Defaults:
// state and residual scales 1, parameter scale |P0_i| (1 where P0_i = 0).
// Worked example (tests/averaging/test_trim.cpp): one DOF, x = [q; u], P = [U]:
//   Lambda(x; U) = [u - a U^2;  k U^2 - g - d u]
// is zero at U*^2 = g / (k - d a), u* = a U*^2: a non-zero trim velocity.
//   TrimProblem p;
//   p.function = [](const Eigen::VectorXd& x, const Eigen::VectorXd& P) -> Eigen::VectorXd {...};
//   p.position_count = 1; p.velocity_count = 1;
//   p.operating_point = Eigen::Vector2d(0, 0);   // q fixed, u initial guess
//   p.parameters = Eigen::VectorXd::Constant(1, 1.0);   // U initial guess
//   p.parameter_names = {"U"};
//   const TrimResult r = solveTrimOrThrow(p);    // r.state, r.parameters, r.residual, ...
#include <Eigen/Dense>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "averaging/core/richardson_derivative.h"
#include "averaging/core/vector_field.h"

namespace flapbody::averaging {

/// Lambda(x; P): x dimension n, P dimension np -> R^n.
using ParametricFunction =
    std::function<Eigen::VectorXd(const Eigen::VectorXd& x, const Eigen::VectorXd& parameters)>;
/// Lambda(x; P) with a componentwise bound of its absolute error (numerical fields).
using ParametricFunctionWithError =
    std::function<FieldValue(const Eigen::VectorXd& x, const Eigen::VectorXd& parameters)>;

struct TrimProblem {
  /// The field. Set exactly one of function and function_with_error.
  ParametricFunction function;
  ParametricFunctionWithError function_with_error;
  int position_count = 0;  ///< nq
  int velocity_count = 0;  ///< nu (x = [q; u], n = nq + nu, Lambda of dimension n)
  /// x at the start: the positions (fixed) and the initial guess of the velocities. Dimension n.
  Eigen::VectorXd operating_point;
  /// P at the start: the initial guess of the unknown parameters, the fixed values of the
  /// others. Dimension np (may be 0 when only velocities are solved for).
  Eigen::VectorXd parameters;
  /// Indices into x of the unknown velocities (each in [nq, n)). Empty: all velocities.
  /// Set solve_velocities = false to keep every velocity fixed.
  std::vector<int> velocity_unknowns;
  bool solve_velocities = true;
  /// Indices into x of positions that are unknowns as well (each in [0, nq)): a mean flap
  /// angle that a bias torque holds, say. Empty: every position is given.
  std::vector<int> position_unknowns;
  /// Indices into P of the unknown parameters. Empty: all parameters.
  std::vector<int> parameter_unknowns;
  /// Scales (> 0). Empty: defaults (see the header comment).
  Eigen::VectorXd state_scale;      ///< dimension n
  Eigen::VectorXd parameter_scale;  ///< dimension np
  Eigen::VectorXd residual_scale;   ///< dimension n
  /// Names for messages (optional; empty: "x[i]", "P[j]").
  std::vector<std::string> coordinate_names;  ///< n names
  std::vector<std::string> parameter_names;   ///< np names
};

/// The tableau options trim uses by default: a Newton Jacobian needs ~1e-7, not 1e-13.
inline RichardsonOptions makeTrimRichardsonOptions() {
  RichardsonOptions r;
  r.relative_tolerance = 1e-7;
  r.max_levels = 8;
  r.min_levels = 3;
  return r;
}

/// How trim keeps its Jacobian between iterations.
///  Recompute: a fresh numerical Jacobian (one Richardson tableau per unknown) every iteration:
///             Gauss-Newton, quadratic convergence near the solution.
///  Broyden:   the numerical Jacobian J_s of the first iteration, then Broyden's rank-one
///             ("good") update after every accepted step dz (scaled) with the change df of the
///             scaled residual, J_s += (df - J_s dz) dz^T / (dz^T dz): no field evaluations
///             beyond the step's own, superlinear convergence. A fresh numerical Jacobian is
///             taken when a step reduces |r_s|_2 by less than broyden_refresh_ratio, or when the
///             updated one gives no descent, no acceptable step or a stationary point (so a
///             failure is never reported from a secant Jacobian). For an expensive field (the
///             exact Lambda_1: about 170 system evaluations each, a tableau column 6-10 of them)
///             this replaces most Jacobians by one evaluation each.
enum class TrimJacobianUpdate { Recompute, Broyden };

struct TrimOptions {
  /// Converged when |Lambda_i| <= residual_tolerance * residual_scale_i + error_factor * e_i.
  double residual_tolerance = 1e-10;
  double error_factor = 1.0;
  int max_iterations = 50;
  /// Stop (not converged) when the accepted scaled step alpha |dz|_inf falls below this.
  double step_tolerance = 1e-14;
  /// Stop (not converged) when |J_s^T r_s|_2 <= stationarity_tolerance |J_s|_2 |r_s|_2.
  double stationarity_tolerance = 1e-12;
  /// Singular values of J_s below rank_tolerance * sigma_max count as zero (neutral directions).
  double rank_tolerance = 1e-10;
  /// Longest step in the scaled max-norm (|dy_j| / scale_j); larger Newton steps are shortened.
  double max_step = 1e6;
  /// Armijo constant c and the line search's step factor and minimum step.
  double armijo = 1e-4;
  double backtrack_factor = 0.5;
  double min_step_fraction = 1e-10;
  /// First Richardson step in units of each unknown's scale.
  double initial_step = 1e-2;
  /// Tableau options of the Jacobian.
  RichardsonOptions richardson = makeTrimRichardsonOptions();
  /// Recompute the Jacobian at the final point (for rank and singular values there).
  bool jacobian_at_solution = true;
  /// Jacobian between iterations (see TrimJacobianUpdate).
  TrimJacobianUpdate jacobian_update = TrimJacobianUpdate::Recompute;
  /// Broyden: a fresh numerical Jacobian when |r_s|_2 falls by less than this factor in a step.
  double broyden_refresh_ratio = 0.5;
};

struct TrimResult {
  Eigen::VectorXd state;            ///< x* (dimension n): given positions, solved velocities
  Eigen::VectorXd parameters;       ///< P* (dimension np)
  Eigen::VectorXd residual;         ///< Lambda(x*; P*) (dimension n, unscaled)
  Eigen::VectorXd residual_error;   ///< the field's own error bound of it (zeros when exact)
  Eigen::VectorXd scaled_residual;  ///< Lambda_i / residual_scale_i
  double residual_norm = 0;         ///< |scaled_residual|_inf (what the tolerance tests)
  double residual_norm2 = 0;        ///< |scaled_residual|_2 (the line search's merit, rooted)
  int iterations = 0;               ///< Newton iterations taken (steps accepted or tried)
  int jacobian_evaluations = 0;     ///< numerical Jacobians computed (= iterations with
                                    ///< Recompute; fewer with Broyden; + 1 at the solution)
  int field_evaluations = 0;        ///< calls of Lambda
  bool converged = false;
  /// "converged", or why not: "max_iterations", "line_search" (no acceptable step),
  /// "step" (step below step_tolerance), "stationary" (gradient of the merit vanishes: no
  /// solution nearby), "no_descent", "non_finite_initial_residual", "non_finite_jacobian".
  std::string stop_reason;
  /// residual_norm at the initial guess and after every iteration (iterations + 1 entries).
  std::vector<double> residual_history;
  /// The unknowns: indices into x (velocities), then indices into P, with names.
  std::vector<int> position_unknowns;
  std::vector<int> velocity_unknowns;
  std::vector<int> parameter_unknowns;
  std::vector<std::string> unknown_names;
  /// Names of the n components of x and of Lambda (from the problem, or "x[i]").
  std::vector<std::string> coordinate_names;
  /// The last numerical Jacobian d Lambda / d y (n x (velocities + parameters), unscaled; not
  /// a Broyden update), its error estimate, the singular values of the scaled Jacobian J_s and
  /// its numerical rank. A rank below the number of unknowns reports neutral directions (not
  /// all unknowns determined).
  Eigen::MatrixXd jacobian;
  Eigen::MatrixXd jacobian_error;
  Eigen::VectorXd singular_values;
  int rank = 0;
};

/// Non-convergence of trim: the message gives the stop reason, the iterations and the last
/// residual (scaled norm and each component with its name); result() holds everything.
class TrimError : public std::runtime_error {
 public:
  explicit TrimError(TrimResult result);
  const TrimResult& result() const { return result_; }

 private:
  TrimResult result_;
};

/// Solves the trim problem; never throws for non-convergence (see converged, stop_reason).
/// Throws std::invalid_argument for an inconsistent problem (dimensions, indices, scales).
TrimResult solveTrim(const TrimProblem& problem, const TrimOptions& options = {});

/// solveTrim, and throws TrimError when it did not converge.
TrimResult solveTrimOrThrow(const TrimProblem& problem, const TrimOptions& options = {});

/// A multi-line human-readable summary (unknowns with values, residual components, history).
std::string formatTrimResult(const TrimResult& result);

}  // namespace flapbody::averaging
