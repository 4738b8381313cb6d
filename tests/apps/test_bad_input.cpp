// Bad input through the real command line (FLAPBODY_EXE): each bad model or morphology gives a
// non-zero exit status, a message on stderr naming the file, the element and (where there is
// one) the offending value, and leaves no output file (nor a temporary one) behind.
// Bad models are made by editing the text of urdf/hawkmoth.urdf or written by hand, into
// FLAPBODY_TEST_TMP under names unique to each test (ctest may run them in parallel).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "../support/cli.h"

namespace {

namespace fs = std::filesystem;

const std::string kSourceDir = FLAPBODY_SOURCE_DIR;
const std::string kExe = FLAPBODY_EXE;
const std::string kTmp = FLAPBODY_TEST_TMP;
const std::string kHawkmothJson = kSourceDir + "/urdf/morphology/hawkmoth.json";

// A value "named" in a message must be recognizable: some number in the message equals it to
// 6 significant digits (what %g prints by default).
constexpr double kValueRelTol = 1e-6;
// Every run here takes well under a second (1 simulated cycle of the hawkmoth: ~0.4 s).
constexpr int kRunTimeoutSeconds = 120;

using flapbody::test::quoteShell;
using flapbody::test::readFile;
using flapbody::test::RunResult;
using flapbody::test::testName;
using flapbody::test::writeFile;

RunResult runFlapbody(const std::string& args) {
  return flapbody::test::runCommand(kExe, args, kTmp + "/" + testName(), kRunTimeoutSeconds);
}

/// The shipped model, or (while urdf/hawkmoth.urdf is missing) one generated into the scratch
/// directory by `flapbody generate`.
std::string hawkmothUrdfPath() {
  const std::string shipped = kSourceDir + "/urdf/hawkmoth.urdf";
  if (fs::exists(shipped)) return shipped;
  const std::string generated = kTmp + "/bad_input_hawkmoth_generated.urdf";
  if (!fs::exists(generated)) {
    const std::string mine = kTmp + "/bad_input_hawkmoth_" + testName() + ".urdf";
    const std::string cmd = quoteShell(kExe) + " generate " + quoteShell(kHawkmothJson) + " -o " +
                            quoteShell(mine) + " >/dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("cannot generate the hawkmoth");
    fs::rename(mine, generated);  // atomic: parallel tests see a complete file
  }
  return generated;
}

std::string hawkmothText() { return readFile(hawkmothUrdfPath()); }

/// Replaces the single occurrence of `from` (fails the test if it is absent or not unique).
std::string replaceOnce(std::string text, const std::string& from, const std::string& to) {
  const size_t p = text.find(from);
  if (p == std::string::npos) throw std::invalid_argument("not found in the model: " + from);
  if (text.find(from, p + 1) != std::string::npos)
    throw std::invalid_argument("not unique in the model: " + from);
  return text.replace(p, from.size(), to);
}

/// Writes a model under a unique name and returns its path.
std::string writeModel(const std::string& text, const std::string& ext = ".urdf") {
  const std::string path = kTmp + "/" + testName() + ext;
  writeFile(path, text);
  return path;
}

bool mentionsNumber(const std::string& msg, double value) {
  static const std::regex number(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
  for (auto it = std::sregex_iterator(msg.begin(), msg.end(), number); it != std::sregex_iterator();
       ++it) {
    const double v = std::strtod(it->str().c_str(), nullptr);
    if (value == 0 ? v == 0 : std::abs(v - value) <= kValueRelTol * std::abs(value)) return true;
  }
  return false;
}

/// Output files of one run: `out` itself and any `out`.tmp.* (apps/output_file.h).
std::vector<std::string> leftovers(const std::string& out) {
  std::vector<std::string> found;
  const fs::path p(out);
  for (const auto& e : fs::directory_iterator(p.parent_path())) {
    const std::string name = e.path().filename().string();
    if (name == p.filename().string() || name.rfind(p.filename().string() + ".tmp.", 0) == 0)
      found.push_back(name);
  }
  return found;
}

std::string removeOutputs(const std::string& out) {
  for (const auto& n : leftovers(out)) fs::remove(fs::path(out).parent_path() / n);
  return out;
}

struct Expect {
  std::vector<std::string> words;  ///< the element (and attribute) named in the message
  std::vector<double> values;      ///< numeric values named in the message
};

/// Runs `simulate MODEL --cycles 1 --out X.csv` and checks failure, message and no output.
void expectSimulateRejects(const std::string& model, const Expect& e) {
  const std::string csv = removeOutputs(kTmp + "/" + testName() + ".csv");
  const RunResult r =
      runFlapbody("simulate " + quoteShell(model) + " --cycles 1 --out " + quoteShell(csv));
  EXPECT_NE(r.status, 0) << "stderr: " << r.err;
  EXPECT_NE(r.status, -1) << "did not exit normally (crash?); stderr: " << r.err;
  EXPECT_NE(r.err.find(model), std::string::npos) << "message does not name the file: " << r.err;
  for (const auto& w : e.words)
    EXPECT_NE(r.err.find(w), std::string::npos) << "message does not name '" << w << "': " << r.err;
  for (double v : e.values)
    EXPECT_TRUE(mentionsNumber(r.err, v))
        << "message does not give the value " << v << ": " << r.err;
  EXPECT_TRUE(leftovers(csv).empty()) << "output left behind: " << leftovers(csv).front();
}

/// Runs `generate JSON -o X.urdf` and checks failure, message and no output.
void expectGenerateRejects(const std::string& json, const Expect& e) {
  const std::string urdf = removeOutputs(kTmp + "/" + testName() + ".out.urdf");
  const RunResult r = runFlapbody("generate " + quoteShell(json) + " -o " + quoteShell(urdf));
  EXPECT_NE(r.status, 0) << "stderr: " << r.err;
  EXPECT_NE(r.status, -1) << "did not exit normally (crash?); stderr: " << r.err;
  EXPECT_NE(r.err.find(json), std::string::npos) << "message does not name the file: " << r.err;
  for (const auto& w : e.words)
    EXPECT_NE(r.err.find(w), std::string::npos) << "message does not name '" << w << "': " << r.err;
  for (double v : e.values)
    EXPECT_TRUE(mentionsNumber(r.err, v))
        << "message does not give the value " << v << ": " << r.err;
  EXPECT_TRUE(leftovers(urdf).empty()) << "output left behind: " << leftovers(urdf).front();
}

// The left wing's extension element, as the generator writes it (attributes edited below).
const std::string kLeftWingLength =
    "link=\"wing_left\" flap_joint=\"flap_left\" "
    "pitch_joint=\"wing_pitch_left\" length=\"0.051900000000000002\"";

// ---- controls: the unedited inputs are accepted ----------------------------------------------

TEST(bad_input, AcceptedHawkmothSimulatesAndWritesTheCsv) {
  // The plain command, without --U: it must finish. (The shipped model has no amplitude: at
  // U = 0 the wings sit on the switching surface phi-dot = 0, where the pitch rule can chatter.)
  const std::string csv = removeOutputs(kTmp + "/" + testName() + ".csv");
  const RunResult r = runFlapbody("simulate " + quoteShell(hawkmothUrdfPath()) +
                                  " --cycles 1 --out " + quoteShell(csv));
  EXPECT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(fs::exists(csv));
  EXPECT_EQ(readFile(csv).rfind("time,heave,body_pitch,flap_left,flap_right,", 0), 0u);
  std::vector<std::string> rest = leftovers(csv);
  EXPECT_EQ(rest, std::vector<std::string>{fs::path(csv).filename().string()}) << "temporary left";
  removeOutputs(csv);
}

TEST(bad_input, AcceptedThinPlateOnTheTriangleBoundary) {
  // docs/theory/MODEL.md §4.5: a thin plate sits exactly on the triangle-inequality boundary I_zz =
  // I_xx + I_yy and must be accepted. The body becomes a plate in its x-y plane: izz = ixx + iyy
  // exactly (in double arithmetic, written with 17 digits). The generated wings are plates already.
  const double ixx = 1.6000000000000001e-08, iyy = 2.0800000000000001e-07;
  char izz[40];
  std::snprintf(izz, sizeof izz, "%.17g", ixx + iyy);
  ASSERT_EQ(std::strtod(izz, nullptr), ixx + iyy);
  const std::string model = writeModel(replaceOnce(
      hawkmothText(), "iyy=\"2.0800000000000001e-07\" iyz=\"0\" izz=\"2.0800000000000001e-07\"",
      std::string("iyy=\"2.0800000000000001e-07\" iyz=\"0\" izz=\"") + izz + "\""));
  const std::string csv = removeOutputs(kTmp + "/" + testName() + ".csv");
  const RunResult r = runFlapbody("simulate " + quoteShell(model) + " --U eq19 --cycles 1 --out " +
                                  quoteShell(csv));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(csv));
  removeOutputs(csv);
}

TEST(bad_input, AcceptedGenerateHawkmoth) {
  const std::string urdf = removeOutputs(kTmp + "/" + testName() + ".out.urdf");
  const RunResult r =
      runFlapbody("generate " + quoteShell(kHawkmothJson) + " -o " + quoteShell(urdf));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(urdf));
  removeOutputs(urdf);
}

