// First-order averaged trim and stability of built models (averaging/adapter/averaged_hover.h;
// docs/theory/AVERAGING.md §7, §5.2, §8), checked against closed forms:
//  - the hawkmoth: numerical U_trim against eq. 19 (both methods), the exact method's heave and
//    flap damping A_44, A_55 against their closed forms, the small mean heave velocity of the
//    trim, the linear growth of the smoothed series' A_44 with n, a sine input;
//  - a hawkmoth variant on which eq. 19's assumptions hold exactly (heave only, wing centre of
//    mass on the pitch axis): U_trim equals eq. 19;
//  - a Kapitza pendulum on a vertical slider: first-order averaging stabilizes the inverted
//    position above the classic threshold, for a cosine and a sine input.
// Hawkmoth runs take seconds each: every result is computed once per binary (static caches).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "../support/coordinate_error.h"
#include "averaging/adapter/averaged_hover.h"
#include "averaging/adapter/simbody_system.h"
#include "plugin/flap_model.h"
#include "plugin/hover_figures.h"
#include "plugin/model_description.h"
#include "plugin/morphology.h"
#include "plugin/urdf_writer.h"

namespace {

using namespace flapbody;
using namespace flapbody::averaging;

const std::string kSourceDir = FLAPBODY_SOURCE_DIR;
const std::string kHawkmoth = kSourceDir + "/urdf/hawkmoth.urdf";
const std::string kHawkmothJson = kSourceDir + "/urdf/morphology/hawkmoth.json";

// ---- tolerances ----
// Required: the numerical U_trim of the hawkmoth lies within 2 % of eq. 19 (the exact plate's
// flap-heave inertial coupling and the switching of b = M^-1 B move it by about a percent).
constexpr double kEq19HawkmothRelTol = 0.02;
// Required: the closed forms of A_44 and A_55 neglect the body coupling (docs/theory/AVERAGING.md
// §5.5: both wings, body coupling neglected, at the eq.-19 torque): 5 %.
constexpr double kDampingRelTol = 0.05;
// docs/theory/AVERAGING.md §7.1: "about 2 mm/s of heave" for the trim's mean heave velocity: accept
// 1-4 mm/s.
constexpr double kMeanHeaveMin = 1e-3, kMeanHeaveMax = 4e-3;
// w* = -<s b_z> holds up to the shift of the switching instants by the trimmed flap rates
// (small velocities, O(1e-2) relative at most).
constexpr double kMeanHeaveSignRelTol = 0.05;
// <s b_z> at rest from the exact pullback's quadrature against its closed form from the two
// branches' b (the same quantity; quadrature error only).
constexpr double kMeanHeaveClosedRelTol = 1e-4;
// The n-slope of the smoothed series' A_44 (docs/theory/AVERAGING.md §5.5): to a few percent; the
// n-independent part (the exact damping, a few 1/s) cancels in the difference of two n.
constexpr double kSlopeRelTol = 0.05;
// Measured at U_eq19: -0.21 % (13 Dec 2026); 1 % leaves room for the speed-up's changes within
// the error estimates. (At the exact trim's U, 1 % above U_eq19, the slope is 1.8 % off: the
// entry scales with U^2.)
constexpr double kSlopeTightRelTol = 0.01;
// Eq. 19's assumptions hold exactly on the heave-only, pitch_axis 0.5 variant: the trim's
// Newton tolerance (1e-9 scaled) and the quadrature error are far below this.
constexpr double kEq19ExactRelTol = 1e-6;
// Kapitza: the averaged field of a smooth mechanical system (quadratic in u, Y independent of
// u) is computed exactly by both methods up to the quadrature/derivative errors (1e-8
// relative and below); the Jacobian entry against its closed form to 1e-5 relative.
constexpr double kKapitzaRelTol = 1e-5;
// |Lambda_1| at the inverted position (scaled by the system's coordinate scales): zero up to
// rounding and the quadrature tolerance.
constexpr double kKapitzaResidual = 1e-9;
// The sine input gives the same averaged field as the cosine (Lambda_1 depends on t only
// through s(t), and a time shift does not change the mean): the residual of the sine input at
// the cosine trim must be below 5 % of the change that a 1e-3 relative change of U makes (U
// then agrees to 5e-5 relative).
constexpr double kSineResidualFraction = 0.05;
constexpr double kSineProbeRelStep = 1e-3;

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  if (!in) throw std::runtime_error("cannot read " + path);
  return s.str();
}

