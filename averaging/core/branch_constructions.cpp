#include "averaging/core/branch_constructions.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <utility>

#include "averaging/core/linear_combination.h"

namespace flapbody::averaging {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEps = std::numeric_limits<double>::epsilon();

Eigen::VectorXd getScale(const SwitchedMechanicalSystem& sys) {
  if (sys.scale.size() == sys.size()) return sys.scale;
  return Eigen::VectorXd::Ones(sys.size());
}

// The scale with every switching velocity lowered to at most 1/n (steps resolve h).
Eigen::VectorXd getSmoothedScale(const SwitchedMechanicalSystem& sys, double n) {
  Eigen::VectorXd scale = getScale(sys);
  for (int k : sys.switch_u) {
    const int i = sys.nq + k;
    scale(i) = std::min(scale(i), 1.0 / n);
  }
  return scale;
}

void checkSmoothing(double n) {
  if (!(n > 0) || !std::isfinite(n)) {
    throw std::invalid_argument("smoothed construction: n must be finite and > 0");
  }
}

void addScaled(VectorEstimate& sum, double c, const FieldValue& v) {
  sum.value += c * v.value;
  sum.error += std::abs(c) * v.error;
  sum.field_evaluations += 1;
}

VectorEstimate zeroEstimate(int n) {
  VectorEstimate e;
  e.value = Eigen::VectorXd::Zero(n);
  e.error = Eigen::VectorXd::Zero(n);
  return e;
}

VectorEstimate toEstimate(const FieldValue& v) {
  VectorEstimate e;
  e.value = v.value;
  e.error = v.error;
  e.field_evaluations = 1;
  return e;
}

SeriesAverageTerms sumTerms(VectorEstimate drift, VectorEstimate single, VectorEstimate dbl) {
  SeriesAverageTerms t;
  t.average.value = drift.value + single.value + dbl.value;
  t.average.error =
      drift.error + single.error + dbl.error +
      4 * kEps * (drift.value.cwiseAbs() + single.value.cwiseAbs() + dbl.value.cwiseAbs());
  t.average.field_evaluations =
      drift.field_evaluations + single.field_evaluations + dbl.field_evaluations;
  t.drift_term = std::move(drift);
  t.single_bracket_term = std::move(single);
  t.double_bracket_term = std::move(dbl);
  return t;
}

}  // namespace

std::vector<std::vector<int>> enumerateBranches(int switch_count) {
  if (switch_count < 0 || switch_count > 20) {
    throw std::invalid_argument("enumerateBranches: bad switch count");
  }
  std::vector<std::vector<int>> out;
  for (int c = 0; c < (1 << switch_count); ++c) {
    std::vector<int> sigma(switch_count);
    for (int k = 0; k < switch_count; ++k) sigma[k] = ((c >> k) & 1) ? -1 : 1;
    out.push_back(sigma);
  }
  return out;
}

std::vector<int> getVelocityIndices(const SwitchedMechanicalSystem& sys) {
  std::vector<int> out;
  for (int i = 0; i < sys.nu; ++i) out.push_back(sys.nq + i);
  return out;
}

std::vector<int> getNonSwitchingVelocityIndices(const SwitchedMechanicalSystem& sys) {
  std::vector<int> out;
  for (int i = 0; i < sys.nu; ++i) {
    if (std::find(sys.switch_u.begin(), sys.switch_u.end(), i) == sys.switch_u.end()) {
      out.push_back(sys.nq + i);
    }
  }
  return out;
}

VectorField makeBranchDriftField(const SwitchedMechanicalSystem& sys, const std::vector<int>& sigma,
                                 SpeedModel model) {
  VectorField field(sys.size(), [sys, sigma, model](const Eigen::VectorXd& x) {
    return calcBranchDrift(sys, x, sigma, model);
  });
  field = field.withScale(getScale(sys));
  if (model == SpeedModel::Branch) field = field.withQuadraticCoordinates(getVelocityIndices(sys));
  return field;
}

VectorField makeBranchControlField(const SwitchedMechanicalSystem& sys,
                                   const std::vector<int>& sigma) {
  return VectorField(
             sys.size(),
             [sys, sigma](const Eigen::VectorXd& x) { return calcBranchControl(sys, x, sigma); })
      .withScale(getScale(sys))
      .withQuadraticCoordinates(getVelocityIndices(sys));
}

