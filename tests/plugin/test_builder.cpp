// The Simbody builder (plugin/flap_model.h): small hand-derivable URDFs written in this file,
// built with FlapModel::build and checked against closed forms, and the axis conventions of
// the shipped hawkmoth model (docs/theory/MODEL.md §2).
//
// Sign conventions used throughout: world z up, gravity (0, 0, -g). A revolute joint about
// +y turns x toward -z: R_y(th) = [[c, 0, s], [0, 1, 0], [-s, 0, c]], so a point at (0, 0, -l)
// (hanging below the pivot) goes to (-l sin th, 0, -l cos th), and with F = (0, 0, -m g) the
// gravity torque about +y is (r x F)_y = r_z F_x - r_x F_z = -m g l sin th (restoring).
#include <Simbody.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "plugin/flap_model.h"
#include "plugin/model_description.h"
#include "plugin/model_error.h"
#include "plugin/morphology.h"
#include "plugin/urdf_writer.h"

namespace {

namespace sb = SimTK;
using flapbody::BuildOptions;
using flapbody::FlapModel;
using flapbody::ModelDescription;

const std::string kSourceDir = FLAPBODY_SOURCE_DIR;
const std::string kHawkmothUrdf = kSourceDir + "/urdf/hawkmoth.urdf";
const std::string kHawkmothJson = kSourceDir + "/urdf/morphology/hawkmoth.json";

// Tolerances. All test models have O(1) masses, lengths and inertias (except the hawkmoth),
// so the quantities compared are O(1) and the results of a few dozen floating-point operations
// (Simbody's O(n) recursions over <= 2 bodies): a few hundred ulps at most.
constexpr double kMassMatrixTol = 1e-12;  // relative to the largest entry of M
constexpr double kAccelTol = 1e-12;       // [1/s^2] or [m/s^2]: forward dynamics, O(1) values
constexpr double kPositionTol = 1e-14;    // [m] / [-]: one or two 3x3 rotations of O(1) vectors
// The hawkmoth's lengths are ~5e-2 m; its comparisons are of exact trigonometry at that scale.
constexpr double kHawkPositionTol = 1e-15;   // [m]
constexpr double kHawkDirectionTol = 1e-14;  // unit vectors

// ---- helpers --------------------------------------------------------------------------------

std::string robot(const std::string& body) {
  return "<?xml version=\"1.0\"?>\n"
         "<robot name=\"t\" xmlns:flapbody=\"https://flapbody.github.io/urdf-extension/1\">\n"
         "  <link name=\"world\"/>\n" +
         body + "</robot>\n";
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

/// A link with an inertial block: mass m, COM at xyz (inertial frame rotated by rpy),
/// inertia about the COM in the inertial frame.
std::string link(const std::string& name, double m, std::array<double, 3> xyz,
                 std::array<double, 6> I, std::array<double, 3> rpy = {0, 0, 0}) {
  return "  <link name=\"" + name + "\"><inertial>\n    <origin xyz=\"" + num(xyz[0]) + " " +
         num(xyz[1]) + " " + num(xyz[2]) + "\" rpy=\"" + num(rpy[0]) + " " + num(rpy[1]) + " " +
         num(rpy[2]) + "\"/>\n    <mass value=\"" + num(m) + "\"/>\n    <inertia ixx=\"" +
         num(I[0]) + "\" iyy=\"" + num(I[1]) + "\" izz=\"" + num(I[2]) + "\" ixy=\"" + num(I[3]) +
         "\" ixz=\"" + num(I[4]) + "\" iyz=\"" + num(I[5]) + "\"/>\n  </inertial></link>\n";
}

std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& axis,
                  const std::string& xyz = "0 0 0", const std::string& rpy = "0 0 0") {
  std::string j = "  <joint name=\"" + name + "\" type=\"" + type + "\">\n    <parent link=\"" +
                  parent + "\"/>\n    <child link=\"" + child + "\"/>\n    <origin xyz=\"" + xyz +
                  "\" rpy=\"" + rpy + "\"/>\n";
  if (!axis.empty()) j += "    <axis xyz=\"" + axis + "\"/>\n";
  if (type == "revolute" || type == "prismatic")
    j += "    <limit lower=\"-10\" upper=\"10\" effort=\"0\" velocity=\"100\"/>\n";
  return j + "  </joint>\n";
}

FlapModel buildString(const std::string& xml, const std::string& file,
                      const BuildOptions& options = {}) {
  return FlapModel::build(flapbody::parseModelString(xml, file), options);
}

/// System q index of a coordinate name (all q, free or not).
int qIndex(const FlapModel& model, const std::string& name) {
  for (const auto& [n, i] : model.getAllQNames())
    if (n == name) return i;
  throw std::invalid_argument("no q named " + name);
}

/// System u index of a free coordinate's rate ("name_dot").
int uIndex(const FlapModel& model, const std::string& name) {
  const int x = model.findStateIndex(name + "_dot");
  return model.getFreeUIndices().at(x - model.getNumFreeQ());
}

void setQ(const FlapModel& model, sb::State& s, const std::string& name, double value) {
  s.updQ()[qIndex(model, name)] = value;
}

sb::Matrix massMatrix(const FlapModel& model, sb::State& s) {
  model.getSystem().realize(s, sb::Stage::Position);
  sb::Matrix M;
  model.getMatter().calcM(s, M);
  return M;
}

double maxAbs(const sb::Matrix& M) {
  double m = 0;
  for (int i = 0; i < M.nrow(); ++i)
    for (int j = 0; j < M.ncol(); ++j) m = std::max(m, std::abs(M(i, j)));
  return m;
}

const sb::MobilizedBody& bodyOf(const FlapModel& model, const std::string& joint) {
  return model.getMatter().getMobilizedBody(model.findMobilizer(joint));
}

sb::Mat33 rotX(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return sb::Mat33(1, 0, 0, 0, c, -s, 0, s, c);
}
sb::Mat33 rotY(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return sb::Mat33(c, 0, s, 0, 1, 0, -s, 0, c);
}
sb::Mat33 rotZ(double a) {
  const double c = std::cos(a), s = std::sin(a);
  return sb::Mat33(c, -s, 0, s, c, 0, 0, 0, 1);
}
/// URDF rpy: roll about fixed X, then pitch about fixed Y, then yaw about fixed Z.
sb::Mat33 rpyMatrix(double r, double p, double y) { return rotZ(y) * rotY(p) * rotX(r); }

sb::Mat33 cross(const sb::Vec3& c) {
  return sb::Mat33(0, -c[2], c[1], c[2], 0, -c[0], -c[1], c[0], 0);
}

void expectVecNear(const sb::Vec3& got, const sb::Vec3& want, double tol, const std::string& what) {
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(got[k], want[k], tol)
        << what << " component " << k << ": got " << got << ", want " << want;
}

void expectMatNear(const sb::Mat33& got, const sb::Mat33& want, double tol,
                   const std::string& what) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(got(i, j), want(i, j), tol) << what << " (" << i << "," << j << ")";
}

