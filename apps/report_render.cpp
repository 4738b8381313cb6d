#include "apps/report_render.h"

#include <algorithm>
#include <cmath>

#include "apps/report_json.h"
#include "apps/report_summary.h"

namespace flapbody::app::report {

const std::vector<std::string>& reportFigureNames() {
  static const std::vector<std::string> names = {"figure1_A63",         "figure2_A66",
                                                 "figure3_eigenvalues", "figure3_multipliers",
                                                 "hover_time_history",  "perturbed_hover"};
  return names;
}

namespace {

// The higher-order sections of report.json: key and label.
const std::vector<std::pair<std::string, std::string>> kHigherOrderSections = {
    {"second_order", "Second order, series (one-sided)"},
    {"third_order", "Third order, series (one-sided)"},
    {"second_order_exact", "Second order, exact pullback of the branch fields"},
    {"third_order_exact", "Third order, exact pullback of the branch fields"}};

using nlohmann::json;

std::string num(const json& v, int digits = 6) {
  if (v.is_number()) return formatNumber(v.get<double>(), digits);
  if (v.is_null()) return "-";
  return v.dump();
}

/// A relative difference (a fraction) in percent; "-" where there is nothing to compare with.
std::string percent(const json& v) {
  return v.is_number() ? formatNumber(v.get<double>() * 100, 4) : "-";
}

/// What the report calls one period and the input: wingbeats and "per wing" only with wings.
struct Wording {
  bool wings = true;
  std::string unit = "N m";  ///< of the input U: N m (a hinge) or N (a slider)
  std::string per = "wing";  ///< U is per ...
  std::string period = "wingbeat";
};

Wording wordingOf(const json& model) {
  Wording w;
  w.wings = model.contains("wings") && !model["wings"].empty();
  w.unit = model.value("input_unit", std::string("N m"));
  if (!w.wings) {
    w.per = "actuated joint";
    w.period = "forcing period";
  }
  return w;
}

std::string cplx(const json& v, int digits = 5) {
  return formatComplex(v[0].get<double>(), v[1].get<double>(), digits);
}

std::string pm(const json& v, const json& e, int digits = 5) {
  return num(v, digits) + " +- " + num(e, 2);
}

std::string eigenList(const json& ev, int digits = 4) {
  std::string s;
  for (const auto& e : ev) s += (s.empty() ? "" : "; ") + cplx(e, digits);
  return s;
}

std::vector<std::vector<std::string>> matrixRows(const json& m, const std::vector<std::string>& n,
                                                 int digits = 5) {
  std::vector<std::vector<std::string>> rows;
  for (size_t i = 0; i < m.size(); ++i) {
    std::vector<std::string> r = {n.at(i)};
    for (const auto& v : m[i]) r.push_back(num(v, digits));
    rows.push_back(r);
  }
  return rows;
}

class Writer {
 public:
  Writer(Document& d, const std::vector<std::string>& drawn, const std::string& warning)
      : d_(d), drawn_(drawn), warning_(warning) {}
  void figure(const std::string& name, const std::string& caption) {
    if (std::find(drawn_.begin(), drawn_.end(), name) != drawn_.end())
      d_.figure(name, caption);
    else
      d_.paragraph("[Figure " + name + " not drawn" +
                   (warning_.empty() ? std::string(": the figure script did not produce it")
                                     : ": " + warning_) +
                   "] " + caption);
  }

