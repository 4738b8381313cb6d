// The report text's sections on the sweeps, the simulations and the nondimensional derivatives
// (apps/report_render_sections.h).
#include <algorithm>
#include <cmath>

#include "apps/report_nondimensional.h"
#include "apps/report_render_sections.h"
#include "apps/report_render_text.h"

namespace flapbody::app::report {

using namespace text;

void FigureSlot::figure(const std::string& name, const std::string& caption) {
  if (std::find(drawn_.begin(), drawn_.end(), name) != drawn_.end())
    d_.figure(name, caption);
  else
    d_.paragraph("[Figure " + name + " not drawn" +
                 (warning_.empty() ? std::string(": the figure script did not produce it")
                                   : ": " + warning_) +
                 "] " + caption);
}

void nondimensionalSection(Document& d, const averaging::NondimensionalDerivatives& n) {
  // JSON writes a value that is not finite as null, which the page showed as "-".
  const auto value = [](double v, int digits = 6) {
    return std::isfinite(v) ? num(v, digits) : std::string("-");
  };
  const auto valuePm = [&](double v, double e) { return value(v, 5) + " +- " + value(e, 2); };
  const averaging::NondimensionalReference& r = n.reference;
  d.heading(2, "Nondimensional stability derivatives");
  d.paragraph(std::string("Normalization: ") + kNondimensionalNormalization + ". Phi = " +
              value(r.Phi * 180 / M_PI, 5) + " deg (" + kNondimensionalPhiSource + ").");
  d.table({"reference", "value"},
          {{"U_ref = 2 Phi f r_2 [m/s]", value(r.U_ref)},
           {"c (mean chord) [m]", value(r.c)},
           {"t_ref = c / U_ref [s]", value(r.t_ref)},
           {"S_t (both wings) [m^2]", value(r.S_t)},
           {"r_2 [m]", value(r.r2)},
           {"rho [kg/m^3]", value(r.rho)},
           {"m+ = m_v / (0.5 rho U_ref S_t t_ref)", value(r.m_plus)},
           {"I_y [kg m^2]; I_y+", value(r.I_y) + "; " + value(r.I_y_plus)}});
  std::vector<std::vector<std::string>> rows;
  for (const auto& v : n.derivatives)
    rows.push_back({v.symbol, v.with_respect_to, valuePm(v.dimensional, v.dimensional_error),
                    valuePm(v.nondimensional, v.nondimensional_error)});
  d.table({"derivative", "with respect to", "dimensional (SI)", "nondimensional"}, rows);
  d.paragraph(std::string(kNondimensionalDerivativesNote) + ".");
  std::vector<std::string> header = {"A+"};
  header.insert(header.end(), n.names.begin(), n.names.end());
  std::vector<std::vector<std::string>> a_plus;
  for (int i = 0; i < n.A_plus.value.rows(); ++i) {
    std::vector<std::string> row = {n.names.at(static_cast<size_t>(i))};
    for (int k = 0; k < n.A_plus.value.cols(); ++k) row.push_back(value(n.A_plus.value(i, k), 5));
    a_plus.push_back(row);
  }
  d.table(header, a_plus);
  std::string ev;
  for (const auto& e : n.eigenvalues_plus)
    ev += (ev.empty() ? "" : "; ") + formatComplex(e.real(), e.imag(), 5);
  d.paragraph("Nondimensional eigenvalues lambda+ = lambda t_ref: " + ev + ".");
}

namespace {

std::vector<std::vector<std::string>> pointRows(const AlphaSweep& s, const std::string& failed) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& p : s.points) {
    if (!p.ok) {
      rows.push_back({num(p.alpha_m_deg), failed + p.error, "", "", ""});
      continue;
    }
    rows.push_back({num(p.alpha_m_deg), num(p.U, 5), pm(p.A63, p.A63_error), pm(p.A66, p.A66_error),
                    p.verdict});
  }
  return rows;
}

}  // namespace

void sweepSection(Document& d, const Report& r, FigureSlot& w) {
  const ReportOptions& g = r.options;
  const AlphaSweeps& s = *r.sweeps;
  d.heading(2, "Pitch stiffness and damping against alpha_m (the paper's Figures 1 and 2)");
  d.paragraph("U re-trimmed at every alpha_m. First-order series (one-sided) every " +
              num(g.series_step_deg) + " deg from " + num(g.sweep_from_deg) + " to " +
              num(g.sweep_to_deg) + " deg; exact pullback every " + num(g.exact_step_deg) +
              " deg from " + num(g.exact_from_deg) + " deg.");
  w.figure("figure1_A63", "Figure 1: pitch stiffness A_63 [1/s^2] against alpha_m.");
  w.figure("figure2_A66", "Figure 2: pitch damping A_66 [1/s] against alpha_m.");
  const std::vector<std::string> header = {"alpha_m [deg]", "U [N m]", "A_63 [1/s^2]", "A_66 [1/s]",
                                           "verdict"};
  d.paragraph("Exact pullback points:");
  d.table(header, pointRows(s.exact.sweep, "no result: "));
  d.paragraph("Floquet points (A_floquet in the symmetric coordinates, U of the orbit):");
  d.table(header, pointRows(s.floquet.sweep, "no orbit / no A_floquet: "));
  std::vector<std::string> failed;
  for (const auto& p : s.series_one_sided.sweep.points)
    if (!p.ok) failed.push_back(num(p.alpha_m_deg) + " deg: " + p.error);
  if (!failed.empty()) {
    d.paragraph("Series points without a result (gaps in the curve):");
    d.list(failed);
  }
}