/// The shipped hawkmoth model; if urdf/hawkmoth.urdf is absent (generator being finished),
/// the same text generated in-process from urdf/morphology/hawkmoth.json.
ModelDescription hawkmothDescription() {
  if (std::filesystem::exists(kHawkmothUrdf)) return flapbody::readModelFile(kHawkmothUrdf);
  return flapbody::parseModelString(
      flapbody::writeUrdf(flapbody::readMorphologyJson(kHawkmothJson)), "generated hawkmoth.urdf");
}

std::string hawkmothText() {
  if (std::filesystem::exists(kHawkmothUrdf)) {
    std::ifstream in(kHawkmothUrdf, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  return flapbody::writeUrdf(flapbody::readMorphologyJson(kHawkmothJson));
}

std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  size_t n = 0;
  for (size_t p = text.find(from); p != std::string::npos; p = text.find(from, p + to.size())) {
    text.replace(p, from.size(), to);
    ++n;
  }
  if (n == 0) throw std::invalid_argument("text to replace not found: " + from);
  return text;
}

// ---- simple pendulum -------------------------------------------------------------------------
// world -(revolute | continuous about +y)-> bob: mass m at (0, 0, -l) in the link frame,
// inertia I_c about its COM. Expected (see the file comment):
//   M = I_c,yy + m l^2,  theta'' = -m g l sin(theta) / (I_c,yy + m l^2),
//   COM in ground = (-l sin theta, 0, -l cos theta).

constexpr double kPendM = 2.0, kPendL = 0.5;
constexpr std::array<double, 6> kPendI{2e-4, 3e-4, 2e-4, 0, 0, 0};

std::string pendulum(const std::string& type) {
  return robot(joint("pivot", type, "world", "bob", "0 1 0") +
               link("bob", kPendM, {0, 0, -kPendL}, kPendI));
}

TEST(builder, PendulumMassMatrixGravityAndKinematics) {
  for (const std::string type : {"continuous", "revolute"}) {
    SCOPED_TRACE(type);
    const FlapModel model = buildString(pendulum(type), "pendulum.urdf");
    ASSERT_EQ(model.getStateNames(), (std::vector<std::string>{"pivot", "pivot_dot"}));
    const double I = kPendI[1] + kPendM * kPendL * kPendL;
    const double g = model.getGravity();
    EXPECT_EQ(g, 9.81);  // docs/theory/MODEL.md §2.1 default when <flapbody:environment> is absent
    const sb::MobilizedBody& bob = bodyOf(model, "pivot");
    for (double th : {0.0, 0.3, -1.1, 2.0, 3.0}) {
      SCOPED_TRACE("theta = " + num(th));
      sb::State s = model.getDefaultState();
      setQ(model, s, "pivot", th);
      const sb::Matrix M = massMatrix(model, s);
      ASSERT_EQ(M.nrow(), 1);
      EXPECT_NEAR(M(0, 0), I, kMassMatrixTol * I);

      model.getSystem().realize(s, sb::Stage::Acceleration);
      const double want = -kPendM * g * kPendL * std::sin(th) / I;
      EXPECT_NEAR(s.getUDot()[uIndex(model, "pivot")], want, kAccelTol);

      const sb::Vec3 com = bob.findStationLocationInGround(s, sb::Vec3(0, 0, -kPendL));
      expectVecNear(com, sb::Vec3(-kPendL * std::sin(th), 0, -kPendL * std::cos(th)), kPositionTol,
                    "pendulum COM");
      expectVecNear(bob.findMassCenterLocationInGround(s), com, kPositionTol, "mass centre");
    }
  }
}

// ---- slider-pendulum --------------------------------------------------------------------------
// world -prismatic along +x-> cart (mass Mc) -continuous about +y-> bob (m at (0,0,-l), I_c).
// Bob COM = (x - l sin th, 0, -l cos th), velocity (x' - l cos th th', 0, l sin th th'):
//   T = 1/2 (Mc + m) x'^2 - m l cos th x' th' + 1/2 (I_c + m l^2) th'^2
//   M = [[Mc + m, -m l cos th], [-m l cos th, I_c + m l^2]]   (rows/cols: x, th)

constexpr double kCartM = 3.0;

std::string sliderPendulum() {
  return robot(joint("slider", "prismatic", "world", "cart", "1 0 0") +
               link("cart", kCartM, {0, 0, 0}, {0.1, 0.2, 0.25, 0, 0, 0}) +
               joint("pivot", "continuous", "cart", "bob", "0 1 0") +
               link("bob", kPendM, {0, 0, -kPendL}, kPendI));
}

TEST(builder, SliderPendulumMassMatrixAtSeveralAngles) {
  const FlapModel model = buildString(sliderPendulum(), "slider_pendulum.urdf");
  ASSERT_EQ(model.getStateNames(),
            (std::vector<std::string>{"slider", "pivot", "slider_dot", "pivot_dot"}));
  const int ux = uIndex(model, "slider"), ut = uIndex(model, "pivot");
  for (double th : {0.0, 0.4, M_PI / 2, 2.5, -1.2}) {
    SCOPED_TRACE("theta = " + num(th));
    sb::State s = model.getDefaultState();
    setQ(model, s, "slider", 0.7);  // x must not matter
    setQ(model, s, "pivot", th);
    const sb::Matrix M = massMatrix(model, s);
    ASSERT_EQ(M.nrow(), 2);
    const double coupling = -kPendM * kPendL * std::cos(th);
    const double tol = kMassMatrixTol * maxAbs(M);
    EXPECT_NEAR(M(ux, ux), kCartM + kPendM, tol);
    EXPECT_NEAR(M(ux, ut), coupling, tol);
    EXPECT_NEAR(M(ut, ux), coupling, tol);
    EXPECT_NEAR(M(ut, ut), kPendI[1] + kPendM * kPendL * kPendL, tol);
  }
}

// ---- fixed_joints (= --fix) -------------------------------------------------------------------

TEST(builder, FixedJointsLockedCartGivesTheSimplePendulum) {
  BuildOptions options;
  options.fixed_joints = {"slider"};
  const FlapModel model = buildString(sliderPendulum(), "slider_pendulum.urdf", options);
  EXPECT_EQ(model.getStateNames(), (std::vector<std::string>{"pivot", "pivot_dot"}));
  EXPECT_EQ(model.getNumFreeQ(), 1);
  EXPECT_EQ(model.getNumFreeU(), 1);
  EXPECT_THROW(model.findStateIndex("slider"), std::invalid_argument);
  // With the cart held, the bob is a simple pendulum about a fixed pivot.
  const double I = kPendI[1] + kPendM * kPendL * kPendL;
  const double th = 0.8;
  sb::State s = model.getDefaultState();
  setQ(model, s, "pivot", th);
  model.getSystem().prescribe(s);
  model.getSystem().realize(s, sb::Stage::Acceleration);
  EXPECT_EQ(s.getQ()[qIndex(model, "slider")], 0.0);
  const int cart_u = bodyOf(model, "slider").getFirstUIndex(s);
  EXPECT_EQ(s.getUDot()[cart_u], 0.0);
  EXPECT_NEAR(s.getUDot()[uIndex(model, "pivot")],
              -kPendM * model.getGravity() * kPendL * std::sin(th) / I, kAccelTol);
}

// A tree has one parent per link. A second parent joint (here closing a loop through the root
// chain) and a loop cut off from the root are refused by name, before urdfdom or the builder
// walk them (found by fuzz/fuzz_model_loader: endless recursion, and a leak inside urdfdom).
std::string modelErrorOf(const std::string& xml) {
  try {
    flapbody::parseModelString(xml, "loop.urdf");
  } catch (const flapbody::ModelError& e) {
    return e.what();
  }
  return "no ModelError";
}

TEST(builder, LinkWithTwoParentJointsIsAModelError) {
  const std::string xml = robot(
      "  <link name=\"a\"/>\n  <link name=\"b\"/>\n" + joint("wa", "fixed", "world", "a", "") +
      joint("ab", "fixed", "a", "b", "") + joint("ba", "fixed", "b", "a", ""));
  const std::string what = modelErrorOf(xml);
  EXPECT_NE(what.find("joint 'ba'"), std::string::npos) << what;
  EXPECT_NE(what.find("already has the parent joint 'wa'"), std::string::npos) << what;
}

TEST(builder, LoopCutOffFromTheRootIsAModelError) {
  const std::string xml =
      robot("  <link name=\"a\"/>\n  <link name=\"b\"/>\n" + joint("ab", "fixed", "a", "b", "") +
            joint("ba", "fixed", "b", "a", ""));
  const std::string what = modelErrorOf(xml);
  EXPECT_NE(what.find("closes a cycle in the link tree"), std::string::npos) << what;
}

// tinyxml2 (our reader) turns a carriage return in an attribute into a line feed, urdfdom's
// TinyXML 1 keeps it: the joint is then not found in urdfdom's model (found by
// fuzz/fuzz_model_loader: a null dereference).
TEST(builder, NameReadDifferentlyByUrdfdomIsAModelError) {
  const std::string xml =
      robot("  <link name=\"a\"/>\n" + joint("fix\red", "fixed", "world", "a", ""));
  const std::string what = modelErrorOf(xml);
  EXPECT_NE(what.find("not found in urdfdom's model"), std::string::npos) << what;
}

// urdfdom logs an <inertial> it cannot read and keeps the link with zero mass and inertia; the
// loader refuses it instead of building a massless link (found with the fuzz seed corpus).
TEST(builder, UnreadableInertialIsAModelError) {
  const std::string body = link("b", 1.0, {0, 0, 0}, {1, 1, 1, 0, 0, 0});
  const std::string tail = joint("j", "fixed", "world", "b", "");
  const std::string nan_mass =
      modelErrorOf(robot(replaceAll(body, "<mass value=\"1\"", "<mass value=\"nan\"") + tail));
  EXPECT_NE(nan_mass.find("<mass> attribute value"), std::string::npos) << nan_mass;
  EXPECT_NE(nan_mass.find("'nan' is not a finite number"), std::string::npos) << nan_mass;
  const std::string bad_origin = modelErrorOf(
      robot(replaceAll(body, "<origin xyz=\"0 0 0\"", "<origin xyz=\"0 x 0\"") + tail));
  EXPECT_NE(bad_origin.find("urdfdom could not read it"), std::string::npos) << bad_origin;
}

TEST(builder, FixedJointsUnknownJointIsAModelError) {
  BuildOptions options;
  options.fixed_joints = {"no_such_joint"};
  try {
    buildString(sliderPendulum(), "slider_pendulum.urdf", options);
    FAIL() << "expected ModelError";
  } catch (const flapbody::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_joint"), std::string::npos) << e.what();
  }
}

// ---- planar base -------------------------------------------------------------------------------
// world -planar, normal (0 -1 0)-> body (mass m, COM at its origin, inertia diag).
// docs/MODEL_FILE.md / flap_model.cpp: e1 = the first of the joint frame's x, y, z not parallel
// to the normal n, e2 = n x e1. For n = -y: e1 = +x, e2 = (-y) x (+x) = +z. The rotation is
// about n = -y: the body x axis goes to (cos a, 0, sin a) (nose up).
// M = diag(I_yy, m, m) (rotation about the COM; translations of the COM).

constexpr double kPlanarM = 1.5;
constexpr std::array<double, 6> kPlanarI{0.02, 0.03, 0.04, 0, 0, 0};

TEST(builder, PlanarNamesDirectionsAndMassMatrix) {
  const FlapModel model = buildString(robot(joint("base", "planar", "world", "body", "0 -1 0") +
                                            link("body", kPlanarM, {0, 0, 0}, kPlanarI)),
                                      "planar.urdf");
  ASSERT_EQ(model.getStateNames(),
            (std::vector<std::string>{"base.rot", "base.x", "base.y", "base.rot_dot", "base.x_dot",
                                      "base.y_dot"}));
  const sb::MobilizedBody& body = bodyOf(model, "base");

  sb::State s = model.getDefaultState();
  setQ(model, s, "base.x", 0.3);
  model.getSystem().realize(s, sb::Stage::Position);
  expectVecNear(body.getBodyOriginLocation(s), sb::Vec3(0.3, 0, 0), kPositionTol, "base.x -> +x");

  s = model.getDefaultState();
  setQ(model, s, "base.y", 0.2);
  model.getSystem().realize(s, sb::Stage::Position);
  expectVecNear(body.getBodyOriginLocation(s), sb::Vec3(0, 0, 0.2), kPositionTol, "base.y -> +z");

  s = model.getDefaultState();
  const double a = 0.4;
  setQ(model, s, "base.rot", a);
  setQ(model, s, "base.x", -0.1);
  setQ(model, s, "base.y", 0.25);
  model.getSystem().realize(s, sb::Stage::Position);
  // Translations are along the fixed in-plane axes, whatever the rotation.
  expectVecNear(body.getBodyOriginLocation(s), sb::Vec3(-0.1, 0, 0.25), kPositionTol,
                "translation after rotation");
  expectVecNear(body.getBodyRotation(s).x(), sb::Vec3(std::cos(a), 0, std::sin(a)), kPositionTol,
                "body x axis after base.rot");
  const sb::Matrix M = massMatrix(model, s);
  ASSERT_EQ(M.nrow(), 3);
  const int ur = uIndex(model, "base.rot"), ux = uIndex(model, "base.x"),
            uy = uIndex(model, "base.y");
  const double tol = kMassMatrixTol * maxAbs(M);
  EXPECT_NEAR(M(ur, ur), kPlanarI[1], tol);
  EXPECT_NEAR(M(ux, ux), kPlanarM, tol);
  EXPECT_NEAR(M(uy, uy), kPlanarM, tol);
  EXPECT_NEAR(M(ur, ux), 0, tol);
  EXPECT_NEAR(M(ur, uy), 0, tol);
  EXPECT_NEAR(M(ux, uy), 0, tol);

  // Free fall: only the vertical in-plane coordinate (e2 = +z) accelerates, at -g.
  model.getSystem().realize(s, sb::Stage::Acceleration);
  EXPECT_NEAR(s.getUDot()[uy], -model.getGravity(), kAccelTol);
  EXPECT_NEAR(s.getUDot()[ux], 0, kAccelTol);
  EXPECT_NEAR(s.getUDot()[ur], 0, kAccelTol);
}

TEST(builder, PlanarInPlaneAxesForOtherNormals) {
  struct Case {
    const char* normal;
    sb::Vec3 e1, e2;
  };
  // n = +z: e1 = x, e2 = z x x = y.  n = +x: x is parallel, e1 = y, e2 = x x y = z.
  const Case cases[] = {{"0 0 1", {1, 0, 0}, {0, 1, 0}}, {"1 0 0", {0, 1, 0}, {0, 0, 1}}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.normal);
    const FlapModel model = buildString(robot(joint("base", "planar", "world", "body", c.normal) +
                                              link("body", kPlanarM, {0, 0, 0}, kPlanarI)),
                                        "planar.urdf");
    const sb::MobilizedBody& body = bodyOf(model, "base");
    sb::State s = model.getDefaultState();
    setQ(model, s, "base.x", 0.3);
    setQ(model, s, "base.y", 0.2);
    model.getSystem().realize(s, sb::Stage::Position);
    expectVecNear(body.getBodyOriginLocation(s), 0.3 * c.e1 + 0.2 * c.e2, kPositionTol,
                  "in-plane translation");
  }
}

