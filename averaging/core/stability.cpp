#include "averaging/core/stability.h"

#include "linalg/eigenvalue_bounds.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace flapbody::averaging {

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument("stability: " + message);
}

std::vector<std::string> makeNames(const std::vector<std::string>& given, int n) {
  require(given.empty() || static_cast<int>(given.size()) == n,
          "coordinate_names needs " + std::to_string(n) + " names");
  if (!given.empty()) return given;
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back("x[" + std::to_string(i) + "]");
  return names;
}

std::string formatNumber(double v, int precision = 8) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

std::string formatComplex(std::complex<double> z) {
  std::ostringstream s;
  s.precision(8);
  s << z.real();
  if (z.imag() != 0) s << (z.imag() < 0 ? " - " : " + ") << std::abs(z.imag()) << "i";
  return s.str();
}

// Labels: the largest scaled component, then the next ones above the secondary ratio.
void labelMode(StabilityMode& m, const Eigen::VectorXd& scale,
               const std::vector<std::string>& names, const StabilityOptions& o) {
  const int n = static_cast<int>(m.eigenvector.size());
  Eigen::VectorXcd w = m.eigenvector.cwiseQuotient(scale.cast<std::complex<double>>());
  Eigen::Index top = 0;
  w.cwiseAbs().maxCoeff(&top);
  const std::complex<double> pivot = w(top);
  if (std::abs(pivot) > 0) {
    m.eigenvector /= pivot;
    m.left_eigenvector *= std::conj(pivot);  // keeps y^H x = 1
    w /= pivot;
  }
  m.participation = w.cwiseAbs();
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return m.participation(a) > m.participation(b); });
  m.dominant.clear();
  m.label.clear();
  for (int k = 0; k < n && k < std::max(1, o.max_label_names); ++k) {
    if (k > 0 && m.participation(order[k]) < o.label_secondary_ratio) break;
    m.dominant.push_back(order[k]);
    if (k > 0) m.label += " + ";
    m.label += names[order[k]];
  }
}

}  // namespace

const char* toString(StabilityVerdict verdict) {
  switch (verdict) {
    case StabilityVerdict::Stable:
      return "stable";
    case StabilityVerdict::Unstable:
      return "unstable";
    case StabilityVerdict::Marginal:
      return "marginal";
  }
  return "?";
}

StabilityResult analyzeStability(const VectorField& lambda, const Eigen::VectorXd& x,
                                 const StabilityOptions& options) {
  StabilityOptions o = options;
  if (o.label_scale.size() == 0) o.label_scale = lambda.getScale();
  return analyzeJacobian(calcJacobian(lambda, x, o.derivative), o);
}