// ---- simulate: bad models ----------------------------------------------------------------------

TEST(bad_input, BadModelMalformedXml) {
  // An unclosed <link>: the closing tags no longer match.
  const std::string model = writeModel(
      replaceOnce(hawkmothText(), "<link name=\"heave_link\"/>", "<link name=\"heave_link\">"));
  expectSimulateRejects(model, {{"XML", "line", "malformed"}, {}});
}

TEST(bad_input, BadModelJointNamesAMissingLink) {
  const std::string model = writeModel(replaceOnce(hawkmothText(), "<child link=\"stroke_left\"/>",
                                                   "<child link=\"stroke_nowhere\"/>"));
  expectSimulateRejects(model, {{"joint 'flap_left'", "stroke_nowhere"}, {}});
}

TEST(bad_input, BadModelWingNamesAMissingLink) {
  const std::string model = writeModel(replaceOnce(hawkmothText(), "link=\"wing_left\" flap_joint",
                                                   "link=\"wing_nowhere\" flap_joint"));
  expectSimulateRejects(model, {{"<flapbody:wing name='left'>", "link", "wing_nowhere"}, {}});
}

TEST(bad_input, BadModelWingWithoutLength) {
  const std::string model = writeModel(
      replaceOnce(hawkmothText(), kLeftWingLength,
                  "link=\"wing_left\" flap_joint=\"flap_left\" pitch_joint=\"wing_pitch_left\""));
  expectSimulateRejects(model, {{"<flapbody:wing name='left'>", "length", "missing"}, {}});
}

