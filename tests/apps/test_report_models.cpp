// The report runs on every shipped model, not only the hawkmoth: each model's
// report (reduced resolution, no alpha_m sweeps, no figures: tests/apps/test_report.cpp covers
// those on the hawkmoth) exits 0, its JSON parses, its first-order series trim equals
// `flapbody trim --method series` on the same model, its Floquet multipliers are finite, and
// every section it could not compute names its reason. The comparison table's A_63 and A_66
// are the entries (theta-dot, theta) and (theta-dot, theta-dot) of `flapbody stability`'s
// symmetric block, found by name (a surge shifts every index of the longitudinal models).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "../support/cli.h"
#include "../support/symmetric_json.h"

namespace {

const std::string kSourceDir = FLAPBODY_SOURCE_DIR;
const std::string kExe = FLAPBODY_EXE;
const std::string kTmp = FLAPBODY_TEST_TMP;

// A quick report of a small model takes 15-30 s; the limit only turns a hang into a failure.
constexpr int kRunTimeoutSeconds = 600;
// The report and the trim command run the same computation: equal to rounding.
constexpr double kSameComputationTol = 1e-12;

using flapbody::test::quoteShell;
using flapbody::test::readFile;
using flapbody::test::RunResult;

void checkReport(const std::string& name) {
  const std::string model = kSourceDir + "/urdf/" + name + ".urdf";
  const std::string dir = kTmp + "/report_models_" + name;
  const RunResult r =
      flapbody::test::runCommand(kExe,
                                 "report " + quoteShell(model) + " -o " + quoteShell(dir) +
                                     " --quick --no-sweeps --no-figures",
                                 dir + "_run", kRunTimeoutSeconds);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(readFile(dir + "/report.json"));
  EXPECT_FALSE(readFile(dir + "/report.html").empty());
  EXPECT_FALSE(readFile(dir + "/report.md").empty());

  const RunResult t =
      flapbody::test::runCommand(kExe, "trim " + quoteShell(model) + " --method series --json",
                                 dir + "_trim", kRunTimeoutSeconds);
  ASSERT_EQ(t.status, 0) << t.err;
  const double U_cmd = nlohmann::json::parse(t.out)["U_trim"].get<double>();
  const double U_report = j["trim"]["first_order"]["series_one_sided"]["U_trim"].get<double>();
  EXPECT_NEAR(U_report, U_cmd, kSameComputationTol * U_cmd);
  EXPECT_GT(j["trim"]["eq19"]["U_trim"].get<double>(), 0);

  const RunResult st = flapbody::test::runCommand(
      kExe, "stability " + quoteShell(model) + " --json", dir + "_stability", kRunTimeoutSeconds);
  ASSERT_EQ(st.status, 0) << st.err;
  const nlohmann::json sj = nlohmann::json::parse(st.out);
  bool compared = false;
  for (const auto& row : j["comparison"]["rows"]) {
    if (row["method"] != "exact") continue;
    using flapbody::test::symmetricEntry;
    const double stiffness = symmetricEntry(sj, "A_symmetric", "theta-dot", "theta").get<double>();
    const double damping =
        symmetricEntry(sj, "A_symmetric", "theta-dot", "theta-dot").get<double>();
    EXPECT_NEAR(row["A63"].get<double>(), stiffness, kSameComputationTol * std::abs(stiffness))
        << name;
    EXPECT_NEAR(row["A66"].get<double>(), damping, kSameComputationTol * std::abs(damping)) << name;
    compared = true;
  }
  EXPECT_TRUE(compared) << name << ": no first-order exact row";

  ASSERT_TRUE(j["floquet"].contains("multipliers"));
  ASSERT_FALSE(j["floquet"]["multipliers"].empty());
  for (const auto& mu : j["floquet"]["multipliers"]) {
    EXPECT_TRUE(std::isfinite(mu[0].get<double>()));
    EXPECT_TRUE(std::isfinite(mu[1].get<double>()));
  }
  for (const auto& missing : j["not_available"]) {
    EXPECT_FALSE(missing["section"].get<std::string>().empty());
    EXPECT_FALSE(missing["reason"].get<std::string>().empty()) << missing.dump();
  }
}

TEST(ReportModels, Drosophila) { checkReport("drosophila"); }
TEST(ReportModels, Bumblebee) { checkReport("bumblebee"); }
TEST(ReportModels, HawkmothLongitudinal) { checkReport("hawkmoth_longitudinal"); }

}  // namespace