 private:
  Document& d_;
  const std::vector<std::string>& drawn_;
  const std::string& warning_;
};

void modelSection(Document& d, const json& m, const Wording& w) {
  d.heading(2, "Model");
  std::vector<std::vector<std::string>> rows = {{"name", m["name"].get<std::string>()},
                                                {"file", m["model"].get<std::string>()}};
  if (!w.wings) {
    std::string actuated;
    for (const auto& a : m["actuated"])
      actuated += (actuated.empty() ? "" : " ") + a.get<std::string>();
    double mass = 0;
    for (const auto& l : m["links"]) mass += l["mass"].get<double>();
    rows.push_back({"total mass of the links [kg]", formatNumber(mass, 6)});
    rows.push_back({"forcing frequency f [Hz]", num(m.value("frequency", json()))});
    rows.push_back({"actuated joints (input in " + w.unit + ")", actuated});
  } else {
    rows.insert(rows.end(), {{"vehicle mass m_v [kg]", num(m["m_v"])},
                             {"wingbeat frequency f [Hz]", num(m["frequency"])},
                             {"mean angle of attack alpha_m [deg]", num(m["alpha_m_deg"])},
                             {"lift slope C_La [1/rad]", num(m["C_La"])},
                             {"I_11, I_21, I_31 (all wings) [m^3, m^4, m^5]",
                              num(m["I_11"]) + ", " + num(m["I_21"]) + ", " + num(m["I_31"])},
                             {"flapping inertia I_F [kg m^2] (model; lumped plate)",
                              num(m["I_F"]) + "; " + num(m["I_F_lumped"])},
                             {"k_L [1/rad^2]", num(m["k_L"])},
                             {"eq. 19 flap amplitude [deg]", num(m["flap_amplitude_deg"])}});
  }
  std::string state;
  for (const auto& s : m["state"]) state += (state.empty() ? "" : " ") + s.get<std::string>();
  rows.push_back({"state x = [q; u]", state});
  for (const auto& wj : m["wings"])
    rows.push_back({"wing " + wj["name"].get<std::string>(),
                    "R = " + num(wj["length"]) + " m, S = " + num(wj["area"]) + " m^2, r2_hat = " +
                        num(wj["r2_hat"]) + ", AR = " + num(wj["aspect_ratio"], 4) + ", mass " +
                        num(wj["mass"]) + " kg"});
  d.table({"quantity", "value"}, rows);
}

void trimSection(Document& d, const json& t, const json& evaluated, const Wording& wd) {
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
  std::vector<std::vector<std::string>> rows;
  if (t.contains("eq19"))
    rows.push_back(
        {"eq. 19", num(t["eq19"]["U_trim"]), num(t["eq19"]["U_trim_total"]), "0", "-", "-", "-"});
  for (const auto& [name, v] : t["first_order"].items()) {
    std::string eps;
    for (const auto& e : v["epsilon"]) eps += (eps.empty() ? "" : ", ") + num(e, 4);
    std::string w = "-";
    const auto& st = v["state"];
    for (size_t i = 0; i < st.size(); ++i)
      if (st[i] == "heave_dot") w = num(v["operating_point"][i], 4);
    rows.push_back({"first order, " + name, num(v["U_trim"]), num(v["U_trim_total"]),
                    percent(v["U_trim_relative_to_eq19"]),
                    num(v["residual_norm_scaled"], 3) + " (" +
                        std::to_string(v["iterations"].get<int>()) + " it.)",
                    w, eps});
  }
  if (evaluated.contains("first_order"))
    for (const auto& [name, v] : evaluated["first_order"].items()) {
      const json& e = v["evaluated_at"];
      rows.push_back(
          {"first order, " + name + " (not trimmed: evaluated at the exact trim U)", num(e["U"]),
           num(e["U_total"]), percent(e["U_relative_to_eq19"]),
           num(e["residual_norm_scaled"], 3) +
               (e["equilibrium"].get<bool>() ? " (an equilibrium)" : " (not an equilibrium)"),
           "-", "-"});
    }
  for (const auto& [key, label] : kHigherOrderSections) {
    if (!t.contains(key)) continue;
    const json& v = t[key];
    std::string eps;
    for (const auto& e : v["epsilon"]) eps += (eps.empty() ? "" : ", ") + num(e, 4);
    rows.push_back({label + " (U from the " + v["balance_row"].get<std::string>() + " row)",
                    num(v["U_trim"]), num(v["U_trim_total"]), percent(v["U_trim_relative_to_eq19"]),
                    "-", "-", eps});
  }
  if (t.contains("periodic_orbit")) {
    const json& v = t["periodic_orbit"];
    rows.push_back({std::string("periodic orbit") +
                        (v.value("trimmed", false) ? " (zero net heave drift)" : ""),
                    num(v["U_trim"]), "-", percent(v["U_trim_relative_to_eq19"]),
                    num(v["scaled_residual"], 3) + " (periodicity)", "-", "-"});
  }
  d.table({"method", "U per " + wd.per + " [" + wd.unit + "]", "U total [" + wd.unit + "]",
           "vs eq. 19 [%]", "residual |Lambda|/scale", "mean heave rate [m/s]", "epsilon [rad]"},
          rows);
}

// A in the paper's symmetric coordinates, as a table (when the section has it).
void symmetricTable(Document& d, const json& v) {
  if (!v.contains("A_symmetric")) return;
  std::vector<std::string> names;
  for (const auto& n : v["symmetric_names"]) names.push_back(n.get<std::string>());
  std::vector<std::string> header = {""};
  header.insert(header.end(), names.begin(), names.end());
  d.table(header, matrixRows(v["A_symmetric"], names));
}

void stabilitySection(Document& d, const json& s, const Wording& w) {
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
  for (const auto& [name, v] : s["first_order"].items()) {
    d.heading(3, "First order, " + name);
    symmetricTable(d, v);
    std::vector<std::vector<std::string>> rows;
    for (const auto& m : v["modes"])
      rows.push_back({cplx(m["eigenvalue"], 6), num(m["error"], 2), m["label"].get<std::string>(),
                      m["neutral"].get<bool>() ? "neutral" : ""});
    d.table({"eigenvalue [1/s]", "error", "mode (dominant coordinates)", ""}, rows);
    std::string max_err = "-";
    double me = 0;
    for (const auto& r : v["A_error"])
      for (const auto& e : r) me = std::max(me, e.get<double>());
    max_err = formatNumber(me, 3);
    d.paragraph("Verdict: " + v.value("verdict_text", v["verdict"].get<std::string>()) +
                ". Largest entry error of A: " + max_err + ".");
  }
}

void higherOrderSection(Document& d, const json& s, const Wording& w) {
  for (const auto& [key, label] : kHigherOrderSections) {
    if (!s.contains(key)) continue;
    const json& v = s[key];
    d.heading(3, label + ", the paper's operating point");
    const std::string balance =
        v.contains("U_first_order_balance")
            ? "; order-1 balance of the same branch fields: " + num(v["U_first_order_balance"])
            : "";
    const std::string source =
        v.contains("U_trim")
            ? "U = " + num(v["U_trim"]) + " " + w.unit + " per " + w.per + " from the " +
                  v.value("balance_row", std::string("balance")) +
                  " row (first order: " + num(v["U_trim_first_order"]) + balance + ")"
            : "At the first-order equilibrium and its U = " +
                  num(v.value("evaluated_at", json::object()).value("U", json())) + " " + w.unit +
                  " per " + w.per + " (not re-balanced: no lift)";
    d.paragraph(source + ". Magnus condition int ||A(t)|| dt = " + num(v["magnus_condition"], 4) +
                (v["magnus_condition"].get<double>() < M_PI ? " < pi (the series converges)."
                                                            : " >= pi: the averaging series is "
                                                              "not known to converge here."));
    symmetricTable(d, v);
    std::vector<std::vector<std::string>> rows;
    for (const auto& b : v["by_order"])
      rows.push_back({"up to order " + std::to_string(b["order"].get<int>()),
                      b.contains("eigenvalues_symmetric") ? eigenList(b["eigenvalues_symmetric"])
                                                          : eigenList(b["eigenvalues"]),
                      b["verdict"].get<std::string>()});
    d.table({"A of", w.wings ? "eigenvalues (symmetric where verified) [1/s]" : "eigenvalues [1/s]",
             "verdict"},
            rows);
  }
}

void floquetSection(Document& d, const json& f, const Wording& w) {
  d.heading(2, "Periodic orbit and Floquet analysis");
  d.paragraph(
      "The hover periodic orbit of the time-periodic system (stroke reversals "
      "included): U = " +
      num(f["U"]) + " " + w.unit + " per " + w.per + ", periodicity residual " +
      num(f["scaled_residual"], 3) + " (scaled), T = " + num(f["period"]) +
      " s. Monodromy by differences of fixed-step RK4 periods (" +
      std::to_string(f["steps_per_period"].get<int>()) +
      " steps per period; integration error of Phi from the step study " +
      num(f["integration_error"], 3) + "). Verdict: " + f["verdict"].get<std::string>() +
      " (leading |mu| = " + num(f["leading_modulus"], 6) + " +- " + num(f["leading_error"], 2) +
      ").");
  std::vector<std::vector<std::string>> rows;
  for (size_t i = 0; i < f["multipliers"].size(); ++i) {
    const double re = f["multipliers"][i][0], im = f["multipliers"][i][1];
    rows.push_back({cplx(f["multipliers"][i], 6), formatNumber(std::hypot(re, im), 6),
                    num(f["multiplier_errors"][i], 2), cplx(f["exponents"][i], 6)});
  }
  d.table({"multiplier mu", "|mu|", "error", "exponent ln(mu)/T [1/s]"}, rows);
  std::vector<std::string> items;
  for (const auto& n : f["neutral"])
    items.push_back("neutral: " + n["name"].get<std::string>() +
                    ", |mu - 1| = " + num(n["multiplier_error"], 2));
  for (const auto& n : f["rejected_neutral"])
    items.push_back("not neutral on this orbit: " + n["name"].get<std::string>() +
                    " (scaled |(Phi - I) v| = " + num(n["scaled_residual"], 3) + ")");
  if (!items.empty()) d.list(items);
  if (f.contains("A_floquet_symmetric") && f.contains("symmetric_names")) {
    std::vector<std::string> names;
    for (const auto& n : f["symmetric_names"]) names.push_back(n.get<std::string>());
    std::vector<std::string> header = {"A_floquet"};
    header.insert(header.end(), names.begin(), names.end());
    d.paragraph(
        "A_floquet = (1/T) log Phi at t = 0 in the symmetric coordinates (the limit of "
        "the complete averaging series in stroboscopic coordinates, when it converges):");
    d.table(header, matrixRows(f["A_floquet_symmetric"], names));
  } else if (f.contains("A_floquet_note")) {
    d.paragraph("A_floquet: " + f["A_floquet_note"].get<std::string>() + ".");
  }
}

void comparisonSection(Document& d, const json& c, const Wording& w) {
  d.heading(2, "Comparison of the methods");
  d.paragraph(std::string(w.wings ? "Pitch stiffness A_63 and damping A_66 (paper's symmetric "
                                    "coordinates, with error estimates), the symmetric "
                                    "eigenvalues, and the"
                                  : "The eigenvalues and the") +
              " multipliers mu = exp(lambda T) they imply over one " + w.period + " (T = " +
              num(c["period"]) + " s), the quantity a Floquet analysis would compare with.");
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : c["rows"]) {
    const bool sym = r.contains("multipliers_symmetric");
    std::string mus;
    for (const auto& m : sym ? r["multipliers_symmetric"] : r["multipliers"])
      mus += (mus.empty() ? "" : "; ") + cplx(m, 4);
    rows.push_back({r["label"].get<std::string>() +
                        (r.value("trimmed", true) ? "" : " (evaluated at this U, not trimmed)"),
                    num(r["U"]), r.contains("A63") ? pm(r["A63"], r["A63_error"]) : "-",
                    r.contains("A66") ? pm(r["A66"], r["A66_error"]) : "-",
                    eigenList(sym ? r["eigenvalues_symmetric"] : r["eigenvalues"]), mus,
                    r["verdict"].get<std::string>()});
  }
  d.paragraph(
      "Floquet rows: A_63, A_66 of A_floquet = (1/T) log Phi; exponents and "
      "multipliers of the full state (the averaged rows: the symmetric subsystem).");
  d.table({"method", "U [" + w.unit + "]", "A_63 [1/s^2]", "A_66 [1/s]",
           "eigenvalues / exponents [1/s]", "multipliers", "verdict"},
          rows);
}

void nondimensionalSection(Document& d, const json& n) {
  d.heading(2, "Nondimensional stability derivatives");
  d.paragraph("Normalization: " + n["normalization"].get<std::string>() + ". Phi = " +
              num(n["Phi_deg"], 5) + " deg (" + n["Phi_source"].get<std::string>() + ").");
  d.table({"reference", "value"},
          {{"U_ref = 2 Phi f r_2 [m/s]", num(n["U_ref"])},
           {"c (mean chord) [m]", num(n["c"])},
           {"t_ref = c / U_ref [s]", num(n["t_ref"])},
           {"S_t (both wings) [m^2]", num(n["S_t"])},
           {"r_2 [m]", num(n["r_2"])},
           {"rho [kg/m^3]", num(n["rho"])},
           {"m+ = m_v / (0.5 rho U_ref S_t t_ref)", num(n["m_plus"])},
           {"I_y [kg m^2]; I_y+", num(n["I_y"]) + "; " + num(n["I_y_plus"])}});
  std::vector<std::vector<std::string>> rows;
  for (const auto& v : n["derivatives"])
    rows.push_back({v["symbol"].get<std::string>(), v["with_respect_to"].get<std::string>(),
                    pm(v["dimensional"], v["dimensional_error"]),
                    pm(v["nondimensional"], v["nondimensional_error"])});
  d.table({"derivative", "with respect to", "dimensional (SI)", "nondimensional"}, rows);
  d.paragraph(n["derivatives_note"].get<std::string>() + ".");
  std::vector<std::string> names;
  for (const auto& s : n["symmetric_names"]) names.push_back(s.get<std::string>());
  std::vector<std::string> header = {"A+"};
  header.insert(header.end(), names.begin(), names.end());
  d.table(header, matrixRows(n["A_plus"], names));
  d.paragraph("Nondimensional eigenvalues lambda+ = lambda t_ref: " +
              eigenList(n["eigenvalues_plus"], 5) + ".");
}

void sweepSection(Document& d, const json& s, Writer& w) {
  d.heading(2, "Pitch stiffness and damping against alpha_m (the paper's Figures 1 and 2)");
  const json& g = s["grid"];
  d.paragraph("U re-trimmed at every alpha_m. First-order series (one-sided) every " +
              num(g["series_step_deg"]) + " deg from " + num(g["from_deg"]) + " to " +
              num(g["to_deg"]) + " deg; exact pullback every " + num(g["exact_step_deg"]) +
              " deg from " + num(g["exact_from_deg"]) + " deg.");
  w.figure("figure1_A63", "Figure 1: pitch stiffness A_63 [1/s^2] against alpha_m.");
  w.figure("figure2_A66", "Figure 2: pitch damping A_66 [1/s] against alpha_m.");
  std::vector<std::vector<std::string>> rows;
  for (const auto& p : s["exact"]["points"]) {
    if (!p["ok"].get<bool>()) {
      rows.push_back(
          {num(p["alpha_m_deg"]), "no result: " + p["error"].get<std::string>(), "", "", ""});
      continue;
    }
    rows.push_back({num(p["alpha_m_deg"]), num(p["U_trim"], 5), pm(p["A63"], p["A63_error"]),
                    pm(p["A66"], p["A66_error"]), p["verdict"].get<std::string>()});
  }
  d.paragraph("Exact pullback points:");
  d.table({"alpha_m [deg]", "U [N m]", "A_63 [1/s^2]", "A_66 [1/s]", "verdict"}, rows);
  if (s.contains("floquet")) {
    std::vector<std::vector<std::string>> fr;
    for (const auto& p : s["floquet"]["points"]) {
      if (!p["ok"].get<bool>()) {
        fr.push_back({num(p["alpha_m_deg"]),
                      "no orbit / no A_floquet: " + p["error"].get<std::string>(), "", "", ""});
        continue;
      }
      fr.push_back({num(p["alpha_m_deg"]), num(p["U_trim"], 5), pm(p["A63"], p["A63_error"]),
                    pm(p["A66"], p["A66_error"]), p["verdict"].get<std::string>()});
    }
    d.paragraph("Floquet points (A_floquet in the symmetric coordinates, U of the orbit):");
    d.table({"alpha_m [deg]", "U [N m]", "A_63 [1/s^2]", "A_66 [1/s]", "verdict"}, fr);
  }
  std::vector<std::string> failed;
  for (const auto& p : s["series_one_sided"]["points"])
    if (!p["ok"].get<bool>())
      failed.push_back(num(p["alpha_m_deg"]) + " deg: " + p["error"].get<std::string>());
  if (!failed.empty()) {
    d.paragraph("Series points without a result (gaps in the curve):");
    d.list(failed);
  }
}

void simulationSection(Document& d, const json& sim, const json& validity, Writer& w,
                       const Wording& wd) {
  d.heading(2, wd.wings ? "Simulated hover" : "Simulation");
  const json& h = sim["hover"];
  d.paragraph("The free model at the first-order exact trim input U = " + num(h["U"]) + " " +
              wd.unit + " per " + wd.per +
              (wd.wings ? ", started on the symmetric periodic flap, " : ", ") + num(h["cycles"]) +
              " " + wd.period + "s (accuracy " + num(h["accuracy"]) + ").");
  w.figure("hover_time_history",
           wd.wings ? "Time history of the simulated hover: flap angle phi and wing pitch eta of "
                      "the first wing, body pitch theta, heave z and the vertical aerodynamic "
                      "force."
                    : "Time history of the simulation: the coordinates found by role.");
  std::vector<std::vector<std::string>> rows;
  for (const auto& c : h["per_cycle"]) {
    const std::string cycle = std::to_string(c["cycle"].get<int>() + 1);
    const std::string climb = num(c["climb"].get<double>() * 1e3, 4);
    if (wd.wings)
      rows.push_back({cycle, num(c["lift_to_weight"], 5),
                      num(c.value("flap_amplitude_deg", json()), 5),
                      num(c.value("flap_mean_deg", json()), 4), climb});
    else
      rows.push_back({cycle, climb});
  }
  if (wd.wings)
    d.table({"cycle", "lift / weight", "flap amplitude [deg]", "flap mean [deg]", "climb [mm]"},
            rows);
  else
    d.table({"period", "rise of the vertical coordinate [mm]"}, rows);
  if (sim.contains("perturbed")) {
    const json& p = sim["perturbed"];
    d.heading(3, std::string(wd.wings ? "Perturbed hover" : "Perturbed equilibrium") +
                     ": averaged against full, stroboscopically");
    d.paragraph("Perturbation " + p["perturbation"].dump() +
                " from the exact first-order trim; the averaged system is integrated with RK4 (" +
                std::to_string(p["rk4_steps_per_period"].get<int>()) + " steps per " + wd.period +
                "), the full simulation starts " +
                (wd.wings ? "on the symmetric flap" : "from the same state") +
                "; both are compared at t = nT.");
    w.figure("perturbed_hover",
             "Perturbed hover: the full trajectory (line), its values at t = nT (dots) and "
             "the averaged trajectory at t = nT (squares).");
    for (const auto& c : p["coordinates"]) {
      std::vector<std::vector<std::string>> r;
      for (size_t n = 0; n < c["full_at_nT"].size(); ++n)
        r.push_back({std::to_string(n), num(c["full_at_nT"][n], 5), num(c["averaged_at_nT"][n], 5),
                     n == 0 ? "" : num(c["cycle_mean_rate_full"][n - 1], 5),
                     n == 0 ? "" : num(c["cycle_mean_rate_averaged"][n - 1], 5)});
      const std::string u = c["unit"].get<std::string>();
      d.table(
          {"n (t = nT)", c["name"].get<std::string>() + " full [" + u + "]", "averaged [" + u + "]",
           "cycle-mean rate full [" + u + "/s]", "averaged [" + u + "/s]"},
          r);
    }
  }
  d.heading(2, "Validity of the averaging");
  std::string eps;
  for (const auto& e : validity.value("epsilon", json::array()))
    eps += (eps.empty() ? "" : ", ") + num(e, 4);
  if (wd.wings)
    d.paragraph("epsilon = " + eps + " rad. " + validity["epsilon_note"].get<std::string>() + ".");
  if (validity.contains("perturbed_hover_max_stroboscopic_difference")) {
    std::vector<std::vector<std::string>> r;
    for (const auto& [name, v] : validity["perturbed_hover_max_stroboscopic_difference"].items())
      r.push_back({name, num(v["value"], 4) + " " + v["unit"].get<std::string>()});
    d.paragraph(
        std::string(
            "Largest stroboscopic difference between the averaged and the full perturbed ") +
        (wd.wings ? "hover:" : "motion:"));
    d.table({"coordinate", "max |full - averaged| at t = nT"}, r);
  }
}

}  // namespace