std::string replaceOnce(std::string text, const std::string& from, const std::string& to) {
  const size_t p = text.find(from);
  if (p == std::string::npos) throw std::invalid_argument("not found in the model: " + from);
  if (text.find(from, p + 1) != std::string::npos)
    throw std::invalid_argument("not unique in the model: " + from);
  return text.replace(p, from.size(), to);
}

FlapModel buildFromText(const std::string& xml, const std::string& name) {
  return FlapModel::build(parseModelString(xml, name));
}

int indexOf(const std::vector<std::string>& names, const std::string& name) {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  std::string all;
  for (const auto& n : names) all += " " + n;
  throw std::invalid_argument("no coordinate " + name + " in" + all);
}

// ---- the hawkmoth, computed once ----

const FlapModel& hawkmoth() {
  static const FlapModel m = FlapModel::build(readModelFile(kHawkmoth));
  return m;
}

const HoverFigures& hawkmothFigures() {
  static const HoverFigures h = calcHoverFigures(hawkmoth());
  return h;
}

const AveragedStability& hawkmothExact() {
  static const AveragedStability a = calcAveragedStability(hawkmoth(), AveragingSettings{});
  return a;
}

const AveragedTrim& hawkmothSeriesTrim() {
  static const AveragedTrim t = [] {
    AveragingSettings s;
    s.method = AveragingMethod::Series;
    return calcAveragedTrim(hawkmoth(), s);
  }();
  return t;
}

/// Smoothed series at the eq.-19 U (no trim: the smoothed trim does not converge on the
/// hawkmoth, as expected), cached per n.
const AveragedStability& hawkmothSmoothed(double n) {
  static std::map<double, std::unique_ptr<AveragedStability>> cache;
  auto& slot = cache[n];
  if (!slot) {
    AveragingSettings s;
    s.method = AveragingMethod::Series;
    s.smoothing = n;
    s.U = hawkmothFigures().U_trim_eq19;  // where the closed form is derived
    slot = std::make_unique<AveragedStability>(calcAveragedStability(hawkmoth(), s));
  }
  return *slot;
}

// Indices in the paper's symmetric coordinates z, phi, theta, w, phi-dot, theta-dot.
constexpr int kW = 3, kPhiDot = 4;

void checkExactTrimIsWithinTwoPercentOfEq19() {
  const AveragedTrim& t = hawkmothExact().trim;
  const HoverFigures& h = hawkmothFigures();
  EXPECT_NEAR(t.U_eq19, h.U_trim_eq19, 1e-12 * h.U_trim_eq19);
  EXPECT_TRUE(t.trim.converged);
  const double rel = t.U / t.U_eq19 - 1;
  std::printf("hawkmoth exact: U_trim = %.9g N m per wing, eq. 19 %.9g, U/U_eq19 - 1 = %.6g\n", t.U,
              t.U_eq19, rel);
  EXPECT_NEAR(rel, t.relative_difference, 1e-12);
  EXPECT_LT(std::abs(rel), kEq19HawkmothRelTol);
  EXPECT_NEAR(t.U_total, 2 * t.U, 1e-12 * t.U);
}

TEST(averaged_hover, HawkmothSeriesTrimIsWithinTwoPercentOfEq19) {
  const AveragedTrim& t = hawkmothSeriesTrim();
  EXPECT_TRUE(t.trim.converged);
  const double rel = t.U / t.U_eq19 - 1;
  std::printf("hawkmoth series (one-sided): U_trim = %.9g N m per wing, U/U_eq19 - 1 = %.6g\n", t.U,
              rel);
  EXPECT_LT(std::abs(rel), kEq19HawkmothRelTol);
}

void checkExactHeaveDampingMatchesClosedForm() {
  const AveragedStability& a = hawkmothExact();
  ASSERT_TRUE(a.has_symmetric) << a.symmetric_note;
  const HoverFigures& h = hawkmothFigures();
  // A_44 = -rho C_La cos^2(alpha_m) I_11 phi-dot_ref / (pi m_v) (docs/theory/AVERAGING.md (A14);
  // -3.87 1/s).
  const double ca = std::cos(h.alpha_m);
  const double closed =
      -h.air_density * h.lift_slope * ca * ca * h.I_11 * h.flap_rate_amplitude / (M_PI * h.m_v);
  const double a44 = a.symmetric.symmetric_block.value(kW, kW);
  std::printf("hawkmoth exact: A_44 = %.6g +- %.2g 1/s, closed form %.6g (rel. diff. %.4g)\n", a44,
              a.symmetric.symmetric_block.error(kW, kW), closed, a44 / closed - 1);
  EXPECT_NEAR(closed, -3.87, 0.01);  // the figure docs/theory/AVERAGING.md §5.5 quotes
  EXPECT_NEAR(a44, closed, kDampingRelTol * std::abs(closed));
}

