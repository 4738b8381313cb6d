#pragma once
// Report section "second- and third-order averaging" (averaging/adapter/
// higher_order_hover.h): the series method (one-sided branches) and the exact pullback of the
// branch fields at the paper's operating point, orders 2 and 3, as `flapbody stability --order
// K --method series|exact --json` gives them (the same library and settings, and the same
// writer, higherOrderStabilityJson in apps/averaging_options.h): the order-K trim (U from the
// balance row, beside the first-order U), A and eigenvalues of every cumulative order, the
// symmetric blocks and the Magnus condition int_0^T ||S^-1 D_x F S|| dt (the series converges
// when it is below pi). The two orders of one method are computed together
// (calcHigherOrderStabilities): they share the first-order trim of the report's first-order
// section, the branch fits and their jets, so `seconds` is their shared time, and each order's
// system_evaluations counts the shared total up to it.
//
//   HigherOrderSections s = calcHigherOrderSections(model, method, at, &first_order.trim);
//   for (const auto& o : s.orders) if (o.stability) use(*o.stability);
#include <optional>
#include <string>
#include <vector>

#include "averaging/adapter/averaged_hover.h"
#include "averaging/adapter/higher_order_hover.h"
#include "plugin/flap_model.h"

namespace flapbody::app::report {

struct HigherOrderSection {
  int order = 2;
  std::optional<averaging::HigherOrderStability> stability;
  std::string not_available;  ///< why this order alone has none
};

struct HigherOrderSections {
  std::vector<HigherOrderSection> orders;  ///< 2, then 3
  double seconds = 0;                      ///< wall time of both orders together
};

/// Orders 2 and 3 of `method` (series one-sided or exact) at the operating point `at`.
/// first_order_trim: the first-order trim of the same method and point (calcAveragedTrim with
/// those settings), or null to solve it again. Throws what calcHigherOrderStabilities throws for
/// what the orders share.
HigherOrderSections calcHigherOrderSections(const FlapModel& model,
                                            averaging::AveragingMethod method,
                                            const std::vector<std::string>& at,
                                            const averaging::AveragedTrim* first_order_trim);

}  // namespace flapbody::app::report
