#include "generate.h"

#include <pybind11/pybind11.h>

#include "plugin/flap_model.h"
#include "plugin/model_description.h"
#include "plugin/morphology.h"
#include "plugin/urdf_writer.h"

namespace flapbody::python {

namespace {

std::string checkedUrdf(const Morphology& m, const std::string& source) {
  const std::string urdf = writeUrdf(m);
  FlapModel::build(parseModelString(urdf, source + " (generated URDF)"));
  return urdf;
}

}  // namespace

std::string generateUrdf(const std::string& morphology_json, const std::string& source) {
  pybind11::gil_scoped_release release;
  return checkedUrdf(parseMorphologyJson(morphology_json, source), source);
}

std::string generateUrdfFile(const std::string& path) {
  pybind11::gil_scoped_release release;
  return checkedUrdf(readMorphologyJson(path), path);
}

}  // namespace flapbody::python