void checkExactFlapDampingMatchesClosedForm() {
  const AveragedStability& a = hawkmothExact();
  ASSERT_TRUE(a.has_symmetric) << a.symmetric_note;
  const HoverFigures& h = hawkmothFigures();
  // A_55 = -2 rho C_La sin^2(alpha_m) I_31 phi-dot_ref / (pi I_F) (docs/theory/AVERAGING.md (A15);
  // -39.0 1/s).
  const double sa = std::sin(h.alpha_m);
  const double closed =
      -2 * h.air_density * h.lift_slope * sa * sa * h.I_31 * h.flap_rate_amplitude / (M_PI * h.I_F);
  const double a55 = a.symmetric.symmetric_block.value(kPhiDot, kPhiDot);
  std::printf("hawkmoth exact: A_55 = %.6g +- %.2g 1/s, closed form %.6g (rel. diff. %.4g)\n", a55,
              a.symmetric.symmetric_block.error(kPhiDot, kPhiDot), closed, a55 / closed - 1);
  EXPECT_NEAR(closed, -39.0, 0.1);  // the figure docs/theory/AVERAGING.md §5.5 quotes
  EXPECT_NEAR(a55, closed, kDampingRelTol * std::abs(closed));
}

void checkTrimHasSmallMeanHeaveVelocity() {
  const AveragedTrim& t = hawkmothExact().trim;
  const int w = indexOf(t.state_names, "heave_dot");
  const int z = indexOf(t.state_names, "heave");
  const double mean_w = t.state[w];
  std::printf("hawkmoth exact trim: mean heave velocity %.6g m/s (z points up); series %.6g\n",
              mean_w, hawkmothSeriesTrim().state[w]);
  // Positions stay as given (zero), velocities are trimmed.
  EXPECT_EQ(t.state[z], 0.0);
  EXPECT_GT(std::abs(mean_w), kMeanHeaveMin);
  EXPECT_LT(std::abs(mean_w), kMeanHeaveMax);
  // The height does not drift at the averaged equilibrium although w != 0: the position row
  // of Lambda_1 is w + <s b_z>, not w (docs/theory/AVERAGING.md §7.1).
  EXPECT_LT(std::abs(t.trim.residual[z]), 1e-3 * std::abs(mean_w));
  // The sign: the heave row of Lambda_1 is w + <s b_z> (the mean of the flow's displacement
  // s(t) b_z, b = M^-1 B, which switches with the wing pitch). At zero velocities it is
  // <s b_z> alone, so the trim needs w* = -<s b_z> (up to the small shift of the switching
  // instants by the trimmed flap rates).
  const SwitchedMechanicalSystem sys = makeSwitchedSystem(hawkmoth());
  const Eigen::VectorXd at_rest = t.operating_point;  // positions as given, velocities zero
  const FirstOrderOptions o = makeFirstOrderOptions(hawkmoth(), AveragingSettings{});
  const double s_bz =
      FirstOrderAveraging(sys, makeInput(hawkmoth(), t.U), o).calcAverage(at_rest).average.value[z];
  std::printf("hawkmoth exact: <s b_z> (heave row of Lambda_1 at zero velocities) = %.6g m/s\n",
              s_bz);
  EXPECT_NEAR(mean_w, -s_bz, kMeanHeaveSignRelTol * std::abs(mean_w));
  // Independently, from b on the two branches at rest: for s > 0 the flow moves every flap
  // rate to the sign of its b_phi (branch sigma+), for s < 0 to the other (sigma- = -sigma+),
  // so <s b_z> = <|s|>/2 (b_z(sigma+) - b_z(sigma-)), <|s|> = 2 U / (pi omega).
  std::vector<int> sp(sys.switch_u.size(), 1);
  for (int pass = 0; pass < 2; ++pass) {
    const Eigen::VectorXd b = calcBranchControl(sys, at_rest, sp);
    for (size_t k = 0; k < sp.size(); ++k) sp[k] = b[sys.nq + sys.switch_u[k]] > 0 ? 1 : -1;
  }
  std::vector<int> sm(sp);
  for (int& v : sm) v = -v;
  const int wd = indexOf(t.state_names, "heave_dot");
  const double bz_p = calcBranchControl(sys, at_rest, sp)[wd];
  const double bz_m = calcBranchControl(sys, at_rest, sm)[wd];
  const double omega = hawkmothFigures().omega;
  const double s_bz_closed = t.U / (M_PI * omega) * (bz_p - bz_m);
  std::printf("  b_z(sigma+) = %.6g, b_z(sigma-) = %.6g 1/(kg m): <s b_z> = %.6g m/s\n", bz_p, bz_m,
              s_bz_closed);
  EXPECT_NEAR(s_bz, s_bz_closed, kMeanHeaveClosedRelTol * std::abs(s_bz_closed));
}

