#include "apps/floquet_comparison.h"

#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "apps/averaging_options.h"
#include "apps/number_format.h"
#include "averaging/adapter/higher_order_hover.h"
#include "plugin/model_structure.h"

namespace flapbody::app {

std::vector<int> averagingOrders() { return {1, 2, 3}; }

namespace {

/// The orbit's guesses of positions (not rates): where the averaged trim holds its positions.
CoordinateValues positionGuesses(const FlapModel& model, const CoordinateValues& guesses) {
  CoordinateValues out;
  for (const auto& g : guesses) {
    const int i = model.findStateIndex(g.first);
    if (i >= 0 && i < model.getStructure().nq) out.push_back(g);
  }
  return out;
}

averaging::AveragingSettings makeComparisonSettings(const periodic::HoverOrbit& orbit,
                                                    const std::string& method,
                                                    const std::string& point,
                                                    const CoordinateValues& positions) {
  averaging::AveragingSettings s;
  s.method = averaging::parseAveragingMethod(method);
  if (point == "averaged_trim") s.at = positions;
  if (point == "orbit_t0") {
    s.U = orbit.U;
    for (size_t i = 0; i < orbit.state_names.size(); ++i)
      s.at.push_back({orbit.state_names[i], orbit.x0[i]});
  }
  return s;
}

AveragedComparison makeRow(int order, const std::string& method, const std::string& point) {
  AveragedComparison c;
  c.order = order;
  c.method = method;
  c.operating_point = point;
  return c;
}

void setStability(const averaging::StabilityResult& st, double U, const Eigen::VectorXcd& mu,
                  double period, AveragedComparison& c) {
  c.U = U;
  c.A = st.jacobian.value;
  c.A_error = st.jacobian.error;
  c.eigenvalues = st.eigenvalues;
  c.eigenvalue_errors = st.eigenvalue_errors;
  c.verdict = averaging::toString(st.verdict);
  c.matches = periodic::matchModes(mu, c.eigenvalues, period);
  for (const auto& m : c.matches) c.max_distance = std::max(c.max_distance, m.distance);
}

// The rows of one method at one operating point, every order: first order by the first-order
// averaging, the higher orders by one higher-order call that shares its first-order trim, the
// branch fits and jets (and, at a given U, one analysis for every order). A row that cannot be
// computed (a higher-order balance without a root, a trim that fails) is reported as not
// available with its reason: it is one optional comparison and must not take the orbit and its
// multipliers down with it.
std::vector<AveragedComparison> compareAtPoint(
    const FlapModel& model, const periodic::HoverOrbit& orbit, const Eigen::VectorXcd& mu,
    const std::string& method, const std::string& point, const CoordinateValues& positions,
    const std::shared_ptr<averaging::BranchFitPool>& fits) {
  const averaging::AveragingSettings s = makeComparisonSettings(orbit, method, point, positions);
  std::vector<AveragedComparison> rows;
  for (int order : averagingOrders()) rows.push_back(makeRow(order, method, point));
  averaging::AveragedStability a;
  try {
    a = averaging::calcAveragedStability(model, s);
  } catch (const CoordinateError& e) {  // the guesses as an operating point: in --at's words
    for (auto& r : rows) r.not_available = describeAtError(e, {});
    return rows;
  } catch (const std::exception& e) {  // no first-order trim: no row at this point
    for (auto& r : rows) r.not_available = e.what();
    return rows;
  }
  std::vector<int> higher;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].order == 1) {
      setStability(a.stability, a.trim.U, mu, orbit.period, rows[i]);
      rows[i].system_evaluations = a.system_evaluations;
    } else {
      higher.push_back(rows[i].order);
    }
  }
  if (higher.empty()) return rows;
  averaging::HigherOrderSettings hs;  // the higher orders at the same operating point and U
  hs.averaging = s;
  hs.fit.pool = fits;
  std::vector<averaging::HigherOrderAtOrder> hr;
  try {
    hr = averaging::calcHigherOrderStabilities(model, hs, higher, &a.trim);
  } catch (const std::exception& e) {
    for (auto& r : rows)
      if (r.order > 1) r.not_available = e.what();
    return rows;
  }
  long counted = a.trim.system_evaluations;  // the shared trim is counted in the first row
  for (const auto& h : hr)
    for (auto& r : rows) {
      if (r.order != h.order) continue;
      if (!h.stability) {
        r.not_available = h.not_available;
        continue;
      }
      setStability(h.stability->stability, h.stability->trim.U, mu, orbit.period, r);
      r.system_evaluations = h.stability->system_evaluations - counted;
      counted = h.stability->system_evaluations;
    }
  return rows;
}

}  // namespace