// ---- floating joint ----------------------------------------------------------------------------

TEST(builder, FloatingNamesAndFreeFall) {
  const FlapModel model =
      buildString(robot(joint("free", "floating", "world", "body", "") +
                        link("body", 0.7, {0, 0, 0}, {0.01, 0.02, 0.025, 0, 0, 0})),
                  "floating.urdf");
  const std::vector<std::string> q{"free.rx", "free.ry", "free.rz", "free.x", "free.y", "free.z"};
  ASSERT_EQ(model.getNumFreeQ(), 6);
  ASSERT_EQ(model.getNumFreeU(), 6);
  const auto& names = model.getStateNames();
  EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + 6), q);
  // Rates: the Bushing's u are q-dot, named "<q>_dot" (docs/MODEL_FILE.md).
  for (size_t k = 0; k < q.size(); ++k) EXPECT_EQ(names[6 + k], q[k] + "_dot");

  sb::State s = model.getDefaultState();
  setQ(model, s, "free.x", 0.1);
  setQ(model, s, "free.y", 0.2);
  setQ(model, s, "free.z", 0.3);
  setQ(model, s, "free.rx", 0.25);
  model.getSystem().realize(s, sb::Stage::Acceleration);
  const sb::MobilizedBody& body = bodyOf(model, "free");
  expectVecNear(body.getBodyOriginLocation(s), sb::Vec3(0.1, 0.2, 0.3), kPositionTol, "origin");
  expectMatNear(sb::Mat33(body.getBodyRotation(s)), rotX(0.25), kPositionTol, "rotation");
  for (const auto& n : q) {
    const double want = n == "free.z" ? -model.getGravity() : 0.0;
    EXPECT_NEAR(s.getUDot()[uIndex(model, n)], want, kAccelTol) << n;
  }
}

