// The analyses on the example models of urdf/examples, read through the model structure
// (plugin/model_structure.h): the wingless Kapitza slider-pendulum against the closed form of
// its averaged stiffness, the free-flying hawkmoth against itself with its joints renamed and
// reordered, and the asymmetric model, which must never get a symmetric block.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../support/constants.h"
#include "averaging/adapter/averaged_hover.h"
#include "plugin/model_description.h"

namespace {

namespace fa = flapbody::averaging;
using flapbody::FlapModel;

const std::string kSourceDir = FLAPBODY_SOURCE_DIR;
using flapbody::test::kPi;
// The Kapitza model's parameters, as written in urdf/examples/kapitza_slider_pendulum.urdf.
constexpr double kCartMass = 0.7, kArmMass = 0.3, kArmLength = 0.4, kArmIyy = 0.005;
constexpr double kAmplitude = 150, kFrequency = 5, kGravity = 9.81;
// Rounding of a few hundred operations on O(1) numbers, beside A's own error estimate.
constexpr double kRoundingRelTol = 1e-9;

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

FlapModel load(const std::string& relative) {
  return FlapModel::build(flapbody::readModelFile(kSourceDir + "/" + relative));
}

// First-order averaging of x' = Z + Y tau with Y = [0; M^-1 B] (B the slider column) adds the
// vibrational potential V_vib = <s^2>/2 B^T M^-1 B = <s^2>/2 I_o / (M_t I_o - m^2 l^2 sin^2 th),
// <s^2> = U^2 / (2 omega^2), to the pendulum's -m g l cos th (M_t = m_c + m, I_o about the
// pivot). At th = pi the mass matrix is diagonal, so
//   A(th-dot, th) = -V''(pi) / I_o = (m g l - U^2 m^2 l^2 / (2 omega^2 M_t^2 I_o)) / I_o,
// which tends to Kapitza's heavy-pivot (m g l - m^2 l^2 a^2 omega^2 / (2 I_o)) / I_o as M_t grows
// at a fixed pivot amplitude a = U / (M_t omega^2).
TEST(structure_models, KapitzaAveragedStiffnessIsTheClosedForm) {
  const FlapModel model = load("urdf/examples/kapitza_slider_pendulum.urdf");
  fa::AveragingSettings s;  // no lift: U is the model's amplitude, the velocities are solved
  s.at = {{"swing", M_PI}};
  const fa::AveragedStability a = fa::calcAveragedStability(model, s);
  const double M_t = kCartMass + kArmMass, m = kArmMass, l = kArmLength;
  const double I_o = kArmIyy + m * l * l, omega = 2 * kPi * kFrequency;
  const double expected = (m * kGravity * l - kAmplitude * kAmplitude * m * m * l * l /
                                                  (2 * omega * omega * M_t * M_t * I_o)) /
                          I_o;
  const int th = model.findStateIndex("swing"), th_dot = model.findStateIndex("swing_dot");
  const auto& A = a.stability.jacobian;
  EXPECT_NEAR(A.value(th_dot, th), expected,
              A.error(th_dot, th) + kRoundingRelTol * std::abs(expected));
  EXPECT_LT(expected, 0) << "U = 150 N is above the threshold: the upright pendulum is stiff";
  EXPECT_DOUBLE_EQ(a.trim.U, kAmplitude);
  EXPECT_FALSE(a.has_symmetric) << "a model wholly in the plane has nothing to mirror";
}

// Upright and stabilized, the averaged pendulum is a neutral oscillator: +-i sqrt(-A(th-dot, th))
// beside the slider's Jordan block at 0 (its position is cyclic, nothing depends on its
// velocity). The pair's errors must stay finite and small next to that block, and with a real
// part of rounding size inside its error bar the verdict is marginal, never stable or unstable.
TEST(structure_models, KapitzaUprightOscillatorIsMarginalWithFiniteErrors) {
  const FlapModel model = load("urdf/examples/kapitza_slider_pendulum.urdf");
  fa::AveragingSettings s;
  s.at = {{"swing", M_PI}};
  const fa::AveragedStability a = fa::calcAveragedStability(model, s);
  const int th = model.findStateIndex("swing"), th_dot = model.findStateIndex("swing_dot");
  const double stiffness = a.stability.jacobian.value(th_dot, th);
  ASSERT_LT(stiffness, 0);
  const double omega_vib = std::sqrt(-stiffness);
  int pairs = 0;
  for (const fa::StabilityMode& m : a.stability.modes) {
    if (m.neutral) continue;
    ++pairs;
    EXPECT_NEAR(std::abs(m.eigenvalue.imag()), omega_vib, m.error + kRoundingRelTol * omega_vib);
    EXPECT_TRUE(std::isfinite(m.error));
    EXPECT_LT(m.error, 1e-6 * omega_vib) << "a simple eigenvalue's bound next to a Jordan block";
    EXPECT_EQ(fa::getGrowth(m), fa::ModeGrowth::Marginal);
  }
  EXPECT_EQ(pairs, 2);
  EXPECT_EQ(a.stability.verdict, fa::StabilityVerdict::Marginal);
  EXPECT_FALSE(a.stability.verdict_resolved);
}

/// The free flyer with names changed and the wings (and their joints) in the other order.
std::string renamedFreeFlyer() {
  std::string text = readText(kSourceDir + "/urdf/examples/hawkmoth_free.urdf");
  auto replaceAll = [&](const std::string& from, const std::string& to) {
    for (size_t p = text.find(from); p != std::string::npos; p = text.find(from, p + to.size()))
      text.replace(p, from.size(), to);
  };
  replaceAll("hinge_R", "stroke_joint_starboard");
  replaceAll("hinge_L", "stroke_joint_port");
  replaceAll("\"base\"", "\"fly\"");
  replaceAll("thorax", "trunk");
  replaceAll("actuated=\"stroke_joint_starboard stroke_joint_port\"",
             "actuated=\"stroke_joint_port stroke_joint_starboard\"");
  // The right wing's block moved after the left's: cut it and append it before the extension.
  const size_t right_begin = text.find("  <joint name=\"stroke_joint_starboard\"");
  const size_t left_begin = text.find("  <joint name=\"stroke_joint_port\"");
  const std::string right = text.substr(right_begin, left_begin - right_begin);
  text.erase(right_begin, right.size());
  text.insert(text.find("  <flapbody:environment"), right);
  return text;
}

std::vector<std::complex<double>> sortedEigenvalues(const fa::AveragedStability& a) {
  std::vector<std::complex<double>> ev(
      a.stability.eigenvalues.data(),
      a.stability.eigenvalues.data() + a.stability.eigenvalues.size());
  std::sort(ev.begin(), ev.end(), [](auto x, auto y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  });
  return ev;
}

TEST(structure_models, FreeFlyerRenamedAndReorderedGivesTheSameEigenvalues) {
  const FlapModel original = load("urdf/examples/hawkmoth_free.urdf");
  const FlapModel renamed =
      FlapModel::build(flapbody::parseModelString(renamedFreeFlyer(), "renamed.urdf"));
  ASSERT_NE(original.getStateNames(), renamed.getStateNames());
  fa::AveragingSettings s;
  s.method = fa::AveragingMethod::Series;  // the same on both sides; fast
  const fa::AveragedStability a = fa::calcAveragedStability(original, s);
  const fa::AveragedStability b = fa::calcAveragedStability(renamed, s);
  ASSERT_TRUE(a.has_symmetric && b.has_symmetric) << a.symmetric_note << " / " << b.symmetric_note;
  EXPECT_EQ(a.symmetric.names, b.symmetric.names);  // named by role, not by joint
  const auto ea = sortedEigenvalues(a), eb = sortedEigenvalues(b);
  ASSERT_EQ(ea.size(), eb.size());
  const double size = std::abs(ea.front()) + std::abs(ea.back());
  for (size_t k = 0; k < ea.size(); ++k)
    EXPECT_LE(std::abs(ea[k] - eb[k]), 1e-6 * size) << k << ": " << ea[k] << " vs " << eb[k];
  EXPECT_EQ(a.stability.verdict, b.stability.verdict);
}

TEST(structure_models, AsymmetricModelHasNoSymmetricBlockAndSaysWhy) {
  fa::AveragingSettings s;
  s.method = fa::AveragingMethod::Series;
  const fa::AveragedStability a =
      fa::calcAveragedStability(load("urdf/examples/asymmetric_two_wing.urdf"), s);
  EXPECT_FALSE(a.has_symmetric);
  EXPECT_NE(a.symmetric_note.find("not mirror symmetric"), std::string::npos) << a.symmetric_note;
}

}  // namespace