VectorField makeSwitchedDriftField(const SwitchedMechanicalSystem& sys, SpeedModel model) {
  return VectorField(sys.size(),
                     [sys, model](const Eigen::VectorXd& x) { return calcDrift(sys, x, model); })
      .withScale(getScale(sys));
}

VectorField makeSwitchedControlField(const SwitchedMechanicalSystem& sys) {
  // Y = [0; b(q, sigma)] does not depend on u within a branch, but switches with sign(u_k).
  return VectorField(sys.size(), [sys](const Eigen::VectorXd& x) { return calcControl(sys, x); })
      .withScale(getScale(sys))
      .withQuadraticCoordinates(getNonSwitchingVelocityIndices(sys));
}

double calcSmoothedSign(double v, double n) { return (2.0 / kPi) * std::atan(n * v); }

double calcDefaultSmoothing(double reference_rate) {
  if (!(reference_rate > 0) || !std::isfinite(reference_rate)) {
    throw std::invalid_argument("calcDefaultSmoothing: reference rate must be finite and > 0");
  }
  return std::tan(0.99 * kPi / 2) / (0.02 * reference_rate);
}

std::vector<double> calcSmoothingWeights(const SwitchedMechanicalSystem& sys,
                                         const Eigen::VectorXd& x, double n) {
  checkSmoothing(n);
  const int m = static_cast<int>(sys.switch_u.size());
  std::vector<double> h(m);
  for (int k = 0; k < m; ++k) h[k] = calcSmoothedSign(x(sys.nq + sys.switch_u[k]), n);
  std::vector<double> weights;
  for (const std::vector<int>& sigma : enumerateBranches(m)) {
    double w = 1.0;
    for (int k = 0; k < m; ++k) w *= 0.5 * (1.0 + sigma[k] * h[k]);
    weights.push_back(w);
  }
  return weights;
}

namespace {

template <typename BranchFunction>
Eigen::VectorXd calcSmoothed(const SwitchedMechanicalSystem& sys, const Eigen::VectorXd& x,
                             double n, BranchFunction&& branch_value) {
  const std::vector<std::vector<int>> branches =
      enumerateBranches(static_cast<int>(sys.switch_u.size()));
  const std::vector<double> weights = calcSmoothingWeights(sys, x, n);
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(sys.size());
  for (size_t i = 0; i < branches.size(); ++i) {
    if (weights[i] != 0) sum += weights[i] * branch_value(branches[i]);
  }
  return sum;
}

}  // namespace

VectorField makeSmoothedDriftField(const SwitchedMechanicalSystem& sys, double n,
                                   SpeedModel model) {
  checkSmoothing(n);
  VectorField field(sys.size(), [sys, n, model](const Eigen::VectorXd& x) {
    return calcSmoothed(sys, x, n, [&](const std::vector<int>& sigma) {
      return calcBranchDrift(sys, x, sigma, model);
    });
  });
  field = field.withScale(getSmoothedScale(sys, n));
  if (model == SpeedModel::Branch) {
    field = field.withQuadraticCoordinates(getNonSwitchingVelocityIndices(sys));
  }
  return field;
}

VectorField makeSmoothedControlField(const SwitchedMechanicalSystem& sys, double n) {
  checkSmoothing(n);
  return VectorField(sys.size(),
                     [sys, n](const Eigen::VectorXd& x) {
                       return calcSmoothed(sys, x, n, [&](const std::vector<int>& sigma) {
                         return calcBranchControl(sys, x, sigma);
                       });
                     })
      .withScale(getSmoothedScale(sys, n))
      .withQuadraticCoordinates(getNonSwitchingVelocityIndices(sys));
}

SmoothedSeriesFields makeSmoothedSeriesFields(const SwitchedMechanicalSystem& sys,
                                              const PeriodicInput& input, double n,
                                              const SeriesOptions& options) {
  SmoothedSeriesFields out;
  out.n = n;
  out.drift = makeSmoothedDriftField(sys, n, SpeedModel::Branch);
  out.control = makeSmoothedControlField(sys, n);
  SeriesOptions o = options;
  o.bracket_quadratic_coordinates = getNonSwitchingVelocityIndices(sys);
  out.series = makeFirstOrderSeriesFields(out.drift, out.control, input, o);
  return out;
}

