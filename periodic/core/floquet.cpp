#include "periodic/core/floquet.h"

#include "linalg/eigenvalue_bounds.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace flapbody::periodic {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string complexText(std::complex<double> z) {
  std::ostringstream s;
  s.precision(10);
  s << z.real() << (z.imag() < 0 ? " - " : " + ") << std::abs(z.imag()) << "i";
  return s.str();
}

void checkPeriod(double period, const char* who) {
  if (!(period > 0.0) || !std::isfinite(period))
    throw std::invalid_argument(std::string(who) + ": period must be > 0, got " +
                                std::to_string(period));
}

}  // namespace

const char* toString(FloquetVerdict verdict) {
  switch (verdict) {
    case FloquetVerdict::Stable:
      return "stable";
    case FloquetVerdict::Unstable:
      return "unstable";
    case FloquetVerdict::Marginal:
      return "marginal";
  }
  return "marginal";
}

std::complex<double> floquetExponent(std::complex<double> mu, double period) {
  checkPeriod(period, "floquetExponent");
  std::complex<double> l = std::log(mu);
  if (l.imag() <= -kPi) l = {l.real(), kPi};  // principal branch (-pi, pi]
  return l / period;
}

RealLogarithm realLogarithm(const Eigen::MatrixXd& phi, double period,
                            double negative_axis_tolerance) {
  checkPeriod(period, "realLogarithm");
  if (phi.rows() != phi.cols() || phi.size() == 0)
    throw std::invalid_argument("realLogarithm: Phi must be square and non-empty, got " +
                                std::to_string(phi.rows()) + " x " + std::to_string(phi.cols()));
  RealLogarithm out;
  const Eigen::VectorXcd mu = Eigen::EigenSolver<Eigen::MatrixXd>(phi, false).eigenvalues();
  const double norm = phi.norm();
  for (int i = 0; i < mu.size(); ++i) {
    const double mod = std::abs(mu(i));
    if (mod <= 1e3 * std::numeric_limits<double>::epsilon() * norm) {
      out.reason = "Phi is singular (multiplier " + complexText(mu(i)) +
                   " is zero to rounding): no logarithm";
      return out;
    }
    if (mu(i).real() < 0.0 && std::abs(mu(i).imag()) <= negative_axis_tolerance * mod) {
      out.reason = "multiplier " + complexText(mu(i)) +
                   " lies on the negative real axis: no real principal logarithm";
      return out;
    }
  }
  const Eigen::MatrixXcd log_c = phi.cast<std::complex<double>>().log();
  const double log_norm = log_c.norm();
  out.imaginary_part = log_norm > 0.0 ? log_c.imag().norm() / log_norm : 0.0;
  if (!log_c.allFinite()) {
    out.reason = "the principal logarithm of Phi is not finite";
    return out;
  }
  // The principal log of a real matrix without eigenvalues on the closed negative axis is
  // real; anything beyond rounding means the eigenvalue test above missed a case.
  if (out.imaginary_part > 1e-8) {
    out.reason = "the principal logarithm of Phi is not real (relative imaginary part " +
                 std::to_string(out.imaginary_part) + ")";
    return out;
  }
  out.exists = true;
  out.A = log_c.real() / period;
  const Eigen::MatrixXd back = (out.A * period).exp();
  out.residual = (back - phi).norm() / std::max(norm, std::numeric_limits<double>::min());
  return out;
}

namespace {

/// Checks Phi, its error bound and the known neutral directions; returns |phi_error| (zero when
/// none is given).
Eigen::MatrixXd checkFloquetInputs(const Eigen::MatrixXd& phi, const FloquetOptions& options) {
  checkPeriod(options.period, "analyzeFloquet");
  const int n = static_cast<int>(phi.rows());
  if (phi.cols() != n || n == 0)
    throw std::invalid_argument("analyzeFloquet: Phi must be square and non-empty, got " +
                                std::to_string(phi.rows()) + " x " + std::to_string(phi.cols()));
  if (!phi.allFinite()) throw std::invalid_argument("analyzeFloquet: Phi is not finite");
  Eigen::MatrixXd error = Eigen::MatrixXd::Zero(n, n);
  if (options.phi_error.size() != 0) {
    if (options.phi_error.rows() != n || options.phi_error.cols() != n)
      throw std::invalid_argument("analyzeFloquet: phi_error is " +
                                  std::to_string(options.phi_error.rows()) + " x " +
                                  std::to_string(options.phi_error.cols()) + ", Phi " +
                                  std::to_string(n) + " x " + std::to_string(n));
    error = options.phi_error.cwiseAbs();
  }
  for (const NeutralDirection& d : options.known_neutral) {
    if (d.direction.size() != n)
      throw std::invalid_argument("analyzeFloquet: neutral direction '" + d.name +
                                  "' has dimension " + std::to_string(d.direction.size()) +
                                  ", Phi " + std::to_string(n));
    if (!(d.direction.norm() > 0.0))
      throw std::invalid_argument("analyzeFloquet: neutral direction '" + d.name + "' is zero");
  }
  return error;
}

/// The multipliers with their error bounds, by decreasing modulus (then imaginary part).
std::vector<FloquetMultiplier> calcSortedMultipliers(const Eigen::MatrixXd& phi,
                                                     const Eigen::MatrixXd& error, double period) {
  const int n = static_cast<int>(phi.rows());
  linalg::EigenvalueBoundOptions bo;
  bo.safety_factor = 1.0;  // the verdict's margin_factor carries the safety
  std::vector<linalg::EigenvalueBound> bounds;
  try {
    bounds = linalg::calcEigenvalueBounds(phi, error, bo);
  } catch (const std::runtime_error&) {
    throw std::runtime_error("analyzeFloquet: the eigensolver did not converge");
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const double ma = std::abs(bounds[a].value), mb = std::abs(bounds[b].value);
    if (ma != mb) return ma > mb;
    return bounds[a].value.imag() > bounds[b].value.imag();
  });
  std::vector<FloquetMultiplier> multipliers;
  for (int idx : order) {
    const linalg::EigenvalueBound& b = bounds[idx];
    FloquetMultiplier f;
    f.mu = b.value;
    f.modulus = std::abs(f.mu);
    f.exponent = f.modulus > 0.0 ? floquetExponent(f.mu, period)
                                 : std::complex<double>(-std::numeric_limits<double>::infinity());
    f.eigenvector = b.right;
    f.condition = b.condition;
    f.error = b.error;
    f.error_kind = b.kind;
    multipliers.push_back(std::move(f));
  }
  return multipliers;
}

