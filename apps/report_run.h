#pragma once
// `flapbody report MODEL -o DIR`: the computation behind the report, section by section, into
// one typed Report (apps/report_types.h: every number of the report), which reportJson writes
// as report.json and the data the figures plot (apps/report_json.h).
//
//   ReportOptions o;  o.model = "urdf/hawkmoth.urdf";
//   Report r = calcReport(o);
//   ReportJson j = reportJson(r);           // j.report: report.json, j.figure_data
//
// Sections (keys of report.json), each computed by the module named:
//   model            report_model.h      the model summary (`flapbody info`)
//   trim             report_averaging.h  eq. 19 and the first-order trims of every method
//   stability        report_averaging.h  A, eigenvalues, modes, symmetric blocks per method
//   higher orders    report_higher_order.h orders 2 and 3, series and exact
//   floquet          report_periodic.h   the periodic orbit, its monodromy and multipliers
//   comparison       report_comparison.h eigenvalues and multipliers exp(lambda T) side by side
//   validity                             epsilon, the Magnus condition, the perturbed hover
//   nondimensional   report_nondimensional.h
//   alpha_m_sweep    report_sweep.h      A_63, A_66 against alpha_m (Figures 1 and 2)
//   simulation       report_simulation.h hover time history, perturbed hover
//   not_available                        sections this build cannot compute, with the reason
//   settings, timings
#include <functional>
#include <string>

#include "apps/report_types.h"

namespace flapbody::app::report {

/// --quick: series every 10 deg from 10 to 80, exact at 10, 30 and 70 deg, 2 wingbeats of
/// hover, 2 of the perturbed hover. Every consistency the full report has is still there.
void applyQuick(ReportOptions& o);

/// The whole computation; `progress(what)` is told each section as it starts.
Report calcReport(const ReportOptions& options,
                  const std::function<void(const std::string&)>& progress = {});

}  // namespace flapbody::app::report
