#pragma once
// nlohmann::json -> Python objects, as json.loads would read the text `dump()` writes:
// objects become dicts (keys in the document's order), arrays lists, numbers int or float,
// and a non-finite double None (dump() writes null for NaN and infinity), so that a result's
// to_dict() equals json.loads of the command's `--json` output.
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

namespace flapbody::python {

pybind11::object toPython(const nlohmann::json& j);

}  // namespace flapbody::python
