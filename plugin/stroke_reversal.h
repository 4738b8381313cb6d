#pragma once
// Wing pitch locked to the stroke-reversal schedule of the paper (above its eq. 1):
//   eta = alpha_m while phi-dot > 0 (downstroke), eta = pi - alpha_m while phi-dot < 0,
// switched exactly at the event-located zero crossings of phi-dot; generalized speeds are
// continuous through a flip (the wing's centre of mass jumps with no impulse: docs/theory/MODEL.md
// §7.3).
//
// The lock is a Motion::Custom prescribing the pitch q from a discrete "stroke sign"
// variable that invalidates Stage::Time only. A flip therefore costs a Time-stage
// realization plus System::prescribe(), not the Instance-stage change of lockAt()
// (about 4x a plain realize: docs/theory/SIMBODY_ON_DEBIAN.md item 8). Code that writes a state
// itself must call setStrokeSign() (or System::prescribe()) so that q of the pitch joint follows.
#include <Simbody.h>

#include <string>
#include <vector>

namespace flapbody {

/// Motion of a wing-pitch mobilizer: q = alpha_m (sign +1) or pi - alpha_m (sign -1).
class PitchScheduleMotionImpl : public SimTK::Motion::Custom::Implementation {
 public:
  PitchScheduleMotionImpl(const SimTK::SimbodyMatterSubsystem& matter, double alpha_m,
                          int initial_sign);

  SimTK::Motion::Level getLevel(const SimTK::State&) const override {
    return SimTK::Motion::Position;
  }
  void calcPrescribedPosition(const SimTK::State& s, int nq, SimTK::Real* q) const override;
  void calcPrescribedPositionDot(const SimTK::State& s, int nq, SimTK::Real* qdot) const override;
  void calcPrescribedPositionDotDot(const SimTK::State& s, int nq,
                                    SimTK::Real* qdotdot) const override;
  void realizeTopology(SimTK::State& s) const override;

  int getSign(const SimTK::State& s) const;
  /// Sets the branch; the caller must prescribe() before using q (setStrokeSign does).
  void setSign(SimTK::State& s, int sign) const;
  double getEta(int sign) const { return sign > 0 ? alpha_m_ : SimTK::Pi - alpha_m_; }
  double getAlphaM() const { return alpha_m_; }

 private:
  const SimTK::SimbodyMatterSubsystem& matter_;
  double alpha_m_;
  int initial_sign_;
  mutable SimTK::DiscreteVariableIndex sign_ix_;  // set once, at topology
};

/// Sets the stroke sign of a wing and re-prescribes the locked pitch q (Stage::Time).
void setStrokeSign(const SimTK::MultibodySystem& system, const PitchScheduleMotionImpl& motion,
                   SimTK::State& s, int sign);

/// Event handler for one direction of one wing's phi-dot zero crossing: rising crossings
/// set the downstroke branch (+1), falling crossings the upstroke branch (-1). Transitions
/// away from exactly zero (a start at phi-dot = 0) are not reported by Simbody, so a
/// simulation started at rest on the switching surface keeps its initial branch.
class StrokeReversalHandler : public SimTK::TriggeredEventHandler {
 public:
  /// chatter_window [s]: if this handler fires kMaxFlipsPerWindow times within that
  /// window, the wing is sliding on the switching surface (both sides of phi-dot = 0 push
  /// back to it: Zeno switching of the paper's pitch rule, e.g. with too small an input);
  /// the handler then terminates the integration and isChattering() reports it.
  StrokeReversalHandler(const SimTK::MultibodySystem& system,
                        SimTK::MobilizedBodyIndex flap_mobilizer,
                        const PitchScheduleMotionImpl& motion, int new_sign,
                        double localization_window, double chatter_window);
  static constexpr int kMaxFlipsPerWindow = 8;

  SimTK::Real getValue(const SimTK::State& s) const override;
  void handleEvent(SimTK::State& s, SimTK::Real accuracy, bool& should_terminate) const override;

  /// Diagnostics only (never read by a realization): times at which this handler fired.
  const std::vector<double>& getFlipTimes() const { return flip_times_; }
  void clearFlipTimes() const {
    flip_times_.clear();
    chattering_ = false;
  }
  bool isChattering() const { return chattering_; }

 private:
  const SimTK::MultibodySystem& system_;
  SimTK::MobilizedBodyIndex flap_;
  const PitchScheduleMotionImpl& motion_;
  int new_sign_;
  double chatter_window_;
  mutable std::vector<double> flip_times_;
  mutable bool chattering_ = false;
};

}  // namespace flapbody