TEST(bad_input, BadModelR2HatNotAboveR1Hat) {
  const std::string model = writeModel(
      replaceOnce(hawkmothText(),
                  "link=\"wing_left\" flap_joint=\"flap_left\" pitch_joint=\"wing_pitch_left\" "
                  "length=\"0.051900000000000002\" area=\"0.00094780000000000005\" r1_hat=\"0.44\" "
                  "r2_hat=\"0.52500000000000002\"",
                  "link=\"wing_left\" flap_joint=\"flap_left\" pitch_joint=\"wing_pitch_left\" "
                  "length=\"0.051900000000000002\" area=\"0.00094780000000000005\" r1_hat=\"0.44\" "
                  "r2_hat=\"0.4\""));
  expectSimulateRejects(model, {{"<flapbody:wing name='left'>", "r2_hat"}, {0.4}});
}

TEST(bad_input, BadModelR2HatTooLargeForPositiveBetaParameters) {
  // lambda, gamma > 0 needs r1 (1 - r1) / (r2^2 - r1^2) > 1, i.e. r2^2 < r1 = 0.44 (r2 < 0.6633).
  const std::string model = writeModel(
      replaceOnce(hawkmothText(),
                  "link=\"wing_left\" flap_joint=\"flap_left\" pitch_joint=\"wing_pitch_left\" "
                  "length=\"0.051900000000000002\" area=\"0.00094780000000000005\" r1_hat=\"0.44\" "
                  "r2_hat=\"0.52500000000000002\"",
                  "link=\"wing_left\" flap_joint=\"flap_left\" pitch_joint=\"wing_pitch_left\" "
                  "length=\"0.051900000000000002\" area=\"0.00094780000000000005\" r1_hat=\"0.44\" "
                  "r2_hat=\"0.7\""));
  expectSimulateRejects(model, {{"<flapbody:wing name='left'>", "r2_hat", "Beta"}, {0.7}});
}