TEST(averaged_hover, HawkmothSmoothedSeriesHeaveEntryGrowsLinearlyInN) {
  const HoverFigures& h = hawkmothFigures();
  // A_44^series = -(2n/pi) g cot(alpha_m) I_11 / I_21 (docs/theory/AVERAGING.md (A13), §5.5).
  const double slope_closed =
      -(2 / M_PI) * h.gravity / std::tan(h.alpha_m) * h.I_11 / h.I_21;  // [1/s^2]
  const double n1 = 10, n2 = 20;
  const AveragedStability& a1 = hawkmothSmoothed(n1);
  const AveragedStability& a2 = hawkmothSmoothed(n2);
  ASSERT_TRUE(a1.has_symmetric && a2.has_symmetric);
  const double A1 = a1.symmetric.symmetric_block.value(kW, kW);
  const double A2 = a2.symmetric.symmetric_block.value(kW, kW);
  const double slope = (A2 - A1) / (n2 - n1);
  std::printf(
      "hawkmoth smoothed series at U = %.9g: A_44(n=%g) = %.6g, A_44(n=%g) = %.6g, slope %.6g "
      "1/s^2, closed form %.6g (rel. diff. %.4g); A_44 - closed slope n: %.4g, %.4g; intercept "
      "%.4g\n",
      a1.trim.U, n1, A1, n2, A2, slope, slope_closed, slope / slope_closed - 1,
      A1 - slope_closed * n1, A2 - slope_closed * n2, A1 - slope * n1);
  EXPECT_FALSE(a1.trimmed);
  EXPECT_NEAR(slope, slope_closed, kSlopeRelTol * std::abs(slope_closed));
  // Each value is the n term alone: the measured intercept is zero to rounding (the exact
  // method's -3.87 1/s heave damping has no counterpart in the smoothed series).
  EXPECT_NEAR(A1, slope_closed * n1, kSlopeRelTol * std::abs(slope_closed * n1));
  EXPECT_NEAR(A2, slope_closed * n2, kSlopeRelTol * std::abs(slope_closed * n2));
  // Tighter: what remains is the body coupling the closed form neglects.
  EXPECT_NEAR(slope, slope_closed, kSlopeTightRelTol * std::abs(slope_closed));
}

void checkSineInputHasTheSameAveragedEquilibrium() {
  const AveragedTrim& t = hawkmothExact().trim;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", t.U);
  const std::string text =
      replaceOnce(readFile(kHawkmoth), "actuated=\"flap_left flap_right\"",
                  "actuated=\"flap_left flap_right\" harmonics_sin=\"" + std::string(buf) + "\"");
  const FlapModel sine = buildFromText(text, "hawkmoth_sine.urdf");
  const FirstOrderOptions o = makeFirstOrderOptions(sine, AveragingSettings{});
  const SwitchedMechanicalSystem sys_sine = makeSwitchedSystem(sine);
  const SwitchedMechanicalSystem sys_cos = makeSwitchedSystem(hawkmoth());
  // The sine input alone (cosine amplitude zero) at the cosine trim.
  const Eigen::VectorXd r_sine =
      FirstOrderAveraging(sys_sine, makeInput(sine, 0.0), o).calcAverage(t.state).average.value;
  const Eigen::VectorXd r_probe =
      FirstOrderAveraging(sys_cos, makeInput(hawkmoth(), t.U * (1 + kSineProbeRelStep)), o)
          .calcAverage(t.state)
          .average.value;
  const Eigen::VectorXd r_cos = FirstOrderAveraging(sys_cos, makeInput(hawkmoth(), t.U), o)
                                    .calcAverage(t.state)
                                    .average.value;
  const Eigen::VectorXd scale = sys_cos.scale;
  const double sens = (r_probe - r_cos).cwiseQuotient(scale).norm();
  const double res = r_sine.cwiseQuotient(scale).norm();
  std::printf(
      "sine input at the cosine trim: |Lambda| = %.4g, cosine %.4g, 1e-3 U change %.4g "
      "(scaled)\n",
      res, r_cos.cwiseQuotient(scale).norm(), sens);
  EXPECT_LT(res, kSineResidualFraction * sens);
}

