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
#include "apps/report_json.h"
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
void addFigures(const ReportCli& c, report::Report& data) {
  report::FigureResult figs;
  const nlohmann::json figure_data = report::reportJson(data).figure_data;
  if (c.no_figures) {
    figs.warning = "figures not drawn: --no-figures";
    writeOutputFile(c.out + "/report_figures_data.json",
                    [&](std::ostream& s) { s << figure_data.dump(1) << "\n"; });
  } else {
    std::cerr << "report: figures" << std::endl;
    figs = report::drawFigures({figure_data, c.out, c.python, c.script});
    data.timings["figures"] = figs.seconds;
    data.timings["total"] += figs.seconds;
  }
  if (!figs.warning.empty()) std::cerr << "flapbody report: warning: " << figs.warning << "\n";
  data.figures = figs;
}

void addViewer(const ReportCli& c, report::Report& data) {
  if (!data.viewer) return;
  std::cerr << "report: 3-D view" << std::endl;
  try {  // optional like the figures: a build without the three.js bundle still reports
    const report::FigureResult& figs = *data.figures;
    data.viewer_files = report::writeReportViewer(c.out, *data.viewer, figs.python, figs.script);
    data.timings["viewer_write"] = data.viewer_files->seconds;
  } catch (const std::exception& e) {
    data.not_available.push_back({"3-D view", e.what()});
  }
}

nlohmann::json summaryJson(const ReportCli& c, const report::Report& data,
                           const nlohmann::json& report_json) {
  nlohmann::json summary;
  summary["out"] = c.out;
  summary["files"] = {"report.html", "report.md", "report.json", "report_figures_data.json"};
  if (data.viewer_files) summary["files"].push_back("viewer/index.html");
  summary["figures"] = data.figures->drawn;
  summary["figure_warning"] = data.figures->warning;
  summary["not_available"] = nlohmann::json::array();
  for (const auto& n : data.not_available)
    summary["not_available"].push_back({{"section", n.section}, {"reason", n.reason}});
  // The times as report.json has them (its writer names each section's by its path).
  summary["timings_seconds"] = report_json.at("timings_seconds");
  return summary;
}

void printSummary(const ReportCli& c, const report::Report& data) {
  std::cout << "wrote " << c.out << "/report.html, report.md, report.json ("
            << data.figures->drawn.size() << " figures as PNG and SVG)\n";
  const std::string per = data.model.wings.empty() ? " per actuated joint, " : " per wing, ";
  for (const auto& r : data.comparison)
    std::cout << "  " << r.label << ": U = " << formatNumber(r.U, 5) << " " << data.model.input_unit
              << per << r.verdict << "\n";
  for (const auto& n : data.not_available)
    std::cout << "  not in this report: " << n.section << " (" << n.reason << ")\n";
  std::cout << "  total " << formatNumber(data.timings.at("total"), 3) << " s\n";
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
  report::Report data;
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
  addFigures(c, data);
  addViewer(c, data);
  const report::Document doc =
      report::buildReportDocument(data, data.figures->drawn, data.figures->warning);
  const nlohmann::json report_json = report::reportJson(data).report;
  writeOutputFile(c.out + "/report.json",
                  [&](std::ostream& s) { s << report_json.dump(1) << "\n"; });
  writeOutputFile(c.out + "/report.md", [&](std::ostream& s) { s << report::renderMarkdown(doc); });
  writeOutputFile(c.out + "/report.html", [&](std::ostream& s) { s << report::renderHtml(doc); });
  if (c.json) {
    printJson(summaryJson(c, data, report_json));
    return;
  }
  printSummary(c, data);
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