Document buildReportDocument(const Report& typed, const std::vector<std::string>& drawn,
                             const std::string& figure_warning) {
  const json report = reportJson(typed).report;
  const json& m = report["model"];
  Document d("flapbody report: " + m["name"].get<std::string>());
  Writer w(d, drawn, figure_warning);
  if (wordingOf(m).wings)
    d.paragraph(
        "Trim and stability of hover after Hassan & Taha, Multi-Body Formulation of "
        "Flapping Wing Dynamics, Part II. Every number on this page is in report.json.");
  else
    d.paragraph(
        "Averaged equilibrium and stability of a periodically forced mechanism by "
        "geometric-control averaging (Hassan & Taha, Part II), against its periodic orbit "
        "and Floquet multipliers. Every number on this page is in report.json.");
  if (!figure_warning.empty()) d.paragraph("Warning: " + figure_warning);
  if (!report["not_available"].empty()) {
    std::vector<std::string> items;
    for (const auto& n : report["not_available"])
      items.push_back(n["section"].get<std::string>() + ": " + n["reason"].get<std::string>());
    d.paragraph("Not in this report:");
    d.list(items);
  }
  const Wording wording = wordingOf(m);
  summarySection(d, report, drawn);
  modelSection(d, m, wording);
  trimSection(d, report["trim"], report.value("evaluated_at", json::object()), wording);
  stabilitySection(d, report["stability"], wording);
  higherOrderSection(d, report["stability"], wording);
  if (report.contains("floquet")) floquetSection(d, report["floquet"], wording);
  comparisonSection(d, report["comparison"], wording);
  if (!report.contains("viewer"))  // else it stands beside the 3-D view at the top
    w.figure("figure3_eigenvalues",
             "Figure 3: eigenvalues of the averaged systems on the s-plane (the smoothed series "
             "lies far to the left: see the multiplier plane).");
  w.figure("figure3_multipliers",
           "Figure 3 in the multiplier plane: exp(lambda T) of each averaged system, with the "
           "unit circle.");
  if (report.contains("nondimensional")) nondimensionalSection(d, report["nondimensional"]);
  if (report.contains("alpha_m_sweep")) sweepSection(d, report["alpha_m_sweep"], w);
  simulationSection(d, report["simulation"], report["validity"], w, wording);

  d.heading(2, "Settings");
  const json& s = report["settings"];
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
  for (const auto& [k, v] : report["timings_seconds"].items()) t.push_back({k, num(v, 3)});
  d.table({"section", "wall time [s]"}, t);
  return d;
}

}  // namespace flapbody::app::report
