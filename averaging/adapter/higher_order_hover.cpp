#include "averaging/adapter/higher_order_hover.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "averaging/adapter/mirror_coordinates.h"
#include "plugin/model_error.h"

namespace flapbody::averaging {

std::string toString(OperatingPointChoice choice) {
  return choice == OperatingPointChoice::Paper ? "paper" : "symmetric";
}

namespace {

void requireFreeFlaps(const SwitchedMechanicalSystem& sys, const AveragingSettings& s) {
  for (const auto& [name, value] : s.at)
    for (int k : sys.switch_u)
      if (name == sys.names[k])
        throw CoordinateError(CoordinateError::Kind::Fixed, name, sys.names,
                              "operating point coordinate '" + name +
                                  "': the flap positions are set by the symmetric operating "
                                  "point (phi_bar = -epsilon); give them at the paper point");
}

// The symmetric hover: the paper point's state with the flap positions at -epsilon_k,
// epsilon_k = |b_k(x)| max |S(t)| at that point (a fixed point: b depends on the flap angle).
Eigen::VectorXd calcSymmetricState(const FlapModel& model, const SwitchedMechanicalSystem& sys,
                                   const AveragingSettings& s, const AveragedTrim& paper,
                                   CoordinateValues& positions) {
  requireFreeFlaps(sys, s);
  const double amplitude = calcSecondPrimitiveAmplitude(makeInput(model, paper));
  Eigen::VectorXd x = paper.state;
  constexpr int kMaxIterations = 50;
  constexpr double kTolerance = 1e-12;  // rad
  for (int it = 0; it < kMaxIterations; ++it) {
    const Eigen::VectorXd b = calcControl(sys, x);
    double change = 0;
    for (int k : sys.switch_u) {
      const double target = -std::abs(b[sys.nq + k]) * amplitude;
      change = std::max(change, std::abs(target - x[k]));
      x[k] = target;
    }
    if (change <= kTolerance) {
      positions.clear();
      for (int k : sys.switch_u) positions.push_back({sys.names[k], x[k]});
      return x;
    }
  }
  throw std::runtime_error(
      "the symmetric operating point: phi_bar = -epsilon did not converge in " +
      std::to_string(kMaxIterations) + " iterations");
}

/// The balance row's root near the first-order trim U_1 when the secant iteration missed it:
/// the row sampled over [U_1 / 2, 2 U_1]; a sign change between two samples is closed by the
/// Illinois variant of regula falsi (never leaves its bracket). Without a sign change there is
/// no root there, and `note` says so with the row's range.
struct BalanceSearch {
  bool found = false;
  double U = 0;
  int evaluations = 0;
  double at_U1 = 0;  ///< the row at U_1
  std::string note;
};

template <class Row>
BalanceSearch searchBalanceRow(const Row& row, double U1, double tolerance, int k) {
  BalanceSearch out;
  const std::vector<double> f = {0.5, 0.75, 1.0, 1.5, 2.0};
  std::vector<double> r;
  for (double x : f) r.push_back(row(U1 * x));
  out.evaluations = static_cast<int>(f.size());
  out.at_U1 = r[2];
  const double lo = *std::min_element(r.begin(), r.end());
  const double hi = *std::max_element(r.begin(), r.end());
  for (size_t i = 0; i + 1 < f.size(); ++i) {
    if (!(r[i] * r[i + 1] <= 0)) continue;
    double a = U1 * f[i], b = U1 * f[i + 1], ra = r[i], rb = r[i + 1];
    for (int it = 0; it < 60; ++it) {
      const double c = (a * rb - b * ra) / (rb - ra);
      const double rc = row(c);
      ++out.evaluations;
      if (std::abs(rc) <= tolerance) {
        out.found = true;
        out.U = c;
        return out;
      }
      if (rc * rb < 0) {
        a = b, ra = rb;  // the root lies between b and c
      } else {
        ra *= 0.5;  // a is kept again: halving its value stops one-sided convergence
      }
      b = c, rb = rc;
    }
    out.note = "the row changes sign between U = " + formatNumber(U1 * f[i]) + " and " +
               formatNumber(U1 * f[i + 1]) + " but regula falsi did not reach the tolerance";
    return out;
  }
  out.note = "the row stays between " + formatNumber(lo) + " and " + formatNumber(hi) +
             " for U in [U_1/2, 2 U_1] (U_1 = " + formatNumber(U1) +
             ", the first-order trim): at order " + std::to_string(k) +
             " no U near the first-order trim balances it for this model";
  return out;
}

/// The averaging of the chosen method: the series (truncated pullback of the construction's
/// fields) or the exact pullback of the branch fields (exact_higher_order.h), both on the same
/// branch-field fits.
class HigherOrderMethod {
 public:
  HigherOrderMethod(const SwitchedMechanicalSystem& sys, const Eigen::VectorXd& x_fit,
                    const HigherOrderSettings& settings, const FirstOrderOptions& fo)
      : exact_(settings.averaging.method == AveragingMethod::Exact) {
    if (exact_) {
      ExactHigherOrderOptions eo;
      eo.fit = settings.fit;
      pullback_ = std::make_unique<ExactHigherOrderAveraging>(sys, x_fit, eo);
    } else {
      HigherOrderSeriesOptions ho;
      ho.construction = fo.construction;
      ho.smoothing = fo.smoothing;
      ho.fit = settings.fit;
      series_ = std::make_unique<HigherOrderSeriesAveraging>(sys, x_fit, ho);
    }
  }
  bool isExact() const { return exact_; }
  FieldValue calcValue(const Eigen::VectorXd& x, const PeriodicInput& input, int k,
                       bool with_error) {
    return exact_ ? pullback_->calcValue(x, input, k, with_error)
                  : series_->calcValue(x, input, k, with_error);
  }
  HigherOrderAnalysis analyze(const Eigen::VectorXd& x, const PeriodicInput& input, int order) {
    return exact_ ? pullback_->analyze(x, input, order) : series_->analyze(x, input, order);
  }
  double getQuadraticDeviation() const {
    return exact_ ? pullback_->getQuadraticDeviation() : series_->getQuadraticDeviation();
  }
  double getFitResidual() const {
    return exact_ ? pullback_->getFitResidual() : series_->getFitResidual();
  }
  long getSystemEvaluations() const {
    return exact_ ? pullback_->getSystemEvaluations() : series_->getSystemEvaluations();
  }

