#include "averaging/adapter/averaged_hover.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "averaging/adapter/mirror_coordinates.h"
#include "plugin/hover_figures.h"
#include "plugin/model_error.h"
#include "plugin/model_structure.h"

namespace flapbody::averaging {

FirstOrderOptions makeFirstOrderOptions(const FlapModel& model, const AveragingSettings& s) {
  FirstOrderOptions o;
  o.method = s.method;
  if (s.method == AveragingMethod::Exact && (s.construction || s.smoothing))
    throw std::invalid_argument(
        "a series construction and a smoothing time n apply to the series method only (the exact "
        "pullback uses the model as simulated and has no smoothing parameter)");
  o.construction = s.smoothing ? SeriesConstruction::Smoothed
                               : s.construction.value_or(SeriesConstruction::OneSided);
  if (s.smoothing && s.construction == SeriesConstruction::OneSided)
    throw std::invalid_argument(
        "a smoothing time n implies the smoothed construction, not one-sided");
  if (o.construction == SeriesConstruction::Smoothed) {
    if (s.smoothing) {
      if (!(*s.smoothing > 0) || !std::isfinite(*s.smoothing))
        throw std::invalid_argument(
            "the smoothing time n must be a positive number of seconds (got " +
            formatNumber(*s.smoothing) + ")");
      o.smoothing = *s.smoothing;
    } else {
      o.smoothing = calcDefaultSmoothing(getScales(model).rate);
    }
  }
  return o;
}

PeriodicInput makeInput(const FlapModel& model, double U) {
  return makeInput(model, U, model.getDescription().stroke->bias);
}

PeriodicInput makeInput(const FlapModel& model, const AveragedTrim& trim) {
  return makeInput(model, trim.U, trim.bias);
}

PeriodicInput makeInput(const FlapModel& model, double U, double bias) {
  const auto& stroke = *model.getDescription().stroke;
  const int k = static_cast<int>(
      std::max(stroke.harmonics_cos.size(), std::max<size_t>(1, stroke.harmonics_sin.size())));
  Eigen::VectorXd a = Eigen::VectorXd::Zero(k), b = Eigen::VectorXd::Zero(k);
  for (size_t i = 0; i < stroke.harmonics_cos.size(); ++i) a[i] = stroke.harmonics_cos[i];
  for (size_t i = 0; i < stroke.harmonics_sin.size(); ++i) b[i] = stroke.harmonics_sin[i];
  a[0] += U;
  return PeriodicInput(stroke.getOmega(), bias, a, b);
}

namespace {

/// The state part of a trim problem of sys: positions given at the operating point, velocities
/// solved, every coordinate scaled; x-dot scales are the coordinate scale over the flapping
/// time scale 1/Omega.
void setStateOfTrimProblem(const SwitchedMechanicalSystem& sys, const SimbodyScales& scales,
                           const Eigen::VectorXd& operating_point, TrimProblem& p) {
  p.position_count = sys.nq;
  p.velocity_count = sys.nu;
  p.operating_point = operating_point;
  p.coordinate_names = sys.names;
  p.state_scale = sys.scale;
  p.residual_scale = sys.scale * scales.rate;
}

/// A model without lift (no wings, or k_L = 0: a forced pendulum, a slider): the amplitude is
/// the model's (<flapbody:stroke amplitude>) and only the mean velocities are solved for, so
/// that the result is still an averaged equilibrium where one exists (the weight must then be
/// carried by the bias tau_0 or by a support), and its residual says so where none does.
template <class Lambda>
void solveEquilibriumAtModelAmplitude(const FlapModel& model, const SwitchedMechanicalSystem& sys,
                                      const SimbodyScales& scales, Lambda& lambda,
                                      AveragedTrim& out) {
  const auto& stroke = model.getDescription().stroke;
  if (!stroke || !stroke->amplitude) throw NoLiftError(model.getDescription().file);
  out.U = *stroke->amplitude;
  TrimProblem p;
  p.function_with_error = [&](const Eigen::VectorXd& x, const Eigen::VectorXd&) {
    const FirstOrderAverage a = lambda(x, out.U);
    return FieldValue{a.average.value, a.average.error};
  };
  setStateOfTrimProblem(sys, scales, out.operating_point, p);
  TrimOptions to;
  to.residual_tolerance = 1e-9;
  to.jacobian_at_solution = false;
  out.trim = solveTrimOrThrow(p, to);
  out.trim.parameters = Eigen::VectorXd::Constant(1, out.U);
  out.trim.stop_reason += " (U = the model's amplitude: no lift to trim it against the weight)";
  out.state = out.trim.state;
  out.epsilon = lambda(out.state, out.U).flap_excursion;
}

/// The trim again with the bias tau_0 and the mean flap angles among the unknowns (header
/// comment), from the failed trim's U; the bias enters Lambda_1 through Z_0 = Z + tau_0 Y.
/// Throws the first TrimError when the model has no flap angle to move, and a TrimError
/// naming both attempts when this one fails too.
TrimResult solveWithMomentBalance(const FlapModel& model, TrimProblem p, TrimOptions to,
                                  const TrimError& first, AveragedTrim& out) {
  const ModelStructure& st = model.getStructure();
  for (const SwitchStructure& sw : st.switches)
    if (sw.flap_q >= 0) p.position_unknowns.push_back(sw.flap_q);
  if (p.position_unknowns.empty()) throw first;
  const auto base = p.function_with_error;
  p.function_with_error = [&out, base](const Eigen::VectorXd& x, const Eigen::VectorXd& P) {
    out.bias = P[1];
    return base(x, P.head(1));
  };
  const TrimResult& failed = first.result();
  const double U0 = failed.parameters.size() ? failed.parameters[0] : p.parameters[0];
  p.parameters = Eigen::Vector2d(U0, out.bias);
  p.parameter_names = {"U", "tau_0"};
  // The bias is a torque of the size of U's (a fraction of the flap moment).
  p.parameter_scale = Eigen::Vector2d(p.parameter_scale[0], p.parameter_scale[0]);
  TrimResult r = solveTrim(p, to);
  if (!r.converged) {
    r.stop_reason =
        "with the bias tau_0 and the mean flap angles as unknowns too, after U and "
        "the mean velocities alone left a scaled residual of " +
        formatNumber(failed.residual_norm) + ": " + r.stop_reason;
    throw TrimError(r);
  }
  out.bias = r.parameters[1];  // the last evaluation may have been elsewhere
  out.moment_balanced = true;
  out.balance_note = "U and the mean velocities alone left a scaled residual of " +
                     formatNumber(failed.residual_norm) +
                     ": the bias tau_0 and the mean flap angles were solved for as well";
  return r;
}

void requireActuated(const FlapModel& model) {
  if (model.getActuated().empty() || !model.getDescription().stroke)
    throw std::invalid_argument(model.getDescription().file +
                                ": the model has no actuated joint (<flapbody:stroke actuated=...>)"
                                ": nothing to average or trim");
}

/// Lambda_1 at x for the input amplitude U, with the system evaluations counted.
using LambdaOne = std::function<FirstOrderAverage(const Eigen::VectorXd&, double)>;

/// The Newton options of the trim for `method` (the comments say what each costs).
TrimOptions makeTrimOptions(AveragingMethod method) {
  TrimOptions to;
  to.residual_tolerance = 1e-9;
  // Newton needs a rough Jacobian: five tableau rows (the flap-rate columns, across the jump
  // of the exact Lambda_1 at phi-dot = 0, never converge and would take all eight), and none
  // at the solution (only its rank would be reported; the result does not use it).
  to.richardson.max_levels = 5;
  to.jacobian_at_solution = false;
  if (method == AveragingMethod::Exact) {
    // The exact Lambda_1 costs about 170 system evaluations: one numerical Jacobian of two
    // tableau rows (an extrapolated central difference per unknown, 20 Lambda_1), then
    // Broyden updates (one Lambda_1 per step; a fresh Jacobian only where a step falls short,
    // see trim.h). Measured at the hawkmoth's trim: 24 Lambda_1 instead of 95, the same
    // tolerance met (scaled residual 6e-14 after 3 steps against 1.3e-11 after 2).
    to.jacobian_update = TrimJacobianUpdate::Broyden;
    to.richardson.max_levels = 2;
    to.richardson.min_levels = 2;
  }
  return to;
}

/// Evaluation at a given amplitude: no trim, velocities zero (or as given in settings.at).
void evaluateAtGivenU(const SwitchedMechanicalSystem& sys, const SimbodyScales& scales,
                      const LambdaOne& lambda, double U, AveragedTrim& out) {
  out.U = U;
  out.state = out.operating_point;
  const FirstOrderAverage a = lambda(out.state, out.U);
  out.trim.state = out.state;
  out.trim.parameters = Eigen::VectorXd::Constant(1, out.U);
  setEvaluatedResidual(out, a.average.value, a.average.error, sys.scale * scales.rate);
  out.epsilon = a.flap_excursion;
}

/// The solved trim's state, with the switching velocities that the trim leaves at rounding level
/// (about 1e-14 rad/s, of either sign) put exactly on their surface: hover sits on phi-dot = 0,
/// where a quantity is the mean of its one-sided limits (docs/theory/AVERAGING.md §2.2). Left at
/// +-1e-14, the exact Lambda_1, which jumps across phi-dot = 0, would make A depend on the sign
/// of rounding. Then the flap excursions there.
void finishSolvedTrim(const SwitchedMechanicalSystem& sys, const LambdaOne& lambda,
                      AveragedTrim& out) {
  out.state = out.trim.state;
  constexpr double kOnSurface = 1e-9;  // relative to the rate scale; the trim's tolerance
  for (int k : sys.switch_u) {
    const int i = sys.nq + k;
    if (std::abs(out.state[i]) <= kOnSurface * sys.scale[i]) out.state[i] = 0.0;
  }
  out.trim.state = out.state;
  out.epsilon = lambda(out.state, out.U).flap_excursion;
}

/// Lambda_1 = 0 for U (started at the eq.-19 value) and the mean velocities, and with the
/// moment balance when a residual is left.
void solveLiftTrim(const FlapModel& model, const SwitchedMechanicalSystem& sys,
                   const SimbodyScales& scales, const LambdaOne& lambda, double U_eq19,
                   const AveragingSettings& settings, AveragedTrim& out) {
  TrimProblem p;
  p.function_with_error = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& P) {
    const FirstOrderAverage a = lambda(x, P[0]);
    return FieldValue{a.average.value, a.average.error};
  };
  setStateOfTrimProblem(sys, scales, out.operating_point, p);
  p.parameters = Eigen::VectorXd::Constant(1, U_eq19);
  p.parameter_names = {"U"};
  p.parameter_scale = Eigen::VectorXd::Constant(1, U_eq19);
  const TrimOptions to = makeTrimOptions(out.options.method);
  tellProgress(settings, std::string("trim: solving Lambda_1 = 0 for U and the mean velocities (") +
                             toString(out.options.method) + " method)");
  try {
    out.trim = solveTrimOrThrow(p, to);
  } catch (const TrimError& first) {
    tellProgress(settings,
                 "trim: a residual is left; solving again with the bias and the mean "
                 "flap angles as unknowns (moment balance)");
    out.trim = solveWithMomentBalance(model, p, to, first, out);
  }
  out.U = out.trim.parameters[0];
  finishSolvedTrim(sys, lambda, out);
}

/// U where the chosen unknowns do not include it: the settings', the model's amplitude or the
/// eq.-19 value; the start of U where they do (the settings' U is then refused).
double findFixedOrStartingU(const FlapModel& model, const AveragingSettings& settings,
                            double U_eq19) {
  const TrimUnknowns& u = *settings.unknowns;
  if (settings.U) {
    if (u.U)
      throw std::invalid_argument(
          "U is both given (the settings' U) and a trim unknown: give one or the other");
    return *settings.U;
  }
  const auto& amplitude = model.getDescription().stroke->amplitude;
  if (amplitude && *amplitude > 0) return *amplitude;
  if (U_eq19 > 0) return U_eq19;
  throw NoLiftError(model.getDescription().file);
}

/// The trim with the caller's unknowns (trim_unknowns.h), solved once: the parameters are
/// [U][, tau_0] as chosen, the bias entering Lambda_1 through Z_0 = Z + tau_0 Y.
void solveChosenUnknowns(const FlapModel& model, const SwitchedMechanicalSystem& sys,
                         const SimbodyScales& scales, const LambdaOne& lambda, double U_eq19,
                         const AveragingSettings& settings, AveragedTrim& out) {
  const TrimUnknowns& u = *settings.unknowns;
  out.U = findFixedOrStartingU(model, settings, U_eq19);
  TrimProblem p;
  setStateOfTrimProblem(sys, scales, out.operating_point, p);
  p.position_unknowns = findPositionUnknowns(u, sys.names, sys.nq);
  std::vector<double> start;
  if (u.U) {
    start.push_back(out.U);
    p.parameter_names.push_back("U");
  }
  if (u.bias) {
    start.push_back(out.bias);
    p.parameter_names.push_back("tau_0");
  }
  p.parameters = Eigen::Map<const Eigen::VectorXd>(start.data(), start.size());
  // The bias is a torque of the size of U's (a fraction of the flap moment).
  p.parameter_scale = Eigen::VectorXd::Constant(start.size(), std::abs(out.U));
  p.function_with_error = [&out, &lambda, u](const Eigen::VectorXd& x, const Eigen::VectorXd& P) {
    if (u.U) out.U = P[0];
    if (u.bias) out.bias = P[u.U ? 1 : 0];
    const FirstOrderAverage a = lambda(x, out.U);
    return FieldValue{a.average.value, a.average.error};
  };
  out.unknowns = listTrimUnknowns(u);
  tellProgress(settings, "trim: solving Lambda_1 = 0 for " + joinNames(out.unknowns) + " (" +
                             toString(out.options.method) + " method)");
  TrimResult r = solveTrim(p, makeTrimOptions(out.options.method));
  if (!r.converged) {
    r.stop_reason = "with the unknowns " + joinNames(out.unknowns) + ": " + r.stop_reason;
    throw TrimError(r);
  }
  // The last evaluation may have been elsewhere (a rejected line-search step).
  if (u.U) out.U = r.parameters[0];
  if (u.bias) out.bias = r.parameters[u.U ? 1 : 0];
  out.trim = r;
  out.trim.parameters = Eigen::VectorXd::Constant(1, out.U);
  finishSolvedTrim(sys, lambda, out);
}

}  // namespace

