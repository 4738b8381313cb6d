#pragma once
// Runs one flapbody subcommand in-process, exactly as the command line would, and returns
// what it printed with --json as a Python dict:
//
//   CommandOutput out = runCommand({"stability", "urdf/hawkmoth.urdf", "--json"}, progress);
//   // out.json == json.loads(`flapbody stability urdf/hawkmoth.urdf --json`)
//
// The work runs with the GIL released. Progress lines (the ones the CLI writes on stderr) go
// to `progress` (a Python callable or None) with the GIL held; between them pending signals
// are checked, so Ctrl-C (KeyboardInterrupt) or an exception raised by the callback stops
// the command at its next progress point and propagates unchanged.
// Errors keep the CLI's messages: ModelError -> flapbody.ModelError (a ValueError),
// ShootingError -> flapbody.ShootingError (a RuntimeError), std::invalid_argument and
// command-line parse errors -> ValueError, other std::exception -> RuntimeError.
#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <vector>

#include "plugin/simulation.h"

namespace flapbody::python {

struct CommandOutput {
  pybind11::object json;                       ///< the --json document
  std::optional<SimulationResult> simulation;  ///< `simulate` only
};

CommandOutput runCommand(const std::vector<std::string>& args, pybind11::object progress);

/// Registers flapbody.ModelError and flapbody.ShootingError on `m` and their translators.
void registerErrors(pybind11::module_& m);

}  // namespace flapbody::python
