#pragma once
// The report's text: builds the Document (report_document.h) from the typed Report
// (report_types.h), the same fields reportJson writes (report_json.h), so that every number on
// the HTML page and in the Markdown is a number of report.json, formatted. Figures that were
// drawn are shown; missing ones are named with the reason.
//
//   Document doc = buildReportDocument(report, figures.drawn, figures.warning);
#include <string>
#include <vector>

#include "apps/report_document.h"
#include "apps/report_types.h"

namespace flapbody::app::report {

/// The figure base names the report shows, in order (scripts/report_figures.py draws them).
const std::vector<std::string>& reportFigureNames();

Document buildReportDocument(const Report& report, const std::vector<std::string>& drawn,
                             const std::string& figure_warning);

}  // namespace flapbody::app::report
