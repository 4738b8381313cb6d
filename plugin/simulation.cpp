#include "plugin/simulation.h"

#include <algorithm>
#include <cmath>

#include "plugin/model_error.h"

namespace flapbody {

namespace sb = SimTK;

sb::Vector calcInputResponse(const FlapModel& model, const sb::State& state) {
  sb::State s = state;
  const auto& system = model.getSystem();
  system.realize(s, sb::Stage::Position);
  sb::Vector B(s.getNU(), 0.0);
  for (auto ix : model.getActuated())
    B[model.getMatter().getMobilizedBody(ix).getFirstUIndex(s)] = 1.0;
  sb::Vector MinvB;
  model.getMatter().multiplyByMInv(s, B, MinvB);
  return MinvB;
}

void setBranchesFromState(const FlapModel& model, sb::State& s) {
  // The sign of phi-dot, or on the switching surface the side the input pushes to.
  const double tau0 = model.getInput(s).calcTorque(s.getTime());
  const sb::Vector b = calcInputResponse(model, s);
  std::vector<int> signs(model.getNumWings());
  for (int w = 0; w < model.getNumWings(); ++w) {
    const WingInfo& wing = model.getWing(w);
    const double u = s.getU()[wing.flap_u];
    signs[w] = u > 0 ? 1 : (u < 0 ? -1 : (b[wing.flap_u] * tau0 >= 0 ? 1 : -1));
  }
  model.setStrokeSigns(s, signs);
  model.getSystem().realize(s, sb::Stage::Velocity);
}

void settleOnPeriodicFlap(const FlapModel& model, sb::State& s, int cycles) {
  SimulationOptions opt;
  opt.cycles = 1;
  opt.samples_per_cycle = 100;
  // Each pass removes the drift of one cycle; the velocity mismatch decays with the flap
  // damping (by about 4x per cycle for the hawkmoth), so stop once a cycle drifts < 1e-6 rad.
  constexpr double kDriftTolerance = 1e-6;
  for (int k = 0; k < cycles; ++k) {
    const SimulationResult r = simulate(model, s, opt);
    double drift = 0;
    std::vector<double> lo, hi;
    // Extremes of each actuated joint's q over the cycle, from the samples.
    const auto& fq = model.getFreeQIndices();
    sb::State next = s;
    for (auto ix : model.getActuated()) {
      const auto& mb = model.getMatter().getMobilizedBody(ix);
      if (mb.isLockedByDefault()) continue;
      const int q = mb.getFirstQIndex(s), u = mb.getFirstUIndex(s);
      const auto it = std::find(fq.begin(), fq.end(), q);
      if (it == fq.end()) continue;
      const size_t xi = it - fq.begin();
      double qmin = 1e300, qmax = -1e300;
      for (const auto& smp : r.samples) {
        qmin = std::min(qmin, smp.x[xi]);
        qmax = std::max(qmax, smp.x[xi]);
      }
      const double cycle_mean = 0.5 * (qmin + qmax);
      drift = std::max(drift, std::abs(cycle_mean));
      next.updQ()[q] = r.final_state.getQ()[q] - cycle_mean;
      next.updU()[u] = r.final_state.getU()[u];
    }
    next.setTime(s.getTime());
    setBranchesFromState(model, next);
    s = next;
    if (k > 0 && drift < kDriftTolerance) break;
  }
}

sb::State makeInitialState(const FlapModel& model, InitialCondition init, int settle_cycles) {
  sb::State s = model.getDefaultState();
  const auto& system = model.getSystem();
  const InputSettings& in = model.getInput(s);
  if (init == InitialCondition::Harmonic && in.omega > 0) {
    const sb::Vector b = calcInputResponse(model, s);
    std::vector<double> a = in.harmonics_cos, bs = in.harmonics_sin;
    if (a.empty()) a.push_back(0);
    a[0] += in.amplitude;
    double p0 = 0, v0 = 0;  // sum a_k/(k w)^2, sum b_k/(k w)
    for (size_t k = 0; k < a.size(); ++k) p0 += a[k] / std::pow((k + 1) * in.omega, 2);
    for (size_t k = 0; k < bs.size(); ++k) v0 += bs[k] / ((k + 1) * in.omega);
    for (auto ix : model.getActuated()) {
      const auto& mb = model.getMatter().getMobilizedBody(ix);
      const int u = mb.getFirstUIndex(s);
      if (mb.isLockedByDefault()) continue;
      mb.setOneQ(s, 0, -b[u] * p0);
      mb.setOneU(s, 0, -b[u] * v0);
    }
  }
  setBranchesFromState(model, s);
  if (init == InitialCondition::Harmonic && in.omega > 0 && settle_cycles > 0)
    settleOnPeriodicFlap(model, s, settle_cycles);
  return s;
}

namespace {

// When a stroke reversal falls on a report time, the TimeStepper returns the state right after
// the event handler flipped the pitch sign (a Stage::Time variable), realized only through
// Position; reading body velocities from it then throws "State Cache entry was out of date".
// At the hawkmoth's 26 Hz reversals never land exactly on a sample; from about 300 kHz the event
// localization window is wider than the sample spacing and they do. Such a state is copied
// and realized before anything reads it.
const sb::State& getRealizedState(const sb::System& system, const sb::Integrator& integ,
                                  sb::State& copy) {
  const sb::State& s = integ.getState();
  if (s.getSystemStage() >= sb::Stage::Acceleration) return s;
  copy = s;
  system.realize(copy, sb::Stage::Acceleration);
  return copy;
}

Sample makeSample(const FlapModel& model, const sb::State& s) {
  Sample out;
  out.time = s.getTime();
  const sb::Vector x = model.getStateVector(s);
  out.x.resize(x.size());
  for (int i = 0; i < x.size(); ++i) out.x[i] = x[i];
  for (int w = 0; w < model.getNumWings(); ++w) {
    out.eta.push_back(model.getWingPitch(s, w));
    out.loads.push_back(model.calcWingLoads(s, w));
  }
  out.tau = model.getInput(s).calcTorque(s.getTime());
  out.com_height = model.getMatter().calcSystemMassCenterLocationInGround(s)[2];
  return out;
}

/// Running cycle accumulator (trapezoid rule on the samples of one cycle).
struct CycleAccumulator {
  std::vector<double> phi_max, phi_min, lift_int, moment_int;
  double z0 = 0;
  bool started = false;
  Sample last;

