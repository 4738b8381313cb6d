#pragma once
// The detected model structure (plugin/model_structure.h) as text and JSON: one writer, read by
// `flapbody info` and the report's model section, so that what was detected and what was
// refused reads the same everywhere.
#include <nlohmann/json.hpp>
#include <ostream>

#include "plugin/model_structure.h"

namespace flapbody::app {

/// Keys: coordinates (name, joint, role, unit, axis, rate, scale), cyclic, weight_bearing,
/// switches (wing, flap, flap_rate), actuated (joint, input_unit), mirror (candidate, verified,
/// pairs, reversed, mismatch, tolerance, note), length_scale, rate_scale.
nlohmann::json structureJson(const FlapModel& model, const ModelStructure& st);

/// A block of lines "detected structure: ..." (positions with role, unit and axis; cyclic,
/// weight-bearing, switches, actuated joints, the mirror with its check, the scales).
void printStructure(std::ostream& out, const FlapModel& model, const ModelStructure& st);

}  // namespace flapbody::app
