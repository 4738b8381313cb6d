#pragma once
// Shared pieces of the flapbody subcommands: output files (apps/output_file.h), JSON printing,
// progress on stderr, and loading a model with the options every command shares.
#include <chrono>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>

#include "apps/cli_fwd.h"
#include "apps/output_file.h"
#include "plugin/flap_model.h"
#include "plugin/hover_figures.h"
#include "plugin/simulation.h"

namespace flapbody::app {

/// Prints JSON to stdout (2-space indent, full double precision), or hands it to this
/// thread's CommandCapture when one is installed.
void printJson(const nlohmann::json& j);

/// A subcommand run in-process (the Python module, python/): while a ScopedCapture is alive on
/// a thread, the commands on that thread give their --json document, their simulation and
/// their progress lines to it instead of stdout and stderr. The command's code path is the
/// CLI's, so the document is the bytes `--json` prints, parsed.
///   CommandCapture c;  c.progress = [](const std::string& line) { ... };  // may throw
///   { ScopedCapture scope(c); app.parse(args); }  // c.json, c.simulation
struct CommandCapture {
  std::optional<nlohmann::json> json;
  std::optional<SimulationResult> simulation;  ///< `simulate`: the time histories
  /// Every progress update ("simulate: 42 %", "orbit: ..."); throwing interrupts the command.
  std::function<void(const std::string&)> progress;
};
/// This thread's capture, or nullptr.
CommandCapture* currentCapture();
class ScopedCapture {
 public:
  explicit ScopedCapture(CommandCapture& c);
  ~ScopedCapture();
  ScopedCapture(const ScopedCapture&) = delete;
  ScopedCapture& operator=(const ScopedCapture&) = delete;

 private:
  CommandCapture* previous_;
};

/// The hover figures of eq. 19 (chord moments, I_F, k_L, stroke, U_trim_eq19) as JSON keys of
/// j, shared by `flapbody info` and the report's model section. frequency: the stroke's [Hz].
void writeHoverFiguresJson(nlohmann::json& j, const HoverFigures& h, double frequency);

/// A progress line on stderr (rewritten in place on a terminal, every 10 % otherwise),
/// shown only once the work has run for a second: short runs stay quiet.
class Progress {
 public:
  explicit Progress(std::string what)
      : what_(std::move(what)), start_(std::chrono::steady_clock::now()) {}
  void update(double done, double total);
  void finish();

 private:
  std::string what_;
  std::chrono::steady_clock::time_point start_;
  int last_percent_ = -1, last_decile_ = -1;
};

/// Reads and builds a model; ModelError propagates (main turns it into exit status 1).
FlapModel loadModel(const std::string& path, const BuildOptions& options = {});

/// "N m per actuated joint" (or N for sliders): how U is stated in every text output.
std::string describeInputUnit(const FlapModel& model);

/// Progress lines on stderr ("flapbody: <line>").
std::function<void(const std::string&)> stderrProgress();

/// The whole of `text` as a finite number (std::stod's syntax); false, value untouched, for
/// anything else (empty, trailing characters, NaN, infinite, out of range). Every flag that
/// takes a number reads it here and words its own refusal.
bool parseFiniteNumber(const std::string& text, double& value);

/// Parses "eq19" or a number for --U (per actuated joint). Returns true for eq19.
bool parseAmplitude(const std::string& text, double& value);
/// The warnings of an amplitude U given as `text` (0: no periodic input; negative: the other
/// phase), on stderr.
void warnAboutAmplitude(const std::string& text, double value);

/// Refuses an input amplitude U whose flap semi-amplitude (calcFlapAmplitude) exceeds a full
/// turn, and warns on stderr above 90 deg; `source` names where U came from ("--U 1000").
void checkFlapAmplitude(const FlapModel& model, double U, const std::string& source);

/// Sub-command registration (one file each).
void registerGenerate(CLI::App& app);
void registerInfo(CLI::App& app);
void registerSimulate(CLI::App& app);
void registerTrim(CLI::App& app);
void registerStability(CLI::App& app);
void registerOrbit(CLI::App& app);
void registerFloquet(CLI::App& app);
void registerConvergence(CLI::App& app);
void registerReport(CLI::App& app);
void registerSweep(CLI::App& app);
void registerView(CLI::App& app);

}  // namespace flapbody::app
