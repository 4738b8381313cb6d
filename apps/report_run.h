#pragma once
// `flapbody report MODEL -o DIR`: the computation behind the report, section by section, into
// one JSON object (every number of the report) and the data the figures plot.
//
//   ReportOptions o;  o.model = "urdf/hawkmoth.urdf";
//   ReportData r = calcReport(o);           // r.json: the report's numbers, r.figure_data
//
// Sections (keys of r.json), each computed by the module named:
//   model            report_model.h      the model summary (`flapbody info`)
//   trim             report_averaging.h  eq. 19 and the first-order trims of every method
//   stability        report_averaging.h  A, eigenvalues, modes, symmetric blocks per method
//   comparison                           eigenvalues and multipliers exp(lambda T) side by side
//   validity                             epsilon, and what the perturbed hover shows
//   nondimensional   report_nondimensional.h
//   alpha_m_sweep    report_sweep.h      A_63, A_66 against alpha_m (Figures 1 and 2)
//   simulation       report_simulation.h hover time history, perturbed hover
//   not_available                        sections this build cannot compute, with the reason
//   settings, timings
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/view_output.h"

namespace flapbody::app::report {

struct ReportOptions {
  std::string model;
  std::vector<std::string> at;  ///< operating point (NAME=VALUE), as trim/stability --at
  bool quick = false;           ///< reduced resolution (tests): see applyQuick
  int jobs = 2;                 ///< threads of the alpha_m sweeps
  double sweep_from_deg = 2, sweep_to_deg = 88;
  double series_step_deg = 1;  ///< first-order series sweep step
  double exact_step_deg = 5;   ///< exact-pullback sweep step (from exact_from_deg)
  double exact_from_deg = 5;
  double hover_cycles = 4;     ///< hover time history
  int perturbed_cycles = 4;    ///< perturbed hover
  int perturbed_substeps = 8;  ///< RK4 steps per period
  /// NAME=VALUE; empty: 0.05 m/s on the vertical rate and 0.01 rad on the body pitch, where the
  /// model has them (found by role, plugin/model_structure.h).
  std::vector<std::string> perturbation;
  double accuracy = 1e-6;  ///< integrator accuracy of the simulations
  bool sweeps = true;      ///< false: no alpha_m sweeps (Figures 1, 2 omitted, and said so)
};

/// --quick: series every 10 deg from 10 to 80, exact at 10, 30 and 70 deg, 2 wingbeats of
/// hover, 2 of the perturbed hover. Every consistency the full report has is still there.
void applyQuick(ReportOptions& o);

struct ReportData {
  nlohmann::json json;         ///< the report's numbers
  nlohmann::json figure_data;  ///< what the figures plot
  std::shared_ptr<const ViewerContent> viewer;  ///< the 3-D view (null without the orbit)
};

/// The whole computation; `progress(what)` is told each section as it starts.
ReportData calcReport(const ReportOptions& options,
                      const std::function<void(const std::string&)>& progress = {});

}  // namespace flapbody::app::report
