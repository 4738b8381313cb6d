#include "plugin/stroke_reversal.h"

namespace flapbody {

PitchScheduleMotionImpl::PitchScheduleMotionImpl(const SimTK::SimbodyMatterSubsystem& matter,
                                                 double alpha_m, int initial_sign)
    : matter_(matter), alpha_m_(alpha_m), initial_sign_(initial_sign >= 0 ? 1 : -1) {}

void PitchScheduleMotionImpl::realizeTopology(SimTK::State& s) const {
  sign_ix_ =
      matter_.allocateDiscreteVariable(s, SimTK::Stage::Time, new SimTK::Value<int>(initial_sign_));
}

int PitchScheduleMotionImpl::getSign(const SimTK::State& s) const {
  return SimTK::Value<int>::downcast(matter_.getDiscreteVariable(s, sign_ix_));
}

void PitchScheduleMotionImpl::setSign(SimTK::State& s, int sign) const {
  SimTK::Value<int>::updDowncast(matter_.updDiscreteVariable(s, sign_ix_)) = sign >= 0 ? 1 : -1;
}

void PitchScheduleMotionImpl::calcPrescribedPosition(const SimTK::State& s, int nq,
                                                     SimTK::Real* q) const {
  for (int i = 0; i < nq; ++i) q[i] = getEta(getSign(s));
}
void PitchScheduleMotionImpl::calcPrescribedPositionDot(const SimTK::State&, int nq,
                                                        SimTK::Real* qdot) const {
  for (int i = 0; i < nq; ++i) qdot[i] = 0;
}
void PitchScheduleMotionImpl::calcPrescribedPositionDotDot(const SimTK::State&, int nq,
                                                           SimTK::Real* qdotdot) const {
  for (int i = 0; i < nq; ++i) qdotdot[i] = 0;
}

void setStrokeSign(const SimTK::MultibodySystem& system, const PitchScheduleMotionImpl& motion,
                   SimTK::State& s, int sign) {
  motion.setSign(s, sign);
  system.realize(s, SimTK::Stage::Time);
  system.prescribe(s);
}

StrokeReversalHandler::StrokeReversalHandler(const SimTK::MultibodySystem& system,
                                             SimTK::MobilizedBodyIndex flap_mobilizer,
                                             const PitchScheduleMotionImpl& motion, int new_sign,
                                             double localization_window, double chatter_window)
    : SimTK::TriggeredEventHandler(SimTK::Stage::Velocity),
      system_(system),
      flap_(flap_mobilizer),
      motion_(motion),
      new_sign_(new_sign),
      chatter_window_(chatter_window) {
  getTriggerInfo().setTriggerOnRisingSignTransition(new_sign > 0);
  getTriggerInfo().setTriggerOnFallingSignTransition(new_sign < 0);
  getTriggerInfo().setRequiredLocalizationTimeWindow(localization_window);
}

SimTK::Real StrokeReversalHandler::getValue(const SimTK::State& s) const {
  return system_.getMatterSubsystem().getMobilizedBody(flap_).getOneU(s, 0);
}

void StrokeReversalHandler::handleEvent(SimTK::State& s, SimTK::Real,
                                        bool& should_terminate) const {
  should_terminate = false;
  if (motion_.getSign(s) == new_sign_) return;
  flip_times_.push_back(s.getTime());
  setStrokeSign(system_, motion_, s, new_sign_);
  const size_t n = flip_times_.size();
  if (n >= static_cast<size_t>(kMaxFlipsPerWindow) &&
      flip_times_.back() - flip_times_[n - kMaxFlipsPerWindow] < chatter_window_) {
    chattering_ = true;
    should_terminate = true;
  }
}

}  // namespace flapbody
