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
                            const std::vector<std::string>& perturbation, nlohmann::json& dx) {
  Eigen::VectorXd xbar = trim.state;
  dx = nlohmann::json::object();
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

/// One compared coordinate, full against averaged at t = nT, in deg or mm; `series` gets its
/// whole full trajectory for the figure.
nlohmann::json compareCoordinate(const SimulationResult& sim,
                                 const std::vector<Eigen::VectorXd>& strobe, int i,
                                 const std::string& name, bool angle, nlohmann::json& series) {
  const double T = sim.period;
  const int cycles = static_cast<int>(strobe.size()) - 1;
  const double unit = angle ? 180 / M_PI : 1e3;  // deg or mm
  nlohmann::json c;
  c["name"] = name;
  c["unit"] = angle ? "deg" : "mm";
  nlohmann::json full = nlohmann::json::array(), avgd = full, rate_full = full, rate_avg = full;
  double max_diff = 0;
  for (int n = 0; n <= cycles; ++n) {
    const Sample& smp = sim.samples.at(static_cast<size_t>(n * kPerturbedSamplesPerCycle));
    full.push_back(smp.x[i] * unit);
    avgd.push_back(strobe[n][i] * unit);
    max_diff = std::max(max_diff, std::abs(smp.x[i] - strobe[n][i]) * unit);
    if (n > 0) {
      const Sample& before =
          sim.samples.at(static_cast<size_t>((n - 1) * kPerturbedSamplesPerCycle));
      rate_full.push_back((smp.x[i] - before.x[i]) / T * unit);
      rate_avg.push_back((strobe[n][i] - strobe[n - 1][i]) / T * unit);
    }
  }
  c["full_at_nT"] = full;
  c["averaged_at_nT"] = avgd;
  c["cycle_mean_rate_full"] = rate_full;
  c["cycle_mean_rate_averaged"] = rate_avg;
  c["max_stroboscopic_difference"] = max_diff;
  series = {{"name", name}, {"unit", c["unit"]}, {"full_at_nT", full}, {"averaged_at_nT", avgd}};
  series["full"] = nlohmann::json::array();
  for (const auto& smp : sim.samples) series["full"].push_back(smp.x[i] * unit);
  return c;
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
  const std::string flap = model.getNumWings() > 0 ? model.getWing(0).description->flap_joint : "";
  // The body coordinates of the hover figure by role, whatever the joints are called.
  const ModelStructure& st = model.getStructure();
  const std::vector<int> vertical = st.findRole(CoordinateRole::VerticalTranslation),
                         pitch = st.findRole(CoordinateRole::Pitch);
  const int i_phi = indexOf(names, flap), i_z = vertical.size() == 1 ? vertical[0] : -1,
            i_theta = pitch.size() == 1 ? pitch[0] : -1;
  nlohmann::json t = nlohmann::json::array(), phi = t, eta = t, theta = t, z = t, lift = t;
  for (const auto& s : r.samples) {
    t.push_back(s.time - r.samples.front().time);
    if (i_phi >= 0) phi.push_back(s.x[i_phi] * 180 / M_PI);
    if (!s.eta.empty()) eta.push_back(s.eta[0] * 180 / M_PI);
    if (i_theta >= 0) theta.push_back(s.x[i_theta] * 180 / M_PI);
    if (i_z >= 0) z.push_back(s.x[i_z] * 1e3);
    double fz = 0;
    for (const auto& l : s.loads) fz += l.force_in_ground[2];
    lift.push_back(fz);
  }
  h.series["time_s"] = t;
  if (i_phi >= 0) h.series["phi_deg"] = phi;
  h.series["eta_deg"] = eta;
  if (i_theta >= 0) h.series["theta_deg"] = theta;
  if (i_z >= 0) h.series["z_mm"] = z;
  h.series["lift_N"] = lift;
  h.series["flap_joint"] = flap;
  h.series["weight_N"] =
      r.cycles.empty() ? model.getTotalMass() * model.getGravity() : r.cycles.back().weight;
  h.series["period_s"] = r.period;

  nlohmann::json& j = h.json;
  j["U"] = model.getInput(model.getDefaultState()).amplitude;
  j["cycles"] = cycles;
  j["accuracy"] = accuracy;
  j["init"] = "harmonic";
  j["period"] = r.period;
  j["reversals"] = r.reversals;
  j["steps"] = r.steps_taken;
  j["per_cycle"] = nlohmann::json::array();
  for (const auto& c : r.cycles) {
    nlohmann::json cj;
    cj["cycle"] = c.cycle;
    cj["mean_vertical_force"] = c.mean_vertical_force;
    cj["weight"] = c.weight;
    cj["lift_to_weight"] = c.mean_vertical_force / c.weight;
    cj["climb"] = c.climb;
    if (!c.wings.empty()) {
      cj["flap_amplitude_deg"] = c.wings[0].amplitude * 180 / M_PI;
      cj["flap_mean_deg"] = c.wings[0].mean * 180 / M_PI;
    }
    j["per_cycle"].push_back(cj);
  }
  if (!r.samples.empty()) {
    const Sample& last = r.samples.back();
    if (i_theta >= 0) j["final_body_pitch_deg"] = last.x[i_theta] * 180 / M_PI;
    if (i_z >= 0) j["final_heave_mm"] = last.x[i_z] * 1e3;
  }
  h.seconds = seconds(t0);
  j["seconds"] = h.seconds;
  return h;
}

PerturbedHover calcPerturbedHover(const FlapModel& model, const averaging::AveragedTrim& trim,
                                  const std::vector<std::string>& perturbation, int cycles,
                                  int substeps, double accuracy) {
  const auto t0 = std::chrono::steady_clock::now();
  PerturbedHover p;
  const std::vector<std::string>& names = trim.state_names;
  nlohmann::json dx;
  const Eigen::VectorXd xbar = perturbTrim(model, trim, perturbation, dx);
  const std::vector<int> compared = findComparedCoordinates(model);
  const SimulationResult sim = simulateFromAveraged(model, xbar, cycles, accuracy);
  const double T = sim.period;
  const std::vector<Eigen::VectorXd> strobe =
      averaging::calcAveragedStroboscope(model, trim, xbar, T, cycles, substeps);

  nlohmann::json& j = p.json;
  j["perturbation"] = dx;
  j["cycles"] = cycles;
  j["rk4_steps_per_period"] = substeps;
  j["accuracy"] = accuracy;
  j["U"] = trim.U;
  j["method"] = averaging::toString(trim.options.method);
  j["coordinates"] = nlohmann::json::array();
  p.series["time_s"] = nlohmann::json::array();
  for (const auto& smp : sim.samples) p.series["time_s"].push_back(smp.time - sim.samples[0].time);
  p.series["period_s"] = T;
  p.series["coordinates"] = nlohmann::json::array();
  const ModelStructure& st = model.getStructure();
  for (int i : compared) {
    nlohmann::json series;
    j["coordinates"].push_back(
        compareCoordinate(sim, strobe, i, names[i], st.coordinates[i].angle, series));
    p.series["coordinates"].push_back(series);
  }
  p.seconds = seconds(t0);
  j["seconds"] = p.seconds;
  return p;
}

}  // namespace flapbody::app::report
