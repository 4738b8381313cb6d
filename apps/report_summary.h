#pragma once
// The top of the report, what a reader sees first: one table of the verdicts (method, order,
// trim U, the leading eigenvalue of each averaged system or the leading Floquet multiplier,
// with its error where the method gives one, and the verdict), then the 3-D view with Figure 3
// beside it, then the table of contents; the detailed tables and the other figures follow.
//
//   summarySection(doc, report, drawn_figures);   // before modelSection
//
// "Leading" is the eigenvalue with the largest real part (the symmetric subsystem's when the
// row has one, as in the comparison table), or the multiplier of largest modulus that is not
// neutral (the Floquet analysis' leading_modulus).
#include <string>
#include <vector>

#include "apps/report_document.h"
#include "apps/report_types.h"

namespace flapbody::app::report {

void summarySection(Document& d, const Report& report, const std::vector<std::string>& drawn);

}  // namespace flapbody::app::report
