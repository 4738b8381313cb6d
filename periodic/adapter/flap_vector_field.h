#pragma once
// The time-periodic switched vector field of a built FlapModel, the object the period map
// integrates (docs/theory/AVERAGING.md §9.1; docs/theory/MODEL.md §6, §7):
//   x' = f(t, x, sigma),  x = [free q; free u] in FlapModel::getStateNames() order,
//   f = [q-dot; u-dot] after realize(Acceleration) with the State's time t, its free q and u
//       set from x, each switched wing's stroke branch set to sigma_k (eta = alpha_m for +1,
//       pi - alpha_m for -1), and the model's own input tau(t) = tau_0 + U cos(omega t) +
//       harmonics on every actuated joint (paper eq. 7), U settable (setAmplitude),
//   g_k(t, x) = the flap rate phi-dot of switched wing k (its stroke reverses where g_k = 0:
//       sigma_k becomes the sign of g_k after the crossing).
// This is the same model as plugin/simulation.h's simulate() (its RK-Merson integration with
// the StrokeReversalHandler events), written as a function so that a fixed-step integrator
// with located events (periodic/core/switched_flow.h) gives every perturbed period run the
// same step sequence, as finite differences for the monodromy matrix need.
//
//   FlapVectorField field(model);          // owns one State; not re-entrant
//   field.setAmplitude(2.1e-3);            // U per actuated joint [N m]
//   Eigen::VectorXd xdot = field.evaluate(0.0, x0, {1, 1});   // both wings on the downstroke
//   SwitchedOde ode = makeSwitchedOde(field);                   // for periodic/core
//
// Switches: one per wing with schedule="reversal" whose flap joint is free (the same rule as
// the averaging adapter), in wing order. Wings without a switch keep their default branch.
//
// Scales (getScale, per coordinate: for finite-difference steps and error weights): 1 rad
// for angles, the longest wing's span R for translations (1 m without wings); velocities the
// position scale times Omega = sqrt(2 g / k_L), the hover flap-rate amplitude (172 rad/s for
// the hawkmoth), or sqrt(g / L) without wings. Identical to the averaging adapter's scales so
// that the two sides of a comparison weigh coordinates alike.
//
// Cost: one evaluate is one realize(Acceleration) of the model (about 10 us for the
// hawkmoth); a branch change adds a Time-stage realization and System::prescribe().
#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "periodic/core/switched_flow.h"
#include "plugin/flap_model.h"

namespace flapbody::periodic {

struct FlapFieldOptions {
  double length_scale = 0;  ///< L [m] for translations; <= 0: the default of the file comment
  double rate_scale = 0;    ///< Omega [rad/s]; <= 0: the default of the file comment
};

class FlapVectorField {
 public:
  /// Throws std::invalid_argument for a model without a stroke (no period).
  explicit FlapVectorField(const FlapModel& model, const FlapFieldOptions& options = {});

  const FlapModel& getModel() const;
  int size() const;  ///< n = nq + nu
  int getNumFreeQ() const;
  const std::vector<std::string>& getNames() const;
  /// Per-coordinate scale (n), see the file comment.
  const Eigen::VectorXd& getScale() const;
  /// Omega [rad/s]: the rate reference of the scales (x-dot of coordinate i matters at
  /// getScale()[i] * Omega).
  double getRateScale() const;

  double getOmega() const;   ///< [rad/s]
  double getPeriod() const;  ///< T = 2 pi / omega [s]
  double getAmplitude() const;
  void setAmplitude(double U);       ///< U per actuated joint [N m]
  double getTorque(double t) const;  ///< tau(t) on each actuated joint [N m]

  int getNumSwitches() const;
  const std::vector<int>& getSwitchWings() const;       ///< FlapModel wing index per switch
  const std::vector<int>& getSwitchIndex() const;       ///< index in x of each switch's flap rate
  const std::vector<int>& getSwitchAngleIndex() const;  ///< index in x of each switch's flap angle
  /// Index in x of each actuated joint's free q (size = actuated joints that are free).
  const std::vector<int>& getActuatedQIndex() const;

  /// f(t, x, sigma) (size n). x: n entries; sigma: getNumSwitches() entries, each +1 or -1.
  /// Throws std::invalid_argument for wrong sizes or sigma entries.
  Eigen::VectorXd evaluate(double t, const Eigen::VectorXd& x, const std::vector<int>& sigma);
  /// g_k(t, x) = the flap rate of switch k.
  double switching(int k, double t, const Eigen::VectorXd& x) const;
  /// A State of the model at (t, x, sigma) with this field's input amplitude, realized to
  /// Velocity (for plugin simulate() comparisons and sampling loads).
  SimTK::State makeState(double t, const Eigen::VectorXd& x, const std::vector<int>& sigma) const;

  long getEvaluations() const;

  /// An independent field on a separately built model (same description, options and U):
  /// for another thread. Simbody systems are independent objects; one field per thread.
  FlapVectorField cloneForThread() const;

 private:
  struct Impl;
  std::shared_ptr<Impl> impl_;
};

/// The field as the core's switched ODE (periodic/core/switched_flow.h): derivative = evaluate,
/// switching_function = switching. The ODE holds a shared handle to the field's State: use it
/// from one thread, and not concurrently with the field itself.
SwitchedOde makeSwitchedOde(const FlapVectorField& field);

}  // namespace flapbody::periodic
