#pragma once
// The points of a `flapbody sweep`, one at a time, for the Python sweep (python/flapbody/
// sweep.py) that runs them as Dask tasks. A plan is built from the CLI's own sweep arguments,
// so its checks, its "sweep" identity and every journal line are the command's:
//
//   plan = _flapbody.SweepPlan(["sweep", "urdf/hawkmoth.urdf", "--param", "alpha_m",
//                               "--from", "30", "--to", "60", "--steps", "4"])
//   plan.identity, plan.steps, plan.values   # the "sweep" object, N, the N values
//   plan.point(2)                            # the journal line of point 2 (GIL released)
#include <pybind11/pybind11.h>

namespace flapbody::python {

void registerSweepPoints(pybind11::module_& m);

}  // namespace flapbody::python