void tellProgress(const AveragingSettings& settings, const std::string& stage) {
  if (settings.progress) settings.progress(stage);
}

AveragedTrim calcAveragedTrim(const FlapModel& model, const AveragingSettings& settings) {
  requireActuated(model);
  AveragedTrim out;
  out.options = makeFirstOrderOptions(model, settings);
  const SwitchedMechanicalSystem sys = makeSwitchedSystem(model);
  const SimbodyScales scales = getScales(model);
  out.state_names = sys.names;
  out.operating_point = getOperatingPoint(sys, settings.at);
  // b(q) and D b(q) do not depend on U: one cache for the trim and the stability analysis
  // after it, both methods (the full D b at the trim's q: the trim moves only velocities and
  // U, and A's velocity columns keep q). This is safe for the exact method because the
  // trimmed switching velocities are put exactly on their surface below, so A no longer
  // depends on the rounding of the trim's floating-point path (measured: A unchanged to 2e-11,
  // 531k -> 400k evaluations).
  out.options.control_derivative_cache =
      OneSidedSeriesFields::makeControlDerivativeCache({out.operating_point.head(sys.nq)});
  out.options.pullback_control_cache = MechanicalPullbackSystem::makeControlCache();
  const HoverFigures h = calcHoverFigures(model);
  if (!settings.U)
    refuseBeyondFullTurn(h.flap_amplitude, [&](double degrees) {
      return model.getDescription().file + ": carrying the weight needs a flap semi-amplitude of " +
             formatNumber(degrees) + " deg by eq. 19 (" + kFullTurnReason +
             "): the wings cannot hover this model";
    });
  out.U_eq19 = h.U_trim_eq19;
  const double n_act = static_cast<double>(model.getActuated().size());
  long evaluations = 0;

  out.bias = model.getDescription().stroke->bias;
  const LambdaOne lambda = [&](const Eigen::VectorXd& x, double U) {
    FirstOrderAveraging avg(sys, makeInput(model, U, out.bias), out.options);
    FirstOrderAverage a = avg.calcAverage(x);
    evaluations += a.system_evaluations;
    return a;
  };

  if (settings.unknowns)
    solveChosenUnknowns(model, sys, scales, lambda, h.U_trim_eq19, settings, out);
  else if (settings.U)
    evaluateAtGivenU(sys, scales, lambda, *settings.U, out);
  else if (!(h.U_trim_eq19 > 0))
    solveEquilibriumAtModelAmplitude(model, sys, scales, lambda, out);
  else
    solveLiftTrim(model, sys, scales, lambda, h.U_trim_eq19, settings, out);
  out.U_total = out.U * n_act;
  out.relative_difference = out.U_eq19 > 0 ? out.U / out.U_eq19 - 1 : 0;
  out.system_evaluations = evaluations;
  return out;
}

