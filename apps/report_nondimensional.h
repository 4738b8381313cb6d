#pragma once
// The report's nondimensional section: the JSON of the stability derivatives that
// averaging/adapter/nondimensional_derivatives.h computes (its header states the normalization
// and what the derivatives mean).
//
//   j["nondimensional"] = nondimensionalJson(averaging::calcNondimensionalDerivatives(model, a));
#include <nlohmann/json.hpp>

#include "averaging/adapter/nondimensional_derivatives.h"

namespace flapbody::app::report {

nlohmann::json nondimensionalJson(const averaging::NondimensionalDerivatives& n);

}  // namespace flapbody::app::report
