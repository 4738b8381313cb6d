#include "apps/report_run.h"

#include <simbody/internal/common.h>

#include <CLI/Version.hpp>
#include <chrono>
#include <cmath>
#include <complex>

#include "apps/app_common.h"
#include "apps/averaging_options.h"
#include "apps/report_averaging.h"
#include "apps/report_higher_order.h"
#include "apps/report_model.h"
#include "apps/report_nondimensional.h"
#include "apps/report_periodic.h"
#include "apps/report_simulation.h"
#include "apps/report_sweep.h"
#include "apps/report_version.h"
#include "plugin/hover_figures.h"
#include "plugin/model_description.h"

namespace flapbody::app::report {

void applyQuick(ReportOptions& o) {
  o.quick = true;
  o.sweep_from_deg = 10;
  o.sweep_to_deg = 80;
  o.series_step_deg = 10;
  o.exact_from_deg = 30;
  o.exact_step_deg = 40;
  o.hover_cycles = 2;
  o.perturbed_cycles = 2;
}

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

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

/// Multipliers exp(lambda T) of a list of [re, im] eigenvalues.
nlohmann::json multipliers(const nlohmann::json& eigenvalues, double T) {
  nlohmann::json m = nlohmann::json::array();
  for (const auto& e : eigenvalues) {
    const std::complex<double> mu =
        std::exp(std::complex<double>(e[0].get<double>(), e[1].get<double>()) * T);
    m.push_back({mu.real(), mu.imag()});
  }
  return m;
}

// The paper's A_63, A_66 (and A_62 where asked) of a symmetric block, found by name: they are
// absent where the block has no body pitch.
void pitchEntriesJson(nlohmann::json& row, const averaging::SymmetricDecomposition& d,
                      bool with_A62) {
  const auto p = averaging::findPaperPitchEntries(d);
  if (!p) return;
  row["A63"] = p->A63.value;
  row["A63_error"] = p->A63.error;
  row["A66"] = p->A66.value;
  row["A66_error"] = p->A66.error;
  if (with_A62 && p->A62) row["A62"] = p->A62->value;
}

nlohmann::json comparisonRow(const MethodAnalysis& m, const nlohmann::json& st, double T) {
  nlohmann::json r;
  r["method"] = m.name;
  r["label"] = m.label;
  r["order"] = 1;
  // A method that is evaluated at another method's trim (the smoothed series) has no trim of its
  // own: its row says at which U it was evaluated.
  const bool trimmed = !st.contains("evaluated_at");
  r["trimmed"] = trimmed;
  r["U"] = trimmed ? st["U_trim"] : st["evaluated_at"]["U"];
  r["U_relative_to_eq19"] =
      trimmed ? st["U_trim_relative_to_eq19"] : st["evaluated_at"]["U_relative_to_eq19"];
  if (m.result.has_symmetric) {
    pitchEntriesJson(r, m.result.symmetric, true);
    r["eigenvalues_symmetric"] = st["eigenvalues_symmetric"];
    r["eigenvalue_errors_symmetric"] = st["eigenvalue_errors_symmetric"];
    r["multipliers_symmetric"] = multipliers(st["eigenvalues_symmetric"], T);
  }
  r["eigenvalues"] = st["eigenvalues"];
  r["multipliers"] = multipliers(st["eigenvalues"], T);
  r["verdict"] = st["verdict"];
  r["seconds"] = m.seconds;
  return r;
}

// Timings differ from run to run and nothing else in report.json may: every "seconds" key of a
// section moves under timings_seconds, named by its JSON path, so that two runs (any --jobs)
// are byte-identical outside that one key.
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
/// One row of the figure of eigenvalues and multipliers.
nlohmann::json eigenvalueFigureRow(const std::string& method, const nlohmann::json& label,
                                   const nlohmann::json& eigenvalues,
                                   const nlohmann::json& multipliers) {
  return {{"method", method},
          {"label", label},
          {"eigenvalues", eigenvalues},
          {"multipliers", multipliers}};
}

/// What the sections share while the report is computed: the model, where they write, and the
/// parts (timings, settings, validity) that are put into the report only at its end.
struct ReportRun {
  const ReportOptions& o;
  const std::function<void(const std::string&)>& progress;
  ModelDescription description;
  FlapModel model;
  HoverFigures hover;
  bool lift = false;  ///< the weight is trimmed by U through the lift law (eq. 19)
  double T = 0;       ///< the wingbeat period
  ReportData out;
  nlohmann::json timings, settings, validity;
  nlohmann::json magnus = nlohmann::json::object();