MechanicalPullbackSystem makeSmoothedPullbackSystem(const SwitchedMechanicalSystem& sys, double n,
                                                    double bias, SpeedModel model) {
  checkSmoothing(n);
  MechanicalPullbackSystem out;
  out.nq = sys.nq;
  out.nu = sys.nu;
  out.breakpoint_u = sys.switch_u;
  out.scale = getScale(sys);
  const std::vector<std::vector<int>> branches =
      enumerateBranches(static_cast<int>(sys.switch_u.size()));
  out.control_velocity = [sys, branches](const Eigen::VectorXd& x, const std::vector<int>&) {
    const Eigen::VectorXd b = calcBranchControl(sys, x, branches.front()).tail(sys.nu);
    for (size_t i = 1; i < branches.size(); ++i) {
      const Eigen::VectorXd other = calcBranchControl(sys, x, branches[i]).tail(sys.nu);
      const double size = std::max(b.cwiseAbs().maxCoeff(), other.cwiseAbs().maxCoeff());
      if ((other - b).cwiseAbs().maxCoeff() > 1e-12 * size) {
        throw std::domain_error(
            "makeSmoothedPullbackSystem: Y switches between branches; the exact pullback of "
            "the smoothed field needs a Y that does not depend on the branch");
      }
    }
    return b;
  };
  out.biased_drift = [sys, n, bias, model](const Eigen::VectorXd& x, const std::vector<int>&) {
    return calcSmoothed(sys, x, n, [&](const std::vector<int>& sigma) {
      Eigen::VectorXd f = sys.evaluate(x, sigma, bias, model);
      if (f.size() != sys.size()) {
        throw std::runtime_error("SwitchedMechanicalSystem: evaluate returned the wrong size");
      }
      return f;
    });
  };
  return out;
}

OneSidedSeriesFields makeOneSidedSeriesFields(const SwitchedMechanicalSystem& sys,
                                              const PeriodicInput& input,
                                              const SeriesOptions& options,
                                              const ExactPullbackOptions& flow_options) {
  OneSidedSeriesFields out;
  out.branches = enumerateBranches(static_cast<int>(sys.switch_u.size()));
  SeriesOptions o = options;
  o.bracket_quadratic_coordinates = getVelocityIndices(sys);
  for (const std::vector<int>& sigma : out.branches) {
    out.series.push_back(makeFirstOrderSeriesFields(makeBranchDriftField(sys, sigma),
                                                    makeBranchControlField(sys, sigma), input, o));
  }
  out.flow_system = makePullbackSystem(sys, SpeedModel::Branch, input.getMean());
  out.flow_system.biased_drift = [](const Eigen::VectorXd&,
                                    const std::vector<int>&) -> Eigen::VectorXd {
    throw std::logic_error("one-sided weights: drift not needed");
  };
  out.input = input;
  out.flow_options = flow_options;
  out.scale = getScale(sys);
  out.quadratic_coordinates = getNonSwitchingVelocityIndices(sys);
  out.nq = sys.nq;
  out.bracket = options.bracket;
  out.control_derivatives = OneSidedSeriesFields::makeControlDerivativeCache();
  return out;
}

