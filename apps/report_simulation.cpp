#include "apps/report_simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "apps/averaging_options.h"
#include "averaging/adapter/averaged_flow.h"
#include "averaging/adapter/simbody_system.h"
#include "plugin/model_structure.h"
#include "plugin/simulation.h"

namespace flapbody::app::report {

namespace {

// Samples per wingbeat of the full simulation of the perturbed hover: t = nT is sample n times
// this.
constexpr int kPerturbedSamplesPerCycle = 50;

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int indexOf(const std::vector<std::string>& names, const std::string& n) {
  const auto it = std::find(names.begin(), names.end(), n);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

bool isActuated(const FlapModel& model, const std::string& name) {
  const auto& a = model.getActuatedNames();
  return std::find(a.begin(), a.end(), name) != a.end();
}

/// 0.05 m/s on the vertical rate and 0.01 rad on the body pitch, where the model has them.
std::vector<std::string> defaultPerturbation(const ModelStructure& st) {
  std::vector<std::string> out;
  const std::vector<int> w = st.findRole(CoordinateRole::VerticalTranslation, true);
  const std::vector<int> theta = st.findRole(CoordinateRole::Pitch);
  if (w.size() == 1) out.push_back(st.coordinates[w[0]].name + "=0.05");
  if (theta.size() == 1) out.push_back(st.coordinates[theta[0]].name + "=0.01");
  if (out.empty())
    throw std::invalid_argument(
        "the perturbed hover needs --perturb NAME=VALUE: the model has no single vertical "
        "translation or body pitch to perturb by default");
  return out;
}

/// x_bar(0) = x* + dx; `dx` gets the perturbation by coordinate name.
Eigen::VectorXd perturbTrim(const FlapModel& model, const averaging::AveragedTrim& trim,
                            const std::vector<std::string>& perturbation,
                            std::map<std::string, double>& dx) {
  Eigen::VectorXd xbar = trim.state;
  dx.clear();
  for (const auto& a :
       perturbation.empty() ? defaultPerturbation(model.getStructure()) : perturbation) {
    const auto [name, value] = parseAssignment(a);
    const int i = indexOf(trim.state_names, name);
    if (i < 0) throw std::invalid_argument("--perturb: unknown coordinate '" + name + "'");
    xbar[i] += value;
    dx[name] = value;
  }
  return xbar;
}

/// The compared coordinates: the free positions of non-actuated joints (heave, body pitch).
std::vector<int> findComparedCoordinates(const FlapModel& model) {
  std::vector<int> compared;
  for (int i = 0; i < model.getNumFreeQ(); ++i)
    if (!isActuated(model, model.getStructure().coordinates[i].joint)) compared.push_back(i);
  if (compared.empty())
    throw std::invalid_argument("the model has no free position besides the actuated joints");
  return compared;
}

/// The full simulation: the symmetric flap, the other coordinates from x_bar(0).
SimulationResult simulateFromAveraged(const FlapModel& model, const Eigen::VectorXd& xbar,
                                      int cycles, double accuracy) {
  SimTK::State s = makeInitialState(model, InitialCondition::Harmonic);
  SimTK::Vector x0 = model.getStateVector(s);
  const ModelStructure& st = model.getStructure();
  for (int i = 0; i < static_cast<int>(xbar.size()); ++i)
    if (!isActuated(model, st.coordinates[i].joint)) x0[i] = xbar[i];
  model.setStateVector(s, x0);
  setBranchesFromState(model, s);
  SimulationOptions so;
  so.cycles = cycles;
  so.accuracy = accuracy;
  so.samples_per_cycle = kPerturbedSamplesPerCycle;
  return simulate(model, s, so);
}

/// One compared coordinate, full against averaged at t = nT, in deg or mm.
ComparedCoordinate compareCoordinate(const SimulationResult& sim,
                                     const std::vector<Eigen::VectorXd>& strobe, int i,
                                     const std::string& name, bool angle) {
  const double T = sim.period;
  const int cycles = static_cast<int>(strobe.size()) - 1;
  const double unit = angle ? 180 / M_PI : 1e3;  // deg or mm
  ComparedCoordinate c;
  c.name = name;
  c.unit = angle ? "deg" : "mm";
  for (int n = 0; n <= cycles; ++n) {
    const Sample& smp = sim.samples.at(static_cast<size_t>(n * kPerturbedSamplesPerCycle));
    c.full_at_nT.push_back(smp.x[i] * unit);
    c.averaged_at_nT.push_back(strobe[n][i] * unit);
    c.max_stroboscopic_difference =
        std::max(c.max_stroboscopic_difference, std::abs(smp.x[i] - strobe[n][i]) * unit);
    if (n > 0) {
      const Sample& before =
          sim.samples.at(static_cast<size_t>((n - 1) * kPerturbedSamplesPerCycle));
      c.cycle_mean_rate_full.push_back((smp.x[i] - before.x[i]) / T * unit);
      c.cycle_mean_rate_averaged.push_back((strobe[n][i] - strobe[n - 1][i]) / T * unit);
    }
  }
  for (const auto& smp : sim.samples) c.full.push_back(smp.x[i] * unit);
  return c;
}

HoverCycle hoverCycle(const CycleSummary& c) {
  HoverCycle h;
  h.cycle = c.cycle;
  h.mean_vertical_force = c.mean_vertical_force;
  h.weight = c.weight;
  h.lift_to_weight = c.mean_vertical_force / c.weight;
  h.climb = c.climb;
  if (!c.wings.empty()) {
    h.flap_amplitude_deg = c.wings[0].amplitude * 180 / M_PI;
    h.flap_mean_deg = c.wings[0].mean * 180 / M_PI;
  }
  return h;
}

}  // namespace

HoverHistory calcHoverHistory(const FlapModel& model, double cycles, double accuracy) {
  const auto t0 = std::chrono::steady_clock::now();
  HoverHistory h;
  const SimTK::State s0 = makeInitialState(model, InitialCondition::Harmonic);
  SimulationOptions so;
  so.cycles = cycles;
  so.accuracy = accuracy;
  so.samples_per_cycle = 100;
  const SimulationResult r = simulate(model, s0, so);
  const auto& names = r.state_names;
  h.flap_joint = model.getNumWings() > 0 ? model.getWing(0).description->flap_joint : "";
  // The body coordinates of the hover figure by role, whatever the joints are called.
  const ModelStructure& st = model.getStructure();
  const std::vector<int> vertical = st.findRole(CoordinateRole::VerticalTranslation),
                         pitch = st.findRole(CoordinateRole::Pitch);
  const int i_phi = indexOf(names, h.flap_joint), i_z = vertical.size() == 1 ? vertical[0] : -1,
            i_theta = pitch.size() == 1 ? pitch[0] : -1;
  if (i_phi >= 0) h.phi_deg.emplace();
  if (i_theta >= 0) h.theta_deg.emplace();
  if (i_z >= 0) h.z_mm.emplace();
  for (const auto& s : r.samples) {
    h.time_s.push_back(s.time - r.samples.front().time);
    if (i_phi >= 0) h.phi_deg->push_back(s.x[i_phi] * 180 / M_PI);
    if (!s.eta.empty()) h.eta_deg.push_back(s.eta[0] * 180 / M_PI);
    if (i_theta >= 0) h.theta_deg->push_back(s.x[i_theta] * 180 / M_PI);
    if (i_z >= 0) h.z_mm->push_back(s.x[i_z] * 1e3);
    double fz = 0;
    for (const auto& l : s.loads) fz += l.force_in_ground[2];
    h.lift_N.push_back(fz);
  }
  h.weight_N =
      r.cycles.empty() ? model.getTotalMass() * model.getGravity() : r.cycles.back().weight;
  h.U = model.getInput(model.getDefaultState()).amplitude;
  h.cycles = cycles;
  h.accuracy = accuracy;
  h.period = r.period;
  h.reversals = r.reversals;
  h.steps = r.steps_taken;
  for (const auto& c : r.cycles) h.per_cycle.push_back(hoverCycle(c));
  if (!r.samples.empty()) {
    const Sample& last = r.samples.back();
    if (i_theta >= 0) h.final_body_pitch_deg = last.x[i_theta] * 180 / M_PI;
    if (i_z >= 0) h.final_heave_mm = last.x[i_z] * 1e3;
  }
  h.seconds = seconds(t0);
  return h;
}

PerturbedHover calcPerturbedHover(const FlapModel& model, const averaging::AveragedTrim& trim,
                                  const std::vector<std::string>& perturbation, int cycles,
                                  int substeps, double accuracy) {
  const auto t0 = std::chrono::steady_clock::now();
  PerturbedHover p;
  const std::vector<std::string>& names = trim.state_names;
  const Eigen::VectorXd xbar = perturbTrim(model, trim, perturbation, p.perturbation);
  const std::vector<int> compared = findComparedCoordinates(model);
  const SimulationResult sim = simulateFromAveraged(model, xbar, cycles, accuracy);
  p.period = sim.period;
  const std::vector<Eigen::VectorXd> strobe =
      averaging::calcAveragedStroboscope(model, trim, xbar, p.period, cycles, substeps);
  p.cycles = cycles;
  p.substeps = substeps;
  p.accuracy = accuracy;
  p.U = trim.U;
  p.method = averaging::toString(trim.options.method);
  for (const auto& smp : sim.samples) p.time_s.push_back(smp.time - sim.samples[0].time);
  const ModelStructure& st = model.getStructure();
  for (int i : compared)
    p.coordinates.push_back(compareCoordinate(sim, strobe, i, names[i], st.coordinates[i].angle));
  p.seconds = seconds(t0);
  return p;
}

}  // namespace flapbody::app::report
