#include "command_runner.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <memory>

#include "apps/app_common.h"
#include "json_to_python.h"
#include "periodic/core/shooting.h"
#include "plugin/model_error.h"

namespace py = pybind11;

namespace flapbody::python {

namespace {

// Thrown from a progress point to unwind the command; deliberately not a std::exception, so
// that code catching std::exception on the way (a sweep point, a comparison) lets it pass.
struct Interrupted {};

// Only the subcommand asked for: the other subcommands' options would be built for nothing.
void registerCommand(CLI::App& app, const std::string& name) {
  static const std::pair<const char*, void (*)(CLI::App&)> kCommands[] = {
      {"generate", app::registerGenerate},   {"info", app::registerInfo},
      {"simulate", app::registerSimulate},   {"trim", app::registerTrim},
      {"stability", app::registerStability}, {"orbit", app::registerOrbit},
      {"floquet", app::registerFloquet},     {"convergence", app::registerConvergence},
      {"sweep", app::registerSweep}};
  for (const auto& [command, add] : kCommands)
    if (name == command) return add(app);
  throw std::invalid_argument("unknown command '" + name + "'");
}

}  // namespace

CommandOutput runCommand(const std::vector<std::string>& args, py::object progress) {
  if (args.empty()) throw std::invalid_argument("no command");
  CLI::App app{"flapbody"};
  app.require_subcommand(1);
  registerCommand(app, args.front());
  app::CommandCapture capture;
  // The Python error (KeyboardInterrupt, the callback's own) raised at a progress point.
  auto pending = std::make_shared<std::optional<py::error_already_set>>();
  capture.progress = [progress, pending](const std::string& line) {
    py::gil_scoped_acquire gil;
    if (!progress.is_none()) {
      try {
        progress(line);
      } catch (py::error_already_set& e) {
        *pending = std::move(e);
        throw Interrupted{};
      }
    }
    if (PyErr_CheckSignals() != 0) {
      *pending = py::error_already_set();
      throw Interrupted{};
    }
  };
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses from the back
  try {
    py::gil_scoped_release release;
    app::ScopedCapture scope(capture);
    app.parse(reversed);
  } catch (const Interrupted&) {
    if (*pending) throw std::move(**pending);
    throw std::runtime_error("interrupted");
  } catch (const CLI::ParseError& e) {
    throw std::invalid_argument(std::string(e.what()));
  }
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C after the last point
  if (!capture.json) throw std::runtime_error(args.front() + ": the command printed no JSON");
  CommandOutput out;
  out.json = toPython(*capture.json);
  out.simulation = std::move(capture.simulation);
  return out;
}

void registerErrors(py::module_& m) {
  static py::exception<ModelError> model_error(m, "ModelError", PyExc_ValueError);
  static py::exception<periodic::ShootingError> shooting_error(m, "ShootingError",
                                                               PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ModelError& e) {
      PyErr_SetString(model_error.ptr(), e.what());
    } catch (const periodic::ShootingError& e) {
      PyErr_SetString(shooting_error.ptr(), e.what());
    }
  });
}

}  // namespace flapbody::python