/// The multiplier for a known neutral direction v: among those within assignment_tolerance of
/// 1, the one whose eigenvector is best aligned with v; if none is, the nearest to 1
/// (`within` false).
int assignNeutralMultiplier(const std::vector<FloquetMultiplier>& multipliers,
                            const std::vector<bool>& taken, const Eigen::VectorXcd& v,
                            double assignment_tolerance, double& alignment, bool& within) {
  const int n = static_cast<int>(multipliers.size());
  int best = -1;
  alignment = -1.0;
  for (int i = 0; i < n; ++i) {
    if (taken[i]) continue;
    if (std::abs(multipliers[i].mu - 1.0) > assignment_tolerance) continue;
    const double a = std::abs(v.dot(multipliers[i].eigenvector));
    if (a > alignment) {
      alignment = a;
      best = i;
    }
  }
  within = best >= 0;
  if (within) return best;
  double nearest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    if (taken[i]) continue;
    const double dist = std::abs(multipliers[i].mu - 1.0);
    if (dist < nearest) {
      nearest = dist;
      best = i;
    }
  }
  if (best >= 0) alignment = std::abs(v.dot(multipliers[best].eigenvector));
  return best;
}

void markNeutral(FloquetAnalysis& out, int i, NeutralReport r) {
  out.multipliers[i].neutral = true;
  out.multipliers[i].neutral_index = static_cast<int>(out.neutral.size());
  out.neutral.push_back(std::move(r));
}

/// Each known neutral direction (a symmetry of the orbit: a free phase, a cyclic position)
/// takes one multiplier near 1, which then leaves the verdict.
void assignKnownNeutral(const Eigen::MatrixXd& phi, const FloquetOptions& options,
                        std::vector<bool>& taken, FloquetAnalysis& out) {
  const int n = static_cast<int>(phi.rows());
  for (const NeutralDirection& d : options.known_neutral) {
    const Eigen::VectorXcd v = d.direction.cast<std::complex<double>>() / d.direction.norm();
    double alignment = -1.0;
    bool within = true;
    const int best = assignNeutralMultiplier(out.multipliers, taken, v,
                                             options.assignment_tolerance, alignment, within);
    if (best < 0)
      throw std::invalid_argument("analyzeFloquet: more neutral directions (" +
                                  std::to_string(options.known_neutral.size()) +
                                  ") than multipliers (" + std::to_string(n) + ")");
    taken[best] = true;
    NeutralReport r;
    r.name = d.name;
    r.direction = d.direction;
    r.known = true;
    r.multiplier_index = best;
    r.mu = out.multipliers[best].mu;
    r.multiplier_error = std::abs(r.mu - 1.0);
    r.direction_residual = (phi * d.direction - d.direction).norm() / d.direction.norm();
    r.alignment = alignment;
    r.assigned_within_tolerance = within;
    markNeutral(out, best, std::move(r));
  }
}

/// Multipliers within detection_tolerance of 1 that no known direction took: reported as
/// detected neutral directions (their eigenvector's real part, or imaginary if that is zero).
void detectUnlistedNeutral(const Eigen::MatrixXd& phi, const FloquetOptions& options,
                           std::vector<bool>& taken, FloquetAnalysis& out) {
  for (int i = 0; i < static_cast<int>(phi.rows()); ++i) {
    if (taken[i] || std::abs(out.multipliers[i].mu - 1.0) > options.detection_tolerance) continue;
    taken[i] = true;
    NeutralReport r;
    r.name = "detected " + std::to_string(i);
    r.direction = out.multipliers[i].eigenvector.real();
    if (!(r.direction.norm() > 0.0)) r.direction = out.multipliers[i].eigenvector.imag();
    r.known = false;
    r.multiplier_index = i;
    r.mu = out.multipliers[i].mu;
    r.multiplier_error = std::abs(r.mu - 1.0);
    r.direction_residual = (phi * r.direction - r.direction).norm() / r.direction.norm();
    r.alignment = 1.0;
    markNeutral(out, i, std::move(r));
  }
}