// One ctest process computes the exact stability (seconds) once for all these checks.
TEST(averaged_hover, HawkmothExactTrimAndStability) {
  {
    SCOPED_TRACE("checkExactTrimIsWithinTwoPercentOfEq19");
    checkExactTrimIsWithinTwoPercentOfEq19();
  }
  {
    SCOPED_TRACE("checkExactHeaveDampingMatchesClosedForm");
    checkExactHeaveDampingMatchesClosedForm();
  }
  {
    SCOPED_TRACE("checkExactFlapDampingMatchesClosedForm");
    checkExactFlapDampingMatchesClosedForm();
  }
  {
    SCOPED_TRACE("checkTrimHasSmallMeanHeaveVelocity");
    checkTrimHasSmallMeanHeaveVelocity();
  }
  {
    SCOPED_TRACE("checkSineInputHasTheSameAveragedEquilibrium");
    checkSineInputHasTheSameAveragedEquilibrium();
  }
}

// ---- eq. 19 exact: heave only, wing centre of mass on the pitch axis ----

std::string eq19ExactModelText() {
  Morphology m = readMorphologyJson(kHawkmothJson);
  m.wing.pitch_axis = 0.5;  // wing COM on the pitch axis: no flap-heave inertial coupling
  std::string text = writeUrdf(m);
  // The generator has only "heave_pitch": lock the body pitch by a fixed joint.
  text = replaceOnce(text, "<joint name=\"body_pitch\" type=\"continuous\">",
                     "<joint name=\"body_pitch\" type=\"fixed\">");
  return text;
}

const FlapModel& eq19Model() {
  static const FlapModel m = buildFromText(eq19ExactModelText(), "hawkmoth_eq19_exact.urdf");
  return m;
}

TEST(averaged_hover, Eq19ExactModelHasHeaveAndFlapsOnly) {
  const auto& names = eq19Model().getStateNames();
  ASSERT_EQ(names.size(), 6u);
  EXPECT_NO_THROW(indexOf(names, "heave"));
  EXPECT_NO_THROW(indexOf(names, "flap_left"));
  EXPECT_NO_THROW(indexOf(names, "flap_right"));
}

void expectEq19Exact(AveragingMethod method) {
  AveragingSettings s;
  s.method = method;
  const AveragedTrim t = calcAveragedTrim(eq19Model(), s);
  const double rel = t.U / t.U_eq19 - 1;
  std::printf(
      "eq.-19-exact model, %s: U_trim = %.12g, eq. 19 %.12g, U/U_eq19 - 1 = %.4g; "
      "trimmed velocities:",
      toString(method).c_str(), t.U, t.U_eq19, rel);
  for (int i = 0; i < t.state.size(); ++i)
    std::printf(" %s=%.3g", t.state_names[i].c_str(), t.state[i]);
  std::printf("\n");
  std::printf("  iterations %d, scaled residual norm %.3g\n", t.trim.iterations,
              t.trim.residual_norm);
  EXPECT_TRUE(t.trim.converged);
  EXPECT_LT(std::abs(rel), kEq19ExactRelTol);
  // Independent of where Newton starts (at U_eq19): at the eq.-19 torque and zero velocities
  // the mean vertical acceleration is zero to 2e-6 g (lift ~ U^2: a relative error dU/U of
  // U gives 2 dU/U g).
  AveragingSettings at19 = s;
  at19.U = t.U_eq19;
  const AveragedTrim e = calcAveragedTrim(eq19Model(), at19);
  const double g = calcHoverFigures(eq19Model()).gravity;
  const double wdot = e.trim.residual[indexOf(e.state_names, "heave_dot")];
  std::printf("  at U_eq19, zero velocities: mean heave acceleration %.3g m/s^2 (%.3g g)\n", wdot,
              wdot / g);
  EXPECT_LT(std::abs(wdot), 2 * kEq19ExactRelTol * g);
  // No switching of b: the equilibrium has zero velocities.
  EXPECT_LT(std::abs(t.state[indexOf(t.state_names, "heave_dot")]), 1e-9);
}

