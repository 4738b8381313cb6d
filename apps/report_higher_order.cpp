#include "apps/report_higher_order.h"

#include <chrono>

#include "apps/averaging_options.h"

namespace flapbody::app::report {

HigherOrderSections calcHigherOrderSections(const FlapModel& model,
                                            averaging::AveragingMethod method,
                                            const std::vector<std::string>& at,
                                            const averaging::AveragedTrim* first_order_trim) {
  const auto t0 = std::chrono::steady_clock::now();
  averaging::HigherOrderSettings hs;
  hs.averaging.method = method;
  hs.averaging.at = parseAssignments(at);
  hs.operating_point = averaging::OperatingPointChoice::Paper;
  HigherOrderSections s;
  for (const averaging::HigherOrderAtOrder& h :
       averaging::calcHigherOrderStabilities(model, hs, {2, 3}, first_order_trim)) {
    HigherOrderSection o;
    o.order = h.order;
    o.stability = h.stability;
    o.not_available = h.not_available;
    s.orders.push_back(std::move(o));
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace flapbody::app::report