// Verdict over the non-neutral multipliers (sorted by modulus: the first one leads). Any one
// outside the unit circle by more than its band makes the orbit unstable; stable needs every
// one inside by more than its band; anything else is marginal.
void judgeOrbitStability(const FloquetOptions& options, FloquetAnalysis& out) {
  bool all_inside = true, any_outside = false;
  for (int i = 0; i < static_cast<int>(out.multipliers.size()); ++i) {
    const FloquetMultiplier& f = out.multipliers[i];
    if (f.neutral) continue;
    if (out.leading_index < 0) {
      out.leading_index = i;
      out.leading_modulus = f.modulus;
      out.leading_error = f.error;
    }
    const double band = options.margin_factor * f.error;
    if (f.modulus - band > 1.0) any_outside = true;
    if (!(f.modulus + band < 1.0)) all_inside = false;
  }
  if (out.leading_index >= 0) {
    out.margin = 1.0 - out.leading_modulus;
    out.verdict = any_outside  ? FloquetVerdict::Unstable
                  : all_inside ? FloquetVerdict::Stable
                               : FloquetVerdict::Marginal;
  }
}

}  // namespace

FloquetAnalysis analyzeFloquet(const Eigen::MatrixXd& phi, const FloquetOptions& options) {
  const Eigen::MatrixXd error = checkFloquetInputs(phi, options);
  FloquetAnalysis out;
  out.period = options.period;
  out.multipliers = calcSortedMultipliers(phi, error, options.period);
  std::vector<bool> taken(phi.rows(), false);
  assignKnownNeutral(phi, options, taken, out);
  if (options.detect_unlisted) detectUnlistedNeutral(phi, options, taken, out);
  for (const NeutralReport& r : out.neutral)
    out.trivial_multiplier_error = std::max(out.trivial_multiplier_error, r.multiplier_error);
  judgeOrbitStability(options, out);
  out.logarithm = realLogarithm(phi, options.period, options.negative_axis_tolerance);
  return out;
}

std::vector<ModeMatch> matchModes(const Eigen::VectorXcd& mu, const Eigen::VectorXcd& lambda,
                                  double period, const ModeMatchOptions& options,
                                  const Eigen::MatrixXcd& multiplier_vectors,
                                  const Eigen::MatrixXcd& eigenvalue_vectors) {
  checkPeriod(period, "matchModes");
  const int n = static_cast<int>(mu.size());
  const int m = static_cast<int>(lambda.size());
  const bool vectors = multiplier_vectors.size() != 0 || eigenvalue_vectors.size() != 0;
  if (vectors) {
    if (multiplier_vectors.cols() != n || eigenvalue_vectors.cols() != m ||
        multiplier_vectors.rows() != eigenvalue_vectors.rows())
      throw std::invalid_argument("matchModes: eigenvectors must be given as " + std::to_string(n) +
                                  " and " + std::to_string(m) + " columns of one dimension, got " +
                                  std::to_string(multiplier_vectors.rows()) + " x " +
                                  std::to_string(multiplier_vectors.cols()) + " and " +
                                  std::to_string(eigenvalue_vectors.rows()) + " x " +
                                  std::to_string(eigenvalue_vectors.cols()));
  } else if (options.eigenvector_weight != 0.0) {
    throw std::invalid_argument("matchModes: eigenvector_weight = " +
                                std::to_string(options.eigenvector_weight) + " needs eigenvectors");
  }
  Eigen::VectorXcd predicted(m);
  for (int j = 0; j < m; ++j) predicted(j) = std::exp(lambda(j) * period);
  Eigen::MatrixXd cost(n, m), distance(n, m), alignment = Eigen::MatrixXd::Zero(n, m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      distance(i, j) = std::abs(mu(i) - predicted(j));
      if (vectors) {
        const double den = multiplier_vectors.col(i).norm() * eigenvalue_vectors.col(j).norm();
        alignment(i, j) =
            den > 0.0 ? std::abs(multiplier_vectors.col(i).dot(eigenvalue_vectors.col(j))) / den
                      : 0.0;
      }
      cost(i, j) = options.multiplier_weight * distance(i, j) +
                   options.eigenvector_weight * (1.0 - alignment(i, j));
    }
  }
  const std::vector<int> assignment = minimumCostAssignment(cost);
  std::vector<ModeMatch> out;
  for (int i = 0; i < n; ++i) {
    const int j = assignment[i];
    if (j < 0) continue;
    ModeMatch mm;
    mm.multiplier_index = i;
    mm.eigenvalue_index = j;
    mm.predicted = predicted(j);
    mm.distance = distance(i, j);
    mm.alignment = alignment(i, j);
    mm.cost = cost(i, j);
    out.push_back(mm);
  }
  return out;
}

}  // namespace flapbody::periodic