// ---- axes and origins --------------------------------------------------------------------------

TEST(builder, AxesNonUnitAxisBehavesLikeUnitAxis) {
  const auto make = [](const std::string& axis) {
    return buildString(robot(joint("pivot", "continuous", "world", "arm", axis) +
                             link("arm", 1.3, {0.4, 0.1, 0.2}, {0.02, 0.03, 0.04, 0.001, 0, 0})),
                       "axis.urdf");
  };
  const FlapModel two = make("0 0 2"), one = make("0 0 1");
  const auto& axis = two.getDescription().joints.at(0).axis;
  EXPECT_EQ(axis, (std::array<double, 3>{0, 0, 1})) << "axis normalized on read";
  const double q = 0.7;
  sb::State s2 = two.getDefaultState(), s1 = one.getDefaultState();
  setQ(two, s2, "pivot", q);
  setQ(one, s1, "pivot", q);
  const sb::Matrix M2 = massMatrix(two, s2), M1 = massMatrix(one, s1);
  EXPECT_NEAR(M2(0, 0), M1(0, 0), kMassMatrixTol * M1(0, 0));
  const sb::Vec3 p2 = bodyOf(two, "pivot").findStationLocationInGround(s2, sb::Vec3(0.4, 0.1, 0.2));
  const sb::Vec3 p1 = bodyOf(one, "pivot").findStationLocationInGround(s1, sb::Vec3(0.4, 0.1, 0.2));
  expectVecNear(p2, p1, kPositionTol, "station, axis 0 0 2 vs 0 0 1");
  // Closed form: a right-handed turn about +z by q.
  expectVecNear(
      p2,
      sb::Vec3(0.4 * std::cos(q) - 0.1 * std::sin(q), 0.4 * std::sin(q) + 0.1 * std::cos(q), 0.2),
      kPositionTol, "station, closed form");
}

