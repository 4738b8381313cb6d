// _flapbody: the compiled part of the Python package flapbody (python/flapbody/). It runs the
// CLI's subcommands in-process (command_runner.h), hands simulations over as numpy arrays
// (simulation_arrays.h), generates URDFs from morphologies and evaluates sweep points
// (sweep_points.h). The Python layer checks arguments and wraps the documents in result
// objects.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "command_runner.h"
#include "generate.h"
#include "simulation_arrays.h"
#include "sweep_points.h"

namespace py = pybind11;
using namespace flapbody::python;

PYBIND11_MODULE(_flapbody, m) {
  m.doc() = "Compiled core of flapbody (use the flapbody package, not this module).";
  registerErrors(m);
  m.def(
      "run_command",
      [](const std::vector<std::string>& args, py::object progress) {
        CommandOutput out = runCommand(args, std::move(progress));
        py::object arrays = py::none();
        if (out.simulation) arrays = simulationArrays(*out.simulation);
        return py::make_tuple(out.json, arrays);
      },
      py::arg("args"), py::arg("progress") = py::none(),
      "Runs `flapbody ARGS` in-process; returns (the --json document, simulation arrays or "
      "None).");
  m.def("generate_urdf", &generateUrdf, py::arg("morphology_json"), py::arg("source"),
        "URDF text of a morphology given as JSON text; `source` names it in messages.");
  m.def("generate_urdf_file", &generateUrdfFile, py::arg("path"),
        "URDF text of the morphology JSON file `path`.");
  registerSweepPoints(m);
}