namespace {

void hoverSection(Document& d, const HoverHistory& h, FigureSlot& w, const Wording& wd) {
  d.heading(2, wd.wings ? "Simulated hover" : "Simulation");
  d.paragraph("The free model at the first-order exact trim input U = " + num(h.U) + " " + wd.unit +
              " per " + wd.per + (wd.wings ? ", started on the symmetric periodic flap, " : ", ") +
              num(h.cycles) + " " + wd.period + "s (accuracy " + num(h.accuracy) + ").");
  w.figure("hover_time_history",
           wd.wings ? "Time history of the simulated hover: flap angle phi and wing pitch eta of "
                      "the first wing, body pitch theta, heave z and the vertical aerodynamic "
                      "force."
                    : "Time history of the simulation: the coordinates found by role.");
  std::vector<std::vector<std::string>> rows;
  for (const auto& c : h.per_cycle) {
    const std::string cycle = std::to_string(c.cycle + 1);
    const std::string climb = num(c.climb * 1e3, 4);
    if (wd.wings)
      rows.push_back({cycle, num(c.lift_to_weight, 5), num(c.flap_amplitude_deg, 5),
                      num(c.flap_mean_deg, 4), climb});
    else
      rows.push_back({cycle, climb});
  }
  if (wd.wings)
    d.table({"cycle", "lift / weight", "flap amplitude [deg]", "flap mean [deg]", "climb [mm]"},
            rows);
  else
    d.table({"period", "rise of the vertical coordinate [mm]"}, rows);
}

void perturbedSection(Document& d, const PerturbedHover& p, FigureSlot& w, const Wording& wd) {
  d.heading(3, std::string(wd.wings ? "Perturbed hover" : "Perturbed equilibrium") +
                   ": averaged against full, stroboscopically");
  d.paragraph("Perturbation " + nlohmann::json(p.perturbation).dump() +
              " from the exact first-order trim; the averaged system is integrated with RK4 (" +
              std::to_string(p.substeps) + " steps per " + wd.period +
              "), the full simulation starts " +
              (wd.wings ? "on the symmetric flap" : "from the same state") +
              "; both are compared at t = nT.");
  w.figure("perturbed_hover",
           "Perturbed hover: the full trajectory (line), its values at t = nT (dots) and "
           "the averaged trajectory at t = nT (squares).");
  for (const auto& c : p.coordinates) {
    std::vector<std::vector<std::string>> r;
    for (size_t n = 0; n < c.full_at_nT.size(); ++n)
      r.push_back({std::to_string(n), num(c.full_at_nT[n], 5), num(c.averaged_at_nT[n], 5),
                   n == 0 ? "" : num(c.cycle_mean_rate_full[n - 1], 5),
                   n == 0 ? "" : num(c.cycle_mean_rate_averaged[n - 1], 5)});
    const std::string& u = c.unit;
    d.table({"n (t = nT)", c.name + " full [" + u + "]", "averaged [" + u + "]",
             "cycle-mean rate full [" + u + "/s]", "averaged [" + u + "/s]"},
            r);
  }
}

void validitySection(Document& d, const Validity& v, const Wording& wd) {
  d.heading(2, "Validity of the averaging");
  if (wd.wings)
    d.paragraph("epsilon = " + joinNumbers(v.epsilon.value_or(std::vector<double>{}), 4) +
                " rad. " + kEpsilonNote + ".");
  if (v.perturbed_differences) {
    std::vector<std::vector<std::string>> r;
    for (const auto& [name, s] : *v.perturbed_differences)
      r.push_back({name, num(s.value, 4) + " " + s.unit});
    d.paragraph(
        std::string(
            "Largest stroboscopic difference between the averaged and the full perturbed ") +
        (wd.wings ? "hover:" : "motion:"));
    d.table({"coordinate", "max |full - averaged| at t = nT"}, r);
  }
}

}  // namespace

void simulationSection(Document& d, const Report& r, FigureSlot& w, const Wording& wd) {
  hoverSection(d, r.hover, w, wd);
  if (r.perturbed) perturbedSection(d, *r.perturbed, w, wd);
  validitySection(d, r.validity, wd);
}

}  // namespace flapbody::app::report