TEST(builder, AxesJointOriginRpyRotatesTheChildFrame) {
  // Revolute about the joint frame's x; origin xyz, rpy (URDF: R = Rz(yaw) Ry(pitch) Rx(roll)).
  // At q the child frame is X_GC = (R_origin, p_origin) * (Rx(q), 0).
  const double r = 0.3, p = -0.4, y = 0.5;
  const FlapModel model =
      buildString(robot(joint("hinge", "revolute", "world", "arm", "1 0 0", "0.1 -0.2 0.3",
                              num(r) + " " + num(p) + " " + num(y)) +
                        link("arm", 1.0, {0, 0.5, 0}, {0.02, 0.01, 0.02, 0, 0, 0})),
                  "rpy.urdf");
  const sb::MobilizedBody& arm = bodyOf(model, "hinge");
  const sb::Mat33 R0 = rpyMatrix(r, p, y);
  for (double q : {0.0, 0.6}) {
    SCOPED_TRACE("q = " + num(q));
    sb::State s = model.getDefaultState();
    setQ(model, s, "hinge", q);
    model.getSystem().realize(s, sb::Stage::Position);
    expectMatNear(sb::Mat33(arm.getBodyRotation(s)), R0 * rotX(q), kPositionTol, "R_GC");
    expectVecNear(arm.getBodyOriginLocation(s), sb::Vec3(0.1, -0.2, 0.3), kPositionTol, "origin");
    // A station on the child's y axis, from the closed form.
    expectVecNear(arm.findStationLocationInGround(s, sb::Vec3(0, 0.5, 0)),
                  sb::Vec3(0.1, -0.2, 0.3) + R0 * rotX(q) * sb::Vec3(0, 0.5, 0), kPositionTol,
                  "station");
  }
}

