#pragma once
// A SimulationResult's time histories as numpy arrays, each filled once from the samples
// (the only copy: numpy owns the buffers, Python gets them without another copy):
//   t (n,), x (n, states) in FlapModel::getStateNames() order, eta (n, wings), tau (n,),
//   force (n, wings, 3) in ground axes, lift, drag, normal, center_of_pressure,
//   flap_moment (n, wings), com_height (n,), reversal_times (r,).
#include <pybind11/pybind11.h>

#include "plugin/simulation.h"

namespace flapbody::python {

pybind11::dict simulationArrays(const SimulationResult& r);

}  // namespace flapbody::python
