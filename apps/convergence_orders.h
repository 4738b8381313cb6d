#pragma once
// The observed orders of the frequency study (`flapbody convergence`, docs/theory/AVERAGING.md
// §9.5). At a fixed U / omega the averaging theorem bounds the distance between the order-k
// averaged system and the time-periodic one by O(epsilon^k), epsilon ~ 1 / omega: the exponent
// distance of each (order, method, operating point) should fall like omega^-k. The observed
// order is minus the slope of log(distance) against log(omega factor) (linalg/power_law_fit.h),
// with the successive slopes as its spread. A distance at or below the error bar of the
// compared numbers (the Floquet exponents' and the averaged eigenvalues' own estimates) says
// nothing about the averaging: such a point is left out of the fit and listed as at the floor.
//   ObservedOrderTable t;  t.add(order, method, point, factor, distance, floor);  (per row)
//   for (const ObservedOrder& o : t.calcOrders()) o.fit.slope, o.expected, o.at_floor
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "apps/floquet_comparison.h"
#include "linalg/power_law_fit.h"
#include "periodic/adapter/hover_floquet.h"

namespace flapbody::app {

/// The error bar of the exponent distance of one comparison: over its matched non-neutral
/// modes, (|d mu| / (|mu| T) + |d lambda|) / max(1, |lambda_F|).
double exponentDistanceFloor(const AveragedComparison& c, const periodic::HoverFloquet& f,
                             double period);

struct ObservedOrder {
  int order = 1;
  std::string method, operating_point;
  int expected = 1;               ///< k: the theorem's order
  std::vector<double> factors;    ///< used in the fit
  std::vector<double> distances;  ///< at those factors
  std::vector<double> factors_at_floor;
  bool fitted = false;
  linalg::PowerLawFit fit;    ///< of distance against factor: observed order = -fit.slope
  std::string not_available;  ///< why there is no fit (fewer than two usable factors)
};

class ObservedOrderTable {
 public:
  void add(int order, const std::string& method, const std::string& point, double factor,
           double distance, double floor);
  std::vector<ObservedOrder> calcOrders() const;

 private:
  struct Sample {
    double factor, distance, floor;
  };
  std::map<std::tuple<int, std::string, std::string>, std::vector<Sample>> samples_;
};

nlohmann::json observedOrdersJson(const std::vector<ObservedOrder>& orders);
std::string formatObservedOrders(const std::vector<ObservedOrder>& orders);

}  // namespace flapbody::app
