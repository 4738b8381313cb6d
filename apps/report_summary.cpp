#include "apps/report_summary.h"

#include <algorithm>
#include <cmath>

namespace flapbody::app::report {

namespace {

std::string leadingEigenvalue(const ComparisonRow& row) {
  const bool sym = row.eigenvalues_symmetric.has_value();
  const Eigen::VectorXcd& ev = sym ? *row.eigenvalues_symmetric : row.eigenvalues;
  if (ev.size() == 0) return "-";
  int k = 0;
  for (int i = 1; i < ev.size(); ++i)
    if (ev[i].real() > ev[k].real()) k = i;
  std::string s = formatComplex(ev[k].real(), ev[k].imag(), 4);
  if (sym && row.eigenvalue_errors_symmetric && k < row.eigenvalue_errors_symmetric->size())
    s += " +- " + formatNumber((*row.eigenvalue_errors_symmetric)[k], 2);
  return s + " 1/s";
}

std::string leadingMultiplier(const ComparisonRow& row, const std::optional<FloquetSection>& f) {
  if (!f) return "-";
  const double lead = f->floquet.analysis.leading_modulus;
  const std::complex<double>* best = nullptr;
  for (int i = 0; i < row.multipliers.size(); ++i) {
    const std::complex<double>& m = row.multipliers[i];
    if (!best || std::abs(std::hypot(m.real(), m.imag()) - lead) <
                     std::abs(std::hypot(best->real(), best->imag()) - lead))
      best = &m;
  }
  if (!best) return "-";
  return "mu = " + formatComplex(best->real(), best->imag(), 4) +
         ", |mu| = " + formatNumber(lead, 5) + " +- " +
         formatNumber(f->floquet.analysis.leading_error, 2);
}

void verdictTable(Document& d, const Report& report) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : report.comparison) {
    const bool floquet = r.method == "floquet";
    rows.push_back({r.label, r.order ? std::to_string(*r.order) : "-",
                    formatNumber(r.U, 5) + (r.trimmed ? "" : " (given, not trimmed)"),
                    floquet ? leadingMultiplier(r, report.floquet) : leadingEigenvalue(r),
                    r.verdict});
  }
  const bool wings = !report.model.wings.empty();
  d.table({"method", "order",
           "trim U [" + report.model.input_unit + (wings ? " per wing]" : " per actuated joint]"),
           "leading eigenvalue (averaged) or multiplier (Floquet), with its error", "verdict"},
          rows);
}

}  // namespace

void summarySection(Document& d, const Report& report, const std::vector<std::string>& drawn) {
  d.heading(2, "Verdicts");
  verdictTable(d, report);
  if (report.viewer_files) {
    const ReportViewer& v = *report.viewer_files;
    std::string caption = "3-D view: the hover orbit and the run along its leading Floquet mode";
    for (const auto& m : v.motions)
      if (m.name == "leading mode") caption = "3-D view: the hover orbit and " + m.description;
    caption += ". Play, scrub, change the speed, drag to orbit, wheel to zoom (docs/VIEW.md).";
    if (v.still_note) caption += " (" + *v.still_note + ".)";
    const bool fig3 = std::find(drawn.begin(), drawn.end(), "figure3_eigenvalues") != drawn.end();
    d.embed(v.page, v.still, caption, fig3 ? "figure3_eigenvalues" : "",
            fig3 ? "Figure 3: eigenvalues of the averaged systems and the Floquet exponents on the "
                   "s-plane."
                 : "");
  }
  d.paragraph("Contents:");
  d.contents();
}

}  // namespace flapbody::app::report