  void tell(const std::string& what) const {
    if (progress) progress(what);
  }
  nlohmann::json& json() { return out.json; }
  nlohmann::json& figures() { return out.figure_data; }
  void notAvailable(const std::string& section, const std::string& reason) {
    out.json["not_available"].push_back({{"section", section}, {"reason", reason}});
  }
};

// ---- model ----
void addModelSection(ReportRun& r) {
  const FlapModel& model = r.model;
  if (!r.description.stroke || model.getActuated().empty())
    throw std::invalid_argument(r.o.model +
                                ": the report analyses a periodically forced model: it needs a "
                                "<flapbody:stroke> with actuated joints");
  // Without lift the weight is not trimmed by U: U is the model's amplitude (or --U), and the
  // sections that compare with the lift law (eq. 19) say why they are absent.
  r.lift = r.hover.available && r.hover.k_L > 0;
  r.json()["model"] = calcModelSummary(model, r.o.model);
  r.T = 1.0 / r.description.stroke->frequency;
  r.figures()["model_name"] = r.description.name;
  r.figures()["period_s"] = r.T;
}

nlohmann::json eq19TrimJson(const HoverFigures& h) {
  return {{"U_trim", h.U_trim_eq19},
          {"U_trim_total", h.U_trim_eq19_total},
          {"k_L", h.k_L},
          {"flap_rate_amplitude", h.flap_rate_amplitude},
          {"flap_amplitude_deg", h.flap_amplitude * 180 / M_PI}};
}

// ---- first-order averaging at the operating point: trim and stability per method ----
void addFirstOrderSections(ReportRun& r, const OperatingPointAnalysis& op) {
  nlohmann::json& j = r.json();
  nlohmann::json trim, stab, cmp = nlohmann::json::array();
  if (r.lift)
    trim["eq19"] = eq19TrimJson(r.hover);
  else
    r.notAvailable("eq. 19 trim",
                   std::string(r.model.getNumWings() == 0 ? "the model has no lift"
                                                          : "the wings have no lift (k_L = 0)") +
                       ": the lift law does not apply; U is the model's amplitude (or --U) "
                       "and only the mean velocities are solved");
  for (const auto& m : op.methods) {
    const nlohmann::json st = stabilityJson(m.result, r.o.model, 1);
    nlohmann::json t = trimJson(m.result.trim);
    t["model"] = r.o.model;
    t["trimmed"] = m.result.trimmed;
    // Only solved equilibria sit under "trim"; a point evaluated at a given U has its own key.
    (m.result.trimmed ? trim["first_order"] : j["evaluated_at"]["first_order"])[m.name] = t;
    stab["first_order"][m.name] = st;
    cmp.push_back(comparisonRow(m, st, r.T));
    r.timings["first_order_" + m.name] = m.seconds;
  }
  j["trim"] = trim;
  j["stability"] = stab;
  j["comparison"] = {{"period", r.T},
                     {"rows", cmp},
                     {"multipliers_note",
                      "mu = exp(lambda T); where it overflows the double range (Re lambda T > "
                      "709, the smoothed series) report.json has null"}};
  r.figures()["eigenvalues"] = nlohmann::json::array();
  for (const auto& row : cmp)
    r.figures()["eigenvalues"].push_back(
        eigenvalueFigureRow(row["method"], row["label"], row["eigenvalues"], row["multipliers"]));
}

// ---- second- and third-order averaging (series one-sided, exact; the paper's point) ----
nlohmann::json higherOrderTrimJson(const nlohmann::json& h) {
  nlohmann::json t = {{"U_trim", h["U_trim"]},
                      {"U_trim_total", h["U_trim_total"]},
                      {"U_trim_first_order", h["U_trim_first_order"]},
                      {"U_trim_relative_to_first_order", h["U_trim_relative_to_first_order"]},
                      {"U_trim_relative_to_eq19", h["U_trim_relative_to_eq19"]},
                      {"balance_row", h.value("balance_row", "")},
                      {"residual", h["residual"]},
                      {"epsilon", h["epsilon"]}};
  if (h.contains("U_first_order_balance")) {
    t["U_first_order_balance"] = h["U_first_order_balance"];
    t["U_trim_relative_to_first_order_balance"] = h["U_trim_relative_to_first_order_balance"];
  }
  return t;
}

nlohmann::json higherOrderComparisonRow(const std::string& key, const std::string& label,
                                        const HigherOrderSection& section, double seconds,
                                        double T) {
  const nlohmann::json& h = section.json;
  const bool trimmed = h.value("trimmed", true);
  nlohmann::json r;
  r["method"] = key;
  r["label"] = label;
  r["order"] = section.order;
  r["trimmed"] = trimmed;
  r["U"] = trimmed ? h["U_trim"] : h["evaluated_at"]["U"];
  r["U_relative_to_eq19"] =
      trimmed ? h["U_trim_relative_to_eq19"] : h["evaluated_at"]["U_relative_to_eq19"];
  if (section.stability->has_symmetric) {
    pitchEntriesJson(r, section.stability->symmetric, false);
    r["eigenvalues_symmetric"] = h["eigenvalues_symmetric"];
    r["multipliers_symmetric"] = multipliers(h["eigenvalues_symmetric"], T);
  }
  r["eigenvalues"] = h["eigenvalues"];
  r["multipliers"] = multipliers(h["eigenvalues"], T);
  r["verdict"] = h["verdict"];
  r["seconds"] = seconds;
  return r;
}

std::string higherOrderKey(averaging::AveragingMethod method, int order) {
  return std::string(order == 2 ? "second_order" : "third_order") +
         (method == averaging::AveragingMethod::Exact ? "_exact" : "");
}

void addHigherOrder(ReportRun& r, const std::string& method_label, const std::string& key,
                    const HigherOrderSection& o, double seconds) {
  nlohmann::json& j = r.json();
  const nlohmann::json& h = o.json;
  const bool trimmed = h.value("trimmed", true);
  if (!trimmed)  // no lift: evaluated at the first-order point, the model's amplitude
    j["evaluated_at"][key] = h["evaluated_at"];
  else
    j["trim"][key] = higherOrderTrimJson(h);
  j["stability"][key] = h;
  r.timings[key] = seconds;
  r.magnus[key] = h["magnus_condition"];
  const std::string label =
      std::string(o.order == 2 ? "second" : "third") + " order, " + method_label;
  const nlohmann::json row = higherOrderComparisonRow(key, label, o, seconds, r.T);
  j["comparison"]["rows"].push_back(row);
  r.figures()["eigenvalues"].push_back(
      eigenvalueFigureRow(key, row["label"], row["eigenvalues"], row["multipliers"]));
}

// Orders 2 and 3 of one method together, from the first-order section's trim of that method.
void addHigherOrderSections(ReportRun& r, const MethodAnalysis& first_order,
                            averaging::AveragingMethod method) {
  const bool exact_method = method == averaging::AveragingMethod::Exact;
  const std::string method_label =
      exact_method ? "exact pullback of the branch fields" : "series (one-sided)";
  r.tell(higherOrderKey(method, 2) + " and " + higherOrderKey(method, 3) + " averaging (" +
         method_label + ")");
  try {
    const HigherOrderSections s =
        calcHigherOrderSections(r.model, r.o.model, method, r.o.at,
                                first_order.result.trimmed ? &first_order.result.trim : nullptr);
    for (const HigherOrderSection& o : s.orders) {
      const std::string key = higherOrderKey(method, o.order);
      if (o.stability)
        addHigherOrder(r, method_label, key, o, s.seconds);
      else
        r.notAvailable(key + " averaging", o.not_available);
    }
  } catch (const std::exception& e) {
    for (int order : {2, 3}) r.notAvailable(higherOrderKey(method, order) + " averaging", e.what());
  }
}

void addHigherOrderSections(ReportRun& r, const OperatingPointAnalysis& op) {
  addHigherOrderSections(r, op.get("series_one_sided"), averaging::AveragingMethod::Series);
  addHigherOrderSections(r, op.get("exact"), averaging::AveragingMethod::Exact);
}

// ---- periodic orbit and Floquet analysis ----
nlohmann::json periodicOrbitTrimJson(const nlohmann::json& fj, const ReportRun& r) {
  return {
      {"U_trim", fj["U"]},
      {"U_trim_relative_to_eq19",
       r.lift ? nlohmann::json(fj["U"].get<double>() / r.hover.U_trim_eq19 - 1) : nlohmann::json()},
      {"scaled_residual", fj["scaled_residual"]},
      {"trimmed", fj["trimmed"]},
      {"state", fj["state"]},
      {"x0", fj["x0"]},
      {"mean_flap", fj["mean_flap"]},
      {"flap_amplitude", fj["flap_amplitude"]}};
}

nlohmann::json floquetComparisonRow(const FloquetSection& f,
                                    const nlohmann::json& U_relative_to_eq19) {
  const nlohmann::json& fj = f.json;
  nlohmann::json r;
  r["method"] = "floquet";
  r["label"] = "Floquet (periodic orbit)";
  r["order"] = nullptr;
  r["trimmed"] = true;
  r["U"] = fj["U"];
  r["U_relative_to_eq19"] = U_relative_to_eq19;
  if (f.symmetric.has_symmetric) pitchEntriesJson(r, f.symmetric.symmetric, false);
  r["eigenvalues"] = fj["exponents"];
  r["multipliers"] = fj["multipliers"];
  r["verdict"] = fj["verdict"];
  r["seconds"] = f.seconds;
  return r;
}

void addFloquetSection(ReportRun& r) {
  nlohmann::json& j = r.json();
  r.tell("periodic orbit and Floquet analysis");
  try {
    const FloquetSection f = calcFloquetSection(r.model, r.o.model, r.o.jobs);
    const nlohmann::json& fj = f.json;
    j["floquet"] = fj;
    j["trim"]["periodic_orbit"] = periodicOrbitTrimJson(fj, r);
    r.timings["floquet"] = f.seconds;
    r.timings["viewer_motion"] = f.viewer_seconds;
    r.out.viewer = f.viewer;
    if (!f.viewer) r.notAvailable("3-D view", f.viewer_note);
    j["comparison"]["rows"].push_back(
        floquetComparisonRow(f, j["trim"]["periodic_orbit"]["U_trim_relative_to_eq19"]));
    r.figures()["eigenvalues"].push_back(eigenvalueFigureRow(
        "floquet", "Floquet exponents / multipliers", fj["exponents"], fj["multipliers"]));
  } catch (const std::exception& e) {
    r.notAvailable("periodic orbit and Floquet analysis", e.what());
  }
}

// ---- validity ----
nlohmann::json validityJson(const FlapModel& model, const MethodAnalysis& exact,
                            const nlohmann::json& magnus) {
  nlohmann::json validity;
  if (model.getNumWings() > 0) {
    validity["epsilon"] = exact.result.trim.epsilon;
    validity["epsilon_note"] =
        "flap excursion epsilon = U |b_phi| / omega^2 per wing (rad): the averaged state "
        "follows the full one stroboscopically only up to O(epsilon); it is not small for this "
        "model when it is of order 1";
  }
  validity["magnus_condition"] = magnus;
  validity["magnus_condition_note"] =
      "int_0^T ||S^-1 D_x F(x*, t) S||_2 dt (S the coordinate scales); the averaging series "
      "converges (Magnus) when it is below pi";
  return validity;
}

// ---- settings ----
nlohmann::json settingsJson(const ReportOptions& o, const ModelDescription& description,
                            const OperatingPointAnalysis& op) {
  const MethodAnalysis& exact = op.get("exact");
  nlohmann::json settings;
  settings["model"] = o.model;
  settings["quick"] = o.quick;
  settings["jobs"] = o.jobs;
  settings["operating_point_at"] = o.at;
  settings["operating_point"] = {
      {"state", exact.result.trim.state_names},
      {"positions_given", app::toJson(exact.result.trim.operating_point)}};
  const auto& xo = exact.result.trim.options.exact;
  settings["exact_quadrature"] = {{"gauss_legendre_nodes_per_piece", xo.nodes},
                                  {"max_bisection_depth", xo.max_depth},
                                  {"relative_tolerance", xo.relative_tolerance},
                                  {"absolute_tolerance", xo.absolute_tolerance}};
  settings["series_smoothing_n"] = op.get("series_smoothed").result.trim.options.smoothing;
  settings["series_smoothing_rule"] =
      "the paper's: h = (2/pi) atan(n phi-dot) reaches 0.99 within 1 % of "
      "[-sqrt(2g/k_L), sqrt(2g/k_L)]";
  settings["span_quadrature_nodes"] =
      description.wings.empty() ? 0 : description.wings[0].quadrature_nodes;
  settings["simulation_accuracy"] = o.accuracy;
  settings["simulation_integrator"] =
      "Runge-Kutta-Merson, error-controlled, event-located "
      "stroke reversals";
  settings["versions"] = versions();
  return settings;
}

// ---- nondimensional derivatives ----
void addNondimensionalSection(ReportRun& r, const MethodAnalysis& exact) {
  r.tell("nondimensional derivatives");
  const auto t0 = Clock::now();
  try {
    r.json()["nondimensional"] =
        nondimensionalJson(averaging::calcNondimensionalDerivatives(r.model, exact.result));
  } catch (const std::exception& e) {
    r.notAvailable("nondimensional", e.what());
  }
  r.timings["nondimensional"] = since(t0);
}

// ---- alpha_m sweeps ----
nlohmann::json alphaSweepJson(ReportRun& r, const std::string& name, const std::string& label,
                              const AlphaSweep& sweep) {
  nlohmann::json s = report::toJson(sweep);
  s["label"] = label;
  r.figures()["alpha_sweeps"].push_back(s);
  r.timings["alpha_m_sweep_" + name] = sweep.seconds;
  return s;
}

void addAlphaSweepSections(ReportRun& r, const OperatingPointAnalysis& op) {
  const ReportOptions& o = r.o;
  if (!o.sweeps) {
    r.notAvailable("alpha_m_sweep", "not requested (--no-sweeps)");
    return;
  }
  nlohmann::json sw;
  r.figures()["alpha_sweeps"] = nlohmann::json::array();
  const std::vector<std::pair<std::string, std::vector<double>>> sweeps = {
      {"series_one_sided", alphaGrid(o.sweep_from_deg, o.sweep_to_deg, o.series_step_deg)},
      {"exact", alphaGrid(o.exact_from_deg, o.sweep_to_deg, o.exact_step_deg)}};
  for (const auto& [name, grid] : sweeps) {
    r.tell("alpha_m sweep, " + name + " (" + std::to_string(grid.size()) + " points)");
    Progress p("report: alpha_m sweep " + name);
    const MethodAnalysis& m = op.get(name);
    averaging::AveragingSettings s = m.settings;
    const AlphaSweep sweep =
        calcAlphaSweep(r.description, s, name, grid, o.jobs, [&](int d, int n) { p.update(d, n); });
    p.finish();
    sw[name] = alphaSweepJson(r, name, m.label, sweep);
  }
  const std::vector<double> grid = alphaGrid(o.exact_from_deg, o.sweep_to_deg, o.exact_step_deg);
  r.tell("alpha_m sweep, floquet (" + std::to_string(grid.size()) + " points)");
  Progress p("report: alpha_m sweep floquet");
  const AlphaSweep sweep =
      calcFloquetAlphaSweep(r.description, grid, o.jobs, [&](int d, int n) { p.update(d, n); });
  p.finish();
  sw["floquet"] = alphaSweepJson(r, "floquet", "Floquet, A_floquet = (1/T) log Phi", sweep);
  sw["grid"] = {{"from_deg", o.sweep_from_deg},
                {"to_deg", o.sweep_to_deg},
                {"series_step_deg", o.series_step_deg},
                {"exact_from_deg", o.exact_from_deg},
                {"exact_step_deg", o.exact_step_deg}};
  r.json()["alpha_m_sweep"] = sw;
  r.settings["alpha_m_sweep"] = sw["grid"];
}

// ---- simulations at the exact first-order trim torque ----
void addSimulationSections(ReportRun& r, const MethodAnalysis& exact) {
  nlohmann::json& j = r.json();
  BuildOptions bo;
  bo.amplitude = exact.result.trim.U;
  const FlapModel model_at_trim = FlapModel::build(r.description, bo);
  r.tell("hover time history");
  const HoverHistory hh = calcHoverHistory(model_at_trim, r.o.hover_cycles, r.o.accuracy);
  j["simulation"]["hover"] = hh.json;
  j["simulation"]["hover"]["U_source"] = "first-order exact trim";
  r.figures()["hover"] = hh.series;
  r.timings["simulation_hover"] = hh.seconds;
  r.tell("perturbed hover, averaged against full");
  try {
    const PerturbedHover ph =
        calcPerturbedHover(model_at_trim, exact.result.trim, r.o.perturbation, r.o.perturbed_cycles,
                           r.o.perturbed_substeps, r.o.accuracy);
    j["simulation"]["perturbed"] = ph.json;
    r.figures()["perturbed"] = ph.series;
    r.timings["simulation_perturbed"] = ph.seconds;
    nlohmann::json& differences = r.validity["perturbed_hover_max_stroboscopic_difference"];
    differences = nlohmann::json::object();
    for (const auto& c : ph.json["coordinates"])
      differences[c["name"].get<std::string>()] = {{"value", c["max_stroboscopic_difference"]},
                                                   {"unit", c["unit"]}};
  } catch (const std::invalid_argument& e) {
    r.notAvailable("perturbed hover", e.what());
  }
}

}  // namespace

