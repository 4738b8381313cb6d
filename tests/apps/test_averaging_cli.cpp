// `flapbody trim` and `flapbody stability` through the real command line (FLAPBODY_EXE):
// bad input gives a non-zero exit status and a message on stderr naming the problem (the
// option, the missing element, the coordinate names); `stability --json` carries every key the
// issue and docs/theory/AVERAGING.md §7 and §8 ask for.
// Only two hawkmoth averaging runs (one exact, one series) are made, once per test binary (a
// static cache), since each takes seconds; every bad-input case fails before any averaging.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "../support/cli.h"

namespace {

namespace fs = std::filesystem;

const std::string kSourceDir = FLAPBODY_SOURCE_DIR;
const std::string kExe = FLAPBODY_EXE;
const std::string kTmp = FLAPBODY_TEST_TMP;
const std::string kHawkmoth = kSourceDir + "/urdf/hawkmoth.urdf";

// A hawkmoth stability run takes 4-14 s (the issue); bad input fails before averaging. The
// limit only turns a hang into a failure with a message (instead of ctest's 600 s).
constexpr int kRunTimeoutSeconds = 300;

using flapbody::test::quoteShell;
using flapbody::test::readFile;
using flapbody::test::RunResult;
using flapbody::test::testName;
using flapbody::test::writeFile;

/// Runs flapbody with `args`; `tag` makes the output file names unique (default: the test).
RunResult runFlapbody(const std::string& args, const std::string& tag = "") {
  return flapbody::test::runCommand(
      kExe, args, kTmp + "/averaging_cli_" + (tag.empty() ? testName() : tag), kRunTimeoutSeconds);
}

std::string replaceOnce(std::string text, const std::string& from, const std::string& to) {
  const size_t p = text.find(from);
  if (p == std::string::npos) throw std::invalid_argument("not found in the model: " + from);
  if (text.find(from, p + 1) != std::string::npos)
    throw std::invalid_argument("not unique in the model: " + from);
  return text.replace(p, from.size(), to);
}

std::string writeModel(const std::string& text) {
  const std::string path = kTmp + "/averaging_cli_" + testName() + ".urdf";
  writeFile(path, text);
  return path;
}

bool contains(const std::string& s, const std::string& what) {
  return s.find(what) != std::string::npos;
}

/// Expects failure (non-zero exit), nothing on stdout, and stderr containing every word.
void expectRejected(const RunResult& r, const std::vector<std::string>& words) {
  EXPECT_NE(r.status, 0) << "stderr: " << r.err;
  EXPECT_NE(r.status, 124) << "timed out";
  EXPECT_TRUE(r.out.empty()) << "stdout: " << r.out;
  EXPECT_FALSE(r.err.empty());
  for (const auto& w : words) EXPECT_TRUE(contains(r.err, w)) << "no '" << w << "' in: " << r.err;
}

/// A slider with one body and no actuated joint (no <flapbody:stroke> at all, or a stroke
/// without `actuated`).
std::string unactuatedModel(bool with_stroke) {
  return std::string(R"(<?xml version="1.0"?>
<robot name="block" xmlns:flapbody="https://flapbody.github.io/urdf-extension/1">
  <link name="world"/>
  <joint name="slider" type="prismatic">
    <parent link="world"/>
    <child link="block"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1000" upper="1000" effort="0" velocity="1000"/>
  </joint>
  <link name="block">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>
)") + (with_stroke ? "  <flapbody:stroke frequency=\"10\"/>\n" : "") +
         "</robot>\n";
}

// ---- bad input ----

TEST(averaging_cli, BadInputModelWithoutActuatedJointIsRejected) {
  const std::string model = writeModel(unactuatedModel(false));
  for (const char* cmd : {"trim", "stability"}) {
    SCOPED_TRACE(cmd);
    const RunResult r = runFlapbody(std::string(cmd) + " " + quoteShell(model), testName() + cmd);
    expectRejected(r, {"actuated"});
  }
}

TEST(averaging_cli, BadInputStrokeWithoutActuatedAttributeIsRejected) {
  const std::string model = writeModel(unactuatedModel(true));
  const RunResult r = runFlapbody("trim " + quoteShell(model));
  expectRejected(r, {"actuated"});
}

TEST(averaging_cli, BadInputZeroAlphaMHasNoLiftAndCannotBeTrimmed) {
  const std::string text = readFile(kHawkmoth);
  const std::string model =
      writeModel(replaceOnce(text, "alpha_m_deg=\"30\"", "alpha_m_deg=\"0\""));
  const RunResult r = runFlapbody("trim " + quoteShell(model));
  // The message names the cause (no lift / k_L = 0) and the file.
  expectRejected(r, {"lift", model});
}

