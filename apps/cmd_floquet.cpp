// flapbody floquet MODEL [--U VALUE] [--at NAME=VALUE ...] [--accuracy A] [--steps N]
// [--threads K] [--compare both|series|exact|none] [--json]: the hover orbit, its monodromy
// matrix with a step study (N/2, N, 2N steps per period), Floquet multipliers and exponents,
// neutral directions with their multiplier errors, the verdict, A_floquet = (1/T) log Phi
// (and in the paper's symmetric coordinates), and the comparison with first-order averaging
// in multiplier space (apps/floquet_comparison.h).
#include <CLI/CLI.hpp>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/app_common.h"
#include "apps/averaging_options.h"
#include "apps/floquet_comparison.h"
#include "apps/number_format.h"
#include "apps/periodic_options.h"

namespace flapbody::app {

namespace {

struct FloquetCli : PeriodicCliOptions {
  std::string compare = "both";
};

std::vector<std::string> comparedMethods(const std::string& c) {
  if (c == "both") return {"series", "exact"};
  if (c == "series" || c == "exact") return {c};
  if (c == "none") return {};
  throw std::invalid_argument("--compare '" + c + "': use both, series, exact or none");
}

void run(const FloquetCli& o) {
  const std::vector<std::string> methods = comparedMethods(o.compare);
  const FlapModel model = loadModel(o.model);
  const auto progress = stderrProgress();
  OrbitRun r = solveOrbit(model, o, progress);
  const periodic::HoverFloquet f = analyzeFloquet(r, o, progress);
  std::vector<AveragedComparison> comparison;
  std::string comparison_note;
  if (!methods.empty()) {
    if (model.getActuated().empty() || model.getNumWings() == 0) {
      comparison_note = "no averaged comparison: the model has no wings";
    } else {
      comparison =
          compareWithAveraging(model, r.orbit, f, methods, parseAssignments(o.at), progress);
    }
  }
  nlohmann::json j = orbitJson(r.orbit);
  j.update(floquetJson(f, r.orbit, model.getStructure()));
  j["model"] = o.model;
  j["U_guess_source"] = r.U_guess_source;
  j["comparison"] = comparisonJson(comparison, f);
  long comparison_evaluations = 0;
  for (const auto& c : comparison) comparison_evaluations += c.system_evaluations;
  j["comparison_evaluations"] = comparison_evaluations;
  if (!comparison_note.empty()) j["comparison_note"] = comparison_note;
  j["averaging_orders_available"] = averagingOrders();
  if (o.json) {
    printJson(j);
    return;
  }
  const auto& a = f.analysis;
  std::ostringstream out;
  out << std::setprecision(kSummaryDigits);
  out << "Floquet analysis of " << o.model << " on its hover orbit (U = " << r.orbit.U << " "
      << describeInputUnit(model) << (r.orbit.trimmed ? ", trimmed" : "")
      << ", T = " << r.orbit.period << " s)\n";
  out << "monodromy: " << f.steps << " RK4 steps per period; step study:";
  for (const auto& e : f.study.entries)
    out << " " << e.steps << (e.difference > 0 ? " (max|dPhi| " : "")
        << (e.difference > 0 ? std::to_string(e.difference) +
                                   (e.observed_order > 0  // undefined (0) for the first difference
                                        ? ", order " + std::to_string(e.observed_order)
                                        : std::string()) +
                                   ")"
                             : "");
  out << "\nintegration error of Phi " << f.integration_error << "\nmultipliers:\n";
  for (const auto& m : a.multipliers) {
    out << "  " << std::setw(12) << m.mu.real() << (m.mu.imag() < 0 ? " - " : " + ")
        << std::setw(10) << std::abs(m.mu.imag()) << "i  |mu| " << std::setw(9) << m.modulus
        << " +- " << std::setw(9) << m.error << "  exponent " << std::setw(10) << m.exponent.real()
        << (m.exponent.imag() < 0 ? " - " : " + ") << std::setw(9) << std::abs(m.exponent.imag())
        << "i /s" << (m.neutral ? "  (neutral)" : "") << "\n";
  }
  for (const auto& n : a.neutral)
    out << "neutral: " << n.name << ", |mu - 1| = " << n.multiplier_error << "\n";
  for (const auto& n : f.rejected_neutral)
    out << "not neutral on this orbit: " << n.name
        << " (scaled |(Phi - I) v| = " << n.scaled_residual << ")\n";
  out << "trivial multiplier error " << a.trivial_multiplier_error
      << "\nverdict: " << periodic::toString(a.verdict) << " (leading |mu| = " << a.leading_modulus
      << " +- " << a.leading_error << ")\n";
  if (!a.logarithm.exists) out << "A_floquet: none (" << a.logarithm.reason << ")\n";
  out << formatComparison(comparison, f, r.orbit.state_names);
  if (!comparison_note.empty()) out << comparison_note << "\n";
  std::cout << out.str();
}

}  // namespace

void registerFloquet(CLI::App& app) {
  auto o = std::make_shared<FloquetCli>();
  CLI::App* sub = app.add_subcommand(
      "floquet", "Floquet multipliers of the hover orbit, compared with averaging");
  addPeriodicOptions(sub, *o);
  sub->add_option("--compare", o->compare,
                  "averaging methods to compare: both (default), series, exact, none");
  sub->callback([o] { run(*o); });
}

}  // namespace flapbody::app