// ---- mass properties ---------------------------------------------------------------------------
// URDF inertial: COM c and inertial frame C (rotation R = rpy) in the link frame B; inertia I_C
// about the COM in C. About the B origin, in B:  I_o = R I_C R^T + m (|c|^2 E - c c^T).
// Through a floating joint at q = 0 (Bushing: u = [angular rates; origin velocity], both in
// the world = B at q = 0), T = 1/2 w.I_o.w + m v.(w x c) + 1/2 m v^2, so
//   M = [[I_o, m [c]x], [-m [c]x, m E]].

TEST(builder, MassPropertiesInertialOriginOffsetAndRotation) {
  const double m = 1.2;
  const sb::Vec3 c(0.1, -0.2, 0.05);
  const std::array<double, 3> rpy{0.3, 0.2, -0.6};
  const std::array<double, 6> Ic{0.02, 0.03, 0.04, 0.001, -0.002, 0.003};  // xx yy zz xy xz yz
  const FlapModel model = buildString(robot(joint("free", "floating", "world", "body", "") +
                                            link("body", m, {c[0], c[1], c[2]}, Ic, rpy)),
                                      "mass.urdf");
  const sb::Mat33 R = rpyMatrix(rpy[0], rpy[1], rpy[2]);
  const sb::Mat33 IC(Ic[0], Ic[3], Ic[4], Ic[3], Ic[1], Ic[5], Ic[4], Ic[5], Ic[2]);
  const sb::Mat33 E(1, 0, 0, 0, 1, 0, 0, 0, 1);
  const sb::Mat33 Io = R * IC * ~R + m * (sb::dot(c, c) * E - sb::outer(c, c));

  sb::State s = model.getDefaultState();
  model.getSystem().realize(s, sb::Stage::Position);
  const sb::MassProperties& mp = bodyOf(model, "free").getBodyMassProperties(s);
  EXPECT_DOUBLE_EQ(mp.getMass(), m);
  expectVecNear(mp.getMassCenter(), c, kPositionTol, "mass centre");
  expectMatNear(mp.getInertia().toMat33(), Io, kMassMatrixTol, "inertia about the body origin");

  const sb::Matrix M = massMatrix(model, s);
  ASSERT_EQ(M.nrow(), 6);
  const sb::Mat33 mc = m * cross(c);
  const double tol = kMassMatrixTol * maxAbs(M);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(M(i, j), Io(i, j), tol) << "M_ww(" << i << "," << j << ")";
      EXPECT_NEAR(M(i, 3 + j), mc(i, j), tol) << "M_wv(" << i << "," << j << ")";
      EXPECT_NEAR(M(3 + i, j), -mc(i, j), tol) << "M_vw(" << i << "," << j << ")";
      EXPECT_NEAR(M(3 + i, 3 + j), m * E(i, j), tol) << "M_vv(" << i << "," << j << ")";
    }
}

