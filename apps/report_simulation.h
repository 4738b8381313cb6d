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
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "averaging/adapter/averaged_hover.h"
#include "plugin/flap_model.h"

namespace flapbody::app::report {

/// Time history of a free hover; `json` has the summary (cycle means), `series` the samples
/// (time [s], phi_deg, eta_deg, theta_deg, z_mm, lift_N) for the figure.
struct HoverHistory {
  nlohmann::json json;
  nlohmann::json series;
  double seconds = 0;
};

HoverHistory calcHoverHistory(const FlapModel& model, double cycles, double accuracy);

struct PerturbedHover {
  nlohmann::json json;    ///< perturbation, stroboscopic table, differences
  nlohmann::json series;  ///< the full trajectory of each compared coordinate and the points
  double seconds = 0;
};

/// `model` is built at U = trim.U. Coordinates of `perturbation` that the model lacks are an
/// error (std::invalid_argument naming them).
PerturbedHover calcPerturbedHover(const FlapModel& model, const averaging::AveragedTrim& trim,
                                  const std::vector<std::string>& perturbation, int cycles,
                                  int substeps, double accuracy);

}  // namespace flapbody::app::report
