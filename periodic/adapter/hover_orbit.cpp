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

/// U: given, or the guess of the trim; without a drift condition the model's amplitude. A U
/// whose flap semi-amplitude exceeds 180 deg has no periodic hover and is refused.
double chooseAmplitudeGuess(const FlapPeriodMap& map, const FlapModel& model,
                            const HoverOrbitOptions& o, const HoverFigures& h, bool trimmed) {
  double U_guess = 0;
  if (o.U)
    U_guess = *o.U;
  else if (trimmed)
    U_guess = o.U_guess ? *o.U_guess : h.U_trim_eq19;
  else
    U_guess = map.getAmplitude();
  if (trimmed && !(U_guess > 0))
    throw std::invalid_argument("no positive initial U for the hover trim (eq. 19 gives " +
                                formatShort(h.U_trim_eq19) +
                                " N m): give a fixed U or a positive U_guess");
  refuseBeyondFullTurn(calcFlapAmplitude(h, U_guess), [&](double degrees) {
    return model.getDescription().file + ": U = " + formatShort(U_guess) +
           " N m needs a flap semi-amplitude of " + formatShort(degrees) + " deg (" +
           kFullTurnReason + "): no periodic hover";
  });
  return U_guess;
}

/// The settled guess with the caller's coordinates (by name) put in.
Eigen::VectorXd makeInitialGuess(const FlapModel& model, const HoverOrbitOptions& o,
                                 const std::vector<std::string>& names, double U_guess) {
  if (o.progress) o.progress("orbit: settling the forced motion on its periodic response");
  Eigen::VectorXd guess = makeGuessState(model, U_guess, o.settle_periods);
  const std::vector<int> index = resolveCoordinates(o.initial, names, "initial guess");
  for (size_t k = 0; k < o.initial.size(); ++k) guess[index[k]] = o.initial[k].second;
  return guess;
}

/// The shooting unknowns in the (symmetric) reduced coordinates: the cyclic positions stay at
/// the guess (they only place the orbit), the other reduced coordinates are unknowns, and U
/// too when trimmed; the residual is periodicity of the unknowns and, when trimmed, zero net
/// drift of the cyclic ones.
struct ReducedUnknowns {
  Eigen::MatrixXd E, R;  ///< expand (n x n_s) and restrict (n_s x n)
  Eigen::VectorXd guess_reduced, reduced_scale;
  std::vector<bool> is_cyclic;
  std::vector<int> free_index, residual_index;
  int m_state = 0, m = 0, k = 0;

  ReducedUnknowns(const OrbitStructure& st, bool symmetric, bool trimmed,
                  const Eigen::VectorXd& guess, const Eigen::VectorXd& scale) {
    const int n = static_cast<int>(guess.size());
    E = symmetric ? st.expand : Eigen::MatrixXd::Identity(n, n);
    R = symmetric ? st.restrict : Eigen::MatrixXd::Identity(n, n);
    guess_reduced = R * guess;
    const int n_s = static_cast<int>(E.cols());
    is_cyclic.assign(n_s, false);
    for (int c : st.cyclic)
      for (int j = 0; j < n_s; ++j)
        if (R(j, c) != 0) is_cyclic[j] = true;
    reduced_scale = R * scale;
    for (int j = 0; j < n_s; ++j) {
      if (!is_cyclic[j]) free_index.push_back(j);
      if (!is_cyclic[j] || trimmed) residual_index.push_back(j);
    }
    m_state = static_cast<int>(free_index.size());
    m = m_state + (trimmed ? 1 : 0);
    k = static_cast<int>(residual_index.size());
  }
  Eigen::VectorXd toState(const Eigen::VectorXd& y) const {
    Eigen::VectorXd r = guess_reduced;
    for (int i = 0; i < m_state; ++i) r[free_index[i]] = y[i];
    return Eigen::VectorXd(E * r);
  }
  Eigen::VectorXd residualOf(const Eigen::VectorXd& x0, const Eigen::VectorXd& xT) const {
    const Eigen::VectorXd d = R * (xT - x0);
    Eigen::VectorXd r(k);
    for (int i = 0; i < k; ++i) r[i] = d[residual_index[i]];
    return r;
  }
};

/// Runs the period map on every point, points of the same U together: each point carries its
/// own U when trimmed, and the batch sets the amplitude on every thread's field before running.
std::vector<Eigen::VectorXd> runShootingBatch(FlapPeriodMap& map, const ReducedUnknowns& u,
                                              bool trimmed, double U_fixed,
                                              const std::vector<Eigen::VectorXd>& ys) {
  std::vector<Eigen::VectorXd> images(ys.size());
  std::vector<size_t> order(ys.size());
  for (size_t i = 0; i < ys.size(); ++i) order[i] = i;
  auto U_of = [&](size_t i) { return trimmed ? ys[i][u.m_state] : U_fixed; };
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return U_of(a) < U_of(b); });
  size_t begin = 0;
  while (begin < order.size()) {
    size_t end = begin;
    while (end < order.size() && U_of(order[end]) == U_of(order[begin])) ++end;
    std::vector<Eigen::VectorXd> x0s;
    for (size_t i = begin; i < end; ++i) x0s.push_back(u.toState(ys[order[i]]));
    map.setAmplitude(U_of(order[begin]));
    const std::vector<Eigen::VectorXd> xTs = map.batch()(x0s);
    for (size_t i = begin; i < end; ++i)
      images[order[i]] = u.residualOf(x0s[i - begin], xTs[i - begin]);
    begin = end;
  }
  return images;
}

