#include "apps/report_summary.h"

#include <algorithm>
#include <cmath>

namespace flapbody::app::report {

namespace {

using nlohmann::json;

std::string leadingEigenvalue(const json& row) {
  const bool sym = row.contains("eigenvalues_symmetric");
  const json& ev = sym ? row["eigenvalues_symmetric"] : row["eigenvalues"];
  if (ev.empty()) return "-";
  size_t k = 0;
  for (size_t i = 1; i < ev.size(); ++i)
    if (ev[i][0].get<double>() > ev[k][0].get<double>()) k = i;
  std::string s = formatComplex(ev[k][0].get<double>(), ev[k][1].get<double>(), 4);
  const char* errors = "eigenvalue_errors_symmetric";
  if (sym && row.contains(errors) && k < row[errors].size())
    s += " +- " + formatNumber(row[errors][k].get<double>(), 2);
  return s + " 1/s";
}

std::string leadingMultiplier(const json& row, const json& floquet) {
  if (!floquet.contains("leading_modulus")) return "-";
  const double lead = floquet["leading_modulus"].get<double>();
  const json* best = nullptr;
  for (const auto& m : row["multipliers"])
    if (!best ||
        std::abs(std::hypot(m[0].get<double>(), m[1].get<double>()) - lead) <
            std::abs(std::hypot((*best)[0].get<double>(), (*best)[1].get<double>()) - lead))
      best = &m;
  if (!best) return "-";
  return "mu = " + formatComplex((*best)[0].get<double>(), (*best)[1].get<double>(), 4) +
         ", |mu| = " + formatNumber(lead, 5) + " +- " +
         formatNumber(floquet["leading_error"].get<double>(), 2);
}

void verdictTable(Document& d, const json& report) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : report["comparison"]["rows"]) {
    const bool floquet = r["method"] == "floquet";
    rows.push_back({r["label"].get<std::string>(),
                    r["order"].is_null() ? "-" : std::to_string(r["order"].get<int>()),
                    formatNumber(r["U"].get<double>(), 5) +
                        (r.value("trimmed", true) ? "" : " (given, not trimmed)"),
                    floquet ? leadingMultiplier(r, report.value("floquet", json::object()))
                            : leadingEigenvalue(r),
                    r["verdict"].get<std::string>()});
  }
  const json& m = report["model"];
  const bool wings = m.contains("wings") && !m["wings"].empty();
  d.table({"method", "order",
           "trim U [" + m.value("input_unit", std::string("N m")) +
               (wings ? " per wing]" : " per actuated joint]"),
           "leading eigenvalue (averaged) or multiplier (Floquet), with its error", "verdict"},
          rows);
}

}  // namespace

void summarySection(Document& d, const json& report, const std::vector<std::string>& drawn) {
  d.heading(2, "Verdicts");
  verdictTable(d, report);
  if (report.contains("viewer")) {
    const json& v = report["viewer"];
    std::string caption = "3-D view: the hover orbit and the run along its leading Floquet mode";
    for (const auto& m : v["motions"])
      if (m["name"] == "leading mode")
        caption = "3-D view: the hover orbit and " + m["description"].get<std::string>();
    caption += ". Play, scrub, change the speed, drag to orbit, wheel to zoom (docs/VIEW.md).";
    if (v.contains("still_note")) caption += " (" + v["still_note"].get<std::string>() + ".)";
    const bool fig3 = std::find(drawn.begin(), drawn.end(), "figure3_eigenvalues") != drawn.end();
    d.embed(v["page"].get<std::string>(), v["still"].get<std::string>(), caption,
            fig3 ? "figure3_eigenvalues" : "",
            fig3 ? "Figure 3: eigenvalues of the averaged systems and the Floquet exponents on the "
                   "s-plane."
                 : "");
  }
  d.paragraph("Contents:");
  d.contents();
}

}  // namespace flapbody::app::report
