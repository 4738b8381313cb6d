#pragma once
// Report sections on the time-periodic system itself (periodic/adapter): the hover
// periodic orbit (the "periodic orbit" trim: U with zero net heave drift over a wingbeat),
// its monodromy matrix with the step study, Floquet multipliers and exponents, neutral
// directions, the verdict and A_floquet = (1/T) log Phi at t = 0, as `flapbody floquet
// --compare none --json` gives them (apps/periodic_options.h: the same solveOrbit and
// analyzeFloquet with the command's default options), and the Floquet curve of the paper's
// Figures 1 and 2: A_floquet's A_63 and A_66 in the symmetric coordinates at each alpha_m
// (where the orbit exists and Phi has a real logarithm; else the point's error says why).
//
//   FloquetSection f = calcFloquetSection(model, path, threads);  // f.orbit, f.floquet
//   floquetSectionJson(f)                                         // the command's keys
//   AlphaSweep s = calcFloquetAlphaSweep(description, grid, jobs, progress);
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/floquet_symmetric.h"
#include "apps/report_sweep.h"
#include "apps/view_output.h"
#include "periodic/adapter/hover_floquet.h"
#include "periodic/adapter/hover_orbit.h"
#include "plugin/flap_model.h"

namespace flapbody::app::report {

struct FloquetSection {
  std::string model;  ///< the model's path, as the command writes it
  periodic::HoverOrbit orbit;
  periodic::HoverFloquet floquet;
  std::string U_guess_source;  ///< where the shooting's first U came from
  FloquetSymmetric symmetric;  ///< A_floquet with its error, and its symmetric blocks
  double seconds = 0;
  /// The 3-D view of the orbit and of ten periods along its leading mode (apps/view_output.h),
  /// null when the mode run failed (viewer_note says why); viewer_seconds is its share of
  /// `seconds`.
  std::shared_ptr<const ViewerContent> viewer;
  std::string viewer_note;
  double viewer_seconds = 0;
};

/// The JSON of `flapbody floquet --compare none --json` (orbitJson and floquetJson) with the
/// section's time under "seconds".
nlohmann::json floquetSectionJson(const FloquetSection& f);

/// Throws (ShootingError, SwitchedFlowError, ...) when the orbit cannot be found.
FloquetSection calcFloquetSection(const FlapModel& model, const std::string& path, int threads);

/// A_floquet's A_63 and A_66 against alpha_m (one thread per point, `jobs` points at once).
AlphaSweep calcFloquetAlphaSweep(const ModelDescription& description,
                                 const std::vector<double>& alpha_m_deg, int jobs,
                                 const std::function<void(int, int)>& progress = {});

}  // namespace flapbody::app::report