std::vector<std::array<double, 3>> calcOneSidedWeights(const OneSidedSeriesFields& fields,
                                                       const Eigen::VectorXd& x) {
  SwitchedFlow flow(fields.flow_system, x, fields.flow_options);
  const PeriodicInput& input = fields.input;
  const auto [s_min, s_max] = calcPrimitiveRange(input, fields.flow_options.samples_per_harmonic);
  const std::vector<double> breakpoints = calcPrimitiveBreakpoints(
      input, flow.calcCrossingLevels(s_min, s_max), fields.flow_options.samples_per_harmonic);
  const GaussLegendreRule rule = makeGaussLegendreRule(fields.weight_nodes);
  std::vector<std::array<double, 3>> mu(fields.branches.size(), {0.0, 0.0, 0.0});
  for (size_t p = 0; p + 1 < breakpoints.size(); ++p) {
    const double a = breakpoints[p];
    const double b = breakpoints[p + 1];
    const double half = 0.5 * (b - a);
    for (Eigen::Index i = 0; i < rule.nodes.size(); ++i) {
      const double t = 0.5 * (a + b) + half * rule.nodes(i);
      const double s = input.calcZeroMeanPrimitive(t);
      const double w = half * rule.weights(i);
      for (const FlowEvaluation& f : flow.calcFlowAllStarts(s, false)) {
        const auto it = std::find(fields.branches.begin(), fields.branches.end(), f.final_branch);
        auto& m = mu[it - fields.branches.begin()];
        m[0] += f.weight * w;
        m[1] += f.weight * w * s;
        m[2] += f.weight * w * 0.5 * s * s;
      }
    }
  }
  const double period = input.getPeriod();
  for (auto& m : mu) {
    for (double& v : m) v /= period;
  }
  // A branch that holds the whole period gets the exact moments <1>, <s> = 0, <s^2/2>; weights
  // at rounding level of the period moments are zero (so their brackets are not evaluated).
  const double s_size = std::max(std::abs(s_min), std::abs(s_max));
  for (auto& m : mu) {
    if (std::abs(m[0] - 1.0) <= 1e-13) {
      m = {1.0, input.getMeanOfPrimitive(), input.getMeanHalfSquareOfPrimitive()};
    }
    if (std::abs(m[0]) <= 1e-14) m[0] = 0.0;
    if (std::abs(m[1]) <= 1e-14 * s_size) m[1] = 0.0;
    if (std::abs(m[2]) <= 1e-14 * s_size * s_size) m[2] = 0.0;
  }
  return mu;
}

namespace {

struct StructuredBranchTerms {
  FieldValue biased_drift;
  FieldValue single_bracket;
  FieldValue double_bracket;
};

}  // namespace

struct OneSidedSeriesFields::ControlDerivativeCache {
  // Key: branch index and the bit patterns of q.
  std::map<std::pair<size_t, std::vector<std::uint64_t>>, MatrixEstimate> entries;
  static constexpr size_t kMaxEntries = 256;
  // Empty: full D b everywhere. Otherwise the q (bit patterns) of the full D b.
  std::set<std::vector<std::uint64_t>> full_at;
};

namespace {

std::vector<std::uint64_t> makePositionKey(const Eigen::VectorXd& x, int nq) {
  std::vector<std::uint64_t> q(static_cast<size_t>(nq));
  for (int i = 0; i < nq; ++i) std::memcpy(&q[i], &x(i), sizeof(double));
  return q;
}

}  // namespace

std::shared_ptr<OneSidedSeriesFields::ControlDerivativeCache>
OneSidedSeriesFields::makeControlDerivativeCache(const std::vector<Eigen::VectorXd>& full_at) {
  auto cache = std::make_shared<ControlDerivativeCache>();
  for (const Eigen::VectorXd& q : full_at) {
    cache->full_at.insert(makePositionKey(q, static_cast<int>(q.size())));
  }
  return cache;
}

