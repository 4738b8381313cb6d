#pragma once
// The report's nondimensional section: the JSON of the stability derivatives that
// averaging/adapter/nondimensional_derivatives.h computes (its header states the normalization
// and what the derivatives mean).
//
//   j["nondimensional"] = nondimensionalJson(averaging::calcNondimensionalDerivatives(model, a));
#include <nlohmann/json.hpp>

#include "averaging/adapter/nondimensional_derivatives.h"

namespace flapbody::app::report {

/// The section's words, which report.json and the page both print.
inline constexpr const char* kNondimensionalNormalization =
    "Sun & Xiong 2005 (J. Exp. Biol. 208:447) / Sun, Wang & Xiong 2007 (J. Exp. Biol. "
    "210:2714): U_ref = 2 Phi f r_2, length c (mean chord), time c/U_ref, area S_t (both "
    "wings), force 0.5 rho U_ref^2 S_t, moment 0.5 rho U_ref^2 S_t c";
inline constexpr const char* kNondimensionalPhiSource =
    "twice the flap excursion epsilon of the averaged trim";
inline constexpr const char* kNondimensionalDerivativesNote =
    "Z_y = m_v A(w, y), M_y = I_y A(q, y) from the averaged Jacobian (exact pullback); the "
    "rows of A include the inertial coupling with the flapping wings, so these are effective "
    "derivatives of the averaged body motion";

nlohmann::json nondimensionalJson(const averaging::NondimensionalDerivatives& n);

}  // namespace flapbody::app::report
