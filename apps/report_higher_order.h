#pragma once
// Report section "second- and third-order averaging" (averaging/adapter/
// higher_order_hover.h): the series method (one-sided branches) and the exact pullback of the
// branch fields at the paper's operating point, orders 2 and 3, as `flapbody stability --order
// K --method series|exact --json` gives them
// (the same library call and settings, and the same writer, higherOrderStabilityJson in
// apps/averaging_options.h: the same keys and numbers): the order-K trim (U from the balance row,
// beside the first-order U), A and eigenvalues of every cumulative order, the symmetric blocks and
// the Magnus condition int_0^T ||S^-1 D_x F S|| dt (the series converges when it is below pi).
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "averaging/adapter/averaged_hover.h"
#include "plugin/flap_model.h"

namespace flapbody::app::report {

/// `order` 2 or 3, method series (one-sided) or exact. Throws what calcHigherOrderStability
/// throws.
nlohmann::json calcHigherOrderSection(const FlapModel& model, const std::string& path, int order,
                                      averaging::AveragingMethod method,
                                      const std::vector<std::string>& at, double* seconds);

}  // namespace flapbody::app::report