  void start(const FlapModel& model, const Sample& first, const std::vector<int>& flap_x) {
    const size_t n = model.getNumWings();
    phi_max.assign(n, -1e300);
    phi_min.assign(n, 1e300);
    lift_int.assign(n, 0);
    moment_int.assign(n, 0);
    z0 = first.com_height;
    last = first;
    started = true;
    addExtremes(first, flap_x);
  }
  void addExtremes(const Sample& smp, const std::vector<int>& flap_x) {
    for (size_t w = 0; w < phi_max.size(); ++w) {
      if (flap_x[w] < 0) continue;
      phi_max[w] = std::max(phi_max[w], smp.x[flap_x[w]]);
      phi_min[w] = std::min(phi_min[w], smp.x[flap_x[w]]);
    }
  }
  void add(const Sample& smp, const std::vector<int>& flap_x) {
    const double dt = smp.time - last.time;
    for (size_t w = 0; w < phi_max.size(); ++w) {
      lift_int[w] += 0.5 * dt * (smp.loads[w].lift + last.loads[w].lift);
      moment_int[w] += 0.5 * dt * (smp.loads[w].flap_moment + last.loads[w].flap_moment);
    }
    addExtremes(smp, flap_x);
    last = smp;
  }
};

void checkSimulationOptions(const SimulationOptions& opt) {
  if (!(opt.cycles > 0)) throw std::invalid_argument("the number of cycles must be > 0");
  if (!(opt.accuracy > 0 && opt.accuracy < 1))
    throw std::invalid_argument("the integrator accuracy must lie in (0, 1)");
  if (opt.samples_per_cycle < 4) throw std::invalid_argument("samples per cycle must be >= 4");
}

/// The index in x of each wing's flap q, -1 where the flap joint is locked.
std::vector<int> findFlapIndices(const FlapModel& model, const sb::State& state) {
  std::vector<int> flap_x;
  for (int w = 0; w < model.getNumWings(); ++w) {
    const auto& mb = model.getMatter().getMobilizedBody(model.getWing(w).flap_mobilizer);
    const int q = mb.getFirstQIndex(state);
    const auto& fq = model.getFreeQIndices();
    auto it = std::find(fq.begin(), fq.end(), q);
    flap_x.push_back(it == fq.end() ? -1 : static_cast<int>(it - fq.begin()));
  }
  return flap_x;
}

/// Integrates to the next report time t. A chattering reversal (phi-dot held at 0) and any
/// integrator failure become a SimulationError with the time it happened.
void stepToReportTime(sb::TimeStepper& ts, const sb::Integrator& integ, const FlapModel& model,
                      const sb::State& initial, const SimulationOptions& opt, double t) {
  try {
    ts.stepTo(t);
    for (auto* h : model.getReversalHandlers())
      if (h->isChattering())
        throw SimulationError(
            "stroke reversal chatters at t = " + formatNumber(integ.getTime()) +
            " s: phi-dot is held at 0 (both sides of the switching surface push back to it; "
            "the input is too weak to carry the wing through reversal, e.g. U = " +
            formatNumber(model.getInput(initial).amplitude) + " N m)");
  } catch (const SimulationError&) {
    throw;
  } catch (const std::exception& e) {
    throw SimulationError("integrator failed at t = " + formatNumber(integ.getTime()) +
                          " s (accuracy " + formatNumber(opt.accuracy) + "): " + e.what());
  }
}

void checkFiniteState(const sb::State& s) {
  const sb::Vector& y = s.getY();
  for (int i = 0; i < y.size(); ++i)
    if (!std::isfinite(y[i]))
      throw SimulationError("state became non-finite at t = " + formatNumber(s.getTime()) + " s");
}

/// One wingbeat's summary: climb of the centre of mass, and per wing the flap amplitude and
/// mean (where the flap is free) and the mean lift and flap moment over the period T.
CycleSummary summarizeCycle(const FlapModel& model, const CycleAccumulator& acc,
                            const std::vector<std::string>& wing_names,
                            const std::vector<int>& flap_x, const Sample& last, double weight,
                            double T, int cycle) {
  CycleSummary c;
  c.cycle = cycle;
  c.weight = weight;
  c.climb = last.com_height - acc.z0;
  for (int w = 0; w < model.getNumWings(); ++w) {
    WingCycleSummary ws;
    ws.name = wing_names[w];
    if (flap_x[w] >= 0) {
      ws.amplitude = 0.5 * (acc.phi_max[w] - acc.phi_min[w]);
      ws.mean = 0.5 * (acc.phi_max[w] + acc.phi_min[w]);
    }
    ws.mean_lift = acc.lift_int[w] / T;
    ws.mean_flap_moment = acc.moment_int[w] / T;
    c.mean_vertical_force += ws.mean_lift;
    c.wings.push_back(ws);
  }
  return c;
}

/// The reversal times of every handler, sorted, and the integrator's step counts.
void finishSimulation(const FlapModel& model, const sb::Integrator& integ, SimulationResult& res) {
  for (auto* h : model.getReversalHandlers())
    res.reversal_times.insert(res.reversal_times.end(), h->getFlipTimes().begin(),
                              h->getFlipTimes().end());
  std::sort(res.reversal_times.begin(), res.reversal_times.end());
  res.reversals = static_cast<int>(res.reversal_times.size());
  res.steps_taken = integ.getNumStepsTaken();
  res.steps_attempted = integ.getNumStepsAttempted();
}

}  // namespace

SimulationResult simulate(const FlapModel& model, const sb::State& initial,
                          const SimulationOptions& opt) {
  const auto& system = model.getSystem();
  const auto& desc = model.getDescription();
  checkSimulationOptions(opt);
  const double f = desc.stroke ? desc.stroke->frequency : 1.0;
  const double T = 1.0 / f;

  SimulationResult res;
  res.period = T;
  res.state_names = model.getStateNames();
  for (int w = 0; w < model.getNumWings(); ++w) res.wing_names.push_back(model.getWing(w).name);
  const std::vector<int> flap_x = findFlapIndices(model, initial);
  for (auto* h : model.getReversalHandlers()) h->clearFlipTimes();

  sb::RungeKuttaMersonIntegrator integ(system);
  integ.setAccuracy(opt.accuracy);
  integ.setMaximumStepSize(opt.max_step_fraction * T);
  integ.setReturnEveryInternalStep(false);
  // Samples are interpolated within steps rather than forcing a step end at each sample.
  integ.setAllowInterpolation(true);
  sb::TimeStepper ts(system, integ);
  sb::State s0 = initial;
  system.realize(s0, sb::Stage::Acceleration);
  ts.initialize(s0);

  const int n_total = static_cast<int>(std::llround(opt.cycles * opt.samples_per_cycle));
  const double t0 = initial.getTime();
  const double weight = model.getTotalMass() * model.getGravity();
  CycleAccumulator acc;
  sb::State realized;  // a copy, only where the integrator's state is not fully realized
  Sample smp = makeSample(model, getRealizedState(system, integ, realized));
  if (opt.record_samples) res.samples.push_back(smp);
  acc.start(model, smp, flap_x);
  for (int k = 1; k <= n_total; ++k) {
    stepToReportTime(ts, integ, model, initial, opt, t0 + T * k / opt.samples_per_cycle);
    const sb::State& s = getRealizedState(system, integ, realized);
    checkFiniteState(s);
    smp = makeSample(model, s);
    if (opt.record_samples) res.samples.push_back(smp);
    acc.add(smp, flap_x);
    if (k % opt.samples_per_cycle != 0) continue;
    const int cycle = static_cast<int>(res.cycles.size());
    res.cycles.push_back(summarizeCycle(model, acc, res.wing_names, flap_x, smp, weight, T, cycle));
    acc.start(model, smp, flap_x);
    if (opt.progress) opt.progress(s.getTime(), t0 + T * opt.cycles);
  }
  finishSimulation(model, integ, res);
  res.final_state = getRealizedState(system, integ, realized);
  return res;
}

}  // namespace flapbody
