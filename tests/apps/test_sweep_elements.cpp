// `flapbody sweep` over element addresses (link:NAME:ATTRIBUTE, joint:..., wing:..., stroke:...,
// environment:...) and over U, through the real command line, checked against what the
// physics fixes independently of the code:
//  - eq. 19 gives U proportional to sqrt(m_v g): a link's mass and gravity move U_trim_eq19 by
//    the square root of the change of the vehicle's weight;
//  - the hawkmoth's height is cyclic: moving the heave joint's origin up changes nothing;
//  - a point at a given U is evaluated at that U, not trimmed;
//  - a bad address or value is refused naming the parameter, the element and the value.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../support/cli.h"

namespace {

namespace fs = std::filesystem;
using flapbody::test::quoteShell;
using flapbody::test::RunResult;
using flapbody::test::testName;

const std::string kSourceDir = FLAPBODY_SOURCE_DIR;
const std::string kExe = FLAPBODY_EXE;
const std::string kTmp = FLAPBODY_TEST_TMP;
const std::string kHawkmoth = kSourceDir + "/urdf/hawkmoth.urdf";
constexpr int kTimeoutSeconds = 300;
// The hawkmoth file's masses (urdf/hawkmoth.urdf): body and each of the two wings.
constexpr double kBodyMass = 0.001648, kWingMass = 9.3936e-05;
// eq. 19 is a closed form of the built model's figures: rounding only.
constexpr double kClosedFormRelTol = 1e-10;

std::string scratch(const std::string& suffix) {
  return kTmp + "/sweep_elements_" + testName() + suffix;
}

RunResult runFlapbody(const std::string& args, const std::string& tag = "") {
  return flapbody::test::runCommand(kExe, args, scratch(tag), kTimeoutSeconds);
}

std::vector<nlohmann::json> sweepLines(const std::string& args) {
  const RunResult r = runFlapbody("sweep " + quoteShell(kHawkmoth) + " " + args +
                                  " --steps 2 --method series --json");
  EXPECT_EQ(r.status, 0) << r.err;
  std::vector<nlohmann::json> lines;
  std::istringstream in(r.out);
  std::string line;
  while (std::getline(in, line)) lines.push_back(nlohmann::json::parse(line));
  EXPECT_EQ(lines.size(), 2u) << r.out;
  for (const auto& j : lines) EXPECT_EQ(j["status"], "ok") << j.dump().substr(0, 400);
  return lines;
}

double eq19(const nlohmann::json& j) { return j["U_trim_eq19"].get<double>(); }

TEST(sweep_elements, LinkMassMovesEq19WithTheSquareRootOfTheWeight) {
  const auto l = sweepLines("--param link:body:mass --from 0.0015 --to 0.003");
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0]["unit"], "kg");
  const double m0 = 0.0015 + 2 * kWingMass, m1 = 0.003 + 2 * kWingMass;
  EXPECT_NEAR(eq19(l[1]) / eq19(l[0]), std::sqrt(m1 / m0), kClosedFormRelTol);
}

TEST(sweep_elements, GravityMovesEq19WithItsSquareRoot) {
  const auto l = sweepLines("--param environment:gravity --from 3.71 --to 9.81");
  ASSERT_EQ(l.size(), 2u);
  EXPECT_NEAR(eq19(l[1]) / eq19(l[0]), std::sqrt(9.81 / 3.71), kClosedFormRelTol);
}

TEST(sweep_elements, HeightOfTheHeaveJointChangesNothing) {
  const auto l = sweepLines("--param joint:heave:origin_z --from 0 --to 0.5");
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0]["unit"], "m");
  EXPECT_DOUBLE_EQ(l[0]["U_trim"].get<double>(), l[1]["U_trim"].get<double>());
  EXPECT_EQ(l[0]["eigenvalues"], l[1]["eigenvalues"]);
}