namespace {

// D b (nu x nq) at the q of x on one branch: column j = the u rows of D Y e_j.
// Empty where the cache takes the full D b only at other q (the caller differentiates along
// its directions instead).
std::optional<MatrixEstimate> getControlDerivative(const OneSidedSeriesFields& fields,
                                                   size_t branch, const FirstOrderSeriesFields& f,
                                                   const Eigen::VectorXd& x) {
  const int n = static_cast<int>(x.size());
  const int nq = fields.nq;
  auto key = std::make_pair(branch, makePositionKey(x, nq));
  if (fields.control_derivatives && !fields.control_derivatives->full_at.empty() &&
      fields.control_derivatives->full_at.count(key.second) == 0) {
    return std::nullopt;
  }
  if (fields.control_derivatives) {
    const auto& entries = fields.control_derivatives->entries;
    const auto it = entries.find(key);
    if (it != entries.end()) return it->second;
  }
  MatrixEstimate db;
  db.value.resize(n - nq, nq);
  db.error.resize(n - nq, nq);
  for (int j = 0; j < nq; ++j) {
    const VectorEstimate c = calcDirectionalDerivative(f.control, x, Eigen::VectorXd::Unit(n, j),
                                                       fields.bracket.derivative);
    db.value.col(j) = c.value.tail(n - nq);
    db.error.col(j) = c.error.tail(n - nq);
    db.field_evaluations += c.field_evaluations;
  }
  if (fields.control_derivatives) {
    auto& cache = *fields.control_derivatives;
    if (cache.entries.size() >= cache.kMaxEntries) cache.entries.clear();
    cache.entries.emplace(std::move(key), db);
  }
  return db;
}

// The central differences of Z_0 along v at one step, and their floors (the values' errors and
// noise, and the rounding of the step itself).
struct CentralDifferences {
  Eigen::ArrayXd first, second, first_floor, second_floor;
};

// Z_0 at x (z, with its floor z_floor) and the line x + t v through it.
struct QuadraticLine {
  const VectorField& drift;
  const Eigen::VectorXd& x;
  const Eigen::VectorXd& v;
  const Eigen::VectorXd& z;
  Eigen::ArrayXd z_floor;
  double noise;
  double step_noise;
};

CentralDifferences calcCentralDifferences(const QuadraticLine& line, double step) {
  const FieldValue plus = line.drift.calcValueWithError(line.x + step * line.v);
  const FieldValue minus = line.drift.calcValueWithError(line.x - step * line.v);
  CentralDifferences d;
  d.first = (plus.value - minus.value).array() / (2 * step);
  d.second = (plus.value - 2 * line.z + minus.value).array() / (step * step);
  const Eigen::ArrayXd pm = plus.error.array().abs() + minus.error.array().abs() +
                            line.noise * (plus.value.array().abs() + minus.value.array().abs());
  d.first_floor = pm / (2 * step) + d.first.abs() * (line.step_noise / step);
  d.second_floor =
      (pm + 2 * line.z_floor) / (step * step) + d.second.abs() * (2 * line.step_noise / step);
  return d;
}

// d1 = D Z_0 v and d2 = D^2 Z_0 (v, v) with their errors e1, e2 (all zero when v = 0).
struct AlongControl {
  Eigen::VectorXd d1, d2, e1, e2;
};

AlongControl calcAlongControl(const OneSidedSeriesFields& fields, const FirstOrderSeriesFields& f,
                              const Eigen::VectorXd& x, const Eigen::VectorXd& v,
                              const FieldValue& biased_drift) {
  const int n = static_cast<int>(x.size());
  const DerivativeOptions& o = fields.bracket.derivative;
  const double noise = o.richardson.relative_noise;
  const double norm_v = calcScaledNorm(v, fields.scale);
  const Eigen::VectorXd& z = biased_drift.value;
  const Eigen::ArrayXd z_floor = biased_drift.error.array().abs() + noise * z.array().abs();
  AlongControl out{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n),
                   Eigen::VectorXd::Zero(n)};
  if (!(norm_v > 0)) return out;
  const double h = o.quadratic_step / norm_v;
  const double step_noise = kEps * calcScaledNorm(x, fields.scale) / norm_v;
  const QuadraticLine line{f.biased_drift, x, v, z, z_floor, noise, step_noise};
  const CentralDifferences full = calcCentralDifferences(line, h);
  Eigen::ArrayXd first_error = full.first_floor, second_error = full.second_floor;
  if (o.check_quadratic) {
    const CentralDifferences half = calcCentralDifferences(line, h / 2);
    const double factor = o.richardson.safety_factor * 4.0 / 3.0;
    first_error = first_error.max(factor * (full.first - half.first).abs());
    second_error = second_error.max(factor * (full.second - half.second).abs());
  }
  out.d1 = full.first.matrix();
  out.d2 = full.second.matrix();
  out.e1 = first_error.matrix();
  out.e2 = second_error.matrix();
  return out;
}