// ---- the hawkmoth: axis conventions of docs/theory/MODEL.md §2 ---------------------------------

/// The hawkmoth model, built once.
const FlapModel& model() {
  static const FlapModel m = FlapModel::build(hawkmothDescription());
  return m;
}

int wingIndex(const FlapModel& m, const std::string& name) {
  for (int i = 0; i < m.getNumWings(); ++i)
    if (m.getWing(i).name == name) return i;
  throw std::invalid_argument("no wing " + name);
}

TEST(builder, HawkmothStateNamesInOrder) {
  EXPECT_EQ(model().getStateNames(),
            (std::vector<std::string>{"heave", "body_pitch", "flap_left", "flap_right", "heave_dot",
                                      "body_pitch_dot", "flap_left_dot", "flap_right_dot"}));
  EXPECT_EQ(model().findStateIndex("flap_right_dot"), 7);
  try {
    model().findStateIndex("wing_pitch_left");  // prescribed: not a state
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("wing_pitch_left"), std::string::npos) << msg;
    for (const auto& n : model().getStateNames())
      EXPECT_NE(msg.find(n), std::string::npos) << "message does not list " << n << ": " << msg;
  }
  EXPECT_THROW(model().findStateIndex(""), std::invalid_argument);
}

TEST(builder, HawkmothPositiveFlapSweepsEachWingTipForward) {
  // docs/theory/MODEL.md §2.4: phi = 0 with the span along +/- y_B; positive phi sweeps that wing
  // forward (+x_B).
  for (const std::string side : {"left", "right"}) {
    SCOPED_TRACE(side);
    const int w = wingIndex(model(), side);
    const double R = model().getWing(w).description->length;
    const sb::MobilizedBody& wing =
        model().getMatter().getMobilizedBody(model().getWing(w).wing_body);
    const double span_sign = side == "left" ? 1.0 : -1.0;  // left wing along +y_B
    for (double phi : {0.0, 0.3, -0.5}) {
      SCOPED_TRACE("phi = " + num(phi));
      sb::State s = model().getDefaultState();
      setQ(model(), s, "flap_" + side, phi);
      model().getSystem().prescribe(s);
      model().getSystem().realize(s, sb::Stage::Position);
      const sb::Vec3 tip = wing.findStationLocationInGround(s, sb::Vec3(0, R, 0));
      expectVecNear(tip, sb::Vec3(R * std::sin(phi), span_sign * R * std::cos(phi), 0),
                    kHawkPositionTol, "wing tip");
      if (phi > 0) EXPECT_GT(tip[0], 0) << "positive phi must move the tip forward";
    }
  }
}