TEST(averaged_hover, Eq19ExactExactTrimEqualsEq19) { expectEq19Exact(AveragingMethod::Exact); }

TEST(averaged_hover, Eq19ExactSeriesTrimEqualsEq19) { expectEq19Exact(AveragingMethod::Series); }

// ---- Kapitza pendulum on a vertical slider ----
// world -prismatic z (slider, actuated)-> cart (mass M) -continuous about y (hinge)-> bob
// (mass m, centre of mass at distance l below the hinge, inertia I_c about it). Force on the
// slider tau = M_t g + U cos(omega t) (M_t = M + m; the bias carries the weight). With theta the
// hinge angle (0 hanging), the kinetic energy is M_t zdot^2/2 + m l sin(theta) zdot thetadot +
// J thetadot^2/2 (J = m l^2 + I_c), the averaged potential (first-order averaging of a
// mechanical system, <s^2>/2 B^T M^-1 B with <s^2> = U^2/(2 omega^2))
//   V_eff = -m g l cos(theta) + U^2/(4 omega^2) J / (M_t J - m^2 l^2 sin^2 theta),
// so at theta = pi (inverted) V_eff'' = -m g l + U^2 m^2 l^2 / (2 omega^2 M_t^2 J) and
//   A(thetadot, theta) = -V_eff'' / J,  stable for U > U_c = omega M_t sqrt(2 g J / (m l)),
// which for a point bob (I_c = 0) is the classic (a omega)^2 > 2 g l with a = U/(M_t omega^2).
struct Kapitza {
  double M = 1.0, m = 0.1, l = 0.2, I_c = 1e-4, f = 20.0, g = 9.81;
  double Mt() const { return M + m; }
  double J() const { return m * l * l + I_c; }
  double omega() const { return 2 * M_PI * f; }
  double U_c() const { return omega() * Mt() * std::sqrt(2 * g * J() / (m * l)); }
  double A_closed(double U) const {
    const double w = omega();
    return -(-m * g * l + U * U * m * m * l * l / (2 * w * w * Mt() * Mt() * J())) / J();
  }
  /// stroke_extra: attributes added to <flapbody:stroke> (harmonics_sin for the sine input).
  std::string urdf(const std::string& stroke_extra = "") const {
    char buf[4096];
    std::snprintf(buf, sizeof buf, R"(<?xml version="1.0"?>
<robot name="kapitza" xmlns:flapbody="https://flapbody.github.io/urdf-extension/1">
  <link name="world"/>
  <joint name="slider" type="prismatic">
    <parent link="world"/>
    <child link="cart"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1000" upper="1000" effort="0" velocity="1000"/>
  </joint>
  <link name="cart">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="%.17g"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/>
    </inertial>
  </link>
  <joint name="hinge" type="continuous">
    <parent link="cart"/>
    <child link="bob"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="bob">
    <inertial>
      <origin xyz="0 0 %.17g" rpy="0 0 0"/>
      <mass value="%.17g"/>
      <inertia ixx="%.17g" ixy="0" ixz="0" iyy="%.17g" iyz="0" izz="%.17g"/>
    </inertial>
  </link>
  <flapbody:environment gravity="%.17g" air_density="1.225"/>
  <flapbody:stroke frequency="%.17g" actuated="slider" bias="%.17g" %s/>
</robot>
)",
                  M, -l, m, I_c, I_c, I_c, g, f, Mt() * g, stroke_extra.c_str());
    return buf;
  }
};

struct KapitzaResult {
  double A_thth = 0;         ///< A(hinge_dot, hinge)
  double max_real = 0;       ///< largest real part of the eigenvalues
  double max_abs = 0;        ///< largest |eigenvalue|
  double residual_norm = 0;  ///< |Lambda_1| at the operating point (scaled)
  double A_w_theta = 0;      ///< A(slider_dot, hinge): zero at theta = pi
};