// D b w along the q-direction w only, where no cached D b(q) is at hand: a tableau of Y, and
// |D b| e_w by a rough probe (two rows, as for nested brackets) along |e_w| scaled up to the
// size of w.
VectorEstimate calcControlDerivativeAlong(const OneSidedSeriesFields& fields,
                                          const FirstOrderSeriesFields& f, const Eigen::VectorXd& x,
                                          const Eigen::VectorXd& w_q,
                                          const Eigen::VectorXd& w_error) {
  const int n = static_cast<int>(x.size());
  const int nq = fields.nq;
  const int nu = n - nq;
  const DerivativeOptions& o = fields.bracket.derivative;
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
  w.head(nq) = w_q;
  const VectorField& control = f.control;
  VectorEstimate d = calcDirectionalDerivative(control, x, w, o);
  d.value.head(nq).setZero();
  d.error.head(nq).setZero();
  const double norm_w = calcScaledNorm(w, fields.scale);
  if (norm_w > 0 && w_error.cwiseAbs().maxCoeff() > 0) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    e.head(nq) = w_error.cwiseAbs();
    const double ratio = calcScaledNorm(e, fields.scale) / norm_w;
    DerivativeOptions probe = o;
    probe.richardson.max_levels = 2;
    probe.richardson.min_levels = 2;
    const VectorEstimate de = calcDirectionalDerivative(control, x, e / ratio, probe);
    d.error.tail(nu) += ratio * 2.0 * (de.value.tail(nu).cwiseAbs() + de.error.tail(nu));
  }
  return d;
}

// D b w for a q-direction w with its error e_w: the u rows of D Y [w; 0] (Y has no q rows),
// from the cached D b(q) of this branch when there is one.
VectorEstimate calcControlDerivative(const OneSidedSeriesFields& fields,
                                     const FirstOrderSeriesFields& f, const Eigen::VectorXd& x,
                                     const std::optional<MatrixEstimate>& full,
                                     const Eigen::VectorXd& w_q, const Eigen::VectorXd& w_error) {
  if (!full) return calcControlDerivativeAlong(fields, f, x, w_q, w_error);
  const int n = static_cast<int>(x.size());
  const int nq = fields.nq;
  const int nu = n - nq;
  const MatrixEstimate& db = *full;
  VectorEstimate d;
  d.value = Eigen::VectorXd::Zero(n);
  d.error = Eigen::VectorXd::Zero(n);
  d.value.tail(nu) = db.value * w_q;
  d.error.tail(nu) = db.error * w_q.cwiseAbs() + db.value.cwiseAbs() * w_error.cwiseAbs() +
                     (nq + 2) * kEps * (db.value.cwiseAbs() * w_q.cwiseAbs());
  return d;
}

// The terms of one branch from the structure (see the header). Z_0 is exactly quadratic along
// v = [0; b]: with Z_0(x + t v) = z + t d1 + (t^2 / 2) d2, the central differences
//   D_h = (Z_0(x + h v) - Z_0(x - h v)) / (2 h),  S_h = (Z_0(x + h v) - 2 z + Z_0(x - h v)) / h^2
// are exact for every h; the half step checks it (a cubic or quartic term c t^k changes them
// by (3/4) of their own error between h and h/2, hence the (4/3) factor of the estimate).
StructuredBranchTerms calcStructuredBranchTerms(const OneSidedSeriesFields& fields, size_t branch,
                                                const FirstOrderSeriesFields& f,
                                                const Eigen::VectorXd& x, bool need_double) {
  const int n = static_cast<int>(x.size());
  const int nq = fields.nq;
  const int nu = n - nq;
  StructuredBranchTerms out;
  out.biased_drift = f.biased_drift.calcValueWithError(x);
  const FieldValue y = f.control.calcValueWithError(x);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
  v.tail(nu) = y.value.tail(nu);
  const AlongControl a = calcAlongControl(fields, f, x, v, out.biased_drift);
  const Eigen::VectorXd& z = out.biased_drift.value;

  const std::optional<MatrixEstimate> full = getControlDerivative(fields, branch, f, x);
  const VectorEstimate db_z =
      calcControlDerivative(fields, f, x, full, z.head(nq), out.biased_drift.error.head(nq));
  out.single_bracket.value = a.d1;
  out.single_bracket.error = a.e1;
  out.single_bracket.value.tail(nu) -= db_z.value.tail(nu);
  out.single_bracket.error.tail(nu) +=
      db_z.error.tail(nu) + 2 * kEps * (a.d1.tail(nu).cwiseAbs() + db_z.value.tail(nu).cwiseAbs());
  if (need_double) {
    const VectorEstimate db_d1 =
        calcControlDerivative(fields, f, x, full, a.d1.head(nq), a.e1.head(nq));
    out.double_bracket.value = a.d2;
    out.double_bracket.error = a.e2;
    out.double_bracket.value.head(nq).setZero();  // q rows: D_u of N(q) u along b twice
    out.double_bracket.value.tail(nu) -= 2 * db_d1.value.tail(nu);
    out.double_bracket.error.tail(nu) +=
        2 * db_d1.error.tail(nu) +
        2 * kEps * (a.d2.tail(nu).cwiseAbs() + 2 * db_d1.value.tail(nu).cwiseAbs());
  } else {
    out.double_bracket.value = Eigen::VectorXd::Zero(n);
    out.double_bracket.error = Eigen::VectorXd::Zero(n);
  }
  return out;
}

}  // namespace