ReportData calcReport(const ReportOptions& o,
                      const std::function<void(const std::string&)>& progress) {
  const auto t_all = Clock::now();
  if (progress) progress("model");
  auto t0 = Clock::now();
  ModelDescription description = readModelFile(o.model);
  FlapModel model = FlapModel::build(description);
  const HoverFigures hover = calcHoverFigures(model);
  ReportRun r{o, progress, std::move(description), std::move(model), hover};
  r.json()["flapbody_report"] = 1;
  r.json()["not_available"] = nlohmann::json::array();
  addModelSection(r);
  r.timings["model"] = since(t0);

  r.tell("first-order averaging (exact, series one-sided, series smoothed)");
  const OperatingPointAnalysis op = calcOperatingPointAnalysis(r.model, o.at);
  addFirstOrderSections(r, op);
  const MethodAnalysis& exact = op.get("exact");
  addHigherOrderSections(r, op);
  addFloquetSection(r);
  r.validity = validityJson(r.model, exact, r.magnus);
  r.settings = settingsJson(o, r.description, op);
  addNondimensionalSection(r, exact);
  addAlphaSweepSections(r, op);
  addSimulationSections(r, exact);

  nlohmann::json& j = r.json();
  j["validity"] = r.validity;
  r.timings["total"] = since(t_all);
  moveTimings(j, "", r.timings);
  j["timings_seconds"] = r.timings;
  j["settings"] = r.settings;
  return std::move(r.out);
}

}  // namespace flapbody::app::report
