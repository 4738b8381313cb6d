#pragma once
// Report sections built on time simulation (plugin/simulation.h):
//
// Hover time history. The free model at the first-order exact trim torque, started on the
// symmetric periodic flap (`harmonic` start, phi(0) = -U b_phi / omega^2), over a few
// wingbeats: flap angle phi and wing pitch eta of the first wing, body pitch theta, heave z and
// the vertical aerodynamic force of all wings (lift) against the weight.
//
// Perturbed hover, averaged against full (docs/theory/AVERAGING.md §4.3): the
// averaged state x_bar(0) = x* + dx (x* the exact first-order trim, dx the perturbation, e.g.
// heave_dot=0.05 body_pitch=0.01) integrated on Lambda_1 (RK4, `substeps` steps per period),
// and the full simulation started on the symmetric flap with the non-flap coordinates of
// x_bar(0). The two are compared stroboscopically, at t = nT (the zeros of s(t) where x and the
// averaged variable coincide up to O(epsilon)): every non-flap position at nT, and the
// cycle-mean rates (q(nT) - q((n-1)T)) / T.
//
//   HoverHistory h = calcHoverHistory(model_at_trim, cycles, accuracy);
//   PerturbedHover p = calcPerturbedHover(model_at_trim, trim, {"heave_dot=0.05"}, 4, ...);
//   p.coordinates[0].max_stroboscopic_difference;   hoverHistoryJson(h), perturbedHoverJson(p)
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "averaging/adapter/averaged_hover.h"
#include "plugin/flap_model.h"

namespace flapbody::app::report {

/// One wingbeat of the hover: mean vertical aerodynamic force against the weight, net climb
/// [m], and the first wing's flap amplitude and mean [deg] (none without wings).
struct HoverCycle {
  int cycle = 0;
  double mean_vertical_force = 0, weight = 0, lift_to_weight = 0, climb = 0;
  std::optional<double> flap_amplitude_deg, flap_mean_deg;
};

/// Time history of a free hover: the summary (cycle means) and the samples of the figure.
struct HoverHistory {
  double U = 0, cycles = 0, accuracy = 0, period = 0;
  int reversals = 0, steps = 0;
  std::vector<HoverCycle> per_cycle;
  std::optional<double> final_body_pitch_deg, final_heave_mm;
  // The figure's samples: time [s] from the start, and what the model has of phi, eta (first
  // wing), theta, z by role; lift: the vertical aerodynamic force of all wings.
  std::vector<double> time_s, eta_deg, lift_N;
  std::optional<std::vector<double>> phi_deg, theta_deg, z_mm;
  std::string flap_joint;
  double weight_N = 0;
  double seconds = 0;
};

HoverHistory calcHoverHistory(const FlapModel& model, double cycles, double accuracy);

/// One compared coordinate, full against averaged at t = nT, in deg or mm; `full` is the whole
/// full trajectory (the figure's line).
struct ComparedCoordinate {
  std::string name, unit;
  std::vector<double> full_at_nT, averaged_at_nT, cycle_mean_rate_full, cycle_mean_rate_averaged;
  double max_stroboscopic_difference = 0;
  std::vector<double> full;
};

struct PerturbedHover {
  std::map<std::string, double> perturbation;  ///< dx by coordinate name
  int cycles = 0, substeps = 0;
  double accuracy = 0, U = 0, period = 0;
  std::string method;
  std::vector<ComparedCoordinate> coordinates;
  std::vector<double> time_s;  ///< of the full trajectory, from its start
  double seconds = 0;
};

/// `model` is built at U = trim.U. Coordinates of `perturbation` that the model lacks are an
/// error (std::invalid_argument naming them).
PerturbedHover calcPerturbedHover(const FlapModel& model, const averaging::AveragedTrim& trim,
                                  const std::vector<std::string>& perturbation, int cycles,
                                  int substeps, double accuracy);

/// report.json's simulation.hover (with `U_source`) and the figure data's hover.
nlohmann::json hoverHistoryJson(const HoverHistory& h, const std::string& U_source);
nlohmann::json hoverSeriesJson(const HoverHistory& h);
/// report.json's simulation.perturbed and the figure data's perturbed.
nlohmann::json perturbedHoverJson(const PerturbedHover& p);
nlohmann::json perturbedSeriesJson(const PerturbedHover& p);

}  // namespace flapbody::app::report
