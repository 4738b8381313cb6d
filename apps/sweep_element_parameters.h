#pragma once
// Sweep parameters addressed by element (docs/SWEEP.md "Any numeric attribute"): a number of
// the model file named by where it sits, so that any model can be swept without a registry
// entry for its own link and joint names.
//
//   link:thorax:mass         the <mass value> of link `thorax` (its inertia scales with it)
//   link:thorax:com_x        the x of its <inertial><origin xyz> [m]
//   joint:hinge_L:origin_x   the x of the joint's <origin xyz> in its parent [m]
//   wing:left:area           the `area` attribute of <flapbody:wing name="left">
//   stroke:bias              <flapbody:stroke bias>;  environment:wind_x, ...
//
//   std::optional<SweepParameter> p = findElementParameter(description, "link:body:mass");
//   applyElementParameter(copy, *p, 2e-3);   // throws when the value makes the model invalid
//
// Names that do not start with an element kind and a colon are not element names (nullopt);
// a name that does but whose element or attribute does not exist is refused with the list of
// what exists.
#include <optional>
#include <string>

#include "apps/sweep_parameters.h"
#include "plugin/model_description.h"

namespace flapbody::app {

/// The parameter addressed by `name` on this model; nullopt when `name` is no element address.
/// Throws std::invalid_argument "--param NAME: ..." naming what is missing and what exists.
std::optional<SweepParameter> findElementParameter(const ModelDescription& d,
                                                   const std::string& name);

/// Sets the attribute of `p` to `value` on `d`. Throws std::invalid_argument naming the
/// parameter and the value when the result is not a valid model (a non-physical inertia,
/// r2_hat <= r1_hat, ...): the sweep records that point as failed.
void applyElementParameter(ModelDescription& d, const SweepParameter& p, double value);

/// One line per element kind with its attributes and units, for --help and messages.
std::string describeElementParameters();

}  // namespace flapbody::app
