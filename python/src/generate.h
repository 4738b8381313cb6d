#pragma once
// `flapbody generate` without the file: a morphology (docs/MORPHOLOGY.md) to URDF text, checked
// as the command checks it (the text must parse and build) before it is returned.
#include <string>

namespace flapbody::python {

/// The morphology as JSON text; `source` names it in error messages.
std::string generateUrdf(const std::string& morphology_json, const std::string& source);
std::string generateUrdfFile(const std::string& path);

}  // namespace flapbody::python
