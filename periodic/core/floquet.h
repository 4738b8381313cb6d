#pragma once
// Floquet analysis of a monodromy matrix (docs/theory/AVERAGING.md §9.4):
// multipliers, exponents, neutral directions, the stability verdict, the real logarithm
// A_floquet = (1/T) log Phi, and matching of multipliers with an averaged Jacobian's modes.
//
// Multipliers and exponents. mu_i = eig(Phi) (Eigen::EigenSolver), sorted by modulus
// descending (ties: imaginary part descending). Exponents lambda_i = ln(mu_i) / T with the
// principal branch of the complex logarithm: Im lambda_i in (-pi/T, pi/T] (the imaginary part
// of a Floquet exponent is defined modulo 2 pi / T). Error of each multiplier from the
// entrywise error E of Phi (monodromy.h) by linalg/eigenvalue_bounds.h: first-order
// perturbation theory for a simple multiplier (|d mu| <= |y|^T E |x| / |y^H x| plus the
// eigensolver's rounding n eps ||Phi||_F kappa), a sampled bound for a defective one (a cyclic
// coordinate's Jordan pair at mu = 1, where the perturbation is O(|E|^(1/2))). Each
// multiplier's left eigenvector is found on its own, so a Jordan pair at 1 does not make the
// other multipliers' errors infinite.
// Neutral directions. A symmetry of the dynamics makes Phi - I singular: a cyclic coordinate
// c (Phi e_c = e_c: shifting the horizontal position shifts the orbit) or a family of orbits
// (the antisymmetric flap offset of two wings). Known directions v (NeutralDirection, in the
// coordinates of Phi) are each assigned one multiplier: among the multipliers not yet assigned
// whose |mu - 1| <= assignment_tolerance, the one whose eigenvector is best aligned with v
// (largest |cos angle| = |v^T x| / (|v| |x|), the alignment, reported); when none is within
// assignment_tolerance, the one nearest to 1 (and assigned_within_tolerance = false, which
// says the "neutral" direction is not neutral). Each reports its multiplier error |mu - 1|
// (the accuracy figure) and the direction residual ||(Phi - I) v|| / ||v|| (which stays small
// also for a Jordan pair, where |mu - 1| ~ sqrt(error)). Then, when detect_unlisted, every
// remaining multiplier with |mu - 1| <= detection_tolerance is reported as a detected neutral
// direction (named "detected <i>", direction = Re of its eigenvector).
// trivial_multiplier_error = the largest |mu - 1| over all neutral multipliers.
//
// Verdict. Over the non-neutral multipliers, each with its error e_i:
//   Unstable  some |mu_i| - margin_factor * e_i > 1
//   Stable    every |mu_i| + margin_factor * e_i < 1
//   Marginal  otherwise (a multiplier within its error bar of the unit circle: the accuracy of
//             Phi does not settle it), or no non-neutral multiplier.
// The leading multiplier is the largest non-neutral one; margin = 1 - its modulus (positive:
// stable by that much per period).
//
// Real logarithm. A_floquet = (1/T) log Phi, the principal matrix logarithm (Eigen unsupported
// MatrixFunctions, MatrixBase::log(), computed in complex arithmetic): the constant matrix with
// exp(A_floquet T) = Phi and eigenvalues in the strip |Im| < pi/T, i.e. the Floquet exponents
// (Floquet's theorem: x(t) = Q(t) exp(A t) x0 with Q T-periodic, Q(0) = I). It is real iff no
// eigenvalue of Phi lies on the closed negative real axis: a real negative multiplier
// (|Im mu| <= negative_axis_tolerance |mu|, Re mu < 0) or a zero multiplier gives "no real
// logarithm" with the reason (a real logarithm of a non-principal branch may still exist when
// the negative multipliers come in equal pairs; it is not this one and not reported). The
// result carries its residual ||exp(A T) - Phi||_F / ||Phi||_F and the imaginary part's size
// ||Im log||_F / ||log||_F before it is dropped.
//
// Mode matching. Averaged Jacobian eigenvalues lambda_j (j = 1..m) map to multipliers
// exp(lambda_j T). Each multiplier is paired with at most one eigenvalue and vice versa by a
// minimum-cost assignment (Hungarian algorithm, exact, O(max(n,m)^3)) on
//   cost_ij = multiplier_weight * |mu_i - exp(lambda_j T)|
//           + eigenvector_weight * (1 - |x_i^H v_j| / (|x_i| |v_j|))
// (eigenvectors in the same coordinates; eigenvector_weight = 0, the default, matches in
// multiplier space alone, docs/theory/AVERAGING.md §9.5).
// Eigenvalues of the smoothed series far outside |Im lambda| < pi/T map to multipliers near
// zero and pair with the small multipliers.
//
// Worked example (tests/periodic/test_floquet.cpp):
//   FloquetOptions o;  o.period = T;
//   o.phi_error = m.error;   // from monodromyByDifferences
//   o.known_neutral = {{"x (cyclic)", Eigen::VectorXd::Unit(n, 0)}};
//   FloquetAnalysis f = analyzeFloquet(m.phi, o);
//   f.multipliers[i].mu, f.multipliers[i].exponent, f.neutral[0].multiplier_error,
//   f.trivial_multiplier_error, f.verdict, f.margin, f.logarithm.exists, f.logarithm.A
#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "linalg/assignment.h"
#include "linalg/eigenvalue_bounds.h"

