#include "apps/convergence_orders.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "apps/number_format.h"

namespace flapbody::app {

double exponentDistanceFloor(const AveragedComparison& c, const periodic::HoverFloquet& f,
                             double period) {
  double floor = 0;
  for (const auto& m : c.matches) {
    const auto& mu = f.analysis.multipliers[m.multiplier_index];
    if (mu.neutral) continue;
    const double d_exponent = mu.error / (std::max(mu.modulus, 1e-300) * period);
    const double d_lambda = c.eigenvalue_errors[m.eigenvalue_index];
    floor = std::max(floor, (d_exponent + d_lambda) / std::max(1.0, std::abs(mu.exponent)));
  }
  return floor;
}

void ObservedOrderTable::add(int order, const std::string& method, const std::string& point,
                             double factor, double distance, double floor) {
  samples_[{order, method, point}].push_back({factor, distance, floor});
}

std::vector<ObservedOrder> ObservedOrderTable::calcOrders() const {
  std::vector<ObservedOrder> out;
  for (const auto& [key, samples] : samples_) {
    ObservedOrder o;
    std::tie(o.order, o.method, o.operating_point) = key;
    o.expected = o.order;
    for (const Sample& s : samples) {
      if (s.distance > s.floor && std::isfinite(s.distance)) {
        o.factors.push_back(s.factor);
        o.distances.push_back(s.distance);
      } else {
        o.factors_at_floor.push_back(s.factor);
      }
    }
    if (o.factors.size() >= 2 && *std::max_element(o.factors.begin(), o.factors.end()) >
                                     *std::min_element(o.factors.begin(), o.factors.end())) {
      o.fit = linalg::fitPowerLaw(o.factors, o.distances);
      o.fitted = true;
    } else {
      o.not_available = std::to_string(o.factors.size()) +
                        " factor(s) with a distance above its error bar; a fit needs 2";
    }
    out.push_back(std::move(o));
  }
  return out;
}

nlohmann::json observedOrdersJson(const std::vector<ObservedOrder>& orders) {
  nlohmann::json j = nlohmann::json::array();
  for (const ObservedOrder& o : orders) {
    nlohmann::json r = {{"order", o.order},
                        {"method", o.method},
                        {"operating_point", o.operating_point},
                        {"expected_order", o.expected},
                        {"factors", o.factors},
                        {"distances", o.distances},
                        {"factors_at_error_floor", o.factors_at_floor}};
    if (o.fitted) {
      r["observed_order"] = -o.fit.slope;
      r["observed_order_standard_error"] = o.fit.standard_error;
      nlohmann::json successive = nlohmann::json::array();
      for (double s : o.fit.successive) successive.push_back(-s);
      r["successive_orders"] = successive;
    } else {
      r["not_available"] = o.not_available;
    }
    j.push_back(r);
  }
  return j;
}

std::string formatObservedOrders(const std::vector<ObservedOrder>& orders) {
  std::ostringstream out;
  out << std::setprecision(kDifferenceDigits);
  out << "\nobserved orders (distance ~ omega^-p; the theorem: p = k at order k)\n";
  for (const ObservedOrder& o : orders) {
    out << "  order " << o.order << " " << o.method << "/" << o.operating_point << ": ";
    if (!o.fitted) {
      out << "not available (" << o.not_available << ")\n";
      continue;
    }
    out << "p = " << -o.fit.slope << " +- " << o.fit.standard_error << " (expected " << o.expected
        << "), between successive factors:";
    for (double s : o.fit.successive) out << " " << -s;
    if (!o.factors_at_floor.empty()) {
      out << "; at the error floor, left out: factor";
      for (double k : o.factors_at_floor) out << " " << k;
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace flapbody::app