/// The guess, scales and names of the unknowns and residuals (names for the failure message).
ShootingProblem makeShootingProblem(const ReducedUnknowns& u, const OrbitStructure& st,
                                    bool trimmed, double U_guess) {
  ShootingProblem p;
  p.initial_guess.resize(u.m);
  p.unknown_scales.resize(u.m);
  p.residual_scales.resize(u.k);
  for (int i = 0; i < u.m_state; ++i) {
    p.initial_guess[i] = u.guess_reduced[u.free_index[i]];
    p.unknown_scales[i] = u.reduced_scale[u.free_index[i]];
    p.unknown_names.push_back(st.reduced_names[u.free_index[i]] + "(0)");
  }
  if (trimmed) {
    p.initial_guess[u.m_state] = U_guess;
    p.unknown_scales[u.m_state] = std::abs(U_guess);
    p.unknown_names.push_back("U");
  }
  for (int i = 0; i < u.k; ++i) {
    const int j = u.residual_index[i];
    p.residual_scales[i] = u.reduced_scale[j];
    p.residual_names.push_back((u.is_cyclic[j] ? "net drift of " : "periodicity of ") +
                               st.reduced_names[j]);
  }
  return p;
}

/// One period from the solved x*(0): its residual over the imposed entries, the branches at
/// t = 0, the reversal times and the mean and amplitude of each switch's flap angle.
void describeOrbit(FlapPeriodMap& map, const FlapVectorField& field, HoverOrbit& out) {
  const OrbitStructure& st = out.structure;
  const Eigen::VectorXd& scale = field.getScale();
  map.setAmplitude(out.U);
  const FlowResult run = map.run(out.x0, 1.0, true, 1);
  out.x_T = run.x;
  out.residual = out.x_T - out.x0;
  out.scaled_residual = 0;
  for (int i = 0; i < field.size(); ++i) {
    const bool cyclic = std::find(st.cyclic.begin(), st.cyclic.end(), i) != st.cyclic.end();
    if (cyclic && !out.trimmed) continue;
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

  HoverOrbit out;
  out.state_names = field.getNames();
  out.period = field.getPeriod();
  out.structure = detectOrbitStructure(field);
  const OrbitStructure& st = out.structure;
  // U is trimmed for zero net drift of the cyclic coordinates where the model has lift; a
  // model without lift (a forced pendulum, a slider) keeps its own amplitude.
  const HoverFigures h = calcHoverFigures(model);
  out.trimmed = !o.U && !st.cyclic.empty() && h.U_trim_eq19 > 0;
  out.U_guess = chooseAmplitudeGuess(map, model, o, h, out.trimmed);
  map.setAmplitude(out.U_guess);

  const Eigen::VectorXd guess = makeInitialGuess(model, o, out.state_names, out.U_guess);
  out.solved_symmetric = o.use_symmetry && st.mirror_symmetric;
  const ReducedUnknowns unknowns(st, out.solved_symmetric, out.trimmed, guess, field.getScale());
  out.guess = unknowns.E * unknowns.guess_reduced;  // symmetrized (the mean flap is the left's)

  const bool trimmed = out.trimmed;
  const double U_fixed = out.U_guess;
  ShootingProblem p = makeShootingProblem(unknowns, st, trimmed, out.U_guess);
  p.residual_batch = [&map, &unknowns, trimmed, U_fixed](const std::vector<Eigen::VectorXd>& ys) {
    return runShootingBatch(map, unknowns, trimmed, U_fixed, ys);
  };
  p.residual = [batch = p.residual_batch](const Eigen::VectorXd& y) { return batch({y})[0]; };
  ShootingOptions so;
  so.residual_tolerance = o.accuracy;
  so.max_iterations = o.max_iterations;
  if (o.progress)
    so.progress = [&](const ShootingIterate& it) {
      o.progress("orbit: iteration " + std::to_string(it.iteration) + ", scaled residual " +
                 formatShort(it.scaled_residual));
    };
  out.shooting = solveShooting(p, so);  // throws ShootingError

  out.U = trimmed ? out.shooting.y[unknowns.m_state] : U_fixed;
  out.x0 = unknowns.toState(out.shooting.y);
  describeOrbit(map, field, out);
  out.evaluations = map.getEvaluations() - evaluations_before;
  return out;
}

}  // namespace flapbody::periodic
