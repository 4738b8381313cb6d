#pragma once
// Stability of the averaged system (paper eqs. 20, 23, 24; docs/theory/AVERAGING.md
// §8.1): A = D Lambda(x*) at the trim point, its eigenvalues and eigenvectors with
// error estimates and mode labels, a verdict that reports neutral modes separately, and the
// split of A into the contributions of the terms of Lambda (A = A_d + A_c for the series
// method, per-term contributions, "Lambda_terms", in general).
//
// Jacobian. A and A_error come from the core's calcJacobian (numerical_derivative.h): central
// differences with scaled steps and Richardson extrapolation, exact along declared quadratic
// coordinates, analytic where the field has a Jacobian. The field is any VectorField, i.e. any
// callable x -> Lambda(x) (with P bound to the trim values): how Lambda is computed (series,
// exact pullback, orders 1-3) does not matter here.
//
// Eigenvalues. Eigen::EigenSolver of A; eigenvalues complex, sorted by real part descending
// (ties: imaginary part descending, so +i before -i). The error estimate of each eigenvalue comes
// from linalg/eigenvalue_bounds.h: first-order perturbation theory for a simple eigenvalue with
// right eigenvector x and left eigenvector y (for any dA with |dA_ij| <= A_error_ij,
//   |d lambda| <= |y|^T A_error |x| / |y^H x|        (|.| entrywise),
// times error_safety_factor, plus the eigensolver's rounding n eps |A|_F kappa, kappa the
// condition number), and a sampled bound (perturbed copies of A) for a defective or clustered
// eigenvalue, where first-order theory fails (a Jordan block moves by O(|dA|^(1/m))). Each
// eigenvalue's left eigenvector is found on its own, so a cyclic coordinate's Jordan block at 0
// no longer makes every other eigenvalue's error infinite.
//
// Mode labels. Each eigenvector is scaled coordinatewise, w_i = v_i / label_scale_i (the size of
// a change of x_i that matters: metres and radians compare through it), normalized so that the
// largest |w_i| is 1 (participation = |w|), and labelled by the names of its dominant
// coordinates: the largest, and the next ones (up to max_label_names in all) whose participation
// is at least label_secondary_ratio. Labels are just the coordinate names joined with " + "
// ("w", "phi-dot + theta"): give the coordinates physical names ("heave (w)") to get physical
// labels.
//
// Neutral eigenvalues and verdict. An eigenvalue is neutral when |lambda| <= max(
// neutral_absolute_tolerance, neutral_relative_tolerance * max_k |lambda_k|) (a free position:
// the height z, the antisymmetric flap offset). The verdict ignores neutral eigenvalues, which
// are listed separately (neutral_modes), never hidden. With the band b = max(error,
// stability_tolerance) of each non-neutral eigenvalue:
//   Stable   every non-neutral eigenvalue has Re < -b,
//   Unstable some non-neutral eigenvalue has Re > b,
//   Marginal otherwise: some real part lies inside its band, so its sign is not settled by the
//            accuracy of A (sign_resolved false, verdict_resolved false). A verdict is never
//            decided by the rounding of a real part.
//
// Term split. Lambda = sum_k c_k Lambda_k (StabilityTerm): the Jacobian of each term by
// calcJacobian, their sum (which equals A up to the errors: checkTermSplit), and per entry which
// term contributes most. For the series method pass {"A_d", 1, Z_0} and
// {"A_c", <s^2/2>, [Y, [Y, Z_0]]} (series_averaging.h: FirstOrderSeriesFields).
// Worked example (tests/averaging/test_stability.cpp):
//   StabilityOptions o;  o.coordinate_names = {"z", "w"};
//   const StabilityResult s = analyzeStability(lambda, x_trim, o);
//   s.modes[0].eigenvalue, s.modes[0].error, s.modes[0].label, s.verdict, s.neutral_modes
#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "averaging/core/estimate.h"
#include "averaging/core/numerical_derivative.h"
#include "averaging/core/series_averaging.h"
#include "averaging/core/vector_field.h"
#include "linalg/eigenvalue_bounds.h"

