// `flapbody stability MODEL --order 2|3` through the real command line (FLAPBODY_EXE): the JSON
// keys of order 1 plus order, Lambda_terms (per bracket, with its order), magnus_condition,
// the operating point choice and the lower orders' A and eigenvalues; the symmetric operating
// point's flap positions; bad input (order outside 1-3, --method exact at order 2, an unknown
// operating point, --at on a flap with the symmetric point) fails with a message naming the
// option and no output. Hawkmoth runs are cached per binary (each takes a few seconds).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "../support/cli.h"

namespace {

const std::string kSourceDir = FLAPBODY_SOURCE_DIR;
const std::string kExe = FLAPBODY_EXE;
const std::string kTmp = FLAPBODY_TEST_TMP;
const std::string kHawkmoth = kSourceDir + "/urdf/hawkmoth.urdf";
constexpr int kRunTimeoutSeconds = 300;

using flapbody::test::quoteShell;
using flapbody::test::RunResult;
using flapbody::test::testName;

RunResult runFlapbody(const std::string& args, const std::string& tag = "") {
  return flapbody::test::runCommand(kExe, args,
                                    kTmp + "/higher_order_cli_" + (tag.empty() ? testName() : tag),
                                    kRunTimeoutSeconds);
}

void expectRejected(const RunResult& r, const std::vector<std::string>& words) {
  EXPECT_NE(r.status, 0) << "stderr: " << r.err;
  EXPECT_NE(r.status, 124) << "timed out";
  EXPECT_TRUE(r.out.empty()) << "stdout: " << r.out;
  for (const auto& w : words)
    EXPECT_NE(r.err.find(w), std::string::npos) << "no '" << w << "' in: " << r.err;
}

const nlohmann::json& stabilityJson(const std::string& extra) {
  static std::map<std::string, nlohmann::json> cache;
  auto it = cache.find(extra);
  if (it != cache.end()) return it->second;
  const RunResult r = runFlapbody("stability " + quoteShell(kHawkmoth) + " --json " + extra,
                                  "json" + std::to_string(cache.size()));
  EXPECT_EQ(r.status, 0) << r.err;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not JSON: " << e.what() << "\n" << r.out;
  }
  return cache.emplace(extra, j).first->second;
}

bool isSquare(const nlohmann::json& a, size_t n) {
  if (!a.is_array() || a.size() != n) return false;
  for (const auto& row : a)
    if (!row.is_array() || row.size() != n) return false;
  return true;
}

}  // namespace

TEST(higher_order_cli, BadInputOrderOutsideOneToThree) {
  for (const char* order : {"4", "0", "-1"}) {
    const RunResult r =
        runFlapbody("stability " + quoteShell(kHawkmoth) + " --method series --order " + order,
                    testName() + order);
    expectRejected(r, {"--order", order});
  }
}

TEST(higher_order_cli, BadInputSmoothingWithExactMethodAtSecondOrder) {
  const RunResult r = runFlapbody("stability " + quoteShell(kHawkmoth) +
                                  " --order 2 --method exact --smoothing smoothed");
  expectRejected(r, {"--smoothing", "series"});
}