StabilityResult analyzeJacobian(const MatrixEstimate& jacobian, const StabilityOptions& o) {
  const Eigen::MatrixXd& a = jacobian.value;
  const int n = static_cast<int>(a.rows());
  require(n >= 1 && a.cols() == n, "A must be square and non-empty");
  require(a.allFinite(), "A has non-finite entries");
  StabilityResult r;
  r.jacobian = jacobian;
  if (r.jacobian.error.size() == 0) r.jacobian.error = Eigen::MatrixXd::Zero(n, n);
  require(r.jacobian.error.rows() == n && r.jacobian.error.cols() == n,
          "A_error must have the shape of A");
  const Eigen::MatrixXd a_error = r.jacobian.error.cwiseAbs();
  r.coordinate_names = makeNames(o.coordinate_names, n);
  const Eigen::VectorXd scale = o.label_scale.size() ? o.label_scale : Eigen::VectorXd::Ones(n);
  require(scale.size() == n && (scale.array() > 0).all() && scale.allFinite(),
          "label_scale needs n entries > 0");

  linalg::EigenvalueBoundOptions bo;
  bo.safety_factor = o.error_safety_factor;
  std::vector<linalg::EigenvalueBound> bounds;
  try {
    bounds = linalg::calcEigenvalueBounds(a, a_error, bo);
  } catch (const std::runtime_error&) {
    require(false, "the eigensolver did not converge");
  }
  std::vector<StabilityMode> modes(n);
  for (int k = 0; k < n; ++k) {
    StabilityMode& m = modes[k];
    const linalg::EigenvalueBound& b = bounds[k];
    m.eigenvalue = b.value;
    m.eigenvector = b.right;
    m.left_eigenvector = b.left;
    m.condition = b.condition;
    m.error = b.error;
    m.error_kind = b.kind;
    labelMode(m, scale, r.coordinate_names, o);
  }
  std::stable_sort(modes.begin(), modes.end(), [](const StabilityMode& p, const StabilityMode& q) {
    if (p.eigenvalue.real() != q.eigenvalue.real())
      return p.eigenvalue.real() > q.eigenvalue.real();
    return p.eigenvalue.imag() > q.eigenvalue.imag();
  });

  double largest = 0;
  for (const StabilityMode& m : modes) largest = std::max(largest, std::abs(m.eigenvalue));
  r.neutral_threshold =
      std::max(o.neutral_absolute_tolerance, o.neutral_relative_tolerance * largest);
  bool all_decaying = true;
  r.eigenvalues.resize(n);
  r.eigenvalue_errors.resize(n);
  for (int k = 0; k < n; ++k) {
    StabilityMode& m = modes[k];
    r.eigenvalues(k) = m.eigenvalue;
    r.eigenvalue_errors(k) = m.error;
    m.neutral = std::abs(m.eigenvalue) <= r.neutral_threshold;
    // A real part inside its error bar (or inside the tolerance) has no sign: such a mode is
    // marginal, whatever the rounding left in Re.
    const double band = std::max(m.error, o.stability_tolerance);
    m.sign_resolved = std::abs(m.eigenvalue.real()) > band;
    if (m.neutral) {
      r.neutral_modes.push_back(k);
      continue;
    }
    if (!m.sign_resolved) r.verdict_resolved = false;
    if (m.eigenvalue.real() > band) ++r.unstable_count;
    if (!(m.eigenvalue.real() < -band)) all_decaying = false;
  }
  r.modes = std::move(modes);
  r.verdict = r.unstable_count > 0 ? StabilityVerdict::Unstable
              : all_decaying       ? StabilityVerdict::Stable
                                   : StabilityVerdict::Marginal;
  return r;
}

std::string formatStability(const StabilityResult& r) {
  std::ostringstream s;
  const int n = static_cast<int>(r.modes.size());
  s << "eigenvalues of A (" << n << " x " << n << "), real part descending:\n";
  for (int k = 0; k < n; ++k) {
    const StabilityMode& m = r.modes[k];
    s << "  " << formatComplex(m.eigenvalue) << "  +- " << formatNumber(m.error, 3) << "  ["
      << m.label << "]";
    if (m.neutral) s << "  neutral";
    if (!m.neutral && !m.sign_resolved) s << "  sign of Re not resolved";
    s << "\n";
  }
  s << "verdict: " << formatVerdict(r);
  if (!r.neutral_modes.empty()) {
    s << " apart from " << r.neutral_modes.size()
      << " neutral mode(s) (|lambda| <= " << formatNumber(r.neutral_threshold, 3) << "):";
    for (int k : r.neutral_modes) s << " [" << r.modes[k].label << "]";
  }
  return s.str();
}

const char* toString(ModeGrowth growth) {
  switch (growth) {
    case ModeGrowth::Growing:
      return "growing";
    case ModeGrowth::Decaying:
      return "decaying";
    case ModeGrowth::Marginal:
      return "marginal";
    case ModeGrowth::Neutral:
      return "neutral";
  }
  return "?";
}

ModeGrowth getGrowth(const StabilityMode& m) {
  if (m.neutral) return ModeGrowth::Neutral;
  if (!m.sign_resolved) return ModeGrowth::Marginal;
  return m.eigenvalue.real() > 0 ? ModeGrowth::Growing : ModeGrowth::Decaying;
}

std::string formatVerdict(const StabilityResult& r) {
  std::ostringstream s;
  s << toString(r.verdict);
  std::vector<std::string> parts;
  if (r.unstable_count > 0) parts.push_back(std::to_string(r.unstable_count) + " growing mode(s)");
  int marginal = 0;
  std::string labels;
  for (const StabilityMode& m : r.modes) {
    if (getGrowth(m) != ModeGrowth::Marginal) continue;
    labels += (marginal++ ? ", " : "") + m.label;
  }
  if (marginal > 0)
    parts.push_back(std::to_string(marginal) + " mode(s) with Re inside the error bar [" + labels +
                    "]");
  for (size_t k = 0; k < parts.size(); ++k) s << (k ? "; " : " (") << parts[k];
  if (!parts.empty()) s << ")";
  return s.str();
}