void setEvaluatedResidual(AveragedTrim& t, const Eigen::VectorXd& value,
                          const Eigen::VectorXd& error, const Eigen::VectorXd& residual_scale) {
  t.solved = false;
  t.trim.residual = value;
  t.trim.residual_error = error;
  t.trim.scaled_residual = value.cwiseQuotient(residual_scale);
  t.trim.residual_norm = t.trim.scaled_residual.cwiseAbs().maxCoeff();
  t.trim.converged = false;
  t.equilibrium = true;
  for (int i = 0; i < value.size(); ++i) {
    const double e = i < error.size() ? error[i] : 0.0;
    if (std::abs(value[i]) > kEquilibriumTolerance * residual_scale[i] + e) t.equilibrium = false;
  }
  t.trim.stop_reason = t.equilibrium ? "evaluated at the given U: an averaged equilibrium there"
                                     : "evaluated at the given U: not an averaged equilibrium";
}

namespace {

// The exact method's two terms: the mean of Z_0 along the flow (its Jacobian by the tableau) and
// the pullback correction, which is by definition Lambda_1 minus that mean
// (exact_pullback.h: pullback_correction = average - mean_drift_along_flow), so its Jacobian is
// A minus the first, error A_error + the first's error + rounding. Its own tableau cost about 4k
// system evaluations more (the flap-angle columns ran all 10 rows) for the same quantity.
TermJacobians calcExactTermJacobians(const FirstOrderAveraging& avg, const Eigen::VectorXd& x,
                                     const MatrixEstimate& a, const DerivativeOptions& options) {
  TermJacobians out =
      calcTermJacobians({{"mean of Z_0 along the flow", 1.0, avg.makeTermField(0)}}, x, options);
  const MatrixEstimate mean = out.jacobians.front();  // a copy: jacobians grows below
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  MatrixEstimate correction;
  correction.value = a.value - mean.value;
  correction.error = a.error + mean.error + 2 * kEps * (a.value.cwiseAbs() + mean.value.cwiseAbs());
  out.names.push_back("pullback correction");
  out.jacobians.push_back(correction);
  out.total.value = mean.value + correction.value;
  out.total.error = mean.error + correction.error +
                    3 * kEps * (mean.value.cwiseAbs() + correction.value.cwiseAbs());
  out.total.field_evaluations = mean.field_evaluations + a.field_evaluations;
  out.total.low_order_entries = mean.low_order_entries + a.low_order_entries;
  out.total.nonquadratic_entries = mean.nonquadratic_entries + a.nonquadratic_entries;
  out.dominant_term =
      (correction.value.cwiseAbs().array() > mean.value.cwiseAbs().array()).cast<int>().matrix();
  return out;
}

}  // namespace

