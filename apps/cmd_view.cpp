// flapbody view MODEL -o DIR [--orbit | --simulate] [--periods N] [--mode-size S] [--no-mode]
//   [--frames-per-period K] [--cycles N] [--init harmonic|rest] [--fix JOINT...] [orbit options]
//   [--gif FILE] [--mp4 FILE] [--animation-motion K] [--python EXE]
// writes the 3-D viewer folder (apps/view_output.h, docs/VIEW.md): the hover orbit and the run
// along its leading Floquet mode (--orbit, the default), or a time simulation (--simulate);
// --gif/--mp4 draw one of its motions with scripts/view_animation.py.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "apps/app_common.h"
#include "apps/periodic_options.h"
#include "apps/report_figures.h"
#include "apps/view_output.h"
#include "periodic/adapter/orbit_motion.h"
#include "plugin/simulation.h"

namespace flapbody::app {

namespace {

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct ViewCli : PeriodicCliOptions {
  std::string out;
  bool orbit = false, simulate = false, no_mode = false;
  int periods = 10;
  double mode_size = 0.3;
  int frames = 40;
  double cycles = 4;
  std::string init = "harmonic";
  std::vector<std::string> fix;
  std::string gif, mp4, python;
  int animation_motion = 0;
};

// The first of the candidates that imports matplotlib (as the report's figures).
std::string findPython(const std::string& given) {
  const std::vector<std::string> candidates =
      given.empty() ? std::vector<std::string>{"/usr/bin/python3", "python3"}
                    : std::vector<std::string>{given};
  for (const std::string& p : candidates)
    if (std::system((shellQuote(p) + " -c 'import matplotlib' >/dev/null 2>&1").c_str()) == 0)
      return p;
  throw std::runtime_error("--gif/--mp4: no Python that imports matplotlib (tried " +
                           candidates.front() + "; scripts/install_deps.sh installs it)");
}

// The Python for --gif/--mp4, found before any work, and for --mp4 ffmpeg, which matplotlib's
// FFMpegWriter runs (scripts/view_animation.py says the same when it runs alone).
std::string animationPython(const ViewCli& o) {
  if (o.gif.empty() && o.mp4.empty()) return "";
  const std::string python = findPython(o.python);
  const std::string has_ffmpeg =
      " -c 'import sys, matplotlib.animation as a; sys.exit(0 if a.FFMpegWriter.isAvailable() "
      "else 1)' >/dev/null 2>&1";
  if (!o.mp4.empty() && std::system((shellQuote(python) + has_ffmpeg).c_str()) != 0)
    throw std::invalid_argument(
        "--mp4 needs ffmpeg (apt-get install ffmpeg); --gif needs only Pillow");
  return python;
}

// scripts/view_animation.py draws the frames; it writes beside the target and the result is
// renamed over it, so a failure leaves no partial file.
void writeAnimation(const ViewCli& o, const std::string& python, const std::string& target,
                    const std::string& format) {
  namespace fs = std::filesystem;
  const std::string figures = report::findFiguresScript("");
  const fs::path script = fs::path(figures).parent_path() / "view_animation.py";
  std::error_code ec;
  if (figures.empty() || !fs::exists(script, ec))
    throw std::runtime_error("--" + format +
                             ": scripts/view_animation.py not found beside the "
                             "executable (see FLAPBODY_FIGURES_SCRIPT in docs/REPORT.md)");
  const std::string part = target + ".partial-" + std::to_string(::getpid()) + "." + format;
  std::cerr << "view: drawing " << target << " with matplotlib" << std::endl;
  const std::string cmd = shellQuote(python) + " " + shellQuote(script.string()) + " " +
                          shellQuote(o.out + "/motion.js") + " --" + format + " " +
                          shellQuote(part) + " --motion " + std::to_string(o.animation_motion);
  const int status = std::system(cmd.c_str());
  if (status != 0 || !fs::exists(part, ec)) {
    fs::remove(part, ec);
    throw std::runtime_error("--" + format + " " + target + ": " + script.string() +
                             " failed (status " + std::to_string(status) + ")");
  }
  fs::rename(part, target, ec);
  if (ec) throw std::runtime_error("--" + format + " " + target + ": " + ec.message());
}

std::vector<ViewMotion> orbitMotions(const FlapModel& model, const ViewCli& o,
                                     const ViewGeometry& g) {
  const auto progress = stderrProgress();
  OrbitRun r = solveOrbit(model, o, progress);
  std::vector<ViewMotion> motions{periodic::sampleOrbitMotion(*r.map, r.orbit, g, o.frames)};
  if (o.no_mode) return motions;
  periodic::HoverFloquetOptions fo;
  fo.step_counts = {o.steps};  // the mode's shape, not its error: no step study
  fo.progress = progress;
  const periodic::HoverFloquet f = periodic::analyzeHoverFloquet(*r.map, r.orbit, fo);
  progress("view: " + std::to_string(o.periods) + " periods along the leading mode");
  motions.push_back(periodic::runAlongLeadingMode(*r.map, r.orbit, f.analysis, g, o.periods,
                                                  o.mode_size, o.frames));
  return motions;
}

ViewMotion simulationMotion(const ViewCli& o, FlapModel& model, const ViewGeometry& g) {
  if (!(o.cycles > 0))
    throw std::invalid_argument("--cycles must be > 0 (got " + std::to_string(o.cycles) + ")");
  if (o.init != "harmonic" && o.init != "rest")
    throw std::invalid_argument("--init must be 'harmonic' or 'rest' (got '" + o.init + "')");
  BuildOptions bo;
  bo.fixed_joints = o.fix;
  // As `flapbody simulate`: --U, else the model's amplitude, else the eq.-19 torque.
  const auto& stroke = model.getDescription().stroke;
  double U = 0;
  const bool eq19 = o.U.empty() ? !(stroke && stroke->amplitude) : parseAmplitude(o.U, U);
  if (eq19) U = calcHoverFigures(model).U_trim_eq19;
  if (!std::isfinite(U))
    throw std::invalid_argument("--U " + (o.U.empty() ? std::string("eq19") : o.U) +
                                ": not a finite number");
  if (eq19 || !o.U.empty()) bo.amplitude = U;
  model = loadModel(o.model, bo);
  SimulationOptions so;
  so.cycles = o.cycles;
  so.samples_per_cycle = o.frames;
  Progress progress("view: simulate");
  so.progress = [&](double t, double t_end) { progress.update(t, t_end); };
  const SimulationResult r =
      simulate(model,
               makeInitialState(
                   model, o.init == "rest" ? InitialCondition::Rest : InitialCondition::Harmonic),
               so);
  progress.finish();
  ViewMotion m = framesOfSimulation(model, g, r);
  m.description =
      "simulation, " + std::to_string(o.cycles) + " wingbeats from a " + o.init +
      " start at U = " + std::to_string(model.getInput(model.getDefaultState()).amplitude) + " " +
      describeInputUnit(model);
  return m;
}

void run(const ViewCli& o) {
  if (o.out.empty()) throw std::invalid_argument("-o DIR: the output folder is required");
  if (o.orbit && o.simulate)
    throw std::invalid_argument("--orbit and --simulate exclude each other");
  if (o.frames < 2 || o.frames > 1000)
    throw std::invalid_argument("--frames-per-period " + std::to_string(o.frames) +
                                ": must be 2..1000");
  if (!(o.mode_size > 0 && o.mode_size <= 10))
    throw std::invalid_argument("--mode-size " + std::to_string(o.mode_size) +
                                ": must lie in (0, 10]");
  if (o.periods < 1 || o.periods > 100)
    throw std::invalid_argument("--periods " + std::to_string(o.periods) + ": must be 1..100");
  if (!o.gif.empty()) checkOutputPath("--gif", o.gif);
  if (!o.mp4.empty()) checkOutputPath("--mp4", o.mp4);
  const std::string python = animationPython(o);
  {
    std::error_code ec;
    if (std::filesystem::exists(o.out, ec) && !std::filesystem::is_directory(o.out, ec))
      throw std::invalid_argument("-o " + o.out + ": exists and is not a folder");
  }
  FlapModel model = loadModel(o.model, BuildOptions{o.fix, true, {}});
  ViewerContent c;
  c.model = o.model;
  c.geometry = calcViewGeometry(model);
  if (o.simulate) {
    c.motions.push_back(simulationMotion(o, model, c.geometry));
  } else {
    if (!o.fix.empty()) throw std::invalid_argument("--fix needs --simulate");
    c.motions = orbitMotions(model, o, c.geometry);
  }
  c.weight = model.getTotalMass() * model.getGravity();
  if (o.animation_motion < 0 || o.animation_motion >= static_cast<int>(c.motions.size()))
    throw std::invalid_argument("--animation-motion " + std::to_string(o.animation_motion) +
                                ": this view has " + std::to_string(c.motions.size()) + " motions");
  writeViewerFolder(o.out, c);
  if (!o.gif.empty()) writeAnimation(o, python, o.gif, "gif");
  if (!o.mp4.empty()) writeAnimation(o, python, o.mp4, "mp4");
  nlohmann::json j;
  j["out"] = o.out;
  j["files"] = viewerFolderFiles();
  if (!o.gif.empty()) j["gif"] = o.gif;
  if (!o.mp4.empty()) j["mp4"] = o.mp4;
  j["motions"] = nlohmann::json::array();
  for (const ViewMotion& m : c.motions)
    j["motions"].push_back({{"name", m.name},
                            {"frames", m.frames.size()},
                            {"reversals", m.reversal_times.size()},
                            {"description", m.description}});
  if (o.json) {
    printJson(j);
    return;
  }
  std::cout << "wrote " << o.out << "/index.html (open it in a browser; no server needed)\n";
  for (const ViewMotion& m : c.motions)
    std::cout << "  " << m.name << ": " << m.frames.size() << " frames, " << m.reversal_times.size()
              << " stroke reversals; " << m.description << "\n";
  for (const std::string& n : c.geometry.notes) std::cout << "  note: " << n << "\n";
  if (!o.gif.empty()) std::cout << "wrote " << o.gif << "\n";
  if (!o.mp4.empty()) std::cout << "wrote " << o.mp4 << "\n";
}

}  // namespace

void registerView(CLI::App& app) {
  auto o = std::make_shared<ViewCli>();
  CLI::App* sub = app.add_subcommand(
      "view",
      "3-D viewer folder (index.html): the hover orbit and its leading mode, or a simulation");
  addPeriodicOptions(sub, *o);
  sub->add_option("-o,--out", o->out, "output folder (created if missing)")->required();
  sub->add_flag("--orbit", o->orbit,
                "the hover orbit and the run along its leading mode (default)");
  sub->add_flag("--simulate", o->simulate, "a time simulation instead (--cycles, --init, --fix)");
  sub->add_option("--periods", o->periods, "periods of the leading-mode run (default 10)");
  sub->add_option("--mode-size", o->mode_size,
                  "scaled size the leading mode reaches at the end (default 0.3)");
  sub->add_flag("--no-mode", o->no_mode, "the orbit only (no Floquet analysis)");
  sub->add_option("--frames-per-period", o->frames, "frames per wingbeat (default 40)");
  sub->add_option("--cycles", o->cycles, "--simulate: wingbeats (default 4)");
  sub->add_option("--init", o->init, "--simulate: harmonic (default) or rest");
  sub->add_option("--fix", o->fix, "--simulate: joints held at 0");
  sub->add_option("--gif", o->gif, "also an animated GIF of one motion (matplotlib, Pillow)");
  sub->add_option("--mp4", o->mp4, "also an MP4 of one motion (matplotlib, needs ffmpeg)");
  sub->add_option("--animation-motion", o->animation_motion,
                  "the motion of --gif/--mp4: 0 the orbit (default), 1 the leading mode");
  sub->add_option("--python", o->python, "Python with matplotlib (default /usr/bin/python3)");
  sub->callback([o] { run(*o); });
}

}  // namespace flapbody::app
