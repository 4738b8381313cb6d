#include "apps/report_json.h"

#include <simbody/internal/common.h>

#include <CLI/Version.hpp>
#include <cmath>

#include "apps/averaging_options.h"
#include "apps/report_comparison.h"
#include "apps/report_nondimensional.h"
#include "apps/report_version.h"

namespace flapbody::app::report {

namespace {

nlohmann::json versions() {
  int major = 0, minor = 0, build = 0;
  SimTK_version_simbody(&major, &minor, &build);
  nlohmann::json v;
  v["flapbody"] = kFlapbodyVersion;
  v["simbody"] = std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(build);
  v["eigen"] = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
               "." + std::to_string(EIGEN_MINOR_VERSION);
  v["nlohmann_json"] = std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                       std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                       std::to_string(NLOHMANN_JSON_VERSION_PATCH);
  v["cli11"] = CLI11_VERSION;
  v["compiler"] = __VERSION__;
  return v;
}

void moveTimings(nlohmann::json& node, const std::string& path, nlohmann::json& timings) {
  if (node.is_object()) {
    if (node.contains("seconds") && node["seconds"].is_number()) {
      timings[path.empty() ? "seconds" : path] = node["seconds"];
      node.erase("seconds");
    }
    for (auto& [key, value] : node.items())
      moveTimings(value, path.empty() ? key : path + "/" + key, timings);
  } else if (node.is_array()) {
    for (size_t i = 0; i < node.size(); ++i)
      moveTimings(node[i], path + "/" + std::to_string(i), timings);
  }
}

nlohmann::json eq19TrimJson(const HoverFigures& h) {
  return {{"U_trim", h.U_trim_eq19},
          {"U_trim_total", h.U_trim_eq19_total},
          {"k_L", h.k_L},
          {"flap_rate_amplitude", h.flap_rate_amplitude},
          {"flap_amplitude_deg", h.flap_amplitude * 180 / M_PI}};
}

// The trim of a higher-order section, beside the first-order ones under "trim".
nlohmann::json higherOrderTrimJson(const averaging::HigherOrderStability& h) {
  nlohmann::json t = {{"U_trim", h.trim.U},
                      {"U_trim_total", h.trim.U_total},
                      {"U_trim_first_order", h.first_order_trim.U},
                      {"U_trim_relative_to_first_order", h.trim_relative_to_first_order},
                      {"U_trim_relative_to_eq19", h.trim.relative_difference},
                      {"balance_row", h.balance_row},
                      {"residual", app::toJson(h.trim.trim.residual)},
                      {"epsilon", h.trim.epsilon}};
  if (h.method == averaging::AveragingMethod::Exact) {
    t["U_first_order_balance"] = h.first_order_balance_U;
    t["U_trim_relative_to_first_order_balance"] = h.trim_relative_to_first_order_balance;
  }
  return t;
}

nlohmann::json periodicOrbitTrimJson(const Report& r) {
  const periodic::HoverOrbit& o = r.floquet->orbit;
  return {{"U_trim", o.U},
          {"U_trim_relative_to_eq19",
           r.lift ? nlohmann::json(o.U / r.hover_figures.U_trim_eq19 - 1) : nlohmann::json()},
          {"scaled_residual", o.scaled_residual},
          {"trimmed", o.trimmed},
          {"state", o.state_names},
          {"x0", app::toJson(o.x0)},
          {"mean_flap", o.mean_flap},
          {"flap_amplitude", o.flap_amplitude}};
}

// "trim", "stability" and "evaluated_at": every averaged analysis, by method and order.
void writeAveraging(nlohmann::json& j, const Report& r) {
  nlohmann::json trim, stab, evaluated;
  if (r.lift) trim["eq19"] = eq19TrimJson(r.hover_figures);
  const std::string& path = r.options.model;
  for (const auto& m : r.first_order.methods) {
    nlohmann::json t = trimJson(m.result.trim);
    t["model"] = path;
    t["trimmed"] = m.result.trimmed;
    // Only solved equilibria sit under "trim"; a point evaluated at a given U has its own key.
    (m.result.trimmed ? trim["first_order"] : evaluated["first_order"])[m.name] = t;
    stab["first_order"][m.name] = stabilityJson(m.result, path, 1);
  }
  for (const auto& h : r.higher_order) {
    if (!h.stability.trimmed)  // no lift: evaluated at the first-order point
      evaluated[h.key] = evaluatedAtJson(h.stability.trim);
    else
      trim[h.key] = higherOrderTrimJson(h.stability);
    stab[h.key] = higherOrderStabilityJson(h.stability, path);
  }
  if (r.floquet) trim["periodic_orbit"] = periodicOrbitTrimJson(r);
  j["trim"] = trim;
  j["stability"] = stab;
  if (!evaluated.is_null()) j["evaluated_at"] = evaluated;
}

nlohmann::json validityJson(const Validity& v) {
  nlohmann::json validity;
  if (v.epsilon) {
    validity["epsilon"] = *v.epsilon;
    validity["epsilon_note"] = kEpsilonNote;
  }
  validity["magnus_condition"] = nlohmann::json::object();
  for (const auto& [key, value] : v.magnus_condition) validity["magnus_condition"][key] = value;
  validity["magnus_condition_note"] =
      "int_0^T ||S^-1 D_x F(x*, t) S||_2 dt (S the coordinate scales); the averaging series "
      "converges (Magnus) when it is below pi";
  if (v.perturbed_differences) {
    nlohmann::json& d = validity["perturbed_hover_max_stroboscopic_difference"];
    d = nlohmann::json::object();
    for (const auto& [name, s] : *v.perturbed_differences)
      d[name] = {{"value", s.value}, {"unit", s.unit}};
  }
  return validity;
}

nlohmann::json sweepGridJson(const ReportOptions& o) {
  return {{"from_deg", o.sweep_from_deg},
          {"to_deg", o.sweep_to_deg},
          {"series_step_deg", o.series_step_deg},
          {"exact_from_deg", o.exact_from_deg},
          {"exact_step_deg", o.exact_step_deg}};
}

nlohmann::json labelledSweepJson(const AlphaSweeps::Labelled& s) {
  nlohmann::json j = report::toJson(s.sweep);
  j["label"] = s.label;
  return j;
}

nlohmann::json figureDataJson(const Report& r) {
  nlohmann::json f;
  f["model_name"] = r.model.name;
  f["period_s"] = r.period;
  f["eigenvalues"] = nlohmann::json::array();
  for (const auto& e : r.eigenvalue_figure)
    f["eigenvalues"].push_back({{"method", e.method},
                                {"label", e.label},
                                {"eigenvalues", app::toJson(e.eigenvalues)},
                                {"multipliers", app::toJson(e.multipliers)}});
  if (r.sweeps)
    f["alpha_sweeps"] = {labelledSweepJson(r.sweeps->series_one_sided),
                         labelledSweepJson(r.sweeps->exact), labelledSweepJson(r.sweeps->floquet)};
  f["hover"] = hoverSeriesJson(r.hover);
  if (r.perturbed) f["perturbed"] = perturbedSeriesJson(*r.perturbed);
  return f;
}

// Every section that holds numbers (the "seconds" keys still in place).
nlohmann::json sectionsJson(const Report& r) {
  nlohmann::json j;
  j["flapbody_report"] = 1;
  j["not_available"] = nlohmann::json::array();
  for (const auto& n : r.not_available)
    j["not_available"].push_back({{"section", n.section}, {"reason", n.reason}});
  j["model"] = modelSummaryJson(r.model);
  writeAveraging(j, r);
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& row : r.comparison) rows.push_back(comparisonRowJson(row));
  j["comparison"] = {{"period", r.period},
                     {"rows", rows},
                     {"multipliers_note",
                      "mu = exp(lambda T); where it overflows the double range (Re lambda T > "
                      "709, the smoothed series) report.json has null"}};
  if (r.floquet) j["floquet"] = floquetSectionJson(*r.floquet);
  j["validity"] = validityJson(r.validity);
  if (r.nondimensional) j["nondimensional"] = nondimensionalJson(*r.nondimensional);
  if (r.sweeps) {
    nlohmann::json& sw = j["alpha_m_sweep"];
    sw["series_one_sided"] = labelledSweepJson(r.sweeps->series_one_sided);
    sw["exact"] = labelledSweepJson(r.sweeps->exact);
    sw["floquet"] = labelledSweepJson(r.sweeps->floquet);
    sw["grid"] = sweepGridJson(r.options);
  }
  j["simulation"]["hover"] = hoverHistoryJson(r.hover, "first-order exact trim");
  if (r.perturbed) j["simulation"]["perturbed"] = perturbedHoverJson(*r.perturbed);
  return j;
}

}  // namespace

