#include "apps/report_higher_order.h"

#include <chrono>

#include "apps/averaging_options.h"
#include "averaging/adapter/higher_order_hover.h"

namespace flapbody::app::report {

nlohmann::json calcHigherOrderSection(const FlapModel& model, const std::string& path, int order,
                                      averaging::AveragingMethod method,
                                      const std::vector<std::string>& at, double* seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  averaging::HigherOrderSettings hs;
  hs.averaging.method = method;
  hs.averaging.at = parseAssignments(at);
  hs.order = order;
  hs.operating_point = averaging::OperatingPointChoice::Paper;
  const averaging::HigherOrderStability h = averaging::calcHigherOrderStability(model, hs);
  nlohmann::json j = higherOrderStabilityJson(h, path);
  if (seconds)
    *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return j;
}

}  // namespace flapbody::app::report
