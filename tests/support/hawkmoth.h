#pragma once
// Test support: the shipped hawkmoth, built at its eq.-19 trim torque.
#include <string>
#include <vector>

#include "plugin/flap_model.h"
#include "plugin/hover_figures.h"
#include "plugin/model_description.h"

namespace flapbody::test {

inline std::string hawkmothPath() {
  return std::string(FLAPBODY_SOURCE_DIR) + "/urdf/hawkmoth.urdf";
}

/// The hawkmoth at U = U_trim_eq19 per wing, optionally with joints fixed.
inline FlapModel buildHawkmothAtEq19(const std::vector<std::string>& fix = {}, bool aero = true) {
  BuildOptions o;
  o.fixed_joints = fix;
  o.with_aerodynamics = aero;
  const ModelDescription d = readModelFile(hawkmothPath());
  o.amplitude = calcHoverFigures(FlapModel::build(d, o)).U_trim_eq19;
  return FlapModel::build(d, o);
}

}  // namespace flapbody::test
