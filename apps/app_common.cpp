#include "apps/app_common.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "plugin/hover_figures.h"
#include "plugin/model_description.h"
#include "plugin/model_error.h"
#include "plugin/model_structure.h"

namespace flapbody::app {

namespace {
thread_local CommandCapture* tls_capture = nullptr;
}

CommandCapture* currentCapture() { return tls_capture; }
ScopedCapture::ScopedCapture(CommandCapture& c) : previous_(tls_capture) { tls_capture = &c; }
ScopedCapture::~ScopedCapture() { tls_capture = previous_; }

void printJson(const nlohmann::json& j) {
  if (tls_capture) {
    tls_capture->json = j;
    return;
  }
  std::cout << j.dump(2) << std::endl;
}

void writeHoverFiguresJson(nlohmann::json& j, const HoverFigures& h, double frequency) {
  j["I_11"] = h.I_11;
  j["I_21"] = h.I_21;
  j["I_31"] = h.I_31;
  j["C_La"] = h.lift_slope;
  j["I_F"] = h.I_F;
  j["I_F_lumped"] = h.I_F_lumped;
  j["k_L"] = h.k_L;
  j["alpha_m_deg"] = h.alpha_m * 180 / M_PI;
  j["frequency"] = frequency;
  j["omega"] = h.omega;
  j["flap_rate_amplitude"] = h.flap_rate_amplitude;
  j["flap_amplitude_deg"] = h.flap_amplitude * 180 / M_PI;
  j["U_trim_eq19"] = h.U_trim_eq19;
  j["U_trim_eq19_total"] = h.U_trim_eq19_total;
}

void Progress::update(double done, double total) {
  const int pct = total > 0 ? static_cast<int>(100.0 * done / total) : 100;
  if (tls_capture) {  // every update, so that an in-process caller can interrupt promptly
    if (tls_capture->progress) tls_capture->progress(what_ + ": " + std::to_string(pct) + " %");
    return;
  }
  if (pct == last_percent_) return;
  if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() < 1.0)
    return;
  last_percent_ = pct;
  if (::isatty(STDERR_FILENO))
    std::cerr << "\r" << what_ << ": " << pct << " %" << std::flush;
  else if (pct / 10 != last_decile_) {
    last_decile_ = pct / 10;
    std::cerr << what_ << ": " << pct << " %\n";
  }
}

void Progress::finish() {
  if (!tls_capture && ::isatty(STDERR_FILENO) && last_percent_ >= 0) std::cerr << "\n";
}

FlapModel loadModel(const std::string& path, const BuildOptions& options) {
  ModelDescription d = readModelFile(path);
  // The commands' fixed joints come from --fix: refused here in the flag's words, before the
  // builder would refuse them in its own.
  for (const auto& f : options.fixed_joints)
    if (!d.findJoint(f))
      throw ModelError(d.file, "--fix '" + f + "'", "no joint of that name in the model");
  return FlapModel::build(d, options);
}

std::string describeInputUnit(const FlapModel& model) {
  return model.getStructure().getInputUnit() + " per actuated joint";
}

std::function<void(const std::string&)> stderrProgress() {
  return [](const std::string& line) {
    if (CommandCapture* c = currentCapture()) {
      if (c->progress) c->progress(line);
      return;
    }
    std::cerr << "flapbody: " << line << std::endl;
  };
}

bool parseFiniteNumber(const std::string& text, double& value) {
  double v = 0;
  size_t used = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return false;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) return false;
  value = v;
  return true;
}

bool parseAmplitude(const std::string& text, double& value) {
  if (text == "eq19") return true;
  if (!parseFiniteNumber(text, value))
    throw std::invalid_argument("--U: '" + text +
                                "' is neither a number (N m or N per actuated joint) nor 'eq19'");
  warnAboutAmplitude(text, value);
  return false;
}

void warnAboutAmplitude(const std::string& text, double value) {
  if (value == 0.0)
    std::cerr << "warning: --U 0: no periodic input (only the bias acts); with lift from flapping "
                 "the weight cannot be carried, so no hover is analysed\n";
  if (value < 0.0)
    std::cerr << "warning: --U " << text
              << ": a negative amplitude is the positive one half a period later (U cos wt = "
                 "-U cos w(t + T/2)); results are those of that phase of the input\n";
}

void checkFlapAmplitude(const FlapModel& model, double U, const std::string& source) {
  const HoverFigures h = calcHoverFigures(model);
  const double amplitude = calcFlapAmplitude(h, U);
  auto describe = [&](double degrees) {
    std::ostringstream what;
    what << source << ": a flap semi-amplitude of " << degrees
         << " deg (U_total / (I_F omega^2), the wings' harmonic response)";
    return what.str();
  };
  refuseBeyondFullTurn(amplitude,
                       [&](double degrees) { return describe(degrees) + "; " + kFullTurnReason; });
  if (amplitude > kDoubtfulFlapSemiAmplitude)
    std::cerr << "warning: " << describe(amplitude * 180.0 / M_PI)
              << "; above 90 deg the two strokes overlap\n";
}

}  // namespace flapbody::app
