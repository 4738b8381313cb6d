#include "apps/report_run.h"

#include <chrono>
#include <cmath>
#include <complex>

#include "apps/app_common.h"
#include "apps/averaging_options.h"
#include "apps/report_comparison.h"
#include "apps/report_higher_order.h"
#include "apps/report_nondimensional.h"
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

/// What the sections share while the report is computed: the model and the report they fill.
struct ReportRun {
  const std::function<void(const std::string&)>& progress;
  ModelDescription description;
  FlapModel model;
  Report out;

  const ReportOptions& o() const { return out.options; }
  void tell(const std::string& what) const {
    if (progress) progress(what);
  }
  void notAvailable(const std::string& section, const std::string& reason) {
    out.not_available.push_back({section, reason});
  }
  void addRow(const ComparisonRow& row, const std::string& figure_label) {
    out.comparison.push_back(row);
    out.eigenvalue_figure.push_back({row.method, figure_label, row.eigenvalues, row.multipliers});
  }
};

// ---- model ----
void addModelSection(ReportRun& r) {
  Report& out = r.out;
  if (!r.description.stroke || r.model.getActuated().empty())
    throw std::invalid_argument(r.o().model +
                                ": the report analyses a periodically forced model: it needs a "
                                "<flapbody:stroke> with actuated joints");
  // Without lift the weight is not trimmed by U: U is the model's amplitude (or --U), and the
  // sections that compare with the lift law (eq. 19) say why they are absent.
  out.lift = out.hover_figures.available && out.hover_figures.k_L > 0;
  out.model = calcModelSummary(r.model, r.o().model);
  out.period = 1.0 / r.description.stroke->frequency;
  out.span_quadrature_nodes =
      r.description.wings.empty() ? 0 : r.description.wings[0].quadrature_nodes;
}

// ---- first-order averaging at the operating point: trim and stability per method ----
void addFirstOrderSections(ReportRun& r) {
  if (!r.out.lift)
    r.notAvailable("eq. 19 trim",
                   std::string(r.model.getNumWings() == 0 ? "the model has no lift"
                                                          : "the wings have no lift (k_L = 0)") +
                       ": the lift law does not apply; U is the model's amplitude (or --U) "
                       "and only the mean velocities are solved");
  for (const auto& m : r.out.first_order.methods) {
    const ComparisonRow row = firstOrderComparisonRow(m, r.out.period);
    r.addRow(row, row.label);
    r.out.timings["first_order_" + m.name] = m.seconds;
  }
}

// ---- second- and third-order averaging (series one-sided, exact; the paper's point) ----
std::string higherOrderKey(averaging::AveragingMethod method, int order) {
  return std::string(order == 2 ? "second_order" : "third_order") +
         (method == averaging::AveragingMethod::Exact ? "_exact" : "");
}

