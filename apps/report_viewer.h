#pragma once
// The report's 3-D view: DIR/viewer/ (apps/view_output.h: the hover orbit and ten periods along
// its leading Floquet mode) and DIR/viewer_first_frame.png, the first frame drawn by
// scripts/view_animation.py with matplotlib, for readers of report.md. Like the figures, the
// still is optional: without Python or the script the report links the viewer and says why.
//
//   nlohmann::json v = writeReportViewer(dir, *data.viewer, figures.python, figures.script);
//   v["page"] == "viewer/index.html", v["still"] == "viewer_first_frame.png" (or ""),
//   v["seconds"]: the time spent writing both, v["bytes"]: the folder's size.
#include <nlohmann/json.hpp>
#include <string>

#include "apps/view_output.h"

namespace flapbody::app::report {

/// python / figures_script: those the figures used ("" when none was found: no still).
/// Throws std::runtime_error only when the folder cannot be written.
nlohmann::json writeReportViewer(const std::string& dir, const ViewerContent& content,
                                 const std::string& python, const std::string& figures_script);

}  // namespace flapbody::app::report
