// flapbody report MODEL -o DIR [--quick] [--jobs J] [--at NAME=VALUE...] [--no-figures]
//   [--no-sweeps] [--python EXE] [--figures-script PATH] [--json]: the report a researcher
// reads (apps/report_run.h): DIR/report.html, DIR/report.md, DIR/report.json (every number),
// the figures DIR/*.png and *.svg (scripts/report_figures.py, from DIR/report_figures_data.json),
// the 3-D view DIR/viewer/ with its still DIR/viewer_first_frame.png (apps/report_viewer.h).
// The folder is checked before the computation; nothing is written unless the computation
// succeeded; each file is replaced atomically. Figures are optional (a warning, never a failure).
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "apps/app_common.h"
#include "apps/averaging_options.h"
#include "apps/number_format.h"
#include "apps/report_document.h"
#include "apps/report_figures.h"
#include "apps/report_render.h"
#include "apps/report_run.h"
#include "apps/report_viewer.h"
#include "averaging/adapter/simbody_system.h"
#include "plugin/model_description.h"

namespace flapbody::app {

namespace {

struct ReportCli {
  report::ReportOptions options;
  std::string out;
  bool quick = false;
  bool no_figures = false;
  bool no_sweeps = false;
  std::string python, script;
  bool json = false;
};

/// Creates `dir` if needed and checks that files can be created in it. Returns true when it
/// created the folder (so that a failed computation can remove it again).
bool prepareFolder(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  bool created = false;
  if (!fs::exists(dir, ec)) {
    created = fs::create_directories(dir, ec);
    if (ec || !created)
      throw std::runtime_error("-o " + dir + ": cannot create the output folder (" +
                               (ec ? ec.message() : std::string("unknown reason")) + ")");
  } else if (!fs::is_directory(dir, ec)) {
    throw std::runtime_error("-o " + dir + ": exists and is not a folder");
  }
  const std::string probe = dir + "/.flapbody_report_probe." + std::to_string(::getpid());
  FILE* f = std::fopen(probe.c_str(), "w");
  if (!f) throw std::runtime_error("-o " + dir + ": the output folder is not writable");
  std::fclose(f);
  std::remove(probe.c_str());
  return created;
}

// --perturb names coordinates of the state: an unknown one is refused before the hour-long
// part of the report, not at its end.
void checkPerturbationNames(const FlapModel& model, const std::vector<std::string>& perturbation) {
  const std::vector<std::string>& names = model.getStateNames();
  for (const std::string& a : perturbation) {
    std::pair<std::string, double> p;
    try {
      p = parseAssignment(a);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--perturb " + a + ": " + e.what());
    }
    if (std::find(names.begin(), names.end(), p.first) != names.end()) continue;
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument("--perturb " + a + ": unknown coordinate '" + p.first +
                                "' (the state: " + list + ")");
  }
}

/// Draws the figures (or, with --no-figures, writes only their data) and records them.
report::FigureResult addFigures(const ReportCli& c, report::ReportData& data) {
  report::FigureResult figs;
  if (c.no_figures) {
    figs.warning = "figures not drawn: --no-figures";
    writeOutputFile(c.out + "/report_figures_data.json",
                    [&](std::ostream& s) { s << data.figure_data.dump(1) << "\n"; });
  } else {
    std::cerr << "report: figures" << std::endl;
    figs = report::drawFigures({data.figure_data, c.out, c.python, c.script});
    data.json["timings_seconds"]["figures"] = figs.seconds;
    data.json["timings_seconds"]["total"] =
        data.json["timings_seconds"]["total"].get<double>() + figs.seconds;
  }
  if (!figs.warning.empty()) std::cerr << "flapbody report: warning: " << figs.warning << "\n";
  data.json["figures"] = {{"drawn", figs.drawn},
                          {"warning", figs.warning},
                          {"python", figs.python},
                          {"script", figs.script},
                          {"matplotlib_version", figs.matplotlib_version},
                          {"data", "report_figures_data.json"}};
  data.json["settings"]["versions"]["matplotlib"] =
      figs.matplotlib_version.empty() ? "-" : figs.matplotlib_version;
  return figs;
}

void addViewer(const ReportCli& c, report::ReportData& data, const report::FigureResult& figs) {
  if (!data.viewer) return;
  std::cerr << "report: 3-D view" << std::endl;
  try {  // optional like the figures: a build without the three.js bundle still reports
    data.json["viewer"] = report::writeReportViewer(c.out, *data.viewer, figs.python, figs.script);
    data.json["timings_seconds"]["viewer_write"] = data.json["viewer"]["seconds"];
    data.json["viewer"].erase("seconds");  // timings live under timings_seconds only
  } catch (const std::exception& e) {
    data.json["not_available"].push_back({{"section", "3-D view"}, {"reason", e.what()}});
  }
}

nlohmann::json summaryJson(const ReportCli& c, const report::ReportData& data,
                           const report::FigureResult& figs) {
  nlohmann::json summary;
  summary["out"] = c.out;
  summary["files"] = {"report.html", "report.md", "report.json", "report_figures_data.json"};
  if (data.json.contains("viewer")) summary["files"].push_back("viewer/index.html");
  summary["figures"] = figs.drawn;
  summary["figure_warning"] = figs.warning;
  summary["not_available"] = data.json["not_available"];
  summary["timings_seconds"] = data.json["timings_seconds"];
  return summary;
}

void printSummary(const ReportCli& c, const report::ReportData& data,
                  const report::FigureResult& figs) {
  std::cout << "wrote " << c.out << "/report.html, report.md, report.json (" << figs.drawn.size()
            << " figures as PNG and SVG)\n";
  const nlohmann::json& m = data.json["model"];
  const std::string per = m["wings"].empty() ? " per actuated joint, " : " per wing, ";
  for (const auto& r : data.json["comparison"]["rows"])
    std::cout << "  " << r["label"].get<std::string>()
              << ": U = " << formatNumber(r["U"].get<double>(), 5) << " "
              << m.value("input_unit", std::string("N m")) << per << r["verdict"].get<std::string>()
              << "\n";
  for (const auto& n : data.json["not_available"])
    std::cout << "  not in this report: " << n["section"].get<std::string>() << " ("
              << n["reason"].get<std::string>() << ")\n";
  std::cout << "  total " << formatNumber(data.json["timings_seconds"]["total"].get<double>(), 3)
            << " s\n";
}

void run(ReportCli& c) {
  report::ReportOptions& o = c.options;
  if (c.out.empty()) throw std::invalid_argument("-o DIR: the output folder is required");
  if (o.jobs < 1)
    throw std::invalid_argument("--jobs must be >= 1 (got " + std::to_string(o.jobs) + ")");
  if (c.quick) report::applyQuick(o);
  o.sweeps = !c.no_sweeps;
  (void)readModelFile(o.model);  // a bad model fails before any folder is touched
  checkPerturbationNames(loadModel(o.model), o.perturbation);
  const bool created = prepareFolder(c.out);
  report::ReportData data;
  try {
    data = report::calcReport(
        o, [](const std::string& what) { std::cerr << "report: " << what << std::endl; });
  } catch (...) {
    if (created) {
      std::error_code ec;
      std::filesystem::remove(c.out, ec);  // only if still empty
    }
    try {
      throw;
    } catch (const CoordinateError& e) {  // a coordinate of --at, in the command's words
      throw std::invalid_argument(describeCoordinateError(e));
    }
  }
  const report::FigureResult figs = addFigures(c, data);
  addViewer(c, data, figs);
  const report::Document doc = report::buildReportDocument(data.json, figs.drawn, figs.warning);
  writeOutputFile(c.out + "/report.json", [&](std::ostream& s) { s << data.json.dump(1) << "\n"; });
  writeOutputFile(c.out + "/report.md", [&](std::ostream& s) { s << report::renderMarkdown(doc); });
  writeOutputFile(c.out + "/report.html", [&](std::ostream& s) { s << report::renderHtml(doc); });
  if (c.json) {
    printJson(summaryJson(c, data, figs));
    return;
  }
  printSummary(c, data, figs);
}

}  // namespace

void registerReport(CLI::App& app) {
  auto c = std::make_shared<ReportCli>();
  CLI::App* sub = app.add_subcommand(
      "report", "The report: HTML, Markdown, JSON and figures of trim, stability, simulation");
  sub->add_option("MODEL", c->options.model, "model file (URDF + flapbody extension)")->required();
  sub->add_option("-o,--out", c->out, "output folder (created if missing)")->required();
  sub->add_flag("--quick", c->quick,
                "reduced resolution (alpha_m every 10 deg, exact at 30 and 70 deg, 2 wingbeats)");
  sub->add_option("--jobs", c->options.jobs, "threads for the alpha_m sweeps (default 2)");
  sub->add_option("--at", c->options.at, "operating point: NAME=VALUE (as trim/stability --at)");
  sub->add_option("--perturb", c->options.perturbation,
                  "perturbation of the perturbed hover, NAME=VALUE (default: 0.05 m/s on the "
                  "vertical rate, 0.01 rad on the body pitch, where the model has them)");
  sub->add_flag("--no-figures", c->no_figures, "do not run the figure script");
  sub->add_flag("--no-sweeps", c->no_sweeps, "skip the alpha_m sweeps (Figures 1 and 2)");
  sub->add_option("--python", c->python,
                  "Python with matplotlib (default: python3, then "
                  "/usr/bin/python3)");
  sub->add_option("--figures-script", c->script, "path of scripts/report_figures.py");
  sub->add_flag("--json", c->json, "print a JSON summary");
  sub->callback([c] { run(*c); });
}

}  // namespace flapbody::app