namespace flapbody::averaging {

struct StabilityOptions {
  DerivativeOptions derivative;
  /// n coordinate names for labels (optional; empty: "x[i]").
  std::vector<std::string> coordinate_names;
  /// n label scales (> 0; optional; empty: the field's scale, or ones for a given matrix).
  Eigen::VectorXd label_scale;
  int max_label_names = 2;
  double label_secondary_ratio = 0.5;
  double neutral_relative_tolerance = 1e-8;
  double neutral_absolute_tolerance = 0.0;
  double stability_tolerance = 0.0;
  double error_safety_factor = 2.0;
};

enum class StabilityVerdict { Stable, Unstable, Marginal };
const char* toString(StabilityVerdict verdict);

/// One eigenvalue of A with its eigenvector, error estimate and label.
struct StabilityMode {
  std::complex<double> eigenvalue;
  /// Estimated bound of |eigenvalue - exact eigenvalue of the exact A| (see the header).
  double error = 0;
  /// kappa = |y|_2 |x|_2 / |y^H x| (1 for a normal matrix; infinite for a defective one).
  double condition = 1;
  /// Right eigenvector, normalized so that its largest scaled component is exactly 1.
  Eigen::VectorXcd eigenvector;
  /// Left eigenvector y (y^H A = lambda y^H), scaled so that y^H eigenvector = 1.
  Eigen::VectorXcd left_eigenvector;
  /// |v_i| / label_scale_i, largest = 1.
  Eigen::VectorXd participation;
  std::vector<int> dominant;  ///< coordinate indices, largest participation first
  std::string label;          ///< dominant names joined with " + "
  bool neutral = false;
  /// |Re| > max(error, stability_tolerance): the sign of the real part is settled.
  bool sign_resolved = true;
  /// How the error was found (first-order theory, or sampling for a defective eigenvalue).
  linalg::BoundKind error_kind = linalg::BoundKind::FirstOrder;
};

struct StabilityResult {
  MatrixEstimate jacobian;  ///< A and A_error (entrywise)
  std::vector<std::string> coordinate_names;
  std::vector<StabilityMode> modes;  ///< sorted by real part, descending
  Eigen::VectorXcd eigenvalues;      ///< the same order
  Eigen::VectorXd eigenvalue_errors;
  std::vector<int> neutral_modes;  ///< indices into modes of the neutral eigenvalues
  double neutral_threshold = 0;    ///< |lambda| at or below this is neutral
  StabilityVerdict verdict = StabilityVerdict::Marginal;
  bool verdict_resolved = true;
  int unstable_count = 0;  ///< non-neutral eigenvalues with Re > stability_tolerance
};

/// A = D lambda(x) by calcJacobian, then analyzeJacobian. x: dimension n.
StabilityResult analyzeStability(const VectorField& lambda, const Eigen::VectorXd& x,
                                 const StabilityOptions& options = {});

/// The analysis of a given A with its error (n x n each; error may be empty: zeros).
StabilityResult analyzeJacobian(const MatrixEstimate& jacobian,
                                const StabilityOptions& options = {});

/// Multi-line report: every eigenvalue with error, label, flags; the verdict and neutral modes.
std::string formatStability(const StabilityResult& result);

/// A mode's fate: Re above its band, below it, inside it, or a neutral eigenvalue.
enum class ModeGrowth { Growing, Decaying, Marginal, Neutral };
/// "growing", "decaying", "marginal", "neutral".
const char* toString(ModeGrowth growth);
ModeGrowth getGrowth(const StabilityMode& mode);

/// "unstable (2 growing mode(s); 1 mode(s) with Re inside the error bar [w])": the verdict with
/// the modes that decide it and those whose sign is not settled.
std::string formatVerdict(const StabilityResult& result);

/// One term c * Lambda_k of Lambda with a name ("A_d", "A_c", "Lambda_2", ...).
struct StabilityTerm {
  std::string name;
  double coefficient = 1.0;
  VectorField field;
};

/// The terms of Lambda_1^series (Section IV.A): {"A_d", 1, Z_0}, {"A_c", <s^2/2>, [Y, [Y, Z_0]]},
/// and {"A_s", <s>, [Y, Z_0]} when <s> != 0 (zero for the zero-mean primitive).
std::vector<StabilityTerm> makeSeriesStabilityTerms(const FirstOrderSeriesFields& fields);

struct TermJacobians {
  std::vector<std::string> names;
  /// c_k D Lambda_k(x) with its error, one per term.
  std::vector<MatrixEstimate> jacobians;
  /// The sum over the terms (errors added).
  MatrixEstimate total;
  /// Per entry, the index of the term with the largest |contribution|.
  Eigen::MatrixXi dominant_term;
};

/// The Jacobians of the terms at x (all fields of one dimension n, at least one term).
TermJacobians calcTermJacobians(const std::vector<StabilityTerm>& terms, const Eigen::VectorXd& x,
                                const DerivativeOptions& options = {});

struct TermSplitCheck {
  double max_mismatch = 0;       ///< max_ij |total - A|
  double relative_mismatch = 0;  ///< max_mismatch / max_ij |A|
  /// |total - A| <= total.error + A.error + rounding, entrywise.
  bool within_error = true;
};

/// Compares the sum of the term Jacobians with A (computed from the whole field).
TermSplitCheck checkTermSplit(const TermJacobians& terms, const MatrixEstimate& a);

/// "A(w, w) = -3.87 +- 1e-9 = A_d: -3.0 + A_c: -0.87" for entry (row, col); names optional.
std::string formatEntryContributions(const TermJacobians& terms, int row, int col,
                                     const std::vector<std::string>& coordinate_names = {});

}  // namespace flapbody::averaging