namespace flapbody::periodic {

/// A direction (dimension n, coordinates of Phi) known to be neutral, with its name.
struct NeutralDirection {
  std::string name;
  Eigen::VectorXd direction;
};

struct FloquetOptions {
  double period = 0.0;        ///< T > 0
  Eigen::MatrixXd phi_error;  ///< n x n entrywise error of Phi (empty: zero, rounding only)
  std::vector<NeutralDirection> known_neutral;
  double assignment_tolerance = 1e-3;  ///< |mu - 1| window for assigning known directions
  bool detect_unlisted = true;
  double detection_tolerance = 1e-6;  ///< |mu - 1| below which an unlisted multiplier is neutral
  double margin_factor = 3.0;         ///< verdict margin in units of the multiplier error
  double negative_axis_tolerance = 1e-12;  ///< relative |Im mu| counted as on the real axis
};

struct FloquetMultiplier {
  std::complex<double> mu;
  std::complex<double> exponent;  ///< ln(mu)/T, principal branch, Im in (-pi/T, pi/T]
  double modulus = 0.0;           ///< |mu|
  double error = 0.0;             ///< estimate of |d mu| (see the file comment)
  double condition = 0.0;         ///< kappa = ||y|| ||x|| / |y^H x|
  linalg::BoundKind error_kind = linalg::BoundKind::FirstOrder;  ///< how error was found
  Eigen::VectorXcd eigenvector;   ///< right eigenvector, dimension n, unit 2-norm
  bool neutral = false;
  int neutral_index = -1;  ///< index into FloquetAnalysis::neutral, -1 if not neutral
};

struct NeutralReport {
  std::string name;
  Eigen::VectorXd direction;  ///< dimension n
  bool known = true;          ///< false: detected (not in FloquetOptions::known_neutral)
  int multiplier_index = -1;  ///< index into FloquetAnalysis::multipliers
  std::complex<double> mu;
  double multiplier_error = 0.0;    ///< |mu - 1|
  double direction_residual = 0.0;  ///< ||(Phi - I) v|| / ||v||
  double alignment = 0.0;           ///< |cos| between v and the multiplier's eigenvector
  bool assigned_within_tolerance = true;
};

enum class FloquetVerdict { Stable, Unstable, Marginal };
/// "stable", "unstable", "marginal".
const char* toString(FloquetVerdict verdict);

struct RealLogarithm {
  bool exists = false;
  Eigen::MatrixXd A;            ///< n x n, (1/T) log Phi when exists (empty otherwise)
  std::string reason;           ///< why none exists (empty when exists)
  double residual = 0.0;        ///< ||exp(A T) - Phi||_F / ||Phi||_F
  double imaginary_part = 0.0;  ///< ||Im log Phi||_F / ||log Phi||_F of the complex principal log
};

struct FloquetAnalysis {
  double period = 0.0;
  std::vector<FloquetMultiplier> multipliers;  ///< sorted by modulus descending
  std::vector<NeutralReport> neutral;          ///< known first (in the given order), then detected
  double trivial_multiplier_error = 0.0;       ///< max |mu - 1| over neutral multipliers
  FloquetVerdict verdict = FloquetVerdict::Marginal;
  int leading_index = -1;  ///< the largest non-neutral multiplier (-1 if none)
  double leading_modulus = 0.0;
  double leading_error = 0.0;
  double margin = 0.0;  ///< 1 - leading_modulus
  RealLogarithm logarithm;
};

/// Everything above for Phi (n x n). Throws std::invalid_argument on a non-square or
/// non-finite Phi, period <= 0, a phi_error or a neutral direction of the wrong dimension or a
/// zero direction.
FloquetAnalysis analyzeFloquet(const Eigen::MatrixXd& phi, const FloquetOptions& options);

/// The principal real logarithm (1/T) log Phi (see the file comment). Throws
/// std::invalid_argument on a non-square Phi or period <= 0.
RealLogarithm realLogarithm(const Eigen::MatrixXd& phi, double period,
                            double negative_axis_tolerance = 1e-12);

/// Floquet exponent ln(mu)/T, principal branch (Im in (-pi/T, pi/T]).
std::complex<double> floquetExponent(std::complex<double> mu, double period);

struct ModeMatchOptions {
  double multiplier_weight = 1.0;
  double eigenvector_weight = 0.0;
};

struct ModeMatch {
  int multiplier_index = -1;       ///< into the multipliers given
  int eigenvalue_index = -1;       ///< into the eigenvalues given
  std::complex<double> predicted;  ///< exp(lambda_j T)
  double distance = 0.0;           ///< |mu_i - exp(lambda_j T)|
  double alignment = 0.0;          ///< |cos| between eigenvectors (0 when none given)
  double cost = 0.0;
};

/// Minimum-cost pairing of multipliers mu (dimension n) with eigenvalues lambda (dimension m)
/// through exp(lambda T) (see the file comment); min(n, m) pairs, sorted by multiplier index.
/// Eigenvectors: multiplier_vectors n columns and eigenvalue_vectors m columns, both of the
/// state dimension, or both empty (then eigenvector_weight must be 0). Throws
/// std::invalid_argument on inconsistent sizes.
std::vector<ModeMatch> matchModes(const Eigen::VectorXcd& mu, const Eigen::VectorXcd& lambda,
                                  double period, const ModeMatchOptions& options = {},
                                  const Eigen::MatrixXcd& multiplier_vectors = {},
                                  const Eigen::MatrixXcd& eigenvalue_vectors = {});

/// The pairing of matchModes (linalg/assignment.h).
using linalg::minimumCostAssignment;

}  // namespace flapbody::periodic