// At alpha_m = 90 deg the lift is zero as well, but cos(pi/2) = 6.1e-17 in floating point: a
// test k_L > 0 would pass k_L = 1e-19 and "trim" at U = 1.7e5 N m per wing. The lift is treated
// as zero below a relative threshold, so the model is refused like alpha_m = 0. With the series
// method because it fails first; the command must name the remedy in its own flag's words.
TEST(averaging_cli, BadInputAlphaM90HasNoLiftAndCannotBeTrimmed) {
  const std::string text = readFile(kHawkmoth);
  const std::string model =
      writeModel(replaceOnce(text, "alpha_m_deg=\"30\"", "alpha_m_deg=\"90\""));
  const RunResult r = runFlapbody("trim " + quoteShell(model) + " --method series");
  expectRejected(r, {"lift", model, "give --U"});
}

TEST(averaging_cli, BadInputNonPositiveNIsRejectedNamingTheOption) {
  for (const std::string n : {"0", "-1"}) {
    SCOPED_TRACE("--n " + n);
    for (const char* cmd : {"trim", "stability"}) {
      SCOPED_TRACE(cmd);
      const RunResult r =
          runFlapbody(std::string(cmd) + " " + quoteShell(kHawkmoth) + " --method series --n " + n,
                      testName() + cmd + n);
      expectRejected(r, {"--n"});
    }
  }
}

TEST(averaging_cli, BadInputSmoothingWithExactMethodIsRejected) {
  for (const std::string extra : {"--smoothing smoothed", "--smoothing one-sided", "--n 18"}) {
    SCOPED_TRACE(extra);
    const RunResult r = runFlapbody("trim " + quoteShell(kHawkmoth) + " --method exact " + extra,
                                    testName() + std::to_string(extra.size()));
    expectRejected(r, {extra.substr(0, extra.find(' ')), "exact"});
  }
}

TEST(averaging_cli, BadInputNWithOneSidedSmoothingIsRejected) {
  const RunResult r = runFlapbody("trim " + quoteShell(kHawkmoth) +
                                  " --method series --smoothing one-sided --n 18");
  expectRejected(r, {"--n", "one-sided"});
}

TEST(averaging_cli, BadInputUnknownCoordinateInAtListsTheNames) {
  const RunResult r = runFlapbody("trim " + quoteShell(kHawkmoth) + " --at no_such_joint=0.1");
  // The offending name and the valid ones (the hawkmoth's joints).
  expectRejected(r, {"no_such_joint", "heave", "body_pitch", "flap_left", "flap_right"});
}

// The analyses refuse --at's coordinates in their own words (operating point coordinate 'x');
// the command line names its flag and quotes the entry as the user typed it.
TEST(averaging_cli, BadInputAtIsRefusedInTheFlagsWords) {
  const RunResult twice =
      runFlapbody("trim " + quoteShell(kHawkmoth) + " --at flap_left=1 --at flap_left=2", "twice");
  expectRejected(twice, {"coordinate 'flap_left' is set twice"});
  EXPECT_EQ(twice.err.find("operating point coordinate"), std::string::npos) << twice.err;
  const RunResult unknown =
      runFlapbody("stability " + quoteShell(kHawkmoth) + " --at nosuch=1", "unknown");
  expectRejected(unknown, {"--at: unknown coordinate 'nosuch' (the state is: heave,"});
  const RunResult flap = runFlapbody(
      "stability " + quoteShell(kHawkmoth) + " --operating-point symmetric --at flap_left=1e-1",
      "flap");
  expectRejected(flap, {"--at flap_left=1e-1: the flap positions are set by --operating-point "
                        "symmetric"});
}

TEST(averaging_cli, BadInputFourthOrderIsRejected) {
  const RunResult r = runFlapbody("stability " + quoteShell(kHawkmoth) + " --order 4");
  expectRejected(r, {"--order", "4"});
}

// ---- stability --json keys ----

/// The parsed `stability --json` output of the hawkmoth for the given extra options, computed
/// once per binary for each option string.
const nlohmann::json& stabilityJson(const std::string& extra) {
  static std::map<std::string, nlohmann::json> cache;
  auto it = cache.find(extra);
  if (it != cache.end()) return it->second;
  const RunResult r = runFlapbody("stability " + quoteShell(kHawkmoth) + " --json " + extra,
                                  testName());  // unique: ctest runs tests in parallel
  nlohmann::json j;
  if (r.status == 0) {
    try {
      j = nlohmann::json::parse(r.out);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "stdout is not JSON: " << e.what() << "\n" << r.out.substr(0, 2000);
    }
  } else {
    ADD_FAILURE() << "stability " << extra << " failed (" << r.status << "): " << r.err;
  }
  return cache.emplace(extra, j).first->second;
}