std::vector<AveragedComparison> compareWithAveraging(
    const FlapModel& model, const periodic::HoverOrbit& orbit,
    const periodic::HoverFloquet& floquet, const std::vector<std::string>& methods,
    const CoordinateValues& guesses, const std::function<void(const std::string&)>& progress,
    std::shared_ptr<averaging::BranchFitPool> fits) {
  if (!fits) fits = std::make_shared<averaging::BranchFitPool>();
  const CoordinateValues positions = positionGuesses(model, guesses);
  Eigen::VectorXcd mu(floquet.analysis.multipliers.size());
  for (size_t i = 0; i < floquet.analysis.multipliers.size(); ++i)
    mu[i] = floquet.analysis.multipliers[i].mu;
  // Computed per method and point (what the orders share), listed per order.
  std::vector<AveragedComparison> all;
  for (const std::string& method : methods)
    for (const std::string point : {"orbit_t0", "averaged_trim"}) {
      if (progress) progress("comparison: " + method + " averaging at " + point + ", orders 1-3");
      for (auto& r : compareAtPoint(model, orbit, mu, method, point, positions, fits)) {
        if (progress && !r.not_available.empty())
          progress("comparison: order " + std::to_string(r.order) +
                   " not available: " + r.not_available);
        all.push_back(std::move(r));
      }
    }
  std::vector<AveragedComparison> out;
  for (int order : averagingOrders())
    for (const std::string& method : methods)
      for (const std::string point : {"orbit_t0", "averaged_trim"})
        for (const auto& r : all)
          if (r.order == order && r.method == method && r.operating_point == point)
            out.push_back(r);
  return out;
}

nlohmann::json comparisonJson(const std::vector<AveragedComparison>& cs,
                              const periodic::HoverFloquet& floquet) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& c : cs) {
    if (!c.not_available.empty()) {
      j.push_back({{"order", c.order},
                   {"method", c.method},
                   {"operating_point", c.operating_point},
                   {"not_available", c.not_available}});
      continue;
    }
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& m : c.matches) {
      const auto& mu = floquet.analysis.multipliers[m.multiplier_index];
      const auto lambda = c.eigenvalues[m.eigenvalue_index];
      rows.push_back({{"mu", {mu.mu.real(), mu.mu.imag()}},
                      {"mu_error", mu.error},
                      {"floquet_exponent", {mu.exponent.real(), mu.exponent.imag()}},
                      {"lambda", {lambda.real(), lambda.imag()}},
                      {"lambda_error", c.eigenvalue_errors[m.eigenvalue_index]},
                      {"exp_lambda_T", {m.predicted.real(), m.predicted.imag()}},
                      {"distance", m.distance}});
    }
    j.push_back({{"order", c.order},
                 {"method", c.method},
                 {"operating_point", c.operating_point},
                 {"U", c.U},
                 {"A", toJson(c.A)},
                 {"A_error", toJson(c.A_error)},
                 {"eigenvalues", toJson(c.eigenvalues)},
                 {"verdict", c.verdict},
                 {"modes", rows},
                 {"max_distance", c.max_distance},
                 {"system_evaluations", c.system_evaluations}});
  }
  return j;
}

namespace {
std::string complexText(std::complex<double> z) {
  std::ostringstream o;
  o << std::setprecision(kTableDigits) << std::setw(11) << z.real()
    << (z.imag() < 0 ? " - " : " + ") << std::setw(9) << std::abs(z.imag()) << "i";
  return o.str();
}
}  // namespace

std::string formatComparison(const std::vector<AveragedComparison>& cs,
                             const periodic::HoverFloquet& floquet,
                             const std::vector<std::string>& names) {
  std::ostringstream out;
  out << std::setprecision(kTableDigits);
  for (const auto& c : cs) {
    if (!c.not_available.empty()) {
      out << "\norder " << c.order << ", " << c.method << " averaging at " << c.operating_point
          << ": not available (" << c.not_available << ")\n";
      continue;
    }
    out << "\norder " << c.order << ", " << c.method << " averaging at " << c.operating_point
        << " (U = " << c.U << " N m, verdict " << c.verdict << ")\n";
    out << "  " << std::setw(26) << "mu (Floquet)" << std::setw(11) << "+-"
        << "  " << std::setw(26) << "exp(lambda T)"
        << "  " << std::setw(26) << "lambda"
        << "  distance\n";
    for (const auto& m : c.matches) {
      const auto& mu = floquet.analysis.multipliers[m.multiplier_index];
      out << "  " << complexText(mu.mu) << std::setw(11) << mu.error << "  "
          << complexText(m.predicted) << "  " << complexText(c.eigenvalues[m.eigenvalue_index])
          << "  " << m.distance << (mu.neutral ? "  (neutral)" : "") << "\n";
    }
  }
  if (floquet.analysis.logarithm.exists && !cs.empty()) {
    // Beside the exact method at the averaged trim when present (the paper's point), else the
    // first averaged-trim comparison.
    const AveragedComparison* ref = &cs[0];
    for (const auto& c : cs)
      if (c.order == 1 && c.operating_point == "averaged_trim" &&
          (ref->operating_point != "averaged_trim" || c.method == "exact"))
        ref = &c;
    const Eigen::MatrixXd& F = floquet.analysis.logarithm.A;
    out << "\nA_floquet beside the averaged A (" << ref->method << ", " << ref->operating_point
        << "), entries (row, column): A_floquet | A_avg\n";
    for (int i = 0; i < F.rows(); ++i)
      for (int k = 0; k < F.cols(); ++k)
        out << "  " << std::left << std::setw(16) << names[i] << std::setw(16) << names[k]
            << std::right << std::setw(13) << F(i, k) << " | " << std::setw(13) << ref->A(i, k)
            << "\n";
  }
  return out.str();
}

}  // namespace flapbody::app