/// A joint appended to the hawkmoth before its extension elements.
std::string withExtraJoint(const std::string& joint_xml) {
  std::string text = hawkmothText();
  const size_t p = text.find("<flapbody:");
  if (p == std::string::npos) throw std::invalid_argument("no extension in the model");
  return text.insert(p, joint_xml + "\n  ");
}

TEST(bad_input, BadModelCycleInTheLinkTree) {
  // A fixed joint from a wing back to heave_link: urdfdom keeps the last parent and the tree
  // walk never ends (it was a stack overflow); the joint and the cycle are named instead.
  const std::string model =
      writeModel(withExtraJoint("<joint name=\"loop\" type=\"fixed\"><parent link=\"wing_left\"/>"
                                "<child link=\"heave_link\"/></joint>"));
  expectSimulateRejects(model, {{"joint 'loop'", "heave_link", "parent"}, {}});
}

TEST(bad_input, BadModelCycleDetachedFromTheRoot) {
  // Two extra links that are each other's parent: every link has one parent, yet no root.
  std::string text = withExtraJoint(
      "<link name=\"a\"/><link name=\"b\"/>"
      "<joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>"
      "<joint name=\"ba\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>");
  expectSimulateRejects(writeModel(text), {{"cycle", "'a'", "'b'"}, {}});
}

TEST(bad_input, BadModelJointJoinsALinkToItself) {
  const std::string model =
      writeModel(withExtraJoint("<joint name=\"self\" type=\"fixed\"><parent link=\"body\"/>"
                                "<child link=\"body\"/></joint>"));
  expectSimulateRejects(model, {{"joint 'self'", "itself"}, {}});
}

TEST(bad_input, BadModelJointDefinedTwice) {
  const std::string model = writeModel(withExtraJoint(
      "<link name=\"extra\"/><joint name=\"heave\" type=\"fixed\"><parent link=\"body\"/>"
      "<child link=\"extra\"/></joint>"));
  expectSimulateRejects(model, {{"joint 'heave'", "defined twice"}, {}});
}

TEST(bad_input, BadModelWingWhoseFlapJointDoesNotCarryIt) {
  // The left wing names the right wing's flap joint: flapping it would not move the wing.
  const std::string model =
      writeModel(replaceOnce(hawkmothText(), "link=\"wing_left\" flap_joint=\"flap_left\"",
                             "link=\"wing_left\" flap_joint=\"flap_right\""));
  expectSimulateRejects(model, {{"<flapbody:wing name='left'>", "flap_joint", "flap_right",
                                 "wing_left", "does not carry"},
                                {}});
}

TEST(bad_input, BadModelTwoWingsOnOneJoint) {
  // A third wing on the left wing's link and joints: two wings cannot share a flap joint.
  std::string text = hawkmothText();
  const size_t p = text.find("<flapbody:wing name=\"right\"");
  ASSERT_NE(p, std::string::npos);
  text.insert(p, "<flapbody:wing name=\"twin\" " + kLeftWingLength +
                     " area=\"0.00094780000000000005\" r1_hat=\"0.44\" r2_hat=\"0.525\"/>\n  ");
  expectSimulateRejects(writeModel(text),
                        {{"<flapbody:wing name='twin'>", "flap_joint", "already", "'left'"}, {}});
}

