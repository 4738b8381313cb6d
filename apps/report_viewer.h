#pragma once
// The report's 3-D view: DIR/viewer/ (apps/view_output.h: the hover orbit and ten periods along
// its leading Floquet mode) and DIR/viewer_first_frame.png, the first frame drawn by
// scripts/view_animation.py with matplotlib, for readers of report.md. Like the figures, the
// still is optional: without Python or the script the report links the viewer and says why.
//
//   ReportViewer v = writeReportViewer(dir, *report.viewer, figures.python, figures.script);
//   v.page == "viewer/index.html", v.still == "viewer_first_frame.png" (or ""),
//   v.seconds: the time spent writing both, v.bytes: the folder's size.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "apps/view_output.h"

namespace flapbody::app::report {

struct ReportViewerMotion {
  std::string name, description;
  size_t frames = 0;
};

struct ReportViewer {
  std::string page;  ///< relative to the report's folder
  std::uintmax_t bytes = 0;
  std::vector<ReportViewerMotion> motions;
  std::string still;                      ///< "" without a still image
  std::optional<std::string> still_note;  ///< why there is none
  double seconds = 0;
};

/// report.json's "viewer" (without the time, which is under timings_seconds).
nlohmann::json reportViewerJson(const ReportViewer& v);

/// python / figures_script: those the figures used ("" when none was found: no still).
/// Throws std::runtime_error only when the folder cannot be written.
ReportViewer writeReportViewer(const std::string& dir, const ViewerContent& content,
                               const std::string& python, const std::string& figures_script);

}  // namespace flapbody::app::report
