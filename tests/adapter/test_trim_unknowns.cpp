// The trim with the caller's unknowns (averaging/adapter/trim_unknowns.h): the moment balance
// named by hand equals the automatic one, a bias solved on the wingless Kapitza slider carries
// the weight exactly, a held U stays where it was put, and every bad choice is refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "../support/coordinate_error.h"
#include "averaging/adapter/averaged_hover.h"
#include "plugin/model_description.h"

namespace flapbody::averaging {
namespace {

const std::string kSource = FLAPBODY_SOURCE_DIR;
const std::string kHingeAhead = kSource + "/urdf/examples/hawkmoth_hinge_ahead.urdf";
const std::string kKapitza = kSource + "/urdf/examples/kapitza_slider_pendulum.urdf";

// Both trims converge to a scaled residual of 1e-9 (trim.h): their U, bias and mean flap angles
// agree to about that, relative to their own sizes.
constexpr double kSameTrimRelative = 1e-6;

AveragingSettings series() {
  AveragingSettings s;
  s.method = AveragingMethod::Series;
  return s;
}

// The hinge 5 mm ahead of the centre of mass leaves a pitch moment that U alone cannot balance:
// the default rule then adds tau_0 and the mean flap angles. Naming exactly those unknowns gives
// the same trim in one solve.
TEST(trim_unknowns, NamedMomentBalanceEqualsTheAutomaticOne) {
  const FlapModel model = FlapModel::build(readModelFile(kHingeAhead));
  const AveragedTrim automatic = calcAveragedTrim(model, series());
  ASSERT_TRUE(automatic.moment_balanced);
  AveragingSettings s = series();
  s.unknowns = TrimUnknowns{true, true, {"flap_left", "flap_right"}};
  const AveragedTrim named = calcAveragedTrim(model, s);
  EXPECT_FALSE(named.moment_balanced) << "solved once, not as a second attempt";
  EXPECT_NEAR(named.U, automatic.U, kSameTrimRelative * automatic.U);
  EXPECT_NEAR(named.bias, automatic.bias, kSameTrimRelative * std::abs(automatic.bias));
  for (const char* flap : {"flap_left", "flap_right"}) {
    const int i = model.findStateIndex(flap);
    EXPECT_NEAR(named.state[i], automatic.state[i],
                kSameTrimRelative * std::abs(automatic.state[i]))
        << flap;
  }
  const std::vector<std::string> listed = {"mean velocities", "U", "tau_0", "flap_left",
                                           "flap_right"};
  EXPECT_EQ(named.unknowns, listed);
  EXPECT_TRUE(automatic.unknowns.empty());
}

// The Kapitza slider hanging (swing = 0) with no bias: the mean vertical force must carry the
// whole weight, tau_0 = (m_slider + m_bob) g, and the pendulum's terms vanish by symmetry at
// swing = 0. U is not an unknown: it stays the model's amplitude.
TEST(trim_unknowns, BiasOfTheWinglessSliderCarriesTheWeight) {
  ModelDescription d = readModelFile(kKapitza);
  d.stroke->bias = 0;
  double mass = 0;
  for (const auto& link : d.links)
    if (link.inertial) mass += link.inertial->mass;
  const FlapModel model = FlapModel::build(d);
  AveragingSettings s;
  s.unknowns = TrimUnknowns{false, true, {}};
  const AveragedTrim t = calcAveragedTrim(model, s);
  EXPECT_NEAR(t.bias, mass * model.getGravity(), kSameTrimRelative * mass * model.getGravity());
  EXPECT_EQ(t.U, *d.stroke->amplitude) << "held, not solved";
}

TEST(trim_unknowns, BadChoicesAreRefusedByName) {
  const FlapModel model = FlapModel::build(readModelFile(kHingeAhead));
  AveragingSettings s = series();
  s.unknowns = TrimUnknowns{true, false, {"flap_left", "flap_middle"}};
  const std::string what = test::expectCoordinateError(
      [&] { calcAveragedTrim(model, s); }, CoordinateError::Kind::Unknown, "flap_middle");
  EXPECT_NE(what.find("trim unknown coordinate 'flap_middle'"), std::string::npos) << what;
  s.unknowns = TrimUnknowns{true, false, {"flap_left", "flap_left"}};
  test::expectCoordinateError([&] { calcAveragedTrim(model, s); },
                              CoordinateError::Kind::GivenTwice, "flap_left");
  s.unknowns = TrimUnknowns{true, false, {"heave_dot"}};
  EXPECT_THROW(calcAveragedTrim(model, s), std::invalid_argument) << "a velocity";
  s.unknowns = TrimUnknowns{true, false, {}};
  s.U = 2e-3;
  EXPECT_THROW(calcAveragedTrim(model, s), std::invalid_argument) << "U given and unknown";
}

}  // namespace
}  // namespace flapbody::averaging
