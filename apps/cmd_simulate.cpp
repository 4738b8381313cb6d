// flapbody simulate MODEL --cycles N [--U VALUE|eq19] [--init harmonic|rest] [--fix JOINT...]
//   [--accuracy A] [--out traj.csv] [--json]: Simbody integration with the stroke-reversal
// events, a CSV time history and the cycle summary (plugin/simulation.h).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/app_common.h"
#include "apps/number_format.h"
#include "plugin/hover_figures.h"
#include "plugin/simulation.h"

namespace flapbody::app {

namespace {

struct SimulateOptions {
  std::string model;
  double cycles = 0;
  std::string amplitude;
  std::string init = "harmonic";
  std::vector<std::string> fix;
  double accuracy = 1e-6;
  int samples = 200;
  std::string out;
  bool json = false;
};

void writeCsv(std::ostream& out, const SimulationResult& r) {
  out << "time";
  for (const auto& n : r.state_names) out << "," << n;
  for (const auto& w : r.wing_names) out << ",eta_" << w;
  out << ",tau";
  for (const auto& w : r.wing_names)
    out << ",Fx_" << w << ",Fy_" << w << ",Fz_" << w << ",lift_" << w << ",drag_" << w << ",normal_"
        << w << ",cop_" << w << ",flap_moment_" << w;
  out << "\n";
  for (const auto& s : r.samples) {
    out << s.time;
    for (double v : s.x) out << "," << v;
    for (double e : s.eta) out << "," << e;
    out << "," << s.tau;
    for (const auto& l : s.loads)
      out << "," << l.force_in_ground[0] << "," << l.force_in_ground[1] << ","
          << l.force_in_ground[2] << "," << l.lift << "," << l.drag << "," << l.normal << ","
          << l.center_of_pressure << "," << l.flap_moment;
    out << "\n";
  }
}

nlohmann::json cycleJson(const CycleSummary& c) {
  nlohmann::json j;
  j["cycle"] = c.cycle;
  j["mean_vertical_force"] = c.mean_vertical_force;
  j["weight"] = c.weight;
  j["climb"] = c.climb;
  j["wings"] = nlohmann::json::array();
  for (const auto& w : c.wings)
    j["wings"].push_back({{"name", w.name},
                          {"amplitude_deg", w.amplitude * 180 / M_PI},
                          {"mean_deg", w.mean * 180 / M_PI},
                          {"mean_lift", w.mean_lift},
                          {"mean_flap_moment", w.mean_flap_moment}});
  return j;
}

// What a run may store, stated up front: every sample keeps the state, the wings' forces and
// the input, about a hundred doubles for a two-wing model.
constexpr double kMaxSamples = 2e7;
constexpr int kMaxSamplesPerCycle = 100000;

void checkSampleCount(const SimulateOptions& o) {
  if (!(o.samples >= 1 && o.samples <= kMaxSamplesPerCycle))
    throw std::invalid_argument("--samples-per-cycle " + std::to_string(o.samples) +
                                ": must lie in [1, " + std::to_string(kMaxSamplesPerCycle) + "]");
  const double total = o.cycles * o.samples;
  if (total > kMaxSamples)
    throw std::invalid_argument("--cycles " + formatNumber(o.cycles, NumberUse::Message) +
                                " with " + std::to_string(o.samples) +
                                " samples per cycle would store " +
                                formatNumber(total, NumberUse::Message) + " samples (at most " +
                                formatNumber(kMaxSamples, NumberUse::Message) +
                                "): give fewer cycles or samples per cycle");
}

void checkOptions(const SimulateOptions& o) {
  if (!(o.cycles > 0))
    throw std::invalid_argument("--cycles must be > 0 (got " +
                                formatNumber(o.cycles, NumberUse::Message) + ")");
  if (o.init != "harmonic" && o.init != "rest")
    throw std::invalid_argument("--init must be 'harmonic' or 'rest' (got '" + o.init + "')");
  if (!o.out.empty()) checkOutputPath("--out", o.out);
}

/// The model at the input amplitude the run uses, and where that amplitude came from.
struct SimulatedModel {
  FlapModel model;
  HoverFigures hover;
  bool eq19 = false;  ///< U is the eq.-19 trim torque
};

SimulatedModel buildSimulatedModel(const SimulateOptions& o) {
  BuildOptions bo;
  bo.fixed_joints = o.fix;
  double U = 0;
  bool eq19 = false;
  if (!o.amplitude.empty()) {
    eq19 = parseAmplitude(o.amplitude, U);
    if (!eq19) bo.amplitude = U;
  }
  FlapModel model = loadModel(o.model, bo);
  if (model.getActuated().empty())
    throw std::invalid_argument(
        o.model + ": the model has no actuated joint (<flapbody:stroke actuated=...>)");
  const HoverFigures h = calcHoverFigures(model);
  // Without --U: the model's own amplitude attribute, else the eq.-19 trim torque.
  if (o.amplitude.empty() && !model.getDescription().stroke->amplitude) eq19 = true;
  if (eq19) {
    if (!h.available || !(h.U_trim_eq19 > 0))
      throw std::invalid_argument(o.model + ": --U eq19 needs wings with lift (k_L > 0)");
    bo.amplitude = h.U_trim_eq19;
    model = loadModel(o.model, bo);
  }
  return {model, h, eq19};
}

SimulationResult runSimulation(const SimulateOptions& o, const FlapModel& model) {
  const SimTK::State s0 = makeInitialState(
      model, o.init == "rest" ? InitialCondition::Rest : InitialCondition::Harmonic);
  if (!(o.accuracy > 0 && o.accuracy < 1))
    throw std::invalid_argument("--accuracy must lie in (0, 1)");
  SimulationOptions so;
  so.cycles = o.cycles;
  so.accuracy = o.accuracy;
  so.samples_per_cycle = o.samples;
  Progress progress("simulate");
  so.progress = [&](double t, double t_end) { progress.update(t, t_end); };
  const auto t_start = std::chrono::steady_clock::now();
  SimulationResult r = simulate(model, s0, so);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  progress.finish();
  if (!currentCapture())  // in-process callers have the steps and reversals in the JSON
    std::cerr << "simulate: " << r.steps_taken << " steps, " << r.reversals << " reversals, "
              << formatNumber(wall, 3) << " s wall time\n";
  return r;
}

nlohmann::json simulateJson(const SimulateOptions& o, const SimulatedModel& m,
                            const SimulationResult& r) {
  const FlapModel& model = m.model;
  const HoverFigures& h = m.hover;
  const double U_used = model.getInput(model.getDefaultState()).amplitude;
  const CycleSummary* last = r.cycles.empty() ? nullptr : &r.cycles.back();
  nlohmann::json j;
  j["model"] = o.model;
  j["U"] = U_used;
  j["U_total"] = U_used * model.getActuated().size();
  if (h.available) j["U_trim_eq19"] = h.U_trim_eq19;
  j["cycles"] = o.cycles;
  j["period"] = r.period;
  j["accuracy"] = o.accuracy;
  j["init"] = o.init;
  j["fixed"] = o.fix;
  j["state"] = r.state_names;
  j["reversals"] = r.reversals;
  j["steps"] = r.steps_taken;
  if (h.available) j["predicted_flap_amplitude_deg"] = h.flap_amplitude * 180 / M_PI;
  if (last) {
    j["last_cycle"] = cycleJson(*last);
    j["mean_vertical_force"] = last->mean_vertical_force;
    j["weight"] = last->weight;
    j["lift_to_weight"] = last->mean_vertical_force / last->weight;
    j["climb_per_cycle"] = last->climb;
    j["flap_amplitude_deg"] = last->wings.empty() ? 0.0 : last->wings[0].amplitude * 180 / M_PI;
    j["flap_mean_deg"] = last->wings.empty() ? 0.0 : last->wings[0].mean * 180 / M_PI;
  }
  j["per_cycle"] = nlohmann::json::array();
  for (const auto& c : r.cycles) j["per_cycle"].push_back(cycleJson(c));
  if (!o.out.empty()) j["out"] = o.out;
  return j;
}

void printLastCycle(std::ostream& out, const CycleSummary& last, const HoverFigures& h) {
  out << "last cycle (" << last.cycle + 1 << "):\n";
  for (const auto& w : last.wings)
    out << "  wing " << w.name << ": flapping amplitude " << w.amplitude * 180 / M_PI
        << " deg about a mean of " << w.mean * 180 / M_PI << " deg; mean lift " << w.mean_lift
        << " N; mean aerodynamic flap moment " << w.mean_flap_moment << " N m\n";
  if (h.available)
    out << "  predicted amplitude (eq. 19, sqrt(2g/k_L)/omega): " << h.flap_amplitude * 180 / M_PI
        << " deg\n";
  out << "  cycle-mean vertical aerodynamic force " << last.mean_vertical_force
      << " N, weight m_v g " << last.weight << " N (ratio "
      << last.mean_vertical_force / last.weight << ")\n";
  out << "  net climb per cycle " << last.climb * 1e3 << " mm\n";
}

void printSummary(const SimulateOptions& o, const SimulatedModel& m, const SimulationResult& r) {
  const FlapModel& model = m.model;
  const double U_used = model.getInput(model.getDefaultState()).amplitude;
  std::ostringstream out;
  out << std::setprecision(kTableDigits);
  out << "simulated " << o.cycles << " cycles of " << o.model << " (T = " << r.period * 1e3
      << " ms, accuracy " << o.accuracy << ", init " << o.init;
  if (!o.fix.empty()) {
    out << ", fixed:";
    for (const auto& f : o.fix) out << " " << f;
  }
  out << ")\n";
  out << "input U = " << U_used << " " << describeInputUnit(model);
  if (m.hover.available) out << " (eq. 19: " << m.hover.U_trim_eq19 << ")";
  out << "\n";
  if (!r.cycles.empty()) printLastCycle(out, r.cycles.back(), m.hover);
  out << "stroke reversals: " << r.reversals << " (" << r.reversals / o.cycles
      << " per cycle, all wings)\n";
  if (!o.out.empty()) out << "time history: " << o.out << "\n";
  std::cout << out.str();
}

void run(const SimulateOptions& o) {
  checkOptions(o);
  const SimulatedModel m = buildSimulatedModel(o);
  checkSampleCount(o);
  const double U_start = m.model.getInput(m.model.getDefaultState()).amplitude;
  checkFlapAmplitude(m.model, U_start,
                     m.eq19
                         ? "--U eq19 (" + formatNumber(U_start, NumberUse::Message) + ")"
                         : (o.amplitude.empty() ? "the model's amplitude" : "--U " + o.amplitude));
  SimulationResult r = runSimulation(o, m.model);
  if (!o.out.empty()) writeOutputFile(o.out, [&](std::ostream& out) { writeCsv(out, r); });
  const nlohmann::json j = simulateJson(o, m, r);
  if (o.json) {
    if (CommandCapture* c = currentCapture()) c->simulation = std::move(r);
    printJson(j);
    return;
  }
  printSummary(o, m, r);
}

}  // namespace

void registerSimulate(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* sub =
      app.add_subcommand("simulate", "Simulate flapping flight with quasi-steady aerodynamics");
  sub->add_option("MODEL", o->model, "model file (URDF + flapbody extension)")->required();
  sub->add_option("--cycles", o->cycles, "duration in wingbeats")->required();
  sub->add_option("--U", o->amplitude,
                  "input amplitude per actuated joint [N m, or N for a slider], or 'eq19' (the "
                  "trim law; the default unless the "
                  "model gives <flapbody:stroke amplitude>)");
  sub->add_option("--init", o->init, "initial condition: harmonic (symmetric flap) or rest");
  sub->add_option("--fix", o->fix, "joints held at q = 0 (e.g. heave body_pitch: tethered)");
  sub->add_option("--accuracy", o->accuracy, "integrator accuracy (default 1e-6)");
  sub->add_option("--samples-per-cycle", o->samples, "output samples per wingbeat (default 200)");
  sub->add_option("--out", o->out, "CSV time history");
  sub->add_flag("--json", o->json, "print the summary as JSON");
  sub->callback([o] { run(*o); });
}

}  // namespace flapbody::app