KapitzaResult kapitzaAt(const Kapitza& k, double U, AveragingMethod method, bool sine,
                        double theta = M_PI) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "harmonics_sin=\"%.17g\"", U);
  const FlapModel model = buildFromText(k.urdf(sine ? buf : ""), "kapitza.urdf");
  AveragingSettings s;
  s.method = method;
  s.U = sine ? 0.0 : U;
  s.at = {{"hinge", theta}};
  const AveragedStability a = calcAveragedStability(model, s);
  const auto& names = a.trim.state_names;
  const int th = indexOf(names, "hinge"), thd = indexOf(names, "hinge_dot");
  const int wd = indexOf(names, "slider_dot");
  KapitzaResult r;
  r.A_thth = a.stability.jacobian.value(thd, th);
  r.A_w_theta = a.stability.jacobian.value(wd, th);
  r.max_real = -1e300;
  for (int i = 0; i < a.stability.eigenvalues.size(); ++i) {
    r.max_real = std::max(r.max_real, a.stability.eigenvalues[i].real());
    r.max_abs = std::max(r.max_abs, std::abs(a.stability.eigenvalues[i]));
  }
  const Eigen::VectorXd scale = makeSwitchedSystem(model).scale;
  r.residual_norm = a.trim.trim.residual.cwiseQuotient(scale).norm();
  return r;
}

void expectKapitza(AveragingMethod method, bool sine) {
  const Kapitza k;
  const double Uc = k.U_c();
  for (double factor : {0.8, 0.95, 1.05, 1.25}) {
    SCOPED_TRACE("U = " + std::to_string(factor) + " U_c");
    const double U = factor * Uc;
    const KapitzaResult r = kapitzaAt(k, U, method, sine);
    const double closed = k.A_closed(U);
    std::printf(
        "Kapitza %s%s U/U_c = %.2f: A(thetadot, theta) = %.10g, closed form %.10g, "
        "max Re lambda = %.4g, |Lambda| = %.3g\n",
        toString(method).c_str(), sine ? " sine" : "", factor, r.A_thth, closed, r.max_real,
        r.residual_norm);
    EXPECT_NEAR(r.A_thth, closed, kKapitzaRelTol * std::abs(k.A_closed(0)));
    EXPECT_NEAR(r.A_w_theta, 0.0, kKapitzaRelTol * std::abs(k.A_closed(0)));
    // The inverted position is an averaged equilibrium with zero velocities (the bias carries
    // the weight); the sine input gives the same equilibrium.
    EXPECT_LT(r.residual_norm, kKapitzaResidual);
    if (factor < 1) {
      // Unstable: a real pair +-sqrt(A), the positive one leading.
      EXPECT_GT(closed, 0.0);
      EXPECT_NEAR(r.max_real, std::sqrt(closed), 1e-4 * std::sqrt(closed));
    } else {
      // Stabilized: a purely imaginary pair (the slider height stays neutral).
      EXPECT_LT(closed, 0.0);
      EXPECT_LT(r.max_real, 1e-6 * r.max_abs);
      EXPECT_NEAR(r.max_abs, std::sqrt(-closed), 1e-4 * std::sqrt(-closed));
    }
  }
}

TEST(averaged_hover, KapitzaClosedFormThresholdIsClassicForPointBob) {
  Kapitza k;
  k.I_c = 0;
  const double a = k.U_c() / (k.Mt() * k.omega() * k.omega());  // cart amplitude at U_c
  EXPECT_NEAR(std::pow(a * k.omega(), 2), 2 * k.g * k.l, 1e-12 * 2 * k.g * k.l);
}

TEST(averaged_hover, KapitzaHangingPositionIsStableAtAnyAmplitude) {
  // At theta = 0 both parts of V_eff'' are positive:
  //   V_eff'' = m g l + U^2 m^2 l^2 / (2 omega^2 M_t^2 J).
  const Kapitza k;
  for (double factor : {0.0, 0.8, 1.25}) {
    SCOPED_TRACE("U = " + std::to_string(factor) + " U_c");
    const double U = factor * k.U_c(), w = k.omega();
    const double closed =
        -(k.m * k.g * k.l + U * U * k.m * k.m * k.l * k.l / (2 * w * w * k.Mt() * k.Mt() * k.J())) /
        k.J();
    const KapitzaResult r = kapitzaAt(k, U, AveragingMethod::Exact, false, 0.0);
    EXPECT_NEAR(r.A_thth, closed, kKapitzaRelTol * std::abs(closed));
    EXPECT_LT(r.residual_norm, kKapitzaResidual);
    EXPECT_LT(r.max_real, 1e-6 * r.max_abs);
    EXPECT_NEAR(r.max_abs, std::sqrt(-closed), 1e-4 * std::sqrt(-closed));
  }
}

TEST(averaged_hover, KapitzaExactMethodStabilizesAboveThreshold) {
  expectKapitza(AveragingMethod::Exact, false);
}

TEST(averaged_hover, KapitzaSeriesMethodStabilizesAboveThreshold) {
  expectKapitza(AveragingMethod::Series, false);
}

