// flapbody orbit MODEL [--U VALUE] [--at NAME=VALUE ...] [--accuracy A] [--steps N]
// [--threads K] [--json] [--out orbit.csv]: the hover periodic orbit by shooting on the
// Simbody period map (periodic/adapter/hover_orbit.h): U per wing, the state at t = 0, the
// periodicity residual, and one period sampled at every RK4 step (--out).
#include <CLI/CLI.hpp>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/app_common.h"
#include "apps/averaging_options.h"
#include "apps/number_format.h"
#include "apps/periodic_options.h"

namespace flapbody::app {

namespace {

struct OrbitCli : PeriodicCliOptions {
  std::string out;
};

void writeCsv(std::ostream& out, const periodic::HoverOrbit& orbit, const periodic::FlowResult& r,
              periodic::FlapVectorField& field) {
  out << std::setprecision(kRoundTripDigits) << "time";
  for (const auto& n : orbit.state_names) out << "," << n;
  for (int k = 0; k < field.getNumSwitches(); ++k)
    out << ",sigma_" << field.getModel().getWing(field.getSwitchWings()[k]).name;
  out << ",tau\n";
  for (const auto& s : r.samples) {
    out << s.time;
    for (int i = 0; i < s.x.size(); ++i) out << "," << s.x[i];
    for (int v : s.sigma) out << "," << v;
    out << "," << field.getTorque(s.time) << "\n";
  }
}

void run(const OrbitCli& o) {
  if (!o.out.empty()) checkOutputPath("--out", o.out);
  const FlapModel model = loadModel(o.model);
  const auto progress = stderrProgress();
  OrbitRun r = solveOrbit(model, o, progress);
  const periodic::HoverOrbit& orbit = r.orbit;
  if (!o.out.empty()) {
    r.map->setAmplitude(orbit.U);
    const periodic::FlowResult sampled = r.map->run(orbit.x0, 1.0, true, 1);
    periodic::FlapVectorField field = r.map->getField();
    writeOutputFile(o.out, [&](std::ostream& out) { writeCsv(out, orbit, sampled, field); });
  }
  if (o.json) {
    nlohmann::json j = orbitJson(orbit);
    j["model"] = o.model;
    j["U_guess_source"] = r.U_guess_source;
    j["steps_per_period"] = o.steps;
    printJson(j);
    return;
  }
  std::ostringstream out;
  out << std::setprecision(kSummaryDigits);
  out << "hover periodic orbit of " << o.model << " (T = " << orbit.period << " s, " << o.steps
      << " RK4 steps per period, reversals located)\n";
  out << "U = " << orbit.U << " " << describeInputUnit(model)
      << (orbit.trimmed ? " (trimmed for zero net drift; guess " : " (given or the model's; ")
      << orbit.U_guess << " from " << r.U_guess_source << ")\n";
  out << orbit.structure.symmetry_note << "\n";
  out << "cyclic:";
  for (int c : orbit.structure.cyclic) out << " " << orbit.state_names[c];
  if (orbit.structure.cyclic.empty()) out << " none";
  out << "\nstate at t = 0 and periodicity residual x(T) - x(0):\n";
  for (size_t i = 0; i < orbit.state_names.size(); ++i)
    out << "  " << std::left << std::setw(18) << orbit.state_names[i] << std::right << std::setw(15)
        << orbit.x0[i] << std::setw(15) << orbit.residual[i] << "\n";
  out << "max scaled residual " << orbit.scaled_residual << " after " << orbit.shooting.iterations
      << " Newton iterations\n";
  for (size_t w = 0; w < orbit.mean_flap.size(); ++w)
    out << "switch " << w << ": mean flap " << orbit.mean_flap[w] << " rad, amplitude "
        << orbit.flap_amplitude[w] << " rad\n";
  out << "stroke reversals at t/T =";
  for (double t : orbit.reversal_times) out << " " << t / orbit.period;
  out << "\n";
  if (!o.out.empty()) out << "wrote " << o.out << "\n";
  std::cout << out.str();
}

}  // namespace

void registerOrbit(CLI::App& app) {
  auto o = std::make_shared<OrbitCli>();
  CLI::App* sub = app.add_subcommand("orbit", "Hover periodic orbit by shooting (Floquet truth)");
  addPeriodicOptions(sub, *o);
  sub->add_option("--out", o->out, "CSV of one period, every RK4 step");
  sub->callback([o] { run(*o); });
}

}  // namespace flapbody::app
