#include "periodic/adapter/hover_orbit.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "plugin/hover_figures.h"
#include "plugin/simulation.h"

namespace flapbody::periodic {

namespace sb = SimTK;

namespace {

/// The guess of docs/theory/AVERAGING.md §9.2 at amplitude U:
/// phi(0) = -b_phi sum_k a_k / (k omega)^2 (a_1 includes U), velocities zero, settled on the
/// periodic flap with the body at rest.
Eigen::VectorXd makeGuessState(const FlapModel& model, double U, int settle_periods) {
  sb::State s = model.getDefaultState();
  model.updInput(s).amplitude = U;
  const InputSettings in = model.getInput(s);
  const sb::Vector b = calcInputResponse(model, s);
  std::vector<double> a = in.harmonics_cos, bs = in.harmonics_sin;
  if (a.empty()) a.push_back(0);
  a[0] += in.amplitude;
  double p0 = 0, v0 = 0;
  for (size_t k = 0; k < a.size(); ++k) p0 += a[k] / std::pow((k + 1) * in.omega, 2);
  for (size_t k = 0; k < bs.size(); ++k) v0 += bs[k] / ((k + 1) * in.omega);
  for (auto ix : model.getActuated()) {
    const auto& mb = model.getMatter().getMobilizedBody(ix);
    if (mb.isLockedByDefault()) continue;
    const int u = mb.getFirstUIndex(s);
    mb.setOneQ(s, 0, -b[u] * p0);
    mb.setOneU(s, 0, -b[u] * v0);
  }
  setBranchesFromState(model, s);
  if (settle_periods > 0) settleOnPeriodicFlap(model, s, settle_periods);
  const sb::Vector x = model.getStateVector(s);
  Eigen::VectorXd out(x.size());
  for (int i = 0; i < x.size(); ++i) out[i] = x[i];
  return out;
}

std::string formatShort(double v) {
  std::ostringstream o;
  o.precision(3);
  o << v;
  return o.str();
}

}  // namespace

std::pair<double, double> sampledMeanAndAmplitude(const std::vector<FlowSample>& samples, int i) {
  double lo = 1e300, hi = -1e300;
  for (const FlowSample& s : samples) {
    lo = std::min(lo, s.x[i]);
    hi = std::max(hi, s.x[i]);
  }
  return {0.5 * (hi + lo), 0.5 * (hi - lo)};
}

HoverOrbit solveHoverOrbit(FlapPeriodMap& map, const HoverOrbitOptions& o) {
  FlapVectorField field = map.getField();  // a handle (shares the State)
  const FlapModel& model = field.getModel();
  if (model.getActuated().empty())
    throw std::invalid_argument("model '" + model.getDescription().name +
                                "' has no actuated joint: no input to find an orbit with");
  if (!(o.accuracy > 0 && o.accuracy < 1))
    throw std::invalid_argument("accuracy must lie in (0, 1), got " + formatShort(o.accuracy));
  const long evaluations_before = map.getEvaluations();
  const int n = field.size();
  const Eigen::VectorXd& scale = field.getScale();

  HoverOrbit out;
  out.state_names = field.getNames();
  out.period = field.getPeriod();
  out.structure = detectOrbitStructure(field);
  const OrbitStructure& st = out.structure;
  // U is trimmed for zero net drift of the cyclic coordinates where the model has lift; a
  // model without lift (a forced pendulum, a slider) keeps its own amplitude.
  const HoverFigures h = calcHoverFigures(model);
  out.trimmed = !o.U && !st.cyclic.empty() && h.U_trim_eq19 > 0;

  // U: given, or the guess of the trim; without a drift condition the model's amplitude.
  if (o.U)
    out.U_guess = *o.U;
  else if (out.trimmed)
    out.U_guess = o.U_guess ? *o.U_guess : h.U_trim_eq19;
  else
    out.U_guess = map.getAmplitude();
  if (out.trimmed && !(out.U_guess > 0))
    throw std::invalid_argument("no positive initial U for the hover trim (eq. 19 gives " +
                                formatShort(h.U_trim_eq19) + " N m): give --U or a guess");
  if (calcFlapAmplitude(h, out.U_guess) > kMaxFlapSemiAmplitude)
    throw std::invalid_argument(
        model.getDescription().file + ": U = " + formatShort(out.U_guess) +
        " N m needs a flap semi-amplitude of " +
        formatShort(calcFlapAmplitude(h, out.U_guess) * 180 / M_PI) +
        " deg (above 180 deg the stroke sweeps more than a full turn): no periodic hover");
  map.setAmplitude(out.U_guess);

  // Initial guess of the state.
  if (o.progress) o.progress("orbit: settling the forced motion on its periodic response");
  Eigen::VectorXd guess = makeGuessState(model, out.U_guess, o.settle_periods);
  for (const auto& [name, value] : o.initial) {
    const auto it = std::find(out.state_names.begin(), out.state_names.end(), name);
    if (it == out.state_names.end()) {
      std::string all;
      for (const auto& s : out.state_names) all += (all.empty() ? "" : ", ") + s;
      throw std::invalid_argument("unknown coordinate '" + name + "' (the state is: " + all + ")");
    }
    guess[it - out.state_names.begin()] = value;
  }
  out.solved_symmetric = o.use_symmetry && st.mirror_symmetric;
  const Eigen::MatrixXd E = out.solved_symmetric ? st.expand : Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd R = out.solved_symmetric ? st.restrict : Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd guess_reduced = R * guess;
  out.guess = E * guess_reduced;  // symmetrized (the mean flap is the left wing's)
  const int n_s = static_cast<int>(E.cols());

  // Reduced indices: cyclic ones stay at the guess; the rest are unknowns.
  std::vector<bool> is_cyclic(n_s, false);
  for (int c : st.cyclic)
    for (int j = 0; j < n_s; ++j)
      if (R(j, c) != 0) is_cyclic[j] = true;
  std::vector<int> free_index, residual_index;
  const Eigen::VectorXd reduced_scale = R * scale;
  for (int j = 0; j < n_s; ++j) {
    if (!is_cyclic[j]) free_index.push_back(j);
    if (!is_cyclic[j] || out.trimmed) residual_index.push_back(j);
  }
  const int m_state = static_cast<int>(free_index.size());
  const int m = m_state + (out.trimmed ? 1 : 0);
  const int k = static_cast<int>(residual_index.size());

  auto toState = [&, guess_reduced](const Eigen::VectorXd& y) {
    Eigen::VectorXd r = guess_reduced;
    for (int i = 0; i < m_state; ++i) r[free_index[i]] = y[i];
    return Eigen::VectorXd(E * r);
  };
  auto residualOf = [&](const Eigen::VectorXd& x0, const Eigen::VectorXd& xT) {
    const Eigen::VectorXd d = R * (xT - x0);
    Eigen::VectorXd r(k);
    for (int i = 0; i < k; ++i) r[i] = d[residual_index[i]];
    return r;
  };

  ShootingProblem p;
  p.initial_guess.resize(m);
  p.unknown_scales.resize(m);
  p.residual_scales.resize(k);
  for (int i = 0; i < m_state; ++i) {
    p.initial_guess[i] = guess_reduced[free_index[i]];
    p.unknown_scales[i] = reduced_scale[free_index[i]];
    p.unknown_names.push_back(st.reduced_names[free_index[i]] + "(0)");
  }
  if (out.trimmed) {
    p.initial_guess[m_state] = out.U_guess;
    p.unknown_scales[m_state] = std::abs(out.U_guess);
    p.unknown_names.push_back("U");
  }
  for (int i = 0; i < k; ++i) {
    const int j = residual_index[i];
    p.residual_scales[i] = reduced_scale[j];
    p.residual_names.push_back((is_cyclic[j] ? "net drift of " : "periodicity of ") +
                               st.reduced_names[j]);
  }
  const bool trimmed = out.trimmed;
  const double U_fixed = out.U_guess;
  // Each point carries its own U: evaluate points with the same U together (the batch sets
  // the amplitude on every thread's field before running them).
  p.residual_batch = [&, trimmed, U_fixed](const std::vector<Eigen::VectorXd>& ys) {
    std::vector<Eigen::VectorXd> images(ys.size());
    std::vector<size_t> order(ys.size());
    for (size_t i = 0; i < ys.size(); ++i) order[i] = i;
    auto U_of = [&](size_t i) { return trimmed ? ys[i][m_state] : U_fixed; };
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return U_of(a) < U_of(b); });
    size_t begin = 0;
    while (begin < order.size()) {
      size_t end = begin;
      while (end < order.size() && U_of(order[end]) == U_of(order[begin])) ++end;
      std::vector<Eigen::VectorXd> x0s;
      for (size_t i = begin; i < end; ++i) x0s.push_back(toState(ys[order[i]]));
      map.setAmplitude(U_of(order[begin]));
      const std::vector<Eigen::VectorXd> xTs = map.batch()(x0s);
      for (size_t i = begin; i < end; ++i)
        images[order[i]] = residualOf(x0s[i - begin], xTs[i - begin]);
      begin = end;
    }
    return images;
  };
  p.residual = [&](const Eigen::VectorXd& y) { return p.residual_batch({y})[0]; };

  ShootingOptions so;
  so.residual_tolerance = o.accuracy;
  so.max_iterations = o.max_iterations;
  if (o.progress)
    so.progress = [&](const ShootingIterate& it) {
      o.progress("orbit: iteration " + std::to_string(it.iteration) + ", scaled residual " +
                 formatShort(it.scaled_residual));
    };
  out.shooting = solveShooting(p, so);  // throws ShootingError

  out.U = trimmed ? out.shooting.y[m_state] : U_fixed;
  out.x0 = toState(out.shooting.y);
  map.setAmplitude(out.U);
  const FlowResult run = map.run(out.x0, 1.0, true, 1);
  out.x_T = run.x;
  out.residual = out.x_T - out.x0;
  out.scaled_residual = 0;
  for (int i = 0; i < n; ++i) {
    const bool cyclic = std::find(st.cyclic.begin(), st.cyclic.end(), i) != st.cyclic.end();
    if (cyclic && !trimmed) continue;
    out.scaled_residual = std::max(out.scaled_residual, std::abs(out.residual[i]) / scale[i]);
  }
  out.sigma0 = map.initialBranchesAt(out.x0);
  for (const SwitchEvent& e : run.events) out.reversal_times.push_back(e.time);
  const auto& wings = field.getSwitchWings();
  for (size_t w = 0; w < wings.size(); ++w) {
    const int qi = field.getSwitchAngleIndex()[w];
    const auto [mean, amplitude] = sampledMeanAndAmplitude(run.samples, qi);
    out.mean_flap.push_back(mean);
    out.flap_amplitude.push_back(amplitude);
  }
  out.evaluations = map.getEvaluations() - evaluations_before;
  return out;
}

}  // namespace flapbody::periodic