void addHigherOrder(ReportRun& r, const std::string& method_label, const std::string& key,
                    const HigherOrderSection& o, double seconds) {
  HigherOrderResult h;
  h.key = key;
  h.label = std::string(o.order == 2 ? "second" : "third") + " order, " + method_label;
  h.stability = *o.stability;
  h.seconds = seconds;
  r.out.timings[key] = seconds;
  r.out.validity.magnus_condition[key] = h.stability.analysis.magnus_condition;
  const ComparisonRow row = higherOrderComparisonRow(h, r.out.period);
  r.addRow(row, row.label);
  r.out.higher_order.push_back(std::move(h));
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
    const HigherOrderSections s = calcHigherOrderSections(
        r.model, method, r.o().at, first_order.result.trimmed ? &first_order.result.trim : nullptr);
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

// ---- periodic orbit and Floquet analysis ----
void addFloquetSection(ReportRun& r) {
  r.tell("periodic orbit and Floquet analysis");
  try {
    FloquetSection f = calcFloquetSection(r.model, r.o().model, r.o().jobs);
    r.out.timings["floquet"] = f.seconds;
    r.out.timings["viewer_motion"] = f.viewer_seconds;
    r.out.viewer = f.viewer;
    if (!f.viewer) r.notAvailable("3-D view", f.viewer_note);
    const std::optional<double> U_eq19 =
        r.out.lift ? std::optional<double>(r.out.hover_figures.U_trim_eq19) : std::nullopt;
    r.addRow(floquetComparisonRow(f, U_eq19), "Floquet exponents / multipliers");
    r.out.floquet = std::move(f);
  } catch (const std::exception& e) {
    r.notAvailable("periodic orbit and Floquet analysis", e.what());
  }
}

// ---- nondimensional derivatives ----
void addNondimensionalSection(ReportRun& r, const MethodAnalysis& exact) {
  r.tell("nondimensional derivatives");
  const auto t0 = Clock::now();
  try {
    r.out.nondimensional = averaging::calcNondimensionalDerivatives(r.model, exact.result);
  } catch (const std::exception& e) {
    r.notAvailable("nondimensional", e.what());
  }
  r.out.timings["nondimensional"] = since(t0);
}

// ---- alpha_m sweeps ----
AlphaSweep runSweep(ReportRun& r, const std::string& name, const std::vector<double>& grid,
                    const std::function<AlphaSweep(const std::function<void(int, int)>&)>& calc) {
  r.tell("alpha_m sweep, " + name + " (" + std::to_string(grid.size()) + " points)");
  Progress p("report: alpha_m sweep " + name);
  AlphaSweep sweep = calc([&](int d, int n) { p.update(d, n); });
  p.finish();
  r.out.timings["alpha_m_sweep_" + name] = sweep.seconds;
  return sweep;
}

void addAlphaSweepSections(ReportRun& r) {
  const ReportOptions& o = r.o();
  if (!o.sweeps) {
    r.notAvailable("alpha_m_sweep", "not requested (--no-sweeps)");
    return;
  }
  AlphaSweeps sw;
  const std::vector<std::pair<std::string, std::vector<double>>> sweeps = {
      {"series_one_sided", alphaGrid(o.sweep_from_deg, o.sweep_to_deg, o.series_step_deg)},
      {"exact", alphaGrid(o.exact_from_deg, o.sweep_to_deg, o.exact_step_deg)}};
  for (const auto& [name, grid] : sweeps) {
    const MethodAnalysis& m = r.out.first_order.get(name);
    AlphaSweeps::Labelled& out = name == "exact" ? sw.exact : sw.series_one_sided;
    out.label = m.label;
    out.sweep = runSweep(r, name, grid, [&](const std::function<void(int, int)>& progress) {
      return calcAlphaSweep(r.description, m.settings, name, grid, o.jobs, progress);
    });
  }
  const std::vector<double> grid = alphaGrid(o.exact_from_deg, o.sweep_to_deg, o.exact_step_deg);
  sw.floquet.label = "Floquet, A_floquet = (1/T) log Phi";
  sw.floquet.sweep = runSweep(r, "floquet", grid, [&](const std::function<void(int, int)>& p) {
    return calcFloquetAlphaSweep(r.description, grid, o.jobs, p);
  });
  r.out.sweeps = std::move(sw);
}

// ---- simulations at the exact first-order trim torque ----
void addSimulationSections(ReportRun& r, const MethodAnalysis& exact) {
  BuildOptions bo;
  bo.amplitude = exact.result.trim.U;
  const FlapModel model_at_trim = FlapModel::build(r.description, bo);
  r.tell("hover time history");
  r.out.hover = calcHoverHistory(model_at_trim, r.o().hover_cycles, r.o().accuracy);
  r.out.timings["simulation_hover"] = r.out.hover.seconds;
  r.tell("perturbed hover, averaged against full");
  try {
    r.out.perturbed =
        calcPerturbedHover(model_at_trim, exact.result.trim, r.o().perturbation,
                           r.o().perturbed_cycles, r.o().perturbed_substeps, r.o().accuracy);
    r.out.timings["simulation_perturbed"] = r.out.perturbed->seconds;
    auto& differences = r.out.validity.perturbed_differences.emplace();
    for (const auto& c : r.out.perturbed->coordinates)
      differences[c.name] = {c.max_stroboscopic_difference, c.unit};
  } catch (const std::invalid_argument& e) {
    r.notAvailable("perturbed hover", e.what());
  }
}

}  // namespace

Report calcReport(const ReportOptions& o, const std::function<void(const std::string&)>& progress) {
  const auto t_all = Clock::now();
  if (progress) progress("model");
  auto t0 = Clock::now();
  ModelDescription description = readModelFile(o.model);
  FlapModel model = FlapModel::build(description);
  ReportRun r{progress, std::move(description), std::move(model), {}};
  r.out.options = o;
  r.out.hover_figures = calcHoverFigures(r.model);
  addModelSection(r);
  r.out.timings["model"] = since(t0);

  r.tell("first-order averaging (exact, series one-sided, series smoothed)");
  r.out.first_order = calcOperatingPointAnalysis(r.model, o.at);
  addFirstOrderSections(r);
  const MethodAnalysis& exact = r.out.first_order.get("exact");
  addHigherOrderSections(r, r.out.first_order.get("series_one_sided"),
                         averaging::AveragingMethod::Series);
  addHigherOrderSections(r, exact, averaging::AveragingMethod::Exact);
  addFloquetSection(r);
  if (r.model.getNumWings() > 0) r.out.validity.epsilon = exact.result.trim.epsilon;
  addNondimensionalSection(r, exact);
  addAlphaSweepSections(r);
  addSimulationSections(r, exact);
  r.out.timings["total"] = since(t_all);
  return std::move(r.out);
}

}  // namespace flapbody::app::report