TEST(bad_input, BadModelDeviceThatNeverEnds) {
  // /dev/urandom as the model: read up to the size bound, then refused (it used to hang).
  const RunResult r = runFlapbody("info /dev/urandom");
  EXPECT_NE(r.status, 0) << r.err;
  EXPECT_NE(r.status, -1) << r.err;
  EXPECT_NE(r.err.find("/dev/urandom"), std::string::npos) << r.err;
}

TEST(bad_input, BadModelZeroJointAxis) {
  const std::string model =
      writeModel(replaceOnce(hawkmothText(), "<axis xyz=\"0 0 -1\"/>", "<axis xyz=\"0 0 0\"/>"));
  expectSimulateRejects(model, {{"joint 'flap_left'", "axis", "zero"}, {}});
}

TEST(bad_input, BadModelNegativeMass) {
  // The left wing's mass, negated: an insect-scale value, which the message must still give.
  std::string text = hawkmothText();
  const std::string wing = "<link name=\"wing_left\">";
  const size_t at = text.find(wing);
  ASSERT_NE(at, std::string::npos);
  const std::string mass = "<mass value=\"9.3936000000000003e-05\"/>";
  const size_t m = text.find(mass, at);
  ASSERT_NE(m, std::string::npos);
  text.replace(m, mass.size(), "<mass value=\"-9.3936000000000003e-05\"/>");
  expectSimulateRejects(writeModel(text), {{"link 'wing_left'", "mass"}, {-9.3936e-05}});
}

TEST(bad_input, BadModelInertiaNotPositiveDefinite) {
  const std::string model =
      writeModel(replaceOnce(hawkmothText(), "ixx=\"1.6000000000000001e-08\"", "ixx=\"-1e-09\""));
  expectSimulateRejects(model, {{"link 'body'", "inertia", "positive"}, {-1e-9}});
}

TEST(bad_input, BadModelInertiaViolatesTriangleInequality) {
  const std::string model = writeModel(replaceOnce(
      hawkmothText(), "iyz=\"0\" izz=\"2.0800000000000001e-07\"", "iyz=\"0\" izz=\"5e-07\""));
  expectSimulateRejects(model, {{"link 'body'", "inertia", "triangle"}, {5e-7}});
}

TEST(bad_input, BadModelMasslessLeafMovedByAJoint) {
  // Remove the left wing's inertial: a massless leaf on wing_pitch_left.
  std::string text = hawkmothText();
  const size_t at = text.find("<link name=\"wing_left\">");
  ASSERT_NE(at, std::string::npos);
  const size_t b = text.find("<inertial>", at), e = text.find("</inertial>", at);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  text.erase(b, e + std::string("</inertial>").size() - b);
  expectSimulateRejects(writeModel(text),
                        {{"link 'wing_left'", "massless", "wing_pitch_left"}, {}});
}

TEST(bad_input, BadModelMasslessLeafHandWritten) {
  // world -continuous-> arm (mass) -continuous-> tip (no inertial).
  const std::string xml =
      "<?xml version=\"1.0\"?>\n<robot name=\"leaf\">\n  <link name=\"world\"/>\n"
      "  <joint name=\"shoulder\" type=\"continuous\"><parent link=\"world\"/><child link=\"arm\"/>"
      "<axis xyz=\"0 1 0\"/></joint>\n"
      "  <link name=\"arm\"><inertial><mass value=\"1\"/>"
      "<inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" "
      "iyz=\"0\"/></inertial></link>\n"
      "  <joint name=\"elbow\" type=\"continuous\"><parent link=\"arm\"/><child link=\"tip\"/>"
      "<origin xyz=\"0 0 -1\"/><axis xyz=\"0 1 0\"/></joint>\n"
      "  <link name=\"tip\"/>\n</robot>\n";
  expectSimulateRejects(writeModel(xml), {{"link 'tip'", "massless", "elbow"}, {}});
}

