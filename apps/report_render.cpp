#include "apps/report_render.h"

#include <algorithm>
#include <cmath>

#include "apps/report_json.h"
#include "apps/report_render_sections.h"
#include "apps/report_render_text.h"
#include "apps/report_summary.h"

namespace flapbody::app::report {

const std::vector<std::string>& reportFigureNames() {
  static const std::vector<std::string> names = {"figure1_A63",         "figure2_A66",
                                                 "figure3_eigenvalues", "figure3_multipliers",
                                                 "hover_time_history",  "perturbed_hover"};
  return names;
}

Wording wordingOf(const ModelSummary& model) {
  Wording w;
  w.wings = !model.wings.empty();
  w.unit = model.input_unit;
  if (!w.wings) {
    w.per = "actuated joint";
    w.period = "forcing period";
  }
  return w;
}

namespace {

using namespace text;

// The headings of the higher-order sections, by key.
std::string higherOrderHeading(const std::string& key) {
  static const std::vector<std::pair<std::string, std::string>> headings = {
      {"second_order", "Second order, series (one-sided)"},
      {"third_order", "Third order, series (one-sided)"},
      {"second_order_exact", "Second order, exact pullback of the branch fields"},
      {"third_order_exact", "Third order, exact pullback of the branch fields"}};
  for (const auto& [k, label] : headings)
    if (k == key) return label;
  return key;
}

void modelSection(Document& d, const ModelSummary& m, const Wording& w) {
  d.heading(2, "Model");
  std::vector<std::vector<std::string>> rows = {{"name", m.name}, {"file", m.path}};
  if (!w.wings) {
    double mass = 0;
    for (const auto& l : m.links) mass += l.mass;
    rows.push_back({"total mass of the links [kg]", formatNumber(mass, 6)});
    rows.push_back({"forcing frequency f [Hz]", num(m.frequency)});
    rows.push_back({"actuated joints (input in " + w.unit + ")", join(m.actuated, " ")});
  } else {
    const HoverFigures h = m.hover.value_or(HoverFigures{});
    rows.insert(rows.end(), {{"vehicle mass m_v [kg]", num(m.m_v)},
                             {"wingbeat frequency f [Hz]", num(m.frequency)},
                             {"mean angle of attack alpha_m [deg]", num(h.alpha_m * 180 / M_PI)},
                             {"lift slope C_La [1/rad]", num(h.lift_slope)},
                             {"I_11, I_21, I_31 (all wings) [m^3, m^4, m^5]",
                              num(h.I_11) + ", " + num(h.I_21) + ", " + num(h.I_31)},
                             {"flapping inertia I_F [kg m^2] (model; lumped plate)",
                              num(h.I_F) + "; " + num(h.I_F_lumped)},
                             {"k_L [1/rad^2]", num(h.k_L)},
                             {"eq. 19 flap amplitude [deg]", num(h.flap_amplitude * 180 / M_PI)}});
  }
  rows.push_back({"state x = [q; u]", join(m.state, " ")});
  for (const auto& wg : m.wings)
    rows.push_back({"wing " + wg.name, "R = " + num(wg.length) + " m, S = " + num(wg.area) +
                                           " m^2, r2_hat = " + num(wg.r2_hat) +
                                           ", AR = " + num(wg.aspect_ratio, 4) + ", mass " +
                                           num(wg.mass) + " kg"});
  d.table({"quantity", "value"}, rows);
}

std::vector<std::string> firstOrderTrimRow(const MethodAnalysis& m) {
  const averaging::AveragedTrim& t = m.result.trim;
  std::string w = "-";
  for (size_t i = 0; i < t.state_names.size(); ++i)
    if (t.state_names[i] == "heave_dot") w = num(t.state[static_cast<int>(i)], 4);
  return {"first order, " + m.name,
          num(t.U),
          num(t.U_total),
          percent(t.relative_difference),
          num(t.trim.residual_norm, 3) + " (" + std::to_string(t.trim.iterations) + " it.)",
          w,
          joinNumbers(t.epsilon, 4)};
}

std::vector<std::string> evaluatedTrimRow(const MethodAnalysis& m) {
  const averaging::AveragedTrim& t = m.result.trim;
  return {"first order, " + m.name + " (not trimmed: evaluated at the exact trim U)",
          num(t.U),
          num(t.U_total),
          percent(t.relative_difference),
          num(t.trim.residual_norm, 3) +
              (t.equilibrium ? " (an equilibrium)" : " (not an equilibrium)"),
          "-",
          "-"};
}

std::vector<std::vector<std::string>> trimRows(const Report& r) {
  std::vector<std::vector<std::string>> rows;
  if (r.lift)
    rows.push_back({"eq. 19", num(r.hover_figures.U_trim_eq19),
                    num(r.hover_figures.U_trim_eq19_total), "0", "-", "-", "-"});
  for (const auto& m : r.first_order.methods)
    if (m.result.trimmed) rows.push_back(firstOrderTrimRow(m));
  for (const auto& m : r.first_order.methods)
    if (!m.result.trimmed) rows.push_back(evaluatedTrimRow(m));
  for (const auto& h : r.higher_order) {
    if (!h.stability.trimmed) continue;
    const averaging::AveragedTrim& t = h.stability.trim;
    rows.push_back({higherOrderHeading(h.key) + " (U from the " + h.stability.balance_row + " row)",
                    num(t.U), num(t.U_total), percent(t.relative_difference), "-", "-",
                    joinNumbers(t.epsilon, 4)});
  }
  if (r.floquet) {
    const periodic::HoverOrbit& o = r.floquet->orbit;
    rows.push_back({std::string("periodic orbit") + (o.trimmed ? " (zero net heave drift)" : ""),
                    num(o.U), "-",
                    percent(r.lift ? std::optional<double>(o.U / r.hover_figures.U_trim_eq19 - 1)
                                   : std::nullopt),
                    num(o.scaled_residual, 3) + " (periodicity)", "-", "-"});
  }
  return rows;
}

void trimSection(Document& d, const Report& r, const Wording& wd) {
  d.heading(2, "Trim");
  if (wd.wings)
    d.paragraph(
        "U is the input amplitude per actuated joint (per wing; the paper's U is the total over "
        "the wings). The first-order trims solve Lambda_1(x*; U) = 0 for U and the free "
        "velocities with the positions given; eq. 19 is the paper's closed form "
        "U = sqrt(2 g I_F^2 omega^2 / k_L).");
  else
    d.paragraph("U is the input amplitude per actuated joint [" + wd.unit +
                "]. Without lift U is not trimmed against the weight: it is the model's "
                "amplitude, and the first-order trim solves Lambda_1(x*; U) = 0 for the free "
                "velocities with the positions given.");
  d.table({"method", "U per " + wd.per + " [" + wd.unit + "]", "U total [" + wd.unit + "]",
           "vs eq. 19 [%]", "residual |Lambda|/scale", "mean heave rate [m/s]", "epsilon [rad]"},
          trimRows(r));
}

std::vector<std::string> symmetricNames(const averaging::SymmetricDecomposition& s) {
  return std::vector<std::string>(s.names.begin(), s.names.begin() + s.symmetric_count);
}

// A in the paper's symmetric coordinates, as a table.
void symmetricTable(Document& d, const averaging::SymmetricDecomposition& s) {
  const std::vector<std::string> names = symmetricNames(s);
  std::vector<std::string> header = {""};
  header.insert(header.end(), names.begin(), names.end());
  d.table(header, matrixRows(s.symmetric_block.value, names));
}

void firstOrderStability(Document& d, const MethodAnalysis& m) {
  const averaging::AveragedStability& a = m.result;
  d.heading(3, "First order, " + m.name);
  if (a.has_symmetric) symmetricTable(d, a.symmetric);
  std::vector<std::vector<std::string>> rows;
  for (const auto& mode : a.stability.modes)
    rows.push_back(
        {cplx(mode.eigenvalue, 6), num(mode.error, 2), mode.label, mode.neutral ? "neutral" : ""});
  d.table({"eigenvalue [1/s]", "error", "mode (dominant coordinates)", ""}, rows);
  double me = 0;
  const Eigen::MatrixXd& e = a.stability.jacobian.error;
  for (int i = 0; i < e.rows(); ++i)
    for (int k = 0; k < e.cols(); ++k) me = std::max(me, e(i, k));
  d.paragraph("Verdict: " + averaging::formatVerdict(a.stability) +
              ". Largest entry error of A: " + formatNumber(me, 3) + ".");
}

void stabilitySection(Document& d, const Report& r, const Wording& w) {
  d.heading(2, "Averaged Jacobians and eigenvalues");
  if (w.wings)
    d.paragraph(
        "A = D Lambda_1 at the trim, where the mirror is verified in the symmetric coordinates "
        "(z, phi, theta, w, phi-dot, theta-dot; z and w up, theta nose up; phi the mean flap "
        "angle of a wing pair). Row i, column k is dx_i-dot/dx_k; the paper's A_63 is row "
        "theta-dot, column theta. The full Jacobians in the model's coordinates, their "
        "entrywise errors, the eigenvectors and the per-term split are in report.json "
        "(stability.first_order.*).");
  else
    d.paragraph(
        "A = D Lambda_1 at the averaged equilibrium, in the model's coordinates (report.json "
        "has A, its entrywise errors, the eigenvectors and the per-term split under "
        "stability.first_order.*).");
  for (const auto& m : r.first_order.methods) firstOrderStability(d, m);
}

void higherOrderSection(Document& d, const HigherOrderResult& h, const Wording& w) {
  const averaging::HigherOrderStability& v = h.stability;
  d.heading(3, higherOrderHeading(h.key) + ", the paper's operating point");
  const bool balance = v.method == averaging::AveragingMethod::Exact && v.trimmed;
  const std::string source =
      v.trim.solved ? "U = " + num(v.trim.U) + " " + w.unit + " per " + w.per + " from the " +
                          (v.balance_row.empty() ? std::string("balance") : v.balance_row) +
                          " row (first order: " + num(v.first_order_trim.U) +
                          (balance ? "; order-1 balance of the same branch fields: " +
                                         num(v.first_order_balance_U)
                                   : std::string()) +
                          ")"
                    : "At the first-order equilibrium and its U = " + num(v.trim.U) + " " + w.unit +
                          " per " + w.per + " (not re-balanced: no lift)";
  const double magnus = v.analysis.magnus_condition;
  d.paragraph(source + ". Magnus condition int ||A(t)|| dt = " + num(magnus, 4) +
              (magnus < M_PI ? " < pi (the series converges)."
                             : " >= pi: the averaging series is "
                               "not known to converge here."));
  if (v.has_symmetric) symmetricTable(d, v.symmetric);
  std::vector<std::vector<std::string>> rows;
  for (int k = 0; k < v.order; ++k)
    rows.push_back({"up to order " + std::to_string(k + 1),
                    v.has_symmetric
                        ? eigenList(v.symmetric_by_order[k].symmetric_stability.eigenvalues)
                        : eigenList(v.stability_by_order[k].eigenvalues),
                    averaging::toString(v.stability_by_order[k].verdict)});
  d.table({"A of", w.wings ? "eigenvalues (symmetric where verified) [1/s]" : "eigenvalues [1/s]",
           "verdict"},
          rows);
}

void floquetSection(Document& d, const FloquetSection& fs, const Wording& w) {
  const periodic::HoverOrbit& o = fs.orbit;
  const periodic::HoverFloquet& f = fs.floquet;
  const auto& a = f.analysis;
  d.heading(2, "Periodic orbit and Floquet analysis");
  d.paragraph(
      "The hover periodic orbit of the time-periodic system (stroke reversals "
      "included): U = " +
      num(o.U) + " " + w.unit + " per " + w.per + ", periodicity residual " +
      num(o.scaled_residual, 3) + " (scaled), T = " + num(o.period) +
      " s. Monodromy by differences of fixed-step RK4 periods (" + std::to_string(f.steps) +
      " steps per period; integration error of Phi from the step study " +
      num(f.integration_error, 3) + "). Verdict: " + periodic::toString(a.verdict) +
      " (leading |mu| = " + num(a.leading_modulus, 6) + " +- " + num(a.leading_error, 2) + ").");
  std::vector<std::vector<std::string>> rows;
  for (const auto& m : a.multipliers)
    rows.push_back({cplx(m.mu, 6), formatNumber(std::hypot(m.mu.real(), m.mu.imag()), 6),
                    num(m.error, 2), cplx(m.exponent, 6)});
  d.table({"multiplier mu", "|mu|", "error", "exponent ln(mu)/T [1/s]"}, rows);
  std::vector<std::string> items;
  for (const auto& n : a.neutral)
    items.push_back("neutral: " + n.name + ", |mu - 1| = " + num(n.multiplier_error, 2));
  for (const auto& n : f.rejected_neutral)
    items.push_back("not neutral on this orbit: " + n.name +
                    " (scaled |(Phi - I) v| = " + num(n.scaled_residual, 3) + ")");
  if (!items.empty()) d.list(items);
  const FloquetSymmetric& s = fs.symmetric;
  if (s.jacobian.logarithm.exists && s.has_symmetric) {
    const std::vector<std::string> names = symmetricNames(s.symmetric);
    std::vector<std::string> header = {"A_floquet"};
    header.insert(header.end(), names.begin(), names.end());
    d.paragraph(
        "A_floquet = (1/T) log Phi at t = 0 in the symmetric coordinates (the limit of "
        "the complete averaging series in stroboscopic coordinates, when it converges):");
    d.table(header, matrixRows(s.symmetric.symmetric_block.value, names));
  } else if (!s.jacobian.logarithm.exists) {
    d.paragraph("A_floquet: no real logarithm: " + s.jacobian.logarithm.reason + ".");
  }
}

std::vector<std::string> comparisonCells(const ComparisonRow& r) {
  const bool sym = r.multipliers_symmetric.has_value();
  const Eigen::VectorXcd& mu = sym ? *r.multipliers_symmetric : r.multipliers;
  std::string mus;
  for (int i = 0; i < mu.size(); ++i) mus += (mus.empty() ? "" : "; ") + cplx(mu[i], 4);
  return {r.label + (r.trimmed ? "" : " (evaluated at this U, not trimmed)"),
          num(r.U),
          r.pitch ? pm(r.pitch->A63.value, r.pitch->A63.error) : "-",
          r.pitch ? pm(r.pitch->A66.value, r.pitch->A66.error) : "-",
          eigenList(sym ? *r.eigenvalues_symmetric : r.eigenvalues),
          mus,
          r.verdict};
}

void comparisonSection(Document& d, const Report& r, const Wording& w) {
  d.heading(2, "Comparison of the methods");
  d.paragraph(std::string(w.wings ? "Pitch stiffness A_63 and damping A_66 (paper's symmetric "
                                    "coordinates, with error estimates), the symmetric "
                                    "eigenvalues, and the"
                                  : "The eigenvalues and the") +
              " multipliers mu = exp(lambda T) they imply over one " + w.period + " (T = " +
              num(r.period) + " s), the quantity a Floquet analysis would compare with.");
  std::vector<std::vector<std::string>> rows;
  for (const auto& row : r.comparison) rows.push_back(comparisonCells(row));
  d.paragraph(
      "Floquet rows: A_63, A_66 of A_floquet = (1/T) log Phi; exponents and "
      "multipliers of the full state (the averaged rows: the symmetric subsystem).");
  d.table({"method", "U [" + w.unit + "]", "A_63 [1/s^2]", "A_66 [1/s]",
           "eigenvalues / exponents [1/s]", "multipliers", "verdict"},
          rows);
}

void introduction(Document& d, const Report& r, const Wording& w, const std::string& warning) {
  if (w.wings)
    d.paragraph(
        "Trim and stability of hover after Hassan & Taha, Multi-Body Formulation of "
        "Flapping Wing Dynamics, Part II. Every number on this page is in report.json.");
  else
    d.paragraph(
        "Averaged equilibrium and stability of a periodically forced mechanism by "
        "geometric-control averaging (Hassan & Taha, Part II), against its periodic orbit "
        "and Floquet multipliers. Every number on this page is in report.json.");
  if (!warning.empty()) d.paragraph("Warning: " + warning);
  if (!r.not_available.empty()) {
    std::vector<std::string> items;
    for (const auto& n : r.not_available) items.push_back(n.section + ": " + n.reason);
    d.paragraph("Not in this report:");
    d.list(items);
  }
}

// Each setting as report.json writes it (its JSON text is the setting's value).
void settingsSection(Document& d, const Report& r) {
  d.heading(2, "Settings");
  const nlohmann::json s = settingsJson(r);
  std::vector<std::vector<std::string>> rows;
  for (const auto& [k, v] : s.items()) {
    if (k == "versions") continue;
    rows.push_back({k, v.is_string() ? v.get<std::string>() : v.dump()});
  }
  for (const auto& [k, v] : s["versions"].items())
    rows.push_back({"version of " + k, v.get<std::string>()});
  d.table({"setting", "value"}, rows);
  d.heading(2, "Timings");
  std::vector<std::vector<std::string>> t;
  for (const auto& [k, v] : r.timings) t.push_back({k, num(v, 3)});
  d.table({"section", "wall time [s]"}, t);
}

}  // namespace

Document buildReportDocument(const Report& r, const std::vector<std::string>& drawn,
                             const std::string& figure_warning) {
  Document d("flapbody report: " + r.model.name);
  FigureSlot w(d, drawn, figure_warning);
  const Wording wording = wordingOf(r.model);
  introduction(d, r, wording, figure_warning);
  summarySection(d, r, drawn);
  modelSection(d, r.model, wording);
  trimSection(d, r, wording);
  stabilitySection(d, r, wording);
  for (const auto& h : r.higher_order) higherOrderSection(d, h, wording);
  if (r.floquet) floquetSection(d, *r.floquet, wording);
  comparisonSection(d, r, wording);
  if (!r.viewer_files)  // else it stands beside the 3-D view at the top
    w.figure("figure3_eigenvalues",
             "Figure 3: eigenvalues of the averaged systems on the s-plane (the smoothed series "
             "lies far to the left: see the multiplier plane).");
  w.figure("figure3_multipliers",
           "Figure 3 in the multiplier plane: exp(lambda T) of each averaged system, with the "
           "unit circle.");
  if (r.nondimensional) nondimensionalSection(d, *r.nondimensional);
  if (r.sweeps) sweepSection(d, r, w);
  simulationSection(d, r, w, wording);
  settingsSection(d, r);
  return d;
}

}  // namespace flapbody::app::report
