#include "simulation_arrays.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

namespace py = pybind11;

namespace flapbody::python {

namespace {

using Array = py::array_t<double, py::array::c_style>;

// One per-wing load figure as an (n, wings) array.
template <class Get>
Array perWing(const SimulationResult& r, Get get) {
  const py::ssize_t n = r.samples.size(), w = r.wing_names.size();
  Array a({n, w});
  auto v = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i)
    for (py::ssize_t k = 0; k < w; ++k) v(i, k) = get(r.samples[i].loads[k]);
  return a;
}

}  // namespace

py::dict simulationArrays(const SimulationResult& r) {
  const py::ssize_t n = r.samples.size();
  const py::ssize_t states = r.state_names.size(), wings = r.wing_names.size();
  Array t(n), tau(n), com(n), x({n, states}), eta({n, wings}), force({n, wings, py::ssize_t(3)});
  auto tv = t.mutable_unchecked<1>(), tauv = tau.mutable_unchecked<1>();
  auto comv = com.mutable_unchecked<1>();
  auto xv = x.mutable_unchecked<2>(), etav = eta.mutable_unchecked<2>();
  auto fv = force.mutable_unchecked<3>();
  for (py::ssize_t i = 0; i < n; ++i) {
    const Sample& s = r.samples[i];
    tv(i) = s.time;
    tauv(i) = s.tau;
    comv(i) = s.com_height;
    for (py::ssize_t k = 0; k < states; ++k) xv(i, k) = s.x[k];
    for (py::ssize_t k = 0; k < wings; ++k) {
      etav(i, k) = s.eta[k];
      for (int c = 0; c < 3; ++c) fv(i, k, c) = s.loads[k].force_in_ground[c];
    }
  }
  py::dict d;
  d["t"] = t;
  d["x"] = x;
  d["eta"] = eta;
  d["tau"] = tau;
  d["force"] = force;
  d["lift"] = perWing(r, [](const WingLoads& l) { return l.lift; });
  d["drag"] = perWing(r, [](const WingLoads& l) { return l.drag; });
  d["normal"] = perWing(r, [](const WingLoads& l) { return l.normal; });
  d["center_of_pressure"] = perWing(r, [](const WingLoads& l) { return l.center_of_pressure; });
  d["flap_moment"] = perWing(r, [](const WingLoads& l) { return l.flap_moment; });
  d["com_height"] = com;
  d["reversal_times"] = Array(r.reversal_times.size(), r.reversal_times.data());
  d["state_names"] = r.state_names;
  d["wing_names"] = r.wing_names;
  return d;
}

}  // namespace flapbody::python