SeriesAverageTerms calcOneSidedSeriesTerms(const OneSidedSeriesFields& fields,
                                           const Eigen::VectorXd& x) {
  const int n = static_cast<int>(x.size());
  const std::vector<std::array<double, 3>> mu = calcOneSidedWeights(fields, x);
  VectorEstimate drift = zeroEstimate(n);
  VectorEstimate single = zeroEstimate(n);
  VectorEstimate dbl = zeroEstimate(n);
  for (size_t i = 0; i < fields.branches.size(); ++i) {
    const FirstOrderSeriesFields& f = fields.series[i];
    if (fields.structured_brackets) {
      if (mu[i][0] == 0 && mu[i][1] == 0 && mu[i][2] == 0) continue;
      const StructuredBranchTerms b = calcStructuredBranchTerms(fields, i, f, x, mu[i][2] != 0);
      if (mu[i][0] != 0) addScaled(drift, mu[i][0], b.biased_drift);
      if (mu[i][1] != 0) addScaled(single, mu[i][1], b.single_bracket);
      if (mu[i][2] != 0) addScaled(dbl, mu[i][2], b.double_bracket);
      continue;
    }
    if (mu[i][0] != 0) addScaled(drift, mu[i][0], f.biased_drift.calcValueWithError(x));
    if (mu[i][1] != 0) addScaled(single, mu[i][1], f.single_bracket.calcValueWithError(x));
    if (mu[i][2] != 0) addScaled(dbl, mu[i][2], f.double_bracket.calcValueWithError(x));
  }
  return sumTerms(std::move(drift), std::move(single), std::move(dbl));
}

SeriesAverageTerms calcSmoothedSeriesTerms(const SmoothedSeriesFields& fields,
                                           const Eigen::VectorXd& x) {
  const int n = static_cast<int>(x.size());
  const FirstOrderSeriesFields& f = fields.series;
  VectorEstimate drift = toEstimate(f.biased_drift.calcValueWithError(x));
  VectorEstimate single = zeroEstimate(n);
  VectorEstimate dbl = zeroEstimate(n);
  // <s> = 0 by construction: the single bracket is then not evaluated.
  if (f.mean_primitive != 0) {
    addScaled(single, f.mean_primitive, f.single_bracket.calcValueWithError(x));
  }
  if (f.mean_half_square_primitive != 0) {
    addScaled(dbl, f.mean_half_square_primitive, f.double_bracket.calcValueWithError(x));
  }
  return sumTerms(std::move(drift), std::move(single), std::move(dbl));
}

VectorField makeOneSidedAverageField(const OneSidedSeriesFields& fields) {
  const int n = static_cast<int>(fields.scale.size());
  return VectorField::fromFunctionWithError(n,
                                            [fields](const Eigen::VectorXd& x) {
                                              const SeriesAverageTerms t =
                                                  calcOneSidedSeriesTerms(fields, x);
                                              return FieldValue{t.average.value, t.average.error};
                                            })
      .withScale(fields.scale)
      .withQuadraticCoordinates(fields.quadratic_coordinates);
}

}  // namespace flapbody::averaging