std::vector<StabilityTerm> makeSeriesStabilityTerms(const FirstOrderSeriesFields& fields) {
  std::vector<StabilityTerm> terms = {
      {"A_d", 1.0, fields.biased_drift},
      {"A_c", fields.mean_half_square_primitive, fields.double_bracket}};
  if (fields.mean_primitive != 0.0) {
    terms.push_back({"A_s", fields.mean_primitive, fields.single_bracket});
  }
  return terms;
}

TermJacobians calcTermJacobians(const std::vector<StabilityTerm>& terms, const Eigen::VectorXd& x,
                                const DerivativeOptions& options) {
  require(!terms.empty(), "no terms");
  const int n = terms.front().field.getDimension();
  TermJacobians out;
  out.total.value = Eigen::MatrixXd::Zero(n, n);
  out.total.error = Eigen::MatrixXd::Zero(n, n);
  for (const StabilityTerm& term : terms) {
    require(!term.field.isEmpty() && term.field.getDimension() == n,
            "term " + term.name + " has the wrong dimension");
    MatrixEstimate j = calcJacobian(term.field, x, options);
    j.value *= term.coefficient;
    j.error *= std::abs(term.coefficient);
    out.total.value += j.value;
    out.total.error += j.error;
    out.total.field_evaluations += j.field_evaluations;
    out.total.low_order_entries += j.low_order_entries;
    out.total.nonquadratic_entries += j.nonquadratic_entries;
    out.names.push_back(term.name);
    out.jacobians.push_back(std::move(j));
  }
  // Rounding of the sum.
  Eigen::MatrixXd magnitude = Eigen::MatrixXd::Zero(n, n);
  for (const MatrixEstimate& j : out.jacobians) magnitude += j.value.cwiseAbs();
  out.total.error += static_cast<double>(terms.size() + 1) * kEps * magnitude;
  out.dominant_term = Eigen::MatrixXi::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < n; ++c) {
      double best = -1;
      for (int k = 0; k < static_cast<int>(out.jacobians.size()); ++k) {
        const double v = std::abs(out.jacobians[k].value(i, c));
        if (v > best) {
          best = v;
          out.dominant_term(i, c) = k;
        }
      }
    }
  }
  return out;
}

TermSplitCheck checkTermSplit(const TermJacobians& terms, const MatrixEstimate& a) {
  require(terms.total.value.rows() == a.value.rows() && terms.total.value.cols() == a.value.cols(),
          "term Jacobians and A differ in shape");
  TermSplitCheck c;
  const Eigen::MatrixXd gap = (terms.total.value - a.value).cwiseAbs();
  c.max_mismatch = gap.maxCoeff();
  const double size = a.value.cwiseAbs().maxCoeff();
  c.relative_mismatch = size > 0 ? c.max_mismatch / size : c.max_mismatch;
  Eigen::MatrixXd bound = terms.total.error.cwiseAbs() +
                          16 * kEps * (terms.total.value.cwiseAbs() + a.value.cwiseAbs());
  if (a.error.size()) bound += a.error.cwiseAbs();
  c.within_error = (gap.array() <= bound.array()).all();
  return c;
}

std::string formatEntryContributions(const TermJacobians& terms, int row, int col,
                                     const std::vector<std::string>& coordinate_names) {
  const int n = static_cast<int>(terms.total.value.rows());
  require(row >= 0 && row < n && col >= 0 && col < n, "entry outside A");
  const std::vector<std::string> names = makeNames(coordinate_names, n);
  std::ostringstream s;
  s << "A(" << names[row] << ", " << names[col]
    << ") = " << formatNumber(terms.total.value(row, col)) << " +- "
    << formatNumber(terms.total.error(row, col), 3) << " =";
  for (std::size_t k = 0; k < terms.jacobians.size(); ++k) {
    s << (k ? " + " : " ") << terms.names[k] << ": "
      << formatNumber(terms.jacobians[k].value(row, col));
  }
  return s.str();
}

}  // namespace flapbody::averaging