bool isNumber(const nlohmann::json& j) { return j.is_number() && std::isfinite(j.get<double>()); }

bool isSquareMatrix(const nlohmann::json& j, size_t n) {
  if (!j.is_array() || j.size() != n) return false;
  for (const auto& row : j) {
    if (!row.is_array() || row.size() != n) return false;
    for (const auto& v : row)
      if (!isNumber(v)) return false;
  }
  return true;
}

bool isPairList(const nlohmann::json& j, size_t n) {
  if (!j.is_array() || j.size() != n) return false;
  for (const auto& p : j)
    if (!p.is_array() || p.size() != 2 || !isNumber(p[0]) || !isNumber(p[1])) return false;
  return true;
}

void expectCommonKeys(const nlohmann::json& j, const std::string& method) {
  for (const char* key :
       {"U_trim", "U_trim_eq19", "residual", "method", "state", "operating_point", "epsilon", "A",
        "A_error", "eigenvalues", "A_symmetric", "eigenvalues_symmetric"})
    EXPECT_TRUE(j.contains(key)) << "missing key " << key;
  if (!j.contains("state") || !j["state"].is_array()) return;
  const size_t n = j["state"].size();
  EXPECT_EQ(n, 8u);  // heave, body pitch, two flaps; and their rates
  for (const auto& s : j["state"]) EXPECT_TRUE(s.is_string());
  EXPECT_EQ(j.value("method", std::string()), method);
  EXPECT_TRUE(isNumber(j["U_trim"]));
  EXPECT_GT(j["U_trim"].get<double>(), 0.0);
  EXPECT_TRUE(isNumber(j["U_trim_eq19"]));
  EXPECT_GT(j["U_trim_eq19"].get<double>(), 0.0);
  EXPECT_TRUE(j["residual"].is_array());
  EXPECT_EQ(j["residual"].size(), n);
  EXPECT_TRUE(j["operating_point"].is_array());
  EXPECT_EQ(j["operating_point"].size(), n);
  EXPECT_TRUE(j["epsilon"].is_array());
  EXPECT_EQ(j["epsilon"].size(), 2u);  // one per switching wing
  EXPECT_TRUE(isSquareMatrix(j["A"], n));
  EXPECT_TRUE(isSquareMatrix(j["A_error"], n));
  EXPECT_TRUE(isPairList(j["eigenvalues"], n)) << j["eigenvalues"].dump();
  EXPECT_TRUE(isSquareMatrix(j["A_symmetric"], 6));  // z, phi, theta, w, phi-dot, theta-dot
  EXPECT_TRUE(isPairList(j["eigenvalues_symmetric"], 6)) << j["eigenvalues_symmetric"].dump();
}

TEST(averaging_cli, JsonExactStabilityHasAllKeysAndLambdaTerms) {
  const nlohmann::json& j = stabilityJson("");
  ASSERT_FALSE(j.is_null());
  expectCommonKeys(j, "exact");
  ASSERT_TRUE(j.contains("Lambda_terms"));
  ASSERT_TRUE(j["Lambda_terms"].is_array());
  EXPECT_GE(j["Lambda_terms"].size(), 1u);
  for (const auto& t : j["Lambda_terms"]) {
    EXPECT_TRUE(t.contains("name"));
    EXPECT_TRUE(t.contains("A") && isSquareMatrix(t["A"], 8));
  }
}

TEST(averaging_cli, JsonSeriesStabilityHasAllKeysAndTheSplit) {
  const nlohmann::json& j = stabilityJson("--method series");
  ASSERT_FALSE(j.is_null());
  expectCommonKeys(j, "series");
  ASSERT_TRUE(j.contains("A_d"));
  ASSERT_TRUE(j.contains("A_c"));
  EXPECT_TRUE(isSquareMatrix(j["A_d"], 8));
  EXPECT_TRUE(isSquareMatrix(j["A_c"], 8));
}

TEST(averaging_cli, JsonSeriesTrimHasTheTrimKeys) {
  // The one-sided series trim of the hawkmoth takes about a second.
  const RunResult r = runFlapbody("trim " + quoteShell(kHawkmoth) + " --method series --json");
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(r.out)) << r.out.substr(0, 2000);
  for (const char* key :
       {"U_trim", "U_trim_total", "U_trim_eq19", "U_trim_relative_to_eq19", "residual",
        "iterations", "converged", "method", "smoothing", "state", "operating_point", "epsilon"})
    EXPECT_TRUE(j.contains(key)) << "missing key " << key;
  EXPECT_EQ(j.value("method", std::string()), "series");
  EXPECT_EQ(j.value("smoothing", std::string()), "one-sided");
  EXPECT_TRUE(j.value("converged", false));
  // U is per wing; the paper's total is over both (docs/theory/AVERAGING.md §7.3).
  EXPECT_NEAR(j.value("U_trim_total", 0.0), 2 * j.value("U_trim", 0.0),
              1e-12 * j.value("U_trim_total", 0.0));
  // Within 2 % of eq. 19 (the issue; measured +0.75 %).
  EXPECT_LT(std::abs(j.value("U_trim_relative_to_eq19", 1.0)), 0.02);
}