nlohmann::json settingsJson(const Report& r) {
  const ReportOptions& o = r.options;
  const averaging::AveragedTrim& exact = r.first_order.get("exact").result.trim;
  nlohmann::json settings;
  settings["model"] = o.model;
  settings["quick"] = o.quick;
  settings["jobs"] = o.jobs;
  settings["operating_point_at"] = o.at;
  settings["operating_point"] = {{"state", exact.state_names},
                                 {"positions_given", app::toJson(exact.operating_point)}};
  const auto& xo = exact.options.exact;
  settings["exact_quadrature"] = {{"gauss_legendre_nodes_per_piece", xo.nodes},
                                  {"max_bisection_depth", xo.max_depth},
                                  {"relative_tolerance", xo.relative_tolerance},
                                  {"absolute_tolerance", xo.absolute_tolerance}};
  settings["series_smoothing_n"] =
      r.first_order.get("series_smoothed").result.trim.options.smoothing;
  settings["series_smoothing_rule"] =
      "the paper's: h = (2/pi) atan(n phi-dot) reaches 0.99 within 1 % of "
      "[-sqrt(2g/k_L), sqrt(2g/k_L)]";
  settings["span_quadrature_nodes"] = r.span_quadrature_nodes;
  settings["simulation_accuracy"] = o.accuracy;
  settings["simulation_integrator"] =
      "Runge-Kutta-Merson, error-controlled, event-located "
      "stroke reversals";
  if (r.sweeps) settings["alpha_m_sweep"] = sweepGridJson(o);
  settings["versions"] = versions();
  if (r.figures)
    settings["versions"]["matplotlib"] =
        r.figures->matplotlib_version.empty() ? "-" : r.figures->matplotlib_version;
  return settings;
}

ReportJson reportJson(const Report& r) {
  ReportJson out;
  nlohmann::json& j = out.report;
  j = sectionsJson(r);
  nlohmann::json timings = nlohmann::json::object();
  for (const auto& [key, value] : r.timings) timings[key] = value;
  moveTimings(j, "", timings);
  j["timings_seconds"] = timings;
  j["settings"] = settingsJson(r);
  if (r.figures) {
    const FigureResult& f = *r.figures;
    j["figures"] = {{"drawn", f.drawn},
                    {"warning", f.warning},
                    {"python", f.python},
                    {"script", f.script},
                    {"matplotlib_version", f.matplotlib_version},
                    {"data", "report_figures_data.json"}};
  }
  if (r.viewer_files) j["viewer"] = reportViewerJson(*r.viewer_files);
  out.figure_data = figureDataJson(r);
  return out;
}

}  // namespace flapbody::app::report
