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
  if (st.contains("A_symmetric")) {
    r["A63"] = st["A_symmetric"][5][2];
    r["A63_error"] = st["A_symmetric_error"][5][2];
    r["A66"] = st["A_symmetric"][5][5];
    r["A66_error"] = st["A_symmetric_error"][5][5];
    r["A62"] = st["A_symmetric"][5][1];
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

}  // namespace

ReportData calcReport(const ReportOptions& o,
                      const std::function<void(const std::string&)>& progress) {
  const auto t_all = Clock::now();
  auto tell = [&](const std::string& what) {
    if (progress) progress(what);
  };
  ReportData out;
  nlohmann::json& j = out.json;
  nlohmann::json& fig = out.figure_data;
  nlohmann::json timings;
  j["flapbody_report"] = 1;
  j["not_available"] = nlohmann::json::array();

  // ---- model ----
  tell("model");
  auto t0 = Clock::now();
  const ModelDescription description = readModelFile(o.model);
  const FlapModel model = FlapModel::build(description);
  const HoverFigures h = calcHoverFigures(model);
  if (!description.stroke || model.getActuated().empty())
    throw std::invalid_argument(o.model +
                                ": the report analyses a periodically forced model: it needs a "
                                "<flapbody:stroke> with actuated joints");
  // Without lift the weight is not trimmed by U: U is the model's amplitude (or --U), and the
  // sections that compare with the lift law (eq. 19) say why they are absent.
  const bool lift = h.available && h.k_L > 0;
  j["model"] = calcModelSummary(model, o.model);
  const double T = 1.0 / description.stroke->frequency;
  fig["model_name"] = description.name;
  fig["period_s"] = T;
  timings["model"] = since(t0);

  // ---- first-order averaging at the operating point: trim and stability per method ----
  tell("first-order averaging (exact, series one-sided, series smoothed)");
  t0 = Clock::now();
  const OperatingPointAnalysis op = calcOperatingPointAnalysis(model, o.at);
  nlohmann::json trim, stab, cmp = nlohmann::json::array();
  if (lift)
    trim["eq19"] = {{"U_trim", h.U_trim_eq19},
                    {"U_trim_total", h.U_trim_eq19_total},
                    {"k_L", h.k_L},
                    {"flap_rate_amplitude", h.flap_rate_amplitude},
                    {"flap_amplitude_deg", h.flap_amplitude * 180 / M_PI}};
  else
    j["not_available"].push_back(
        {{"section", "eq. 19 trim"},
         {"reason", std::string(model.getNumWings() == 0 ? "the model has no lift"
                                                         : "the wings have no lift (k_L = 0)") +
                        ": the lift law does not apply; U is the model's amplitude (or --U) "
                        "and only the mean velocities are solved"}});
  for (const auto& m : op.methods) {
    const nlohmann::json st = stabilityJson(m.result, o.model, 1);
    nlohmann::json t = trimJson(m.result.trim);
    t["model"] = o.model;
    t["trimmed"] = m.result.trimmed;
    // Only solved equilibria sit under "trim"; a point evaluated at a given U has its own key.
    (m.result.trimmed ? trim["first_order"] : j["evaluated_at"]["first_order"])[m.name] = t;
    stab["first_order"][m.name] = st;
    cmp.push_back(comparisonRow(m, st, T));
    timings["first_order_" + m.name] = m.seconds;
  }
  j["trim"] = trim;
  j["stability"] = stab;
  j["comparison"] = {{"period", T},
                     {"rows", cmp},
                     {"multipliers_note",
                      "mu = exp(lambda T); where it overflows the double range (Re lambda T > "
                      "709, the smoothed series) report.json has null"}};
  fig["eigenvalues"] = nlohmann::json::array();
  for (const auto& r : cmp)
    fig["eigenvalues"].push_back({{"method", r["method"]},
                                  {"label", r["label"]},
                                  {"eigenvalues", r["eigenvalues"]},
                                  {"multipliers", r["multipliers"]}});
  const MethodAnalysis& exact = op.get("exact");

  // ---- second- and third-order averaging (series one-sided, exact; the paper's point) ----
  nlohmann::json magnus = nlohmann::json::object();
  for (const auto method : {averaging::AveragingMethod::Series, averaging::AveragingMethod::Exact})
    for (int order : {2, 3}) {
      const bool exact_method = method == averaging::AveragingMethod::Exact;
      const std::string key =
          std::string(order == 2 ? "second_order" : "third_order") + (exact_method ? "_exact" : "");
      const std::string method_label =
          exact_method ? "exact pullback of the branch fields" : "series (one-sided)";
      tell(key + " averaging (" + method_label + ")");
      try {
        double sec = 0;
        const nlohmann::json h = calcHigherOrderSection(model, o.model, order, method, o.at, &sec);
        const bool trimmed = h.value("trimmed", true);
        if (!trimmed)  // no lift: evaluated at the first-order point, the model's amplitude
          j["evaluated_at"][key] = h["evaluated_at"];
        else
          j["trim"][key] = {{"U_trim", h["U_trim"]},
                            {"U_trim_total", h["U_trim_total"]},
                            {"U_trim_first_order", h["U_trim_first_order"]},
                            {"U_trim_relative_to_first_order", h["U_trim_relative_to_first_order"]},
                            {"U_trim_relative_to_eq19", h["U_trim_relative_to_eq19"]},
                            {"balance_row", h.value("balance_row", "")},
                            {"residual", h["residual"]},
                            {"epsilon", h["epsilon"]}};
        if (trimmed && h.contains("U_first_order_balance")) {
          j["trim"][key]["U_first_order_balance"] = h["U_first_order_balance"];
          j["trim"][key]["U_trim_relative_to_first_order_balance"] =
              h["U_trim_relative_to_first_order_balance"];
        }
        j["stability"][key] = h;
        timings[key] = sec;
        magnus[key] = h["magnus_condition"];
        nlohmann::json r;
        r["method"] = key;
        r["label"] = std::string(order == 2 ? "second" : "third") + " order, " + method_label;
        r["order"] = order;
        r["trimmed"] = trimmed;
        r["U"] = trimmed ? h["U_trim"] : h["evaluated_at"]["U"];
        r["U_relative_to_eq19"] =
            trimmed ? h["U_trim_relative_to_eq19"] : h["evaluated_at"]["U_relative_to_eq19"];
        if (h.contains("A_symmetric")) {
          r["A63"] = h["A_symmetric"][5][2];
          r["A63_error"] = h["A_symmetric_error"][5][2];
          r["A66"] = h["A_symmetric"][5][5];
          r["A66_error"] = h["A_symmetric_error"][5][5];
          r["eigenvalues_symmetric"] = h["eigenvalues_symmetric"];
          r["multipliers_symmetric"] = multipliers(h["eigenvalues_symmetric"], T);
        }
        r["eigenvalues"] = h["eigenvalues"];
        r["multipliers"] = multipliers(h["eigenvalues"], T);
        r["verdict"] = h["verdict"];
        r["seconds"] = sec;
        j["comparison"]["rows"].push_back(r);
        fig["eigenvalues"].push_back({{"method", key},
                                      {"label", r["label"]},
                                      {"eigenvalues", r["eigenvalues"]},
                                      {"multipliers", r["multipliers"]}});
      } catch (const std::exception& e) {
        j["not_available"].push_back({{"section", key + " averaging"}, {"reason", e.what()}});
      }
    }

  // ---- periodic orbit and Floquet analysis ----
  tell("periodic orbit and Floquet analysis");
  try {
    const FloquetSection f = calcFloquetSection(model, o.model, o.jobs);
    const nlohmann::json& fj = f.json;
    j["floquet"] = fj;
    j["trim"]["periodic_orbit"] = {
        {"U_trim", fj["U"]},
        {"U_trim_relative_to_eq19",
         lift ? nlohmann::json(fj["U"].get<double>() / h.U_trim_eq19 - 1) : nlohmann::json()},
        {"scaled_residual", fj["scaled_residual"]},
        {"trimmed", fj["trimmed"]},
        {"state", fj["state"]},
        {"x0", fj["x0"]},
        {"mean_flap", fj["mean_flap"]},
        {"flap_amplitude", fj["flap_amplitude"]}};
    timings["floquet"] = f.seconds;
    timings["viewer_motion"] = f.viewer_seconds;
    out.viewer = f.viewer;
    if (!f.viewer)
      j["not_available"].push_back({{"section", "3-D view"}, {"reason", f.viewer_note}});
    nlohmann::json r;
    r["method"] = "floquet";
    r["label"] = "Floquet (periodic orbit)";
    r["order"] = nullptr;
    r["trimmed"] = true;
    r["U"] = fj["U"];
    r["U_relative_to_eq19"] = j["trim"]["periodic_orbit"]["U_trim_relative_to_eq19"];
    if (fj.contains("A_floquet_symmetric")) {
      r["A63"] = fj["A_floquet_symmetric"][5][2];
      r["A63_error"] = fj["A_floquet_symmetric_error"][5][2];
      r["A66"] = fj["A_floquet_symmetric"][5][5];
      r["A66_error"] = fj["A_floquet_symmetric_error"][5][5];
    }
    r["eigenvalues"] = fj["exponents"];
    r["multipliers"] = fj["multipliers"];
    r["verdict"] = fj["verdict"];
    r["seconds"] = f.seconds;
    j["comparison"]["rows"].push_back(r);
    fig["eigenvalues"].push_back({{"method", "floquet"},
                                  {"label", "Floquet exponents / multipliers"},
                                  {"eigenvalues", fj["exponents"]},
                                  {"multipliers", fj["multipliers"]}});
  } catch (const std::exception& e) {
    j["not_available"].push_back(
        {{"section", "periodic orbit and Floquet analysis"}, {"reason", e.what()}});
  }

  // ---- validity ----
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

  // ---- settings ----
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

  // ---- nondimensional derivatives ----
  tell("nondimensional derivatives");
  t0 = Clock::now();
  try {
    j["nondimensional"] = calcNondimensionalDerivatives(model, exact.result);
  } catch (const std::exception& e) {
    j["not_available"].push_back({{"section", "nondimensional"}, {"reason", e.what()}});
  }
  timings["nondimensional"] = since(t0);

  // ---- alpha_m sweeps ----
  if (o.sweeps) {
    nlohmann::json sw;
    fig["alpha_sweeps"] = nlohmann::json::array();
    const std::vector<std::pair<std::string, std::vector<double>>> sweeps = {
        {"series_one_sided", alphaGrid(o.sweep_from_deg, o.sweep_to_deg, o.series_step_deg)},
        {"exact", alphaGrid(o.exact_from_deg, o.sweep_to_deg, o.exact_step_deg)}};
    for (const auto& [name, grid] : sweeps) {
      tell("alpha_m sweep, " + name + " (" + std::to_string(grid.size()) + " points)");
      Progress p("report: alpha_m sweep " + name);
      const MethodAnalysis& m = op.get(name);
      averaging::AveragingSettings s = m.settings;
      const AlphaSweep r =
          calcAlphaSweep(description, s, name, grid, o.jobs, [&](int d, int n) { p.update(d, n); });
      p.finish();
      sw[name] = report::toJson(r);
      sw[name]["label"] = m.label;
      fig["alpha_sweeps"].push_back(sw[name]);
      timings["alpha_m_sweep_" + name] = r.seconds;
    }
    {
      const std::vector<double> grid =
          alphaGrid(o.exact_from_deg, o.sweep_to_deg, o.exact_step_deg);
      tell("alpha_m sweep, floquet (" + std::to_string(grid.size()) + " points)");
      Progress p("report: alpha_m sweep floquet");
      const AlphaSweep r =
          calcFloquetAlphaSweep(description, grid, o.jobs, [&](int d, int n) { p.update(d, n); });
      p.finish();
      sw["floquet"] = report::toJson(r);
      sw["floquet"]["label"] = "Floquet, A_floquet = (1/T) log Phi";
      fig["alpha_sweeps"].push_back(sw["floquet"]);
      timings["alpha_m_sweep_floquet"] = r.seconds;
    }
    sw["grid"] = {{"from_deg", o.sweep_from_deg},
                  {"to_deg", o.sweep_to_deg},
                  {"series_step_deg", o.series_step_deg},
                  {"exact_from_deg", o.exact_from_deg},
                  {"exact_step_deg", o.exact_step_deg}};
    j["alpha_m_sweep"] = sw;
    settings["alpha_m_sweep"] = sw["grid"];
  } else {
    j["not_available"].push_back(
        {{"section", "alpha_m_sweep"}, {"reason", "not requested (--no-sweeps)"}});
  }

  // ---- simulations at the exact first-order trim torque ----
  BuildOptions bo;
  bo.amplitude = exact.result.trim.U;
  const FlapModel model_at_trim = FlapModel::build(description, bo);
  tell("hover time history");
  const HoverHistory hh = calcHoverHistory(model_at_trim, o.hover_cycles, o.accuracy);
  j["simulation"]["hover"] = hh.json;
  j["simulation"]["hover"]["U_source"] = "first-order exact trim";
  fig["hover"] = hh.series;
  timings["simulation_hover"] = hh.seconds;
  tell("perturbed hover, averaged against full");
  try {
    const PerturbedHover ph =
        calcPerturbedHover(model_at_trim, exact.result.trim, o.perturbation, o.perturbed_cycles,
                           o.perturbed_substeps, o.accuracy);
    j["simulation"]["perturbed"] = ph.json;
    fig["perturbed"] = ph.series;
    timings["simulation_perturbed"] = ph.seconds;
    validity["perturbed_hover_max_stroboscopic_difference"] = nlohmann::json::object();
    for (const auto& c : ph.json["coordinates"])
      validity["perturbed_hover_max_stroboscopic_difference"][c["name"].get<std::string>()] = {
          {"value", c["max_stroboscopic_difference"]}, {"unit", c["unit"]}};
  } catch (const std::invalid_argument& e) {
    j["not_available"].push_back({{"section", "perturbed hover"}, {"reason", e.what()}});
  }
  j["validity"] = validity;

  timings["total"] = since(t_all);
  moveTimings(j, "", timings);
  j["timings_seconds"] = timings;
  j["settings"] = settings;
  return out;
}

}  // namespace flapbody::app::report
