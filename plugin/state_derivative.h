#pragma once
// The switched vector field of a FlapModel on one Simbody State, the piece the averaging
// adapter (averaging/adapter/simbody_system.h, x' = F(x, tau, sigma)) and the periodic adapter
// (periodic/adapter/flap_vector_field.h, x' = f(t, x, sigma)) share (docs/theory/MODEL.md §8.2;
// the paper's eq. 1 in the form of its eq. 6, x' = Z(x) + Y(x) tau(t), with
// the wing pitch locked on the stroke branch):
//
//   x = [free q; free u] in FlapModel::getStateNames() order (size nq + nu),
//   sigma_k = +1 (downstroke: pitch eta = alpha_m) or -1 (upstroke: eta = pi - alpha_m) for
//     switch k, one switch per wing of getReversalWings() (schedule="reversal" on a free flap
//     joint, in wing order); the flap rate phi-dot of that wing is the switching function,
//   f = [q-dot; u-dot] of the free coordinates after realize(Acceleration).
//
//   SimTK::State s = model.getDefaultState();
//   const std::vector<int> wings = getReversalWings(model);   // {0, 1} for the hawkmoth
//   model.updInput(s).amplitude = 2.1e-3;                     // the caller's input (eq. 7)
//   setFreeState(model, s, x);                                // x: nq + nu entries
//   setSwitchBranches(model, s, wings, {1, 1});               // both wings on the downstroke
//   Eigen::VectorXd xdot = calcFreeStateDerivative(model, s); // nq + nu entries
//
// The input torque (the model's own schedule tau(t) at the State's time, or a constant
// override) and the aerodynamic speed model are the caller's: they are set on the State before
// calcFreeStateDerivative. Writes invalidate only what changed, so that a caller that moves u at
// fixed q and sigma (the averaging adapter's exact pullback) re-realizes from Stage::Velocity.
// Cost: one realize(Acceleration) (about 10 us for the hawkmoth); a branch change adds a
// Time-stage realization and System::prescribe().
#include <Eigen/Dense>
#include <vector>

#include "plugin/flap_model.h"

namespace flapbody {

/// The wings whose stroke reversal is a switch of the vector field: a pitch joint with
/// schedule="reversal" (WingInfo::pitch_motion) and a free flap joint, in wing order.
std::vector<int> getReversalWings(const FlapModel& model);

/// Sets the free q and u of `s` from x = [free q; free u] (size nq + nu); locked and prescribed
/// entries are untouched. The q (u) block is written only if some entry differs bitwise from the
/// State's: updQ() invalidates Stage::Position and updU() Stage::Velocity even for equal values.
/// Throws std::invalid_argument for a wrong size of x.
void setFreeState(const FlapModel& model, SimTK::State& s, const Eigen::VectorXd& x);

/// Puts the wing of switch k (wings[k], a FlapModel wing index) on branch sigma[k] (+1: pitch
/// alpha_m, -1: pi - alpha_m); other wings keep theirs. Re-prescribes the pitch q once, only if
/// a branch changed (FlapModel::setStrokeSigns). Throws std::invalid_argument if sigma and wings
/// differ in size or sigma has an entry other than +1 or -1.
void setSwitchBranches(const FlapModel& model, SimTK::State& s, const std::vector<int>& wings,
                       const std::vector<int>& sigma);

/// Realizes `s` to Stage::Acceleration and returns [q-dot; u-dot] of the free coordinates
/// (size nq + nu, the order of x).
Eigen::VectorXd calcFreeStateDerivative(const FlapModel& model, SimTK::State& s);

}  // namespace flapbody
