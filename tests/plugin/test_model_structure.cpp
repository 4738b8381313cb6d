// The model structure (plugin/model_structure.h) on the shipped hawkmoth and the example models
// of urdf/examples: roles from the measured axes, cyclic coordinates, the weight-bearing
// translation, switches, and the mirror, which must be found where the model is symmetric
// (whatever its names and joint order) and refused where it is not. The checks are identities
// (M is an involution, the field commutes with it) and facts of the geometry, not values
// printed by the code.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "plugin/flap_model.h"
#include "plugin/model_description.h"
#include "plugin/model_structure.h"

namespace {

using flapbody::CoordinateRole;
using flapbody::FlapModel;
using flapbody::ModelStructure;

const std::string kSourceDir = FLAPBODY_SOURCE_DIR;

FlapModel load(const std::string& relative) {
  return FlapModel::build(flapbody::readModelFile(kSourceDir + "/" + relative));
}

int indexOf(const ModelStructure& st, const std::string& name) {
  for (int i = 0; i < st.size(); ++i)
    if (st.coordinates[i].name == name) return i;
  ADD_FAILURE() << "no coordinate " << name;
  return -1;
}

void expectInvolution(const ModelStructure& st) {
  ASSERT_EQ(static_cast<int>(st.mirror.image.size()), st.size());
  for (int i = 0; i < st.size(); ++i) {
    const int j = st.mirror.image[i];
    EXPECT_EQ(st.mirror.image[j], i) << st.coordinates[i].name;
    EXPECT_EQ(st.mirror.sign[j], st.mirror.sign[i]) << st.coordinates[i].name;
  }
}

TEST(model_structure, HawkmothRolesCyclicAndWeight) {
  const ModelStructure st = flapbody::calcModelStructure(load("urdf/hawkmoth.urdf"));
  ASSERT_EQ(st.size(), 8);
  const int z = indexOf(st, "heave"), th = indexOf(st, "body_pitch");
  EXPECT_EQ(st.coordinates[z].role, CoordinateRole::VerticalTranslation);
  EXPECT_FALSE(st.coordinates[z].angle);
  EXPECT_STREQ(st.coordinates[z].getUnit(), "m");
  EXPECT_EQ(st.coordinates[th].role, CoordinateRole::Pitch);
  EXPECT_EQ(st.coordinates[indexOf(st, "flap_left")].role, CoordinateRole::Flap);
  EXPECT_EQ(st.coordinates[indexOf(st, "body_pitch_dot")].role, CoordinateRole::Pitch);
  EXPECT_STREQ(st.coordinates[indexOf(st, "heave_dot")].getUnit(), "m/s");
  EXPECT_EQ(st.cyclic, std::vector<int>{z});  // uniform gravity and air: height is cyclic
  EXPECT_EQ(st.weight_bearing, std::vector<int>{z});
  ASSERT_EQ(st.switches.size(), 2u);
  EXPECT_EQ(st.switches[0].flap_q, indexOf(st, "flap_left"));
  EXPECT_EQ(st.switches[0].flap_u, indexOf(st, "flap_left_dot"));
  EXPECT_EQ(st.getInputUnit(), "N m");
  EXPECT_EQ(st.findPartner(z), indexOf(st, "heave_dot"));
}

TEST(model_structure, HawkmothMirrorSwapsTheFlapsAndKeepsTheBody) {
  const ModelStructure st = flapbody::calcModelStructure(load("urdf/hawkmoth.urdf"));
  ASSERT_TRUE(st.mirror.verified) << st.mirror.note;
  expectInvolution(st);
  const int fl = indexOf(st, "flap_left"), fr = indexOf(st, "flap_right");
  EXPECT_EQ(st.mirror.image[fl], fr);
  EXPECT_EQ(st.mirror.sign[fl], 1);  // positive phi sweeps either wing forward
  EXPECT_EQ(st.mirror.image[indexOf(st, "heave")], indexOf(st, "heave"));
  EXPECT_EQ(st.mirror.image[indexOf(st, "body_pitch_dot")], indexOf(st, "body_pitch_dot"));
  EXPECT_EQ(st.mirror.switch_image, (std::vector<int>{1, 0}));
  EXPECT_LE(st.mirror.mismatch, st.mirror.tolerance);
}

TEST(model_structure, FreeFlyerRolesAndMirrorWhateverTheNamesAndOrder) {
  const ModelStructure st = flapbody::calcModelStructure(load("urdf/examples/hawkmoth_free.urdf"));
  ASSERT_EQ(st.size(), 16);
  const struct {
    const char* name;
    CoordinateRole role;
    int mirror_sign;  // in the plane: +1; roll, yaw and sway reverse
  } body[] = {
      {"base.rx", CoordinateRole::Roll, -1}, {"base.ry", CoordinateRole::Pitch, 1},
      {"base.rz", CoordinateRole::Yaw, -1},  {"base.x", CoordinateRole::Surge, 1},
      {"base.y", CoordinateRole::Sway, -1},  {"base.z", CoordinateRole::VerticalTranslation, 1}};
  ASSERT_TRUE(st.mirror.verified) << st.mirror.note;
  expectInvolution(st);
  for (const auto& b : body) {
    const int i = indexOf(st, b.name);
    EXPECT_EQ(st.coordinates[i].role, b.role) << b.name;
    EXPECT_EQ(st.mirror.image[i], i) << b.name;
    EXPECT_EQ(st.mirror.sign[i], b.mirror_sign) << b.name;
  }
  // Nothing depends on the position of a free body in uniform gravity and still air.
  EXPECT_EQ(st.cyclic, (std::vector<int>{indexOf(st, "base.x"), indexOf(st, "base.y"),
                                         indexOf(st, "base.z")}));
  EXPECT_EQ(st.weight_bearing, std::vector<int>{indexOf(st, "base.z")});
  EXPECT_EQ(st.mirror.image[indexOf(st, "hinge_R")], indexOf(st, "hinge_L"));
}

TEST(model_structure, AsymmetricWingIsRefusedWithItsMismatch) {
  const ModelStructure st =
      flapbody::calcModelStructure(load("urdf/examples/asymmetric_two_wing.urdf"));
  EXPECT_TRUE(st.mirror.candidate) << "the inertias are mirror images: " << st.mirror.note;
  EXPECT_FALSE(st.mirror.verified);
  EXPECT_GT(st.mirror.mismatch, 1e3 * st.mirror.tolerance);  // a 5 % longer wing is not rounding
  EXPECT_NE(st.mirror.note.find("not mirror symmetric"), std::string::npos) << st.mirror.note;
}

TEST(model_structure, SingleWingHasNoMirrorImage) {
  const ModelStructure st = flapbody::calcModelStructure(load("urdf/examples/single_wing.urdf"));
  EXPECT_FALSE(st.mirror.verified);
  // heave moves the body and the one wing: their mass centre is off the plane.
  EXPECT_NE(st.mirror.note.find("has no mirror image"), std::string::npos) << st.mirror.note;
}

TEST(model_structure, HingesAheadStayInThePlane) {
  const ModelStructure st =
      flapbody::calcModelStructure(load("urdf/examples/hawkmoth_hinge_ahead.urdf"));
  EXPECT_TRUE(st.mirror.verified) << st.mirror.note;
  EXPECT_EQ(st.cyclic, std::vector<int>{indexOf(st, "heave")});
}

TEST(model_structure, WinglessSliderPendulum) {
  const ModelStructure st =
      flapbody::calcModelStructure(load("urdf/examples/kapitza_slider_pendulum.urdf"));
  const int s = indexOf(st, "lift"), th = indexOf(st, "swing");
  EXPECT_EQ(st.coordinates[s].role, CoordinateRole::VerticalTranslation);
  EXPECT_EQ(st.coordinates[th].role, CoordinateRole::Pitch);
  EXPECT_EQ(st.cyclic, std::vector<int>{s});  // gravity is uniform; the angle is not cyclic
  EXPECT_TRUE(st.switches.empty());
  EXPECT_EQ(st.getInputUnit(), "N");
  // Everything lies in the plane of symmetry: the mirror is the identity, and it holds.
  EXPECT_TRUE(st.mirror.verified) << st.mirror.note;
  for (int i = 0; i < st.size(); ++i) EXPECT_EQ(st.mirror.image[i], i);
  // Without wings the scales are 1 m and sqrt(g / 1 m).
  EXPECT_DOUBLE_EQ(st.length_scale, 1.0);
}

}  // namespace