namespace {

// Hinges 5 mm ahead of the centre of mass: the lift has a nose-up moment that U and the mean
// velocities cannot balance; the trim then also solves for the bias and the mean flap angles.
// Checked: it says so; the two wings' means agree (the mirror); the stroke moves back (phi < 0
// sweeps a wing backward), as it must to put the lift behind the hinges.
TEST(structure_models, HingesAheadTrimBalancesThePitchMomentWithTheStroke) {
  const FlapModel model = load("urdf/examples/hawkmoth_hinge_ahead.urdf");
  fa::AveragingSettings s;
  s.method = fa::AveragingMethod::Series;
  const fa::AveragedTrim t = fa::calcAveragedTrim(model, s);
  EXPECT_TRUE(t.moment_balanced);
  EXPECT_NE(t.balance_note.find("bias"), std::string::npos) << t.balance_note;
  EXPECT_TRUE(t.trim.converged);
  const int l = model.findStateIndex("flap_left"), r = model.findStateIndex("flap_right");
  EXPECT_NEAR(t.state[l], t.state[r], 1e-9);
  EXPECT_LT(t.state[l], -0.05) << "the mean stroke must move behind the hinge";
  EXPECT_NE(t.bias, 0.0);
  // The shipped hawkmoth (hinges at the centre of mass) needs no such balance.
  EXPECT_FALSE(fa::calcAveragedTrim(load("urdf/hawkmoth.urdf"), s).moment_balanced);
}

}  // namespace