TEST(bad_input, BadModelZeroMassWithInertia) {
  // A link with mass 0 but a rotational inertia is not a rigid body: it must be a model error
  // naming the link, not an internal Simbody exception.
  const std::string xml =
      "<?xml version=\"1.0\"?>\n<robot name=\"zero_mass\">\n  <link name=\"world\"/>\n"
      "  <joint name=\"spin\" type=\"continuous\"><parent link=\"world\"/>"
      "<child link=\"disc\"/><axis xyz=\"0 1 0\"/></joint>\n"
      "  <link name=\"disc\"><inertial><mass value=\"0\"/>"
      "<inertia ixx=\"1e-8\" iyy=\"2e-8\" izz=\"1e-8\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>"
      "</inertial></link>\n</robot>\n";
  expectSimulateRejects(writeModel(xml), {{"link 'disc'", "mass"}, {}});
}

TEST(bad_input, BadModelNonexistentFile) {
  const std::string model = kTmp + "/" + testName() + ".does_not_exist.urdf";
  fs::remove(model);
  expectSimulateRejects(model, {{"cannot be opened"}, {}});
}

// ---- generate: bad morphologies ----------------------------------------------------------------

TEST(bad_input, BadMorphologyMalformedJson) {
  const std::string text = readFile(kHawkmothJson);
  const std::string json = writeModel(text.substr(0, text.size() / 2), ".json");
  expectGenerateRejects(json, {{"malformed JSON"}, {}});
}

TEST(bad_input, BadMorphologyMissingKey) {
  nlohmann::json j = nlohmann::json::parse(readFile(kHawkmothJson));
  ASSERT_EQ(j["wing"].erase("r1_hat"), 1u);
  const std::string json = writeModel(j.dump(2), ".json");
  expectGenerateRejects(json, {{"wing.r1_hat", "missing"}, {}});
}

TEST(bad_input, BadMorphologyR2HatNotAboveR1Hat) {
  nlohmann::json j = nlohmann::json::parse(readFile(kHawkmothJson));
  j["wing"]["r2_hat"]["value"] = 0.4;
  const std::string json = writeModel(j.dump(2), ".json");
  expectGenerateRejects(json, {{"wing.r2_hat"}, {0.4}});
}

// ---- simulate: bad options and integration failures ------------------------------------------

void expectSimulateOptionRejected(const std::string& options, const std::string& needle) {
  const std::string csv = removeOutputs(kTmp + "/" + testName() + ".csv");
  const RunResult r = runFlapbody("simulate " + quoteShell(hawkmothUrdfPath()) + " " + options +
                                  " --out " + quoteShell(csv));
  EXPECT_NE(r.status, 0) << options;
  EXPECT_NE(r.err.find(needle), std::string::npos) << "stderr: " << r.err;
  EXPECT_TRUE(leftovers(csv).empty()) << "output left behind for " << options;
  removeOutputs(csv);
}

TEST(bad_input, SimulateChatterAtZeroInputIsAnError) {
  // U = 0: the paper's pitch rule makes phi-dot = 0 attracting from both sides (Zeno
  // switching); the run must stop with a message, not hang or write a partial file.
  expectSimulateOptionRejected("--cycles 1 --U 0", "chatters");
}

TEST(bad_input, SimulateBadOptions) {
  expectSimulateOptionRejected("--cycles 0", "--cycles");
  expectSimulateOptionRejected("--cycles 1 --accuracy 2", "--accuracy");
  expectSimulateOptionRejected("--cycles 1 --U abc", "'abc'");
  expectSimulateOptionRejected("--cycles 1 --init sideways", "--init");
  expectSimulateOptionRejected("--cycles 1 --fix no_such_joint", "no_such_joint");
}

}  // namespace
