#pragma once
// `flapbody sweep --floquet`: the hover periodic orbit and its Floquet multipliers and exponents
// at one sweep point (periodic/adapter/hover_orbit.h, hover_floquet.h), as the journal's
// "floquet" object. The averaged trim's U is the orbit's initial guess (docs/theory/AVERAGING.md
// §9.2); the orbit is solved on the full model as simulated (fixed-step RK4 with located reversals,
// the period map's default 200 steps per period) and the monodromy Phi by differences with the
// default step study (100, 200, 400 steps per period), whose integration error is part of
// every multiplier's error. One thread per point: the sweep's jobs are the parallelism.
//
//   nlohmann::json f = calcSweepFloquet(model, averaged_trim.U);
//   f["status"]: "ok" or "error" (f["error"]: why, e.g. the shooting did not converge)
//   f["multipliers"], f["exponents"]: [re, im] pairs sorted by |mu| descending (dimension n)
#include <nlohmann/json.hpp>

#include "plugin/flap_model.h"

namespace flapbody::app {

/// Never throws for a failed orbit or monodromy: the failure is the object's "error".
nlohmann::json calcSweepFloquet(const FlapModel& model, double U_guess);

}  // namespace flapbody::app
