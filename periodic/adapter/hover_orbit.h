#pragma once
// The hover periodic orbit of a FlapModel by shooting on its period map (docs/theory/AVERAGING.md
// §9.2):
//   x*(T) = x*(0) with zero net drift of every cyclic coordinate (orbit_structure.h).
// Unknowns y: the state at t = 0 without the cyclic coordinates (these stay at their guess,
// 0 by default: shifting them shifts the orbit), in the symmetric subspace for a mirror-
// symmetric two-wing model (phi_L = phi_R, phi-dot_L = phi-dot_R), plus the input amplitude U
// per actuated joint when there is a drift condition to meet (hover: the heave z is cyclic and
// U makes its net drift zero). Equations r(y): x(T) - x(0) in the same coordinates, the cyclic
// entries being the net drift (dropped when U is given: the drift is then reported, not
// imposed). Newton with least-norm steps and a line search (periodic/core/shooting.h); the
// period map is fixed-step RK4 with located stroke reversals (flap_period_map.h).
//
// Initial guess (docs/theory/AVERAGING.md §9.2): U_guess (the caller passes the averaged trim;
// default eq. 19 of plugin/hover_figures.h), each actuated flap at phi(0) = -U b_phi / omega^2 with
// every velocity zero, then settled on its periodic flap by simulated periods (plugin
// settleOnPeriodicFlap: the flap re-centred on its cycle mean, the body kept at rest), then the
// guesses given by coordinate name. Models without a cyclic coordinate (a forced pendulum) have no
// drift condition: U is the given or the model's amplitude and only periodicity is solved.
//
//   HoverOrbitOptions o;  o.U_guess = averaged_trim.U;  o.threads = 2;
//   FlapPeriodMap map(FlapVectorField(model), {.steps_per_period = 200, .threads = 2});
//   HoverOrbit orbit = solveHoverOrbit(map, o);
//   orbit.U, orbit.x0, orbit.residual (x(T) - x(0), full state), orbit.mean_flap
//
// Scales: unknowns and residuals in the field's coordinate scales (1 rad, the span R,
// Omega times those), U in units of its guess; converged when every scaled residual entry is
// <= accuracy. Non-convergence throws ShootingError with the last iterate (message: largest
// residual and why it stopped).
#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "periodic/adapter/flap_period_map.h"
#include "periodic/adapter/orbit_structure.h"
#include "periodic/core/shooting.h"
#include "plugin/coordinate_values.h"

namespace flapbody::periodic {

struct HoverOrbitOptions {
  std::optional<double> U;        ///< fixed U per actuated joint: no trim
  std::optional<double> U_guess;  ///< initial U of the trim (default: eq. 19)
  /// Guesses for the state at t = 0 by coordinate name, SI units; a cyclic coordinate's value
  /// places the orbit.
  CoordinateValues initial;
  double accuracy = 1e-10;   ///< scaled residual tolerance
  bool use_symmetry = true;  ///< solve in the symmetric subspace when the model is symmetric
  int settle_periods = 12;   ///< at most this many settling periods for the guess
  int max_iterations = 30;
  /// Progress lines ("orbit: iteration 3, scaled residual 2.1e-07").
  std::function<void(const std::string&)> progress;
};

struct HoverOrbit {
  std::vector<std::string> state_names;
  double period = 0;
  Eigen::VectorXd x0;          ///< x*(0), dimension n
  Eigen::VectorXd x_T;         ///< x(T) from x*(0)
  Eigen::VectorXd residual;    ///< x(T) - x(0), dimension n (cyclic entries: net drift)
  double scaled_residual = 0;  ///< max_i |residual_i| / scale_i over the imposed entries
  double U = 0;                ///< per actuated joint [N m]
  double U_guess = 0;
  bool trimmed = false;   ///< U solved from the drift condition
  Eigen::VectorXd guess;  ///< x at the start of Newton (dimension n)
  OrbitStructure structure;
  bool solved_symmetric = false;
  std::vector<int> sigma0;             ///< branches at t = 0
  std::vector<double> reversal_times;  ///< in [0, T), all switches
  std::vector<double> mean_flap;       ///< per switch: (max + min) / 2 of its flap angle [rad]
  std::vector<double> flap_amplitude;  ///< per switch: (max - min) / 2 [rad]
  ShootingResult shooting;
  long evaluations = 0;  ///< model evaluations of the whole solve
};

/// Solves for the orbit (file comment). Throws ShootingError on non-convergence,
/// CoordinateError for a name in `initial` that the state does not have (listing the names), a
/// name given twice or a value that is not finite, std::invalid_argument for a model without
/// actuated joints, SwitchedFlowError from a failed period (chatter, non-finite).
HoverOrbit solveHoverOrbit(FlapPeriodMap& map, const HoverOrbitOptions& options = {});

/// Mean and amplitude ((max + min) / 2, (max - min) / 2) of coordinate i over samples.
std::pair<double, double> sampledMeanAndAmplitude(const std::vector<FlowSample>& samples, int i);

}  // namespace flapbody::periodic
