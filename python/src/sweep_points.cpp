#include "sweep_points.h"

#include <pybind11/stl.h>

#include <CLI/CLI.hpp>
#include <memory>

#include "apps/sweep_journal.h"
#include "apps/sweep_plan.h"
#include "json_to_python.h"

namespace py = pybind11;

namespace flapbody::python {

namespace {

// Owns the plan (its parameter is shared, the rest is values).
struct PythonSweepPlan {
  app::SweepPlan plan;
};

std::unique_ptr<PythonSweepPlan> makePlan(const std::vector<std::string>& args) {
  CLI::App app{"flapbody"};
  app.require_subcommand(1);
  app::SweepCli o;
  app::addSweepCommand(app, o);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw std::invalid_argument(std::string(e.what()));
  }
  auto p = std::make_unique<PythonSweepPlan>();
  py::gil_scoped_release release;
  p->plan = app::makeSweepPlan(o);
  return p;
}

}  // namespace

void registerSweepPoints(py::module_& m) {
  py::class_<PythonSweepPlan>(m, "SweepPlan",
                              "A checked `flapbody sweep` plan built from its CLI arguments.")
      .def(py::init(&makePlan), py::arg("args"))
      .def_property_readonly(
          "identity", [](const PythonSweepPlan& p) { return toPython(p.plan.identity); },
          "The journal's \"sweep\" object of every line.")
      .def_property_readonly(
          "steps", [](const PythonSweepPlan& p) { return p.plan.steps; }, "Number of points.")
      .def_property_readonly(
          "values",
          [](const PythonSweepPlan& p) {
            std::vector<double> v;
            for (int i = 0; i < p.plan.steps; ++i)
              v.push_back(app::getSweepValue(p.plan.from, p.plan.to, p.plan.steps, i));
            return v;
          },
          "The parameter value of every point, in its unit.")
      .def(
          "point",
          [](const PythonSweepPlan& p, int index) {
            if (index < 0 || index >= p.plan.steps)
              throw py::index_error("index " + std::to_string(index) +
                                    ": the sweep has points 0.." +
                                    std::to_string(p.plan.steps - 1));
            py::gil_scoped_release release;
            return app::evaluateSweepPoint(p.plan, index);
          },
          py::arg("index"), "The journal line of point `index` (no newline).");
  m.def(
      "read_journal",
      [](const std::string& path, const std::string& identity_json, int steps) {
        const app::JournalContents c =
            app::readJournal(path, nlohmann::json::parse(identity_json), steps);
        return py::make_tuple(c.lines, c.complete_bytes, c.dropped_bytes);
      },
      py::arg("path"), py::arg("identity_json"), py::arg("steps"),
      "The command's journal reader: ({index: line}, complete_bytes, dropped_bytes); raises "
      "naming the file and line for a line of another sweep, a duplicate or bad JSON.");
  py::class_<app::JournalWriter>(m, "JournalWriter",
                                 "The command's journal writer: one write(2) per line.")
      .def(py::init<const std::string&, bool, long>(), py::arg("path"), py::arg("resume"),
           py::arg("keep_bytes"))
      .def("append", &app::JournalWriter::append, py::arg("line"));
}

}  // namespace flapbody::python