 private:
  bool exact_;
  std::unique_ptr<HigherOrderSeriesAveraging> series_;
  std::unique_ptr<ExactHigherOrderAveraging> pullback_;
};

/// The balance row: the velocity row the input must balance, i.e. the largest (scaled) drift at
/// tau = 0 (the weight: heave acceleration -g for a hover).
int findBalanceRow(const SwitchedMechanicalSystem& sys, const Eigen::VectorXd& x,
                   const Eigen::VectorXd& rate_scale) {
  const Eigen::VectorXd z = calcDrift(sys, x, SpeedModel::Branch);
  int row = sys.nq;
  for (int i = sys.nq; i < sys.size(); ++i)
    if (std::abs(z[i]) / rate_scale[i] > std::abs(z[row]) / rate_scale[row]) row = i;
  return row;
}

/// U from the balance row of Lambda_1 + .. + Lambda_k at the state x: secant iteration from U_1
/// and U_1 (1 + 1e-3) (one evaluation per step; the row is a low-degree polynomial in U).
double solveBalanceU(HigherOrderMethod& method, const FlapModel& model, const Eigen::VectorXd& x,
                     const AveragedTrim& first, int row, const std::string& row_name,
                     double tolerance, int k, int& iterations) {
  constexpr int kMaxNewton = 30;
  auto row_value = [&](double U) {
    return method.calcValue(x, makeInput(model, U, first.bias), k, false).value[row];
  };
  double U0 = first.U, U1 = first.U * (1 + 1e-3);
  double r0 = row_value(U0), r1 = row_value(U1);
  bool converged = std::abs(r0) <= tolerance;
  if (converged) U1 = U0, r1 = r0;
  iterations = 0;
  constexpr double kBalanceRange = 4;  // the secant's U stays within U_1 / 4 .. 4 U_1
  for (; iterations < kMaxNewton && !converged; ++iterations) {
    if (!(std::abs(r1 - r0) > 0)) break;
    const double U2 = U1 - r1 * (U1 - U0) / (r1 - r0);
    // Far from the first-order trim the series is no longer about this hover: stop and say why
    // (searchBalanceRow), rather than follow the secant to U ~ 0 or beyond.
    if (!(U2 > first.U / kBalanceRange && U2 < first.U * kBalanceRange)) break;
    U0 = U1;
    r0 = r1;
    U1 = U2;
    r1 = row_value(U1);
    converged = std::abs(r1) <= tolerance;
  }
  if (converged && U1 > 0) return U1;
  const BalanceSearch search = searchBalanceRow(row_value, first.U, tolerance, k);
  iterations += search.evaluations;
  if (search.found) return search.U;
  // Why: Lambda_1 alone balances the row at U_1; what the higher orders add there, against it.
  const double first_only =
      method.calcValue(x, makeInput(model, first.U, first.bias), 1, false).value[row];
  const std::string reason =
      k >= 2 && search.note.rfind("the row stays", 0) == 0
          ? "; at U_1 Lambda_1 alone gives " + formatNumber(first_only) + " and Lambda_2.." +
                "Lambda_" + std::to_string(k) + " add " + formatNumber(search.at_U1 - first_only) +
                ": the higher-order terms take more from the row than the first-order lift gives "
                "back as U grows (the truncated series is not small here, "
                "docs/AVERAGING_HIGHER_ORDER.md)"
          : "";
  throw std::runtime_error("order-" + std::to_string(k) + " balance: U did not converge from the " +
                           row_name + " row (last U = " + formatNumber(U1) + ", residual " +
                           formatNumber(r1) + "); " + search.note + reason +
                           "; the orders below it and `flapbody floquet` still apply");
}

/// The paper's second-order balance: the state kept at the (first-order) averaged equilibrium
/// and U solved from the balance row (the velocity row in which U acts most: lift against weight
/// for a hover). Lambda_2 adds position-row terms that a zero-velocity state cannot balance
/// (eq. 22 "ruins the mechanical structure"); the full residual of Lambda_1 + .. + Lambda_k is
/// reported beside it (trim.trim.residual).
void trimByBalanceRow(const FlapModel& model, const SwitchedMechanicalSystem& sys,
                      const Eigen::VectorXd& rate_scale, HigherOrderMethod& method, int order,
                      std::optional<double>& first_balance_U, HigherOrderStability& out) {
  const AveragedTrim& first = out.first_order_trim;
  const Eigen::VectorXd x1 = out.trim.state;
  const int row = findBalanceRow(sys, x1, rate_scale);
  out.balance_row = sys.names[row];
  const double tolerance = 1e-12 * rate_scale[row];
  int iterations = 0;
  const double U =
      solveBalanceU(method, model, x1, first, row, out.balance_row, tolerance, order, iterations);
  if (method.isExact() && order >= 2) {
    // The same balance with Lambda_1 of the same (branch) fields: isolates what Lambda_2..k
    // change from what the speed model changes (the first-order trim uses the physical one).
    // The same for every order at this point: solved once.
    int first_iterations = 0;
    if (!first_balance_U)
      first_balance_U = solveBalanceU(method, model, x1, first, row, out.balance_row, tolerance, 1,
                                      first_iterations);
    out.first_order_balance_U = *first_balance_U;
  } else {
    out.first_order_balance_U = first.U;
  }
  const FieldValue full = method.calcValue(x1, makeInput(model, U, first.bias), order, true);
  TrimResult& t = out.trim.trim;
  out.trim.U = U;
  t.parameters = Eigen::VectorXd::Constant(1, U);
  t.residual = full.value;
  t.residual_error = full.error;
  t.scaled_residual = full.value.cwiseQuotient(rate_scale);
  t.residual_norm = t.scaled_residual.cwiseAbs().maxCoeff();
  t.iterations = iterations;
  t.converged = true;
  t.stop_reason = "U from the " + out.balance_row + " row, state of the first-order trim";
  t.residual_history = {};
  out.trim.U_total = out.trim.U * static_cast<double>(model.getActuated().size());
  out.trim.relative_difference = out.trim.U_eq19 > 0 ? out.trim.U / out.trim.U_eq19 - 1 : 0;
  out.trim_relative_to_first_order = out.trim.U / first.U - 1;
  out.trim_relative_to_first_order_balance = out.trim.U / out.first_order_balance_U - 1;
}

/// At a given U the residual that matters is the whole order-k field's, not Lambda_1's.
void setOrderKResidual(const SwitchedMechanicalSystem& sys, const Eigen::VectorXd& rate_scale,
                       HigherOrderStability& out) {
  Eigen::VectorXd value = Eigen::VectorXd::Zero(sys.size());
  Eigen::VectorXd error = Eigen::VectorXd::Zero(sys.size());
  for (const auto& term : out.analysis.lambda) {
    value += term.value;
    if (term.error.size()) error += term.error.cwiseAbs();
  }
  setEvaluatedResidual(out.trim, value, error, rate_scale);
}

/// The stability of A_1 + .. + A_k for every k up to the order, in the model's coordinates and,
/// where the model's mirror is verified (plugin/model_structure.h), in symmetric coordinates.
void analyzeCumulativeJacobians(const FlapModel& model, const SwitchedMechanicalSystem& sys,
                                int order, HigherOrderStability& out) {
  StabilityOptions so;
  so.coordinate_names = sys.names;
  so.label_scale = sys.scale;
  MatrixEstimate cumulative;
  cumulative.value = Eigen::MatrixXd::Zero(sys.size(), sys.size());
  cumulative.error = Eigen::MatrixXd::Zero(sys.size(), sys.size());
  const MirrorCoordinates mirror = findMirrorCoordinates(model.getStructure());
  out.has_symmetric = mirror.available;
  out.symmetric_note = mirror.note;
  for (int k = 0; k < order; ++k) {
    cumulative.value += out.analysis.jacobian[k].value;
    cumulative.error += out.analysis.jacobian[k].error;
    out.A_by_order.push_back(cumulative);
    out.stability_by_order.push_back(analyzeJacobian(cumulative, so));
    if (mirror.available)
      out.symmetric_by_order.push_back(decomposeSymmetric(cumulative, mirror.spec, so));
  }
  out.stability = out.stability_by_order.back();
  if (mirror.available) out.symmetric = out.symmetric_by_order.back();
}

}  // namespace

CoordinateValues findSymmetricOperatingPoint(const FlapModel& model,
                                             const AveragingSettings& settings, double& U,
                                             CoordinateValues* positions) {
  const SwitchedMechanicalSystem sys = makeSwitchedSystem(model);
  requireFreeFlaps(sys, settings);
  const AveragedTrim paper = calcAveragedTrim(model, settings);
  CoordinateValues p;
  calcSymmetricState(model, sys, settings, paper, p);
  CoordinateValues at = settings.at;
  at.insert(at.end(), p.begin(), p.end());
  if (positions) *positions = p;
  U = paper.U;
  return at;
}

namespace {

void requireOrder(int order) {
  if (order < 1 || order > 3)
    throw std::invalid_argument("the averaging order must be 1, 2 or 3 (got " +
                                std::to_string(order) + ")");
}

/// What every order at one operating point shares: the first-order trim, the point, the
/// method's fits and jets, and the first-order balance of its fields.
struct SharedPoint {
  SwitchedMechanicalSystem sys;
  Eigen::VectorXd rate_scale;
  HigherOrderStability base;  ///< operating point, first-order trim, trim = first at the point
  std::unique_ptr<HigherOrderMethod> method;
  std::optional<double> first_balance_U;
};

SharedPoint makeSharedPoint(const FlapModel& model, const HigherOrderSettings& settings,
                            const AveragedTrim* first_order_trim) {
  const bool symmetric = settings.operating_point == OperatingPointChoice::Symmetric;
  SharedPoint p{makeSwitchedSystem(model), {}, {}, nullptr, std::nullopt};
  const FirstOrderOptions fo = makeFirstOrderOptions(model, settings.averaging);
  p.rate_scale = p.sys.scale * getScales(model).rate;
  HigherOrderStability& out = p.base;
  out.operating_point = settings.operating_point;
  out.method = settings.averaging.method;
  // The operating point: the first-order trim's state, or the symmetric hover beside it.
  if (symmetric) requireFreeFlaps(p.sys, settings.averaging);
  out.first_order_trim =
      first_order_trim ? *first_order_trim : calcAveragedTrim(model, settings.averaging);
  const AveragedTrim& first = out.first_order_trim;
  Eigen::VectorXd x_point = first.state;
  if (symmetric)
    x_point =
        calcSymmetricState(model, p.sys, settings.averaging, first, out.operating_point_positions);
  p.method = std::make_unique<HigherOrderMethod>(p.sys, x_point, settings, fo);
  out.trim = first;
  out.trim.state = x_point;
  if (symmetric)
    for (size_t k = 0; k < p.sys.switch_u.size(); ++k)
      out.trim.epsilon[k] = -x_point[p.sys.switch_u[k]];
  // Without lift (U_eq19 = 0) the first-order U is the model's amplitude, not a balance of the
  // weight: the higher orders are evaluated there, and their residual says whether the
  // first-order equilibrium still is one. Where the caller chose the trim's unknowns, U is
  // re-balanced only if it is one of them.
  const auto& chosen = settings.averaging.unknowns;
  out.trimmed = chosen ? chosen->U : !settings.averaging.U && first.U_eq19 > 0;
  return p;
}

/// Whether order k moves U away from the point's (a balance at order >= 2 or at the symmetric
/// point); otherwise every order is evaluated at the same state and U.
bool needsBalance(const SharedPoint& p, int order) {
  return p.base.trimmed &&
         (order >= 2 || p.base.operating_point == OperatingPointChoice::Symmetric);
}

/// The analysis truncated at order k: the Lambda_j, D Lambda_j and terms with j <= k.
HigherOrderAnalysis truncateAnalysis(const HigherOrderAnalysis& a, int k) {
  HigherOrderAnalysis out = a;
  out.order = k;
  out.lambda.resize(k);
  out.jacobian.resize(k);
  out.terms.clear();
  for (const auto& t : a.terms)
    if (t.order <= k) out.terms.push_back(t);
  out.total.value = Eigen::VectorXd::Zero(a.total.value.size());
  out.total.error = out.total.value;
  out.total_jacobian.value =
      Eigen::MatrixXd::Zero(a.total_jacobian.value.rows(), a.total_jacobian.value.cols());
  out.total_jacobian.error = out.total_jacobian.value;
  for (int j = 0; j < k; ++j) {
    out.total.value += out.lambda[j].value;
    out.total.error += out.lambda[j].error;
    out.total_jacobian.value += out.jacobian[j].value;
    out.total_jacobian.error += out.jacobian[j].error;
  }
  return out;
}

/// The order-k result from its analysis (at p.base's point, or at the order's balance).
HigherOrderStability finishOrder(const FlapModel& model, SharedPoint& p, HigherOrderStability h,
                                 HigherOrderAnalysis analysis) {
  h.analysis = std::move(analysis);
  if (!h.trimmed) setOrderKResidual(p.sys, p.rate_scale, h);
  analyzeCumulativeJacobians(model, p.sys, h.order, h);
  h.fit_quadratic_deviation = p.method->getQuadraticDeviation();
  h.fit_residual = p.method->getFitResidual();
  h.system_evaluations = h.first_order_trim.system_evaluations + p.method->getSystemEvaluations();
  return h;
}

/// Order k at its own balance (or at the point when it needs none).
HigherOrderStability calcOneOrder(const FlapModel& model, const HigherOrderSettings& settings,
                                  SharedPoint& p, int order) {
  HigherOrderStability h = p.base;
  h.order = order;
  if (needsBalance(p, order))
    trimByBalanceRow(model, p.sys, p.rate_scale, *p.method, order, p.first_balance_U, h);
  tellProgress(settings.averaging, "stability: Lambda_1..Lambda_" + std::to_string(order) +
                                       " and their Jacobians at the operating point");
  HigherOrderAnalysis a = p.method->analyze(h.trim.state, makeInput(model, h.trim), order);
  return finishOrder(model, p, std::move(h), std::move(a));
}

}  // namespace

BalanceRowCurve calcBalanceRowCurve(const FlapModel& model, const HigherOrderSettings& settings,
                                    const std::vector<double>& factors) {
  requireOrder(settings.order);
  SharedPoint p = makeSharedPoint(model, settings, nullptr);
  const AveragedTrim& first = p.base.first_order_trim;
  const Eigen::VectorXd& x = p.base.trim.state;
  const int row = findBalanceRow(p.sys, x, p.rate_scale);
  BalanceRowCurve out;
  out.row = p.sys.names[row];
  out.U_first_order = first.U;
  for (double f : factors) {
    const double U = f * first.U;
    out.U.push_back(U);
    out.value.push_back(
        p.method->calcValue(x, makeInput(model, U, first.bias), settings.order, false).value[row]);
  }
  return out;
}

HigherOrderStability calcHigherOrderStability(const FlapModel& model,
                                              const HigherOrderSettings& settings) {
  requireOrder(settings.order);
  SharedPoint p = makeSharedPoint(model, settings, nullptr);
  return calcOneOrder(model, settings, p, settings.order);
}

std::vector<HigherOrderAtOrder> calcHigherOrderStabilities(const FlapModel& model,
                                                           const HigherOrderSettings& settings,
                                                           const std::vector<int>& orders,
                                                           const AveragedTrim* first_order_trim) {
  for (int k : orders) requireOrder(k);
  if (!std::is_sorted(orders.begin(), orders.end()))
    throw std::invalid_argument("calcHigherOrderStabilities: orders must be ascending");
  std::vector<HigherOrderAtOrder> out;
  if (orders.empty()) return out;
  SharedPoint p = makeSharedPoint(model, settings, first_order_trim);
  // The orders evaluated at the point itself share one analysis of the highest of them (exact
  // method: its lower-order terms and their difference columns come out bitwise the same). The
  // series' coefficient derivatives are one Richardson tableau over every order's coefficients,
  // which stops at another step with the third order's in it (the hawkmoth's order-2 flap-rate
  // damping at the orbit's t = 0 state moved by 1.2 times its error estimate): analysed per order.
  int shared_order = 0;
  for (int k : orders)
    if (!needsBalance(p, k) && p.method->isExact()) shared_order = k;
  std::optional<HigherOrderAnalysis> shared;
  for (int k : orders) {
    HigherOrderAtOrder r;
    r.order = k;
    try {
      if (needsBalance(p, k) || shared_order == 0) {
        r.stability = calcOneOrder(model, settings, p, k);
      } else {
        if (!shared) {
          tellProgress(settings.averaging, "stability: Lambda_1..Lambda_" +
                                               std::to_string(shared_order) +
                                               " and their Jacobians at the operating point");
          shared =
              p.method->analyze(p.base.trim.state, makeInput(model, p.base.trim), shared_order);
        }
        HigherOrderStability h = p.base;
        h.order = k;
        r.stability = finishOrder(model, p, std::move(h), truncateAnalysis(*shared, k));
      }
    } catch (const std::exception& e) {  // this order alone: the others keep their results
      r.not_available = e.what();
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace flapbody::averaging
