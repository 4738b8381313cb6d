// The averaging theorem on smooth systems, through `flapbody convergence --json`: as omega grows
// at a fixed U / omega, the exponent distance between the order-k averaged system (exact
// pullback) and the Floquet exponents of the periodic orbit falls at least like omega^-k, so the
// observed order must be at least 0.8 k. The Floquet side of both models is checked against
// independent integrations of the variational equations elsewhere
// (tests/periodic_adapter/test_forced_pendulum.cpp, test_kapitza_floquet.cpp); here the
// observed orders are recomputed from the printed distances (a least-squares line in log-log,
// written out below), and every factor left out of a fit must have a distance inside its error
// bar.
//   - The Kapitza slider-pendulum upright (a bias input carries the weight): both operating
//     points, orders 1-3.
//   - The forced pendulum hanging: the orbit's t = 0 point only. Its averaged trim is the first-
//     order equilibrium, which the torque (acting on the pendulum itself, breaking theta -> -theta)
//     moves at higher orders, so that row measures the equilibrium's shift, not the averaging.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../support/cli.h"

namespace {

const std::string kSourceDir = FLAPBODY_SOURCE_DIR;
constexpr int kRunTimeoutSeconds = 300;
// The theorem's rate with a margin for the pre-asymptotic factors.
constexpr double kOrderMargin = 0.8;
// The recomputed slope against the printed one: rounding of a few logarithms.
constexpr double kSlopeTol = 1e-9;

using flapbody::test::quoteShell;
using flapbody::test::RunResult;

nlohmann::json runConvergence(const std::string& model, const std::string& extra,
                              const std::string& tag) {
  const RunResult r = flapbody::test::runCommand(
      FLAPBODY_EXE,
      "convergence " + quoteShell(kSourceDir + "/" + model) + " " + extra +
          " --compare exact --json",
      std::string(FLAPBODY_TEST_TMP) + "/convergence_orders_" + tag, kRunTimeoutSeconds);
  EXPECT_EQ(r.status, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

/// Least-squares slope of log(distance) against log(factor).
double slopeOf(const std::vector<double>& k, const std::vector<double>& d) {
  double mx = 0, my = 0;
  for (size_t i = 0; i < k.size(); ++i) mx += std::log(k[i]), my += std::log(d[i]);
  mx /= k.size(), my /= k.size();
  double sxx = 0, sxy = 0;
  for (size_t i = 0; i < k.size(); ++i) {
    sxx += std::pow(std::log(k[i]) - mx, 2);
    sxy += (std::log(k[i]) - mx) * (std::log(d[i]) - my);
  }
  return sxy / sxx;
}

/// The row of `rows` at factor k for (order, point): its exponent distance and error bar.
std::pair<double, double> distanceAt(const nlohmann::json& rows, double k, int order,
                                     const std::string& point) {
  for (const auto& row : rows) {
    if (row["omega_factor"].get<double>() != k) continue;
    for (const auto& a : row["averaging"])
      if (a["order"] == order && a["operating_point"] == point && a.contains("exponent_distance"))
        return {a["exponent_distance"].get<double>(), a["exponent_distance_error"].get<double>()};
  }
  ADD_FAILURE() << "no row at factor " << k << ", order " << order << ", " << point;
  return {0, 0};
}

/// Neither model has lift: every order at every point keeps the model's (scaled) amplitude.
void expectModelAmplitudeEverywhere(const nlohmann::json& j) {
  for (const auto& row : j["rows"])
    for (const auto& a : row["averaging"]) {
      ASSERT_TRUE(a.contains("U")) << a.dump();
      EXPECT_DOUBLE_EQ(a["U"].get<double>(), row["U_orbit"].get<double>())
          << "order " << a["order"] << " at " << a["operating_point"];
    }
}

void expectTheoremOrders(const nlohmann::json& j, const std::vector<std::string>& points) {
  expectModelAmplitudeEverywhere(j);
  int checked = 0;
  for (const auto& o : j["observed_orders"]) {
    const std::string point = o["operating_point"];
    if (std::find(points.begin(), points.end(), point) == points.end()) continue;
    const int k = o["order"];
    ASSERT_TRUE(o.contains("observed_order"))
        << "order " << k << " " << point << ": " << o.value("not_available", "");
    EXPECT_EQ(o["expected_order"].get<int>(), k);
    const auto factors = o["factors"].get<std::vector<double>>();
    std::vector<double> distances;
    for (double f : factors) distances.push_back(distanceAt(j["rows"], f, k, point).first);
    ASSERT_GE(factors.size(), 2u);
    const double p = -slopeOf(factors, distances);
    EXPECT_NEAR(o["observed_order"].get<double>(), p, kSlopeTol);
    EXPECT_GE(p, kOrderMargin * k) << "order " << k << " at " << point;
    for (double f : o["factors_at_error_floor"].get<std::vector<double>>()) {
      const auto [d, bar] = distanceAt(j["rows"], f, k, point);
      EXPECT_LE(d, bar) << "factor " << f << " left out but outside its error bar";
    }
    ++checked;
  }
  EXPECT_EQ(checked, 3 * static_cast<int>(points.size()));
}

TEST(ConvergenceOrders, KapitzaUprightFollowsTheTheorem) {
  const nlohmann::json j =
      runConvergence("urdf/examples/kapitza_slider_pendulum.urdf",
                     "--at swing=3.141592653589793 --omega-factors 1,2,4,8", "kapitza");
  // U / omega fixed: the model's 150 N at factor 1 is 1200 N at factor 8.
  EXPECT_DOUBLE_EQ(j["rows"].back()["U_orbit"].get<double>(), 8 * 150.0);
  expectTheoremOrders(j, {"orbit_t0", "averaged_trim"});
}

TEST(ConvergenceOrders, ForcedPendulumAtTheOrbitFollowsTheTheorem) {
  const nlohmann::json j =
      runConvergence("tests/data/forced_pendulum.urdf", "--omega-factors 0.5,1,2", "pendulum");
  expectTheoremOrders(j, {"orbit_t0"});
}

}  // namespace