TEST(averaged_hover, KapitzaSineInputGivesTheSameAveragedSystem) {
  expectKapitza(AveragingMethod::Exact, true);
}

}  // namespace

// ---------------------------------------------------------------- the typed operating point

// A given position is a number from the caller to the trim: one that needs all 17 digits (the
// double after 0.01) is the trim's position bit for bit, and the trim holds it there.
TEST(averaged_hover, GivenPositionReachesTheTrimExactly) {
  const double heave = std::nextafter(0.01, 1.0);
  AveragingSettings s;
  s.method = AveragingMethod::Series;
  s.at = {{"heave", heave}};
  const AveragedTrim t = calcAveragedTrim(hawkmoth(), s);
  const int i = indexOf(t.state_names, "heave");
  ASSERT_GE(i, 0);
  EXPECT_EQ(t.operating_point[i], heave);
  EXPECT_EQ(t.state[i], heave);
}

// A coordinate the model does not have is refused before any averaging, by a CoordinateError
// that names it as the operating point's and lists the state.
TEST(averaged_hover, UnknownOperatingPointCoordinateIsNamed) {
  AveragingSettings s;
  s.at = {{"body_pitch", 0.1}, {"nosuch", 1.0}};
  const std::string what = test::expectCoordinateError([&] { calcAveragedTrim(hawkmoth(), s); },
                                                       CoordinateError::Kind::Unknown, "nosuch");
  EXPECT_NE(what.find("operating point coordinate 'nosuch'"), std::string::npos) << what;
  EXPECT_NE(what.find("heave"), std::string::npos) << what;
  EXPECT_EQ(what.find("--at"), std::string::npos) << what;
}

// The series settings are checked in the library's words (the command line words its flags).
TEST(averaged_hover, SeriesSettingsAreCheckedInTheLibrarysWords) {
  auto message = [](const AveragingSettings& s) {
    try {
      makeFirstOrderOptions(hawkmoth(), s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  AveragingSettings exact;
  exact.construction = SeriesConstruction::Smoothed;
  EXPECT_NE(message(exact).find("series method only"), std::string::npos) << message(exact);
  AveragingSettings one_sided;
  one_sided.method = AveragingMethod::Series;
  one_sided.construction = SeriesConstruction::OneSided;
  one_sided.smoothing = 0.01;
  EXPECT_NE(message(one_sided).find("not one-sided"), std::string::npos) << message(one_sided);
  AveragingSettings negative;
  negative.method = AveragingMethod::Series;
  negative.smoothing = -1;
  EXPECT_NE(message(negative).find("smoothing time n must be a positive"), std::string::npos)
      << message(negative);
  for (const auto& s : {exact, one_sided, negative})
    EXPECT_EQ(message(s).find("--"), std::string::npos) << message(s);
  // Unset: one-sided, or smoothed when a smoothing time is given.
  AveragingSettings series;
  series.method = AveragingMethod::Series;
  EXPECT_EQ(makeFirstOrderOptions(hawkmoth(), series).construction, SeriesConstruction::OneSided);
  series.smoothing = 0.02;
  const FirstOrderOptions smoothed = makeFirstOrderOptions(hawkmoth(), series);
  EXPECT_EQ(smoothed.construction, SeriesConstruction::Smoothed);
  EXPECT_EQ(smoothed.smoothing, 0.02);
}

namespace {

// A model without lift (alpha_m = 0: k_L = 0) and without an amplitude of its own cannot trim U
// against the weight: the refusal is a NoLiftError that names the model file and both remedies
// in the library's terms, never a command-line flag.
TEST(averaged_hover, NoLiftWithoutAmplitudeNamesTheFileAndTheRemedies) {
  ModelDescription d = readModelFile(kHawkmoth);
  d.stroke->alpha_m = 0;
  d.stroke->amplitude.reset();
  const FlapModel model = FlapModel::build(d);
  try {
    calcAveragedTrim(model, AveragingSettings{});
    ADD_FAILURE() << "a trim without lift was accepted";
  } catch (const NoLiftError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.getFile(), kHawkmoth);
    EXPECT_EQ(what.rfind(kHawkmoth + ": " + NoLiftError::kReason, 0), 0u) << what;
    EXPECT_NE(what.find("<flapbody:stroke amplitude>"), std::string::npos) << what;
    EXPECT_EQ(what.find("--"), std::string::npos) << what;
  }
}

}  // namespace
