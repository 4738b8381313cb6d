// The shipped species and longitudinal models through the real command line (FLAPBODY_EXE):
// `flapbody info`, a short tethered `flapbody simulate` at the eq.-19 torque, and
// `flapbody trim --method series`, each checked against independent figures: the generator's
// closed forms (plugin/urdf_writer.h), the published mass, and the physics of a tethered hover
// at the eq.-19 torque (eq. 19 neglects the flap drag torque, so the wings flap a little less
// than predicted and lift a little less than the weight; docs/theory/MODEL.md §10, docs/HOVER.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../support/cli.h"
#include "plugin/morphology.h"
#include "plugin/urdf_writer.h"

namespace {

const std::string kSourceDir = FLAPBODY_SOURCE_DIR;
const std::string kExe = FLAPBODY_EXE;
const std::string kTmp = FLAPBODY_TEST_TMP;

// Limits a hang; the runs below take a second or a few.
constexpr int kRunTimeoutSeconds = 300;
// info's figures come from the built model (mass matrix, span quadrature) and are printed with
// full precision in JSON: they equal the generator's Beta closed forms to the quadrature's 1e-10.
constexpr double kFigureRelTol = 1e-9;
// Tethered hover at the eq.-19 torque (hawkmoth: amplitude -1.3 %, lift/weight 0.975): the flap
// drag torque, which eq. 19 omits, lowers the amplitude and the lift; the model's own sizes put
// the deficit below kTetheredDeficit for every shipped insect (lift ~ amplitude^2).
constexpr double kTetheredDeficit = 0.10;
// The first-order series trim differs from eq. 19 by the averaged flap drag torque (hawkmoth
// 0.75 %); for these insects it stays below kTrimVsEq19.
constexpr double kTrimVsEq19 = 0.05;

using flapbody::test::RunResult;
using flapbody::test::testName;

RunResult runFlapbody(const std::string& args, const std::string& tag) {
  return flapbody::test::runCommand(kExe, args, kTmp + "/species_cli_" + testName() + "_" + tag,
                                    kRunTimeoutSeconds);
}

nlohmann::json parseJson(const RunResult& r, const std::string& what) {
  EXPECT_EQ(r.status, 0) << what << " failed:\n" << r.err;
  try {
    return nlohmann::json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": stdout is not JSON (" << e.what() << "):\n" << r.out;
    return nlohmann::json::object();
  }
}

double relErr(double a, double b) { return std::abs(a - b) / std::abs(b); }

struct Model {
  const char* name;
  std::vector<std::string> tether;  ///< joints to fix for the tethered run
};

const std::vector<Model> kModels = {
    {"drosophila", {"heave", "body_pitch"}},
    {"bumblebee", {"heave", "body_pitch"}},
    {"hawkmoth_longitudinal", {"base"}},
};

std::string urdfPath(const Model& m) { return kSourceDir + "/urdf/" + m.name + ".urdf"; }

flapbody::MorphologyFigures figuresOf(const Model& m) {
  return flapbody::calcMorphologyFigures(
      flapbody::readMorphologyJson(kSourceDir + "/urdf/morphology/" + m.name + ".json"));
}

TEST(speciesCli, InfoEqualsTheGeneratorFigures) {
  for (const Model& m : kModels) {
    const auto f = figuresOf(m);
    const nlohmann::json j = parseJson(runFlapbody("info " + urdfPath(m) + " --json", m.name),
                                       std::string("info ") + m.name);
    ASSERT_TRUE(j.contains("k_L")) << m.name << ": " << j.dump();
    EXPECT_EQ(j["name"], m.name);
    EXPECT_LT(relErr(j["m_v"].get<double>(), f.vehicle_mass_kg), kFigureRelTol) << m.name;
    EXPECT_LT(relErr(j["I_21"].get<double>(), f.I21), kFigureRelTol) << m.name;
    EXPECT_LT(relErr(j["k_L"].get<double>(), f.k_L), kFigureRelTol) << m.name;
    EXPECT_LT(relErr(j["flap_amplitude_deg"].get<double>(), f.hover_amplitude_deg), kFigureRelTol)
        << m.name;
    EXPECT_GT(j["U_trim_eq19"].get<double>(), 0) << m.name;
  }
  const nlohmann::json j = parseJson(
      runFlapbody("info " + urdfPath(kModels[2]) + " --json", "state"), "info longitudinal");
  const std::vector<std::string> state = j["state"];
  for (const char* name : {"base.rot", "base.x", "base.y", "flap_left", "flap_right",
                           "base.rot_dot", "base.x_dot", "base.y_dot"})
    EXPECT_NE(std::find(state.begin(), state.end(), name), state.end()) << name;
  EXPECT_EQ(state.size(), 10u) << "x, z, theta and two flap angles, with their rates";
}

TEST(speciesCli, TetheredSimulationAtEq19IsAPlausibleHover) {
  for (const Model& m : kModels) {
    std::string fix;
    for (const auto& t : m.tether) fix += " " + t;
    const nlohmann::json j = parseJson(
        runFlapbody("simulate " + urdfPath(m) + " --cycles 6 --U eq19 --fix" + fix + " --json",
                    m.name),
        std::string("simulate ") + m.name);
    ASSERT_TRUE(j.contains("lift_to_weight")) << m.name << ": " << j.dump();
    const double predicted = j["predicted_flap_amplitude_deg"], amplitude = j["flap_amplitude_deg"];
    const double ratio = j["lift_to_weight"];
    EXPECT_LT(amplitude, predicted) << m.name << ": the flap drag torque lowers the amplitude";
    EXPECT_GT(amplitude, (1 - kTetheredDeficit) * predicted) << m.name;
    EXPECT_LT(ratio, 1.0) << m.name;
    EXPECT_GT(ratio, (1 - kTetheredDeficit) * (1 - kTetheredDeficit)) << m.name;
    // Lift ~ (rate amplitude)^2: the lift deficit follows the amplitude deficit.
    EXPECT_NEAR(ratio, std::pow(amplitude / predicted, 2), 0.02) << m.name;
    EXPECT_EQ(j["reversals"].get<int>(), 4 * 6) << m.name << ": two per wing per cycle";
    EXPECT_NEAR(j["flap_mean_deg"].get<double>(), 0.0, 0.01 * predicted)
        << m.name << ": the symmetric start flaps about phi = 0";
  }
}

// The longitudinal hawkmoth tethered is the heave-pitch hawkmoth tethered: same wings, same
// fixed body, so the same cycle figures up to the integrator's accuracy.
TEST(speciesCli, TetheredLongitudinalHawkmothEqualsTheHeavePitchOne) {
  const std::string args = " --cycles 4 --U eq19 --accuracy 1e-8 --json";
  const nlohmann::json a = parseJson(
      runFlapbody("simulate " + kSourceDir + "/urdf/hawkmoth.urdf --fix heave body_pitch" + args,
                  "heave_pitch"),
      "simulate hawkmoth");
  const nlohmann::json b = parseJson(
      runFlapbody("simulate " + urdfPath(kModels[2]) + " --fix base" + args, "longitudinal"),
      "simulate hawkmoth_longitudinal");
  ASSERT_TRUE(a.contains("lift_to_weight") && b.contains("lift_to_weight"));
  EXPECT_NEAR(a["flap_amplitude_deg"].get<double>(), b["flap_amplitude_deg"].get<double>(), 1e-5);
  EXPECT_NEAR(a["lift_to_weight"].get<double>(), b["lift_to_weight"].get<double>(), 1e-6);
}

// Free flight with the forward DOF (x, z, theta all free): two cycles only, since hover is
// unstable in pitch (docs/MORPHOLOGY.md); the flapping stays regular and the eq.-19 torque
// still carries most of the weight while the body is still near its hover attitude.
TEST(speciesCli, FreeLongitudinalHawkmothRuns) {
  const nlohmann::json j = parseJson(
      runFlapbody("simulate " + urdfPath(kModels[2]) + " --cycles 2 --U eq19 --json", "free"),
      "simulate free");
  ASSERT_TRUE(j.contains("per_cycle")) << j.dump();
  EXPECT_EQ(j["per_cycle"].size(), 2u);
  EXPECT_EQ(j["reversals"].get<int>(), 8);
  const double predicted = j["predicted_flap_amplitude_deg"];
  EXPECT_NEAR(j["flap_amplitude_deg"].get<double>(), predicted, 0.1 * predicted);
  EXPECT_GT(j["lift_to_weight"].get<double>(), 0.8);
  EXPECT_LT(j["lift_to_weight"].get<double>(), 1.1);
}

TEST(speciesCli, SeriesTrimOfTheSpecies) {
  for (const Model& m : {kModels[0], kModels[1]}) {
    const nlohmann::json j =
        parseJson(runFlapbody("trim " + urdfPath(m) + " --method series --json", m.name),
                  std::string("trim ") + m.name);
    ASSERT_TRUE(j.contains("U_trim")) << m.name << ": " << j.dump();
    const double U = j["U_trim"], U19 = j["U_trim_eq19"];
    EXPECT_GT(U, U19) << m.name << ": the averaged trim adds the flap drag torque";
    EXPECT_LT(relErr(U, U19), kTrimVsEq19) << m.name;
  }
}

}  // namespace