// The series drift is exactly quadratic in the flap rate, so at zero velocities the mean lift
// grows as U^2: the mean heave acceleration at U is g ((U / U_0)^2 - 1) with U_0 the amplitude
// that balances the weight at zero velocities. The trim's U solves the same balance with the
// trimmed mean velocities (small), so U_0 = U_trim to well within this tolerance.
constexpr double kQuadraticLiftRelTol = 0.03;

TEST(averaging_cli, GivenUIsEvaluatedNotTrimmedAndSaysHowFarFromEquilibrium) {
  const RunResult t = runFlapbody("trim " + quoteShell(kHawkmoth) + " --method series --json", "t");
  ASSERT_EQ(t.status, 0) << t.err;
  const double U_trim = nlohmann::json::parse(t.out)["U_trim"].get<double>();
  const double U = 0.0025;
  const RunResult r =
      runFlapbody("stability " + quoteShell(kHawkmoth) + " --method series --json --U 0.0025");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j.value("trimmed", true));
  for (const char* key : {"U_trim", "converged", "iterations", "residual_history"})
    EXPECT_FALSE(j.contains(key)) << key << " must not describe a point that was not solved";
  ASSERT_TRUE(j.contains("evaluated_at"));
  const nlohmann::json& e = j["evaluated_at"];
  EXPECT_DOUBLE_EQ(e["U"].get<double>(), U);
  EXPECT_FALSE(e["equilibrium"].get<bool>());
  EXPECT_GT(e["residual_norm_scaled"].get<double>(), 1e-3);
  int w = -1;
  for (size_t i = 0; i < j["state"].size(); ++i)
    if (j["state"][i] == "heave_dot") w = static_cast<int>(i);
  ASSERT_GE(w, 0);
  const double g = 9.81;
  const double expected = g * ((U / U_trim) * (U / U_trim) - 1.0);
  EXPECT_NEAR(e["residual"][w].get<double>(), expected, kQuadraticLiftRelTol * expected);

  const RunResult text =
      runFlapbody("stability " + quoteShell(kHawkmoth) + " --method series --U 0.0025", "text");
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("NOT an averaged equilibrium"), std::string::npos) << text.out;
}

TEST(averaging_cli, NegativeOrZeroUIsWarnedAbout) {
  const RunResult r =
      runFlapbody("stability " + quoteShell(kHawkmoth) + " --method series --U -0.002 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("half a period later"), std::string::npos) << r.err;
  const RunResult z =
      runFlapbody("stability " + quoteShell(kHawkmoth) + " --method series --U 0 --json", "z");
  EXPECT_NE(z.err.find("warning: --U 0"), std::string::npos) << z.err;
}

}  // namespace

// --unknowns: each refusal names the flag and the entry; a chosen set is listed in the JSON.
TEST(averaging_cli, BadInputUnknownsNameTheFlagAndTheEntry) {
  const RunResult unknown =
      runFlapbody("trim " + quoteShell(kHawkmoth) + " --unknowns U,nosuch", testName() + "unknown");
  expectRejected(unknown, {"--unknowns", "nosuch", "body_pitch"});
  const RunResult twice =
      runFlapbody("trim " + quoteShell(kHawkmoth) + " --unknowns U,U", testName() + "twice");
  expectRejected(twice, {"--unknowns", "'U'"});
  const RunResult both = runFlapbody(
      "stability " + quoteShell(kHawkmoth) + " --U 0.002 --unknowns U", testName() + "both");
  expectRejected(both, {"--U", "--unknowns"});
}

TEST(averaging_cli, ChosenUnknownsAreListedInTheJson) {
  const std::string model = kSourceDir + "/urdf/examples/hawkmoth_hinge_ahead.urdf";
  const RunResult r =
      runFlapbody("trim " + quoteShell(model) +
                  " --method series --unknowns U,tau_0,flap_left,flap_right --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const std::vector<std::string> listed = {"mean velocities", "U", "tau_0", "flap_left",
                                           "flap_right"};
  EXPECT_EQ(j["unknowns"].get<std::vector<std::string>>(), listed);
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_GT(std::abs(j["bias"].get<double>()), 0) << "the bias carries the hinge's moment";
}