TEST(builder, HawkmothPitchRaisesTheLeadingEdgeOnTheDownstroke) {
  // docs/theory/MODEL.md §2.5: eta = alpha_m on the downstroke (phi-dot > 0), pi - alpha_m on the
  // upstroke; positive eta raises the leading edge: x_W = (cos eta, 0, sin eta) in B at phi = 0.
  const double alpha_m = model().getDescription().stroke->alpha_m;
  for (const std::string side : {"left", "right"}) {
    SCOPED_TRACE(side);
    const int w = wingIndex(model(), side);
    const sb::MobilizedBody& wing =
        model().getMatter().getMobilizedBody(model().getWing(w).wing_body);
    sb::State s = model().getDefaultState();
    EXPECT_EQ(model().getStrokeSign(s, w), +1) << "default state is on the downstroke";
    model().getSystem().realize(s, sb::Stage::Position);
    EXPECT_NEAR(model().getWingPitch(s, w), alpha_m, kHawkDirectionTol);
    const sb::Vec3 xw = wing.getBodyRotation(s).x();
    expectVecNear(xw, sb::Vec3(std::cos(alpha_m), 0, std::sin(alpha_m)), kHawkDirectionTol,
                  "leading edge direction, downstroke");
    EXPECT_GT(xw[0], 0) << "leading edge forward on the downstroke";
    EXPECT_GT(xw[2], 0) << "leading edge up on the downstroke";
    // The planform's y_W is the span, outward.
    expectVecNear(wing.getBodyRotation(s).y(), sb::Vec3(0, side == "left" ? 1 : -1, 0),
                  kHawkDirectionTol, "span axis");

    model().setStrokeSign(s, w, -1);
    model().getSystem().realize(s, sb::Stage::Position);
    EXPECT_NEAR(model().getWingPitch(s, w), M_PI - alpha_m, kHawkDirectionTol);
    expectVecNear(wing.getBodyRotation(s).x(), sb::Vec3(-std::cos(alpha_m), 0, std::sin(alpha_m)),
                  kHawkDirectionTol, "leading edge direction, upstroke");
  }
}

TEST(builder, HawkmothFreePitchPositiveEtaRaisesTheLeadingEdge) {
  // The same joints with schedule="free": the pitch joints become ordinary coordinates.
  std::string text = hawkmothText();
  text = replaceAll(text, "pitch_joint=\"wing_pitch_left\"",
                    "pitch_joint=\"wing_pitch_left\" schedule=\"free\"");
  text = replaceAll(text, "pitch_joint=\"wing_pitch_right\"",
                    "pitch_joint=\"wing_pitch_right\" schedule=\"free\"");
  const FlapModel model = buildString(text, "hawkmoth_free_pitch.urdf");
  EXPECT_EQ(model.getNumFreeQ(), 6);
  for (const std::string side : {"left", "right"}) {
    SCOPED_TRACE(side);
    model.findStateIndex("wing_pitch_" + side);  // a state now (throws if not)
    int w = -1;
    for (int i = 0; i < model.getNumWings(); ++i)
      if (model.getWing(i).name == side) w = i;
    ASSERT_GE(w, 0);
    const double eta = 0.35;
    sb::State s = model.getDefaultState();
    setQ(model, s, "wing_pitch_" + side, eta);
    model.getSystem().realize(s, sb::Stage::Position);
    EXPECT_EQ(model.getWingPitch(s, w), eta);
    const sb::MobilizedBody& wing = model.getMatter().getMobilizedBody(model.getWing(w).wing_body);
    expectVecNear(wing.getBodyRotation(s).x(), sb::Vec3(std::cos(eta), 0, std::sin(eta)),
                  kHawkDirectionTol, "leading edge direction");
  }
}

TEST(builder, HawkmothBodyPitchRaisesTheNoseAndHeaveMovesUp) {
  const sb::MobilizedBody& body = bodyOf(model(), "body_pitch");
  sb::State s = model().getDefaultState();
  const double theta = 0.2, z = 0.01;
  setQ(model(), s, "body_pitch", theta);
  setQ(model(), s, "heave", z);
  model().getSystem().prescribe(s);
  model().getSystem().realize(s, sb::Stage::Position);
  const sb::Vec3 nose = body.getBodyRotation(s).x();
  expectVecNear(nose, sb::Vec3(std::cos(theta), 0, std::sin(theta)), kHawkDirectionTol, "body x");
  EXPECT_GT(nose[2], 0) << "positive body_pitch must raise the nose";
  expectVecNear(body.getBodyOriginLocation(s), sb::Vec3(0, 0, z), kHawkPositionTol, "heave");
}

TEST(builder, HawkmothFixedFixedJointsLeaveTheFreeState) {
  BuildOptions options;
  options.fixed_joints = {"heave", "body_pitch"};
  const FlapModel model = FlapModel::build(hawkmothDescription(), options);
  EXPECT_EQ(model.getStateNames(), (std::vector<std::string>{"flap_left", "flap_right",
                                                             "flap_left_dot", "flap_right_dot"}));
  EXPECT_EQ(model.getNumFreeQ(), 2);
  EXPECT_EQ(model.getNumFreeU(), 2);
  EXPECT_THROW(model.findStateIndex("heave"), std::invalid_argument);
  // Held at q = 0 under gravity.
  sb::State s = model.getDefaultState();
  model.getSystem().realize(s, sb::Stage::Acceleration);
  for (const char* j : {"heave", "body_pitch"}) {
    const sb::MobilizedBody& mb = bodyOf(model, j);
    EXPECT_EQ(mb.getOneQ(s, 0), 0.0) << j;
    EXPECT_EQ(s.getUDot()[mb.getFirstUIndex(s)], 0.0) << j;
  }
}

}  // namespace
