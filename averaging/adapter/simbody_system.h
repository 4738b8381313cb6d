#pragma once
// The Simbody adapter: a built FlapModel as the switched control-affine mechanical system of
// averaging/core/switched_mechanical_system.h (docs/theory/AVERAGING.md §2,
// paper eq. 6):
//   x = [free q; free u] in FlapModel::getStateNames() order (locked, fixed and prescribed
//       coordinates, the wing pitch of schedule="reversal" among them, are not states),
//   f(x, sigma, tau, speed model) = [q-dot; u-dot] after realize(Acceleration), with each
//       switched wing's stroke branch forced to sigma (eta = alpha_m for +1, pi - alpha_m for
//       -1), the constant input tau on every actuated joint (the InputSettings override), and
//       the strip speed model of the aerodynamics (Physical |v_p|, or Branch sigma (v_p . e_s)),
//   so that Z(x) = f(x, sigma, 0) and Y(x) = f(x, sigma, 1) - f(x, sigma, 0) exactly: the
//   generalized force enters the dynamics linearly.
// Switches (switch_u): one per wing with schedule="reversal" whose flap joint is free (a wing
// whose flap joint is held fixed is skipped; schedule="free" wings have no switch), in
// wing order, the index of its flap rate in the free u. Wings without a switch keep their
// stroke branch (the default +1) and the physical |v_p| under the Branch speed model.
//
// Cost: evaluate() writes x into one State it owns and realizes it to Acceleration; nothing
// below Stage::Time is invalidated. A branch change costs a Time-stage realization plus
// System::prescribe() of the pitch q (plugin/stroke_reversal.h), not the Instance-stage cost
// of a lock change; an unchanged branch costs nothing. One evaluate costs about one
// realize(Acceleration): 10 us for the hawkmoth, about 1 us more when both wings change branch
// (tests/adapter/test_simbody_system.cpp, EvaluateCost).
//
// Scales (per coordinate, for finite-difference steps; SimbodySystemOptions):
//   positions: 1 rad for angles; the length reference L for translations,
//     L = the longest wing's span R (a body length: the hawkmoth's R = 51.9 mm against its
//     49 mm body), or 1 m for a model without wings;
//   velocities: the position scale times the rate reference Omega, i.e. one time scale
//     1/Omega for every coordinate: Omega = sqrt(2 g / k_L), the hover flap-rate amplitude of
//     plugin/hover_figures.h (172 rad/s for the hawkmoth: flap and body rates 172 rad/s,
//     heave 8.9 m/s = the wing-tip speed), or sqrt(g / L) without wings (a pendulum's rate).
//   These are the sizes at which the fields change by O(1): the aerodynamics varies on the
//   scale of the wing speed, which body velocities are compared with through v_p.
#include <Eigen/Dense>
#include <string>
#include <utility>
#include <vector>

#include "averaging/core/switched_mechanical_system.h"
#include "plugin/coordinate_values.h"
#include "plugin/flap_model.h"

namespace flapbody::averaging {

struct SimbodySystemOptions {
  double length_scale = 0;  ///< L [m] for translations; <= 0: the default above
  double rate_scale = 0;    ///< Omega [rad/s]; <= 0: the default above
};

/// The system of a built model (see the file comment). The returned evaluate holds the model
/// (a shared handle) and its own State; it is not re-entrant (one thread), and copies of the
/// returned struct share that State (call makeSwitchedSystem again for an independent one).
/// Under SpeedModel::Physical sigma selects only the wing pitch; under Branch it is also the
/// sign of each switched wing's strip speed sigma (v_p . e_s). Throws
/// std::invalid_argument (from evaluate) for an x or sigma of the wrong size, or a sigma entry
/// other than +1/-1.
SwitchedMechanicalSystem makeSwitchedSystem(const FlapModel& model,
                                            const SimbodySystemOptions& options = {});

/// The wing (FlapModel::getWing index) of each switch of makeSwitchedSystem, in switch order.
std::vector<int> getSwitchWings(const FlapModel& model);

/// The length reference L and rate reference Omega that makeSwitchedSystem uses.
struct SimbodyScales {
  double length = 1;  ///< [m]
  double rate = 1;    ///< [rad/s]
};
SimbodyScales getScales(const FlapModel& model, const SimbodySystemOptions& options = {});

/// Index in x of a coordinate name; throws std::invalid_argument listing the names.
int findCoordinate(const SwitchedMechanicalSystem& sys, const std::string& name);

/// The operating point: the zero state (all positions and velocities zero: the paper's
/// choice), with the coordinates given in `at` set (any coordinate of sys.names, positions or
/// velocities, SI units). Throws CoordinateError (plugin/coordinate_values.h) naming the
/// "operating point coordinate" for an unknown name (listing the names), a name given twice or
/// a value that is not finite.
Eigen::VectorXd getOperatingPoint(const SwitchedMechanicalSystem& sys,
                                  const CoordinateValues& at = {});

}  // namespace flapbody::averaging