TEST(sweep_elements, AtAGivenUThePointIsEvaluatedThere) {
  const auto l = sweepLines("--param U --from 0.002 --to 0.0022");
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0]["unit"], "N m");
  EXPECT_DOUBLE_EQ(l[0]["evaluated_at"]["U"].get<double>(), 0.002);
  EXPECT_DOUBLE_EQ(l[1]["evaluated_at"]["U"].get<double>(), 0.0022);
  EXPECT_FALSE(l[0].contains("U_trim"));
}

TEST(sweep_elements, WingAttributeIsSetOnThatWingOnly) {
  // The left wing's lift slope alone: eq. 19 sums the wings' C_La I_21 / I_F^2 (equal wings,
  // equal I_F), so U_eq19 goes as 1 / sqrt(C_La,left + C_La,right).
  const auto l = sweepLines("--param wing:left:C_La --from 2 --to 4");
  ASSERT_EQ(l.size(), 2u);
  const RunResult r = runFlapbody("info " + quoteShell(kHawkmoth) + " --json", "info");
  ASSERT_EQ(r.status, 0) << r.err;
  const double right = nlohmann::json::parse(r.out)["C_La"].get<double>();
  EXPECT_NEAR(eq19(l[1]) / eq19(l[0]), std::sqrt((2 + right) / (4 + right)), kClosedFormRelTol);
}

/// Refused: non-zero exit, the words on stderr, nothing on stdout, no journal.
void expectRefused(const std::string& args, const std::vector<std::string>& words) {
  const std::string out = scratch(".jsonl");
  fs::remove(out);
  const RunResult r = runFlapbody("sweep " + quoteShell(kHawkmoth) + " " + args +
                                  " --steps 2 --method series --out " + quoteShell(out));
  EXPECT_NE(r.status, 0) << args;
  EXPECT_TRUE(r.out.empty()) << r.out;
  for (const auto& w : words)
    EXPECT_NE(r.err.find(w), std::string::npos) << "no '" << w << "' in " << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(sweep_elements, BadAddressesAndValuesAreRefusedByName) {
  expectRefused("--param link:thorax:mass --from 1 --to 2",
                {"--param link:thorax:mass", "no link 'thorax'", "body"});
  expectRefused("--param link:body:colour --from 1 --to 2",
                {"--param link:body:colour", "'colour'", "mass [kg]"});
  expectRefused("--param link:heave_link:mass --from 1 --to 2",
                {"link 'heave_link'", "no <inertial>"});
  expectRefused("--param joint:flap_left --from 1 --to 2", {"joint:NAME:ATTRIBUTE", "origin_x"});
  expectRefused("--param wing:middle:area --from 1e-4 --to 2e-4",
                {"no <flapbody:wing name=\"middle\">", "left, right"});
  expectRefused("--param link:body:mass --from -1 --to 2",
                {"--from -1", "link:body:mass [kg]", "(0, inf]"});
  expectRefused("--param wing:left:r1_hat --from 0.5 --to 1.5",
                {"--to 1.5", "wing:left:r1_hat", "(0, 1)"});
  expectRefused("--param U --from 1e-3 --to 2e-3 --U 1e-3", {"--param U and --U"});
}

TEST(sweep_elements, AnInvalidPointIsAnErrorLineNamingTheValue) {
  // r1_hat above the hawkmoth's r2_hat = 0.525 is no planform: that point fails, the sweep not.
  const RunResult r = runFlapbody("sweep " + quoteShell(kHawkmoth) +
                                  " --param wing:left:r1_hat --from 0.44 --to 0.6 --steps 2 "
                                  "--method series --json");
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream in(r.out);
  std::string first, second;
  std::getline(in, first);
  std::getline(in, second);
  EXPECT_EQ(nlohmann::json::parse(first)["status"], "ok");
  const auto j = nlohmann::json::parse(second);
  EXPECT_EQ(j["status"], "error");
  EXPECT_NE(j["error"].get<std::string>().find("wing:left:r1_hat = 0.6"), std::string::npos)
      << j["error"];
}

}  // namespace
