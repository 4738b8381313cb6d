#pragma once
// The sections of the report's text (apps/report_render.h), each a function from the typed
// Report (apps/report_types.h) to blocks of the Document: the averaging sections in
// report_render.cpp, the sweeps, simulations and the nondimensional derivatives in
// report_render_results.cpp.
//
//   FigureSlot w(doc, drawn, warning);  simulationSection(doc, report, w, wordingOf(report.model));
#include <string>
#include <vector>

#include "apps/report_document.h"
#include "apps/report_types.h"

namespace flapbody::app::report {

/// What the report calls one period and the input: wingbeats and "per wing" only with wings.
struct Wording {
  bool wings = true;
  std::string unit = "N m";  ///< of the input U: N m (a hinge) or N (a slider)
  std::string per = "wing";  ///< U is per ...
  std::string period = "wingbeat";
};

Wording wordingOf(const ModelSummary& model);

/// A figure where it was drawn, else its caption with the reason it is missing.
class FigureSlot {
 public:
  FigureSlot(Document& d, const std::vector<std::string>& drawn, const std::string& warning)
      : d_(d), drawn_(drawn), warning_(warning) {}
  void figure(const std::string& name, const std::string& caption);

 private:
  Document& d_;
  const std::vector<std::string>& drawn_;
  const std::string& warning_;
};

void nondimensionalSection(Document& d, const averaging::NondimensionalDerivatives& n);
void sweepSection(Document& d, const Report& r, FigureSlot& w);
void simulationSection(Document& d, const Report& r, FigureSlot& w, const Wording& wd);

}  // namespace flapbody::app::report