TEST(higher_order_cli, ExactMethodAtSecondOrder) {
  // The exact pullback of the branch fields (exact_higher_order.h), the default method: the same
  // keys as the series plus the order-1 balance of the same fields; the command without
  // --method gives the same numbers.
  const nlohmann::json& j = stabilityJson("--order 2 --method exact");
  ASSERT_TRUE(j.is_object());
  for (const char* key : {"U_trim", "A", "A_error", "eigenvalues", "Lambda_terms", "by_order",
                          "magnus_condition", "fields", "U_first_order_balance",
                          "U_trim_relative_to_first_order_balance", "A_symmetric", "verdict"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["method"], "exact");
  const size_t n = j["state"].size();
  EXPECT_TRUE(isSquare(j["A"], n));
  EXPECT_EQ(j["by_order"].size(), 2u);
  // The paper: the second-order trim equals the first (here to a few 1e-6).
  EXPECT_LT(std::abs(j["U_trim_relative_to_first_order_balance"].get<double>()), 1e-4);
  for (size_t r = 0; r < n; ++r)
    for (size_t c = 0; c < n; ++c) {
      EXPECT_TRUE(std::isfinite(j["A"][r][c].get<double>()));
      EXPECT_LT(j["A_error"][r][c].get<double>(),
                1e-3 * std::max(1.0, std::abs(j["A"][r][c].get<double>())) + 1.0)
          << r << ", " << c;
    }
  const nlohmann::json& d = stabilityJson("--order 2");
  ASSERT_TRUE(d.is_object());
  EXPECT_EQ(d["method"], "exact");
  EXPECT_EQ(d["A"], j["A"]);
}

TEST(higher_order_cli, BadInputUnknownOperatingPoint) {
  const RunResult r = runFlapbody("stability " + quoteShell(kHawkmoth) +
                                  " --order 2 --method series --operating-point middle");
  expectRejected(r, {"--operating-point", "middle", "paper", "symmetric"});
}

TEST(higher_order_cli, BadInputFlapPositionWithSymmetricOperatingPoint) {
  const RunResult r = runFlapbody("stability " + quoteShell(kHawkmoth) +
                                  " --order 2 --method series --operating-point symmetric "
                                  "--at flap_left=0.1");
  expectRejected(r, {"flap_left", "--operating-point"});
}

TEST(higher_order_cli, SecondOrderJsonKeys) {
  const nlohmann::json& j = stabilityJson("--order 2 --method series");
  ASSERT_TRUE(j.is_object());
  for (const char* key : {"U_trim",
                          "U_trim_eq19",
                          "residual",
                          "method",
                          "state",
                          "operating_point",
                          "epsilon",
                          "A",
                          "A_error",
                          "eigenvalues",
                          "Lambda_terms",
                          "A_symmetric",
                          "eigenvalues_symmetric",
                          "order",
                          "magnus_condition",
                          "operating_point_choice",
                          "by_order",
                          "U_trim_first_order",
                          "U_trim_relative_to_first_order",
                          "Lambda_terms_dominant",
                          "verdict"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["order"], 2);
  EXPECT_EQ(j["method"], "series");
  EXPECT_EQ(j["operating_point_choice"], "paper");
  const size_t n = j["state"].size();
  EXPECT_EQ(n, 8u);
  EXPECT_TRUE(isSquare(j["A"], n));
  EXPECT_TRUE(isSquare(j["A_symmetric"], 6));
  EXPECT_EQ(j["by_order"].size(), 2u);
  EXPECT_GT(j["magnus_condition"].get<double>(), 0.0);
  bool has_second_order_term = false;
  for (const auto& t : j["Lambda_terms"]) {
    EXPECT_TRUE(isSquare(t["A"], n));
    if (t["order"] == 2) has_second_order_term = true;
  }
  EXPECT_TRUE(has_second_order_term);
  // A = A_1 + D Lambda_2: the order-2 entry of by_order is the cumulative one.
  const auto& a1 = j["by_order"][0]["A"];
  const auto& dl2 = j["by_order"][1]["D_Lambda"];
  for (size_t r = 0; r < n; ++r)
    for (size_t c = 0; c < n; ++c) {
      const double sum = a1[r][c].get<double>() + dl2[r][c].get<double>();
      const double a = j["A"][r][c].get<double>();
      EXPECT_NEAR(a, sum, 1e-9 * std::max(1.0, std::abs(a))) << r << ", " << c;
    }
}

TEST(higher_order_cli, SymmetricOperatingPointPutsFlapsAtMinusEpsilon) {
  const nlohmann::json& j = stabilityJson("--order 2 --method series --operating-point symmetric");
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["operating_point_choice"], "symmetric");
  ASSERT_TRUE(j.contains("operating_point_positions"));
  const auto& p = j["operating_point_positions"];
  const auto& eps = j["epsilon"];
  ASSERT_EQ(eps.size(), 2u);
  EXPECT_NEAR(p["flap_left"].get<double>(), -eps[0].get<double>(), 1e-8);
  EXPECT_NEAR(p["flap_right"].get<double>(), -eps[1].get<double>(), 1e-8);
  EXPECT_LT(p["flap_left"].get<double>(), -0.5);  // about -1.05 rad for the hawkmoth
}
