#include "apps/report_viewer.h"

#include <chrono>
#include <cstdlib>
#include <filesystem>

namespace flapbody::app::report {

namespace {

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::uintmax_t folderBytes(const std::string& dir) {
  std::uintmax_t total = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file()) total += e.file_size();
  return total;
}

}  // namespace

ReportViewer writeReportViewer(const std::string& dir, const ViewerContent& content,
                               const std::string& python, const std::string& figures_script) {
  namespace fs = std::filesystem;
  const auto t0 = std::chrono::steady_clock::now();
  writeViewerFolder(dir + "/viewer", content);
  ReportViewer v;
  v.page = "viewer/index.html";
  v.bytes = folderBytes(dir + "/viewer");
  for (const ViewMotion& m : content.motions)
    v.motions.push_back({m.name, m.description, m.frames.size()});
  const std::string script =
      figures_script.empty()
          ? std::string()
          : (fs::path(figures_script).parent_path() / "view_animation.py").string();
  std::error_code ec;
  if (python.empty() || script.empty() || !fs::exists(script, ec)) {
    v.still_note =
        "no still image: " + std::string(python.empty() ? "no Python with matplotlib"
                                                        : "scripts/view_animation.py not found");
  } else {
    const std::string still = dir + "/viewer_first_frame.png";
    const std::string cmd = shellQuote(python) + " " + shellQuote(script) + " " +
                            shellQuote(dir + "/viewer/motion.js") + " --still " +
                            shellQuote(still) + " --dpi 80";
    if (std::system(cmd.c_str()) == 0 && fs::exists(still, ec))
      v.still = "viewer_first_frame.png";
    else
      v.still_note = "no still image: " + script + " failed";
  }
  v.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return v;
}

nlohmann::json reportViewerJson(const ReportViewer& v) {
  nlohmann::json j;
  j["page"] = v.page;
  j["bytes"] = v.bytes;
  j["motions"] = nlohmann::json::array();
  for (const auto& m : v.motions)
    j["motions"].push_back(
        {{"name", m.name}, {"description", m.description}, {"frames", m.frames}});
  j["still"] = v.still;
  if (v.still_note) j["still_note"] = *v.still_note;
  return j;
}

}  // namespace flapbody::app::report
