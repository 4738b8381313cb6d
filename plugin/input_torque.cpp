#include "plugin/input_torque.h"

#include <cmath>

namespace flapbody {

double InputSettings::calcScheduledTorque(double t) const {
  double tau = bias + amplitude * std::cos(omega * t);
  for (size_t k = 0; k < harmonics_cos.size(); ++k)
    tau += harmonics_cos[k] * std::cos((k + 1) * omega * t);
  for (size_t k = 0; k < harmonics_sin.size(); ++k)
    tau += harmonics_sin[k] * std::sin((k + 1) * omega * t);
  return tau;
}

double InputSettings::calcTorque(double t) const {
  return override_active ? override_value : calcScheduledTorque(t);
}

InputTorqueImpl::InputTorqueImpl(const SimTK::GeneralForceSubsystem& forces,
                                 std::vector<SimTK::MobilizedBodyIndex> actuated,
                                 InputSettings defaults)
    : forces_(forces), actuated_(std::move(actuated)), defaults_(std::move(defaults)) {}

void InputTorqueImpl::realizeTopology(SimTK::State& s) const {
  settings_ix_ = forces_.allocateDiscreteVariable(s, SimTK::Stage::Dynamics,
                                                  new SimTK::Value<InputSettings>(defaults_));
}

const InputSettings& InputTorqueImpl::getSettings(const SimTK::State& s) const {
  return SimTK::Value<InputSettings>::downcast(forces_.getDiscreteVariable(s, settings_ix_));
}

InputSettings& InputTorqueImpl::updSettings(SimTK::State& s) const {
  return SimTK::Value<InputSettings>::updDowncast(forces_.updDiscreteVariable(s, settings_ix_));
}

void InputTorqueImpl::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                                SimTK::Vector_<SimTK::Vec3>&,
                                SimTK::Vector& mobility_forces) const {
  const double tau = getSettings(s).calcTorque(s.getTime());
  const auto& matter = forces_.getMultibodySystem().getMatterSubsystem();
  for (auto ix : actuated_)
    matter.getMobilizedBody(ix).applyOneMobilityForce(s, 0, tau, mobility_forces);
}

}  // namespace flapbody
