#pragma once
// The report's one JSON writer: report.json and the data the figures plot, from the typed
// Report (apps/report_types.h). Where report.json holds what a command prints, it is written by
// that command's writer (stabilityJson, higherOrderStabilityJson, trimJson in
// apps/averaging_options.h; orbitJson, floquetJson in apps/periodic_options.h; the model
// summary, the sweeps, the simulations and the 3-D view by their section's writer), so a reader
// finds the same keys and numbers in both.
//
//   ReportJson j = reportJson(calcReport(options));
//   j.report["comparison"]["rows"];  j.figure_data["alpha_sweeps"];
//
// Timings differ from run to run and nothing else in report.json may: every "seconds" key of a
// section moves under timings_seconds, named by its JSON path, so that two runs (any --jobs)
// are byte-identical outside that one key.
#include <nlohmann/json.hpp>

#include "apps/report_types.h"

namespace flapbody::app::report {

struct ReportJson {
  nlohmann::json report;       ///< report.json
  nlohmann::json figure_data;  ///< report_figures_data.json
};

ReportJson reportJson(const Report& report);

/// report.json's "settings" (the report's options, quadrature settings, versions).
nlohmann::json settingsJson(const Report& report);

}  // namespace flapbody::app::report
