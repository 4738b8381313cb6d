#pragma once
// The flap input torque (paper eq. 7, generalized): on every actuated joint
//   tau(t) = tau_0 + U cos(omega t) + sum_k (a_k cos(k omega t) + b_k sin(k omega t)),
// U per joint (per wing; the paper's U is the total over both wings).
//
// Everything that can change between evaluations lives in a discrete state variable
// (docs/theory/SIMBODY_ON_DEBIAN.md item 9): the input settings, and an override that replaces
// tau(t) by a constant. The override is how the averaging adapter extracts the control-affine split
// of eq. 6: Z(x) = f(x, tau = 0), Y(x) = f(x, tau = 1) - f(x, tau = 0).
// Changing either invalidates Stage::Dynamics only, so trim iterations stay cheap.
#include <Simbody.h>

#include <vector>

namespace flapbody {

/// The periodic input, in SI units. omega in rad/s; torques in N m per actuated joint.
struct InputSettings {
  double omega = 0;
  double amplitude = 0;               ///< U
  double bias = 0;                    ///< tau_0
  std::vector<double> harmonics_cos;  ///< a_k, k = 1..
  std::vector<double> harmonics_sin;  ///< b_k, k = 1..
  bool override_active = false;       ///< true: tau = override_value for all t
  double override_value = 0;

  /// tau(t) [N m], honouring the override.
  double calcTorque(double t) const;
  /// tau(t) of the schedule itself (override ignored).
  double calcScheduledTorque(double t) const;
};

/// Force::Custom implementation applying tau(t) as a mobility force on each actuated
/// 1-DOF mobilizer. Owned by Simbody through its Force::Custom handle.
class InputTorqueImpl : public SimTK::Force::Custom::Implementation {
 public:
  InputTorqueImpl(const SimTK::GeneralForceSubsystem& forces,
                  std::vector<SimTK::MobilizedBodyIndex> actuated, InputSettings defaults);

  const InputSettings& getSettings(const SimTK::State& s) const;
  InputSettings& updSettings(SimTK::State& s) const;  ///< invalidates Stage::Dynamics
  const std::vector<SimTK::MobilizedBodyIndex>& getActuated() const { return actuated_; }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces,
                 SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  void realizeTopology(SimTK::State& s) const override;

 private:
  const SimTK::GeneralForceSubsystem& forces_;
  std::vector<SimTK::MobilizedBodyIndex> actuated_;
  InputSettings defaults_;
  mutable SimTK::DiscreteVariableIndex settings_ix_;  // set once, at topology
};

}  // namespace flapbody