AveragedStability calcAveragedStability(const FlapModel& model, const AveragingSettings& settings) {
  AveragedStability out;
  out.trim = calcAveragedTrim(model, settings);
  out.trimmed = !settings.U || settings.unknowns.has_value();
  const SwitchedMechanicalSystem sys = makeSwitchedSystem(model);
  FirstOrderAveraging avg(sys, makeInput(model, out.trim), out.trim.options);
  const Eigen::VectorXd& x = out.trim.state;
  out.average = avg.calcAverage(x);

  StabilityOptions so;
  so.coordinate_names = sys.names;
  so.label_scale = sys.scale;
  if (out.trim.options.method == AveragingMethod::Exact) {
    // The exact Lambda_1 is smooth on each side of phi-dot_k = 0 but not across
    // (docs/theory/AVERAGING.md §5.3): where the trim sits on the surface (the switching velocities
    // are put exactly at 0 above), the flap-rate columns of A are the mean of the one-sided
    // derivatives, by the all-powers tableau (numerical_derivative.h). The even tableau converged
    // there only like O(h) and ran all 10 rows (estimates 1e-2); the all-powers one stops after 7-8
    // rows at 1e-8 relative.
    for (int k : sys.switch_u) so.derivative.surface_coordinates.push_back(sys.nq + k);
    // A column along which Lambda_1 is bitwise constant at the first 4 points (two step sizes)
    // is exactly zero: the heave position, on which nothing depends (detected, not declared).
    so.derivative.richardson.constant_stop_levels = 2;
  }
  // Symmetric coordinates only where the model's mirror is verified (plugin/model_structure.h).
  const MirrorCoordinates mirror = findMirrorCoordinates(model.getStructure());
  if (mirror.available) so.derivative.mirror = makeFieldMirror(model.getStructure().mirror);
  tellProgress(settings, "stability: A = D Lambda_1 at the trim (" + std::to_string(sys.size()) +
                             " columns)");
  out.stability = analyzeStability(avg.makeField(), x, so);
  tellProgress(settings, "stability: the Jacobians of the terms of Lambda_1");

  if (out.trim.options.method == AveragingMethod::Series) {
    const std::vector<StabilityTerm> terms = {
        {"A_d (drift Z_0)", 1.0, avg.makeTermField(0)},
        {"single bracket <s>[Y,Z_0]", 1.0, avg.makeTermField(1)},
        {"A_c (<s^2/2>[Y,[Y,Z_0]])", 1.0, avg.makeTermField(2)}};
    out.terms = calcTermJacobians(terms, x, so.derivative);
  } else {
    out.terms = calcExactTermJacobians(avg, x, out.stability.jacobian, so.derivative);
  }

  out.symmetric_note = mirror.note;
  if (mirror.available) {
    out.symmetric = decomposeSymmetric(out.stability.jacobian, mirror.spec, so);
    out.has_symmetric = true;
  }
  out.system_evaluations = out.trim.system_evaluations + avg.getSystemEvaluations();
  return out;
}

}  // namespace flapbody::averaging
