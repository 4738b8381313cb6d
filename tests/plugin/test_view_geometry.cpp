// The geometry a 3-D view draws (plugin/view_geometry.h), judged against closed forms: the
// inertia of a solid ellipsoid, m (b^2 + c^2) / 5 about its axes, must give back each link's
// inertia tensor; the wing outline must span the Beta chord with the pitch axis at x0 of it and
// enclose the wing's area; the wing tips must sit one span from the hinge and sweep forward for
// a positive flap angle (the model-file convention); URDF visuals replace the ellipsoid.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "plugin/flap_model.h"
#include "plugin/model_description.h"
#include "plugin/view_geometry.h"

namespace {

using flapbody::FlapModel;
using flapbody::ViewGeometry;
using flapbody::ViewShapeKind;

const std::string kSourceDir = FLAPBODY_SOURCE_DIR;

FlapModel load(const std::string& path) { return FlapModel::build(flapbody::readModelFile(path)); }

Eigen::Matrix3d toMatrix(const std::array<double, 4>& q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

// The inertia in the link frame of the solid ellipsoid the view draws.
Eigen::Matrix3d ellipsoidInertia(const flapbody::ViewShape& s, double mass) {
  const double a = s.size[0], b = s.size[1], c = s.size[2];
  const Eigen::Vector3d principal(mass * (b * b + c * c) / 5, mass * (a * a + c * c) / 5,
                                  mass * (a * a + b * b) / 5);
  const Eigen::Matrix3d R = toMatrix(s.origin.quaternion_wxyz);
  return R * principal.asDiagonal() * R.transpose();
}

// The link's inertia tensor in the link frame, from the URDF's entries in its inertial frame.
Eigen::Matrix3d linkInertia(const flapbody::InertialDescription& in) {
  const auto& I = in.inertia;
  Eigen::Matrix3d M;
  M << I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2];
  const Eigen::Matrix3d R = toMatrix(in.origin.quaternion_wxyz);
  return R * M * R.transpose();
}

TEST(ViewGeometry, HawkmothBodyEllipsoidHasTheBodysInertia) {
  const FlapModel model = load(kSourceDir + "/urdf/hawkmoth.urdf");
  const ViewGeometry g = flapbody::calcViewGeometry(model);
  ASSERT_EQ(g.shapes.size(), 1u);  // the body; wings are planforms, massless links nothing
  const auto& s = g.shapes[0];
  EXPECT_EQ(g.links[s.link], "body");
  EXPECT_EQ(s.kind, ViewShapeKind::Ellipsoid);
  const auto& in = *model.getDescription().findLink("body")->inertial;
  const Eigen::Matrix3d diff = ellipsoidInertia(s, in.mass) - linkInertia(in);
  EXPECT_LT(diff.norm(), 1e-12 * linkInertia(in).norm());
  // Slender along x (I_xx smallest): the longest semi-axis lies along the body's x axis.
  const Eigen::Matrix3d R = toMatrix(s.origin.quaternion_wxyz);
  int longest = 0;
  for (int k = 1; k < 3; ++k)
    if (s.size[k] > s.size[longest]) longest = k;
  EXPECT_NEAR(std::abs(R.col(longest).x()), 1.0, 1e-12);
}

TEST(ViewGeometry, WingOutlineIsTheBetaChord) {
  const FlapModel model = load(kSourceDir + "/urdf/hawkmoth.urdf");
  const ViewGeometry g = flapbody::calcViewGeometry(model, 201);
  ASSERT_EQ(g.wings.size(), 2u);
  for (int w = 0; w < 2; ++w) {
    const auto& wing = g.wings[w];
    const flapbody::BetaPlanform& p = *model.getWing(w).planform;
    const double x0 = model.getWing(w).description->pitch_axis, R = p.getLength();
    EXPECT_EQ(wing.tip[1], R);
    double area = 0;
    for (size_t k = 0; k < wing.leading.size(); ++k) {
      const double r = wing.leading[k][1], chord = wing.leading[k][0] - wing.trailing[k][0];
      EXPECT_EQ(r, wing.trailing[k][1]);
      EXPECT_NEAR(wing.leading[k][0], x0 * chord, 1e-15);
      // c(r) = (c_bar / beta) r_hat^(lambda - 1) (1 - r_hat)^(gamma - 1), away from the root,
      // where the drawn chord is capped.
      if (k > 0) {
        const double rh = r / R;
        const double c = p.getMeanChord() / std::beta(p.getLambda(), p.getGamma()) *
                         std::pow(rh, p.getLambda() - 1) * std::pow(1 - rh, p.getGamma() - 1);
        EXPECT_NEAR(chord, c, 1e-12 * p.getMeanChord()) << "r_hat " << rh;
      }
      if (k > 0)
        area += 0.5 * (r - wing.leading[k - 1][1]) *
                (chord + wing.leading[k - 1][0] - wing.trailing[k - 1][0]);
    }
    // The capped root loses a sliver of the r^(lambda - 1) singularity: within 1 %.
    EXPECT_NEAR(area, p.getArea(), 0.01 * p.getArea());
  }
}

TEST(ViewGeometry, TipsSitOneSpanFromTheHingeAndSweepForward) {
  const FlapModel model = load(kSourceDir + "/urdf/hawkmoth.urdf");
  const ViewGeometry g = flapbody::calcViewGeometry(model);
  SimTK::State s = model.getDefaultState();
  const double phi = 0.4;
  s.updQ()[model.getFreeQIndices()[model.findStateIndex("flap_left")]] = phi;
  s.updQ()[model.getFreeQIndices()[model.findStateIndex("flap_right")]] = phi;
  model.getSystem().realize(s, SimTK::Stage::Velocity);
  const flapbody::ViewFrame f = flapbody::calcViewFrame(model, g, s);
  ASSERT_EQ(f.poses.size(), g.links.size());
  ASSERT_EQ(f.tips.size(), 2u);
  const double R = g.wings[0].length;
  for (int w = 0; w < 2; ++w) {
    const auto& tip = f.tips[w];
    EXPECT_NEAR(std::hypot(tip[0], tip[1], tip[2]), R, 1e-12 * R);         // hinges at the origin
    EXPECT_NEAR(tip[0], R * std::sin(phi), 1e-12 * R) << g.wings[w].name;  // forward
    EXPECT_NEAR(std::abs(tip[1]), R * std::cos(phi), 1e-12 * R);
  }
  EXPECT_GT(f.tips[0][1], 0);  // left wing on +y
  EXPECT_LT(f.tips[1][1], 0);
  // Each flap hinge axis is drawn, and each wing's stroke plane is normal to it (body z).
  ASSERT_EQ(g.stroke_planes.size(), 2u);
  for (const auto& sp : g.stroke_planes) EXPECT_NEAR(std::abs(sp.normal[2]), 1.0, 1e-12);
  int hinges = 0;
  for (const auto& a : g.axes) hinges += a.joint == "flap_left" || a.joint == "flap_right";
  EXPECT_EQ(hinges, 2);
}

TEST(ViewGeometry, VisualsReplaceTheEllipsoidAndTiltedInertialsAreFollowed) {
  // The Kapitza slider-pendulum with a box visual on the cart, a mesh visual on the arm (not
  // drawn: its ellipsoid is) and the arm's inertial tilted with products of inertia.
  std::ifstream in(kSourceDir + "/urdf/examples/kapitza_slider_pendulum.urdf");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string cart = "<link name=\"cart\">";
  text.replace(text.find(cart), cart.size(),
               cart +
                   "<visual><origin xyz=\"0 0 0.05\" rpy=\"0 0 0\"/><geometry><box size=\"0.2 "
                   "0.1 0.05\"/></geometry></visual>");
  const std::string arm = "<link name=\"arm\">";
  text.replace(text.find(arm), arm.size(),
               arm + "<visual><geometry><mesh filename=\"arm.stl\"/></geometry></visual>");
  const std::string old_inertial =
      "<origin xyz=\"0 0 -0.4\" rpy=\"0 0 0\"/>\n      <mass value=\"0.3\"/>\n      <inertia "
      "ixx=\"0.002\" ixy=\"0\" ixz=\"0\" iyy=\"0.005\" iyz=\"0\" izz=\"0.004\"/>";
  ASSERT_NE(text.find(old_inertial), std::string::npos);
  text.replace(text.find(old_inertial), old_inertial.size(),
               "<origin xyz=\"0 0 -0.4\" rpy=\"0.3 -0.2 0.7\"/><mass value=\"0.3\"/><inertia "
               "ixx=\"0.002\" ixy=\"0.0003\" ixz=\"-0.0002\" iyy=\"0.005\" iyz=\"0.0001\" "
               "izz=\"0.004\"/>");
  const std::string path = std::string(FLAPBODY_TEST_TMP) + "/view_visuals.urdf";
  std::filesystem::create_directories(FLAPBODY_TEST_TMP);
  std::ofstream(path) << text;
  const FlapModel model = load(path);
  const ViewGeometry g = flapbody::calcViewGeometry(model);
  ASSERT_EQ(g.shapes.size(), 2u);
  const flapbody::ViewShape* box = nullptr;
  const flapbody::ViewShape* ellipsoid = nullptr;
  for (const auto& s : g.shapes) (s.kind == ViewShapeKind::Box ? box : ellipsoid) = &s;
  ASSERT_TRUE(box && ellipsoid);
  EXPECT_EQ(g.links[box->link], "cart");
  EXPECT_EQ(box->source, "visual");
  EXPECT_EQ(box->size, (std::array<double, 3>{0.2, 0.1, 0.05}));
  EXPECT_EQ(box->origin.xyz, (std::array<double, 3>{0, 0, 0.05}));
  EXPECT_EQ(g.links[ellipsoid->link], "arm");
  const auto& arm_inertial = *model.getDescription().findLink("arm")->inertial;
  const Eigen::Matrix3d I = linkInertia(arm_inertial);
  EXPECT_LT((ellipsoidInertia(*ellipsoid, arm_inertial.mass) - I).norm(), 1e-12 * I.norm());
  EXPECT_NEAR(ellipsoid->origin.xyz[2], -0.4, 1e-15);
  ASSERT_EQ(g.notes.size(), 1u);
  EXPECT_NE(g.notes[0].find("arm"), std::string::npos);
  EXPECT_TRUE(g.wings.empty());
  EXPECT_GT(g.length_scale, 0);
  EXPECT_THROW(flapbody::calcViewGeometry(model, 2), std::invalid_argument);
}

}  // namespace
