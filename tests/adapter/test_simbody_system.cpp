// The Simbody adapter (averaging/adapter/simbody_system.h): Z and Y of eq. 6 from Simbody
// against closed forms (a pendulum, a vertically forced pendulum), then the hawkmoth: Y against
// M^-1 B, the control-affine split, the Branch speed model against the physical one, exact
// quadratic dependence on u of the branch fields, the forced branch's wing pitch, and that
// evaluation leaves no trace.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <random>

#include "../support/hawkmoth.h"
#include "averaging/adapter/simbody_system.h"
#include "plugin/simulation.h"

namespace flapbody::averaging {
namespace {

// Closed forms and Simbody agree to rounding: a few operations on O(1) numbers.
constexpr double kClosedFormRelTol = 1e-12;
// f(tau) - f(0) = tau Y: only rounding of u-dot ~ 1e5 against tau Y ~ 3e4 (as in
// tests/plugin/test_control_affine.cpp).
constexpr double kAffineRelTol = 1e-9;
// Branch and Physical on the same side: sqrt(vx^2 + vz^2) against vx ex + vz ez, rounding.
constexpr double kSameBranchRelTol = 1e-12;
// A quadratic fit of exactly quadratic samples: rounding of u-dot ~ 1e5 (terms cancel by
// at most a few orders).
constexpr double kQuadraticRelTol = 1e-10;
// |v| v is not quadratic: the fit misses by a fraction of the aerodynamic part, which is
// itself a few percent of f at these flap rates. Far above kQuadraticRelTol.
constexpr double kNotQuadraticRelTol = 1e-5;

// The shared model files: the pendulum of the periodic tests and the shipped Kapitza example
// (their stroke amplitude and bias do not enter Z and Y, which replace the input by a constant).
const std::string kPendulum = std::string(FLAPBODY_SOURCE_DIR) + "/tests/data/forced_pendulum.urdf";
const std::string kSliderPendulum =
    std::string(FLAPBODY_SOURCE_DIR) + "/urdf/examples/kapitza_slider_pendulum.urdf";

constexpr double kArmMass = 0.3, kArmLength = 0.4, kArmIyy = 0.005, kCartMass = 0.7;
constexpr double kArmIo = kArmIyy + kArmMass * kArmLength * kArmLength;  // about the pivot

FlapModel buildFile(const std::string& path) { return FlapModel::build(readModelFile(path)); }

void expectNear(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double rel_tol,
                const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  const double scale = std::max(a.lpNorm<Eigen::Infinity>(), b.lpNorm<Eigen::Infinity>());
  for (int i = 0; i < a.size(); ++i)
    EXPECT_NEAR(a[i], b[i], rel_tol * scale) << what << ", entry " << i;
}

Eigen::VectorXd drift(const SwitchedMechanicalSystem& sys, const Eigen::VectorXd& x,
                      const std::vector<int>& sigma = {}, SpeedModel model = SpeedModel::Physical) {
  return sys.evaluate(x, sigma, 0.0, model);
}
Eigen::VectorXd control(const SwitchedMechanicalSystem& sys, const Eigen::VectorXd& x,
                        const std::vector<int>& sigma = {},
                        SpeedModel model = SpeedModel::Physical) {
  return sys.evaluate(x, sigma, 1.0, model) - sys.evaluate(x, sigma, 0.0, model);
}

// ---------------------------------------------------------------- closed forms

TEST(SimbodySystem, PendulumClosedForm) {
  const FlapModel model = buildFile(kPendulum);
  const SwitchedMechanicalSystem sys = makeSwitchedSystem(model);
  ASSERT_EQ(sys.nq, 1);
  ASSERT_EQ(sys.nu, 1);
  EXPECT_EQ(sys.names, (std::vector<std::string>{"swing", "swing_dot"}));
  EXPECT_TRUE(sys.switch_u.empty());
  EXPECT_EQ(sys.actuated_u, std::vector<int>{0});
  const double g = model.getGravity();
  for (double theta : {0.0, 0.3, -1.2, 2.5}) {
    for (double rate : {0.0, 1.7, -4.0}) {
      const Eigen::Vector2d x(theta, rate);
      const Eigen::Vector2d z(rate, -kArmMass * g * kArmLength / kArmIo * std::sin(theta));
      const Eigen::Vector2d y(0, 1 / kArmIo);
      expectNear(drift(sys, x), z, kClosedFormRelTol, "Z");
      expectNear(control(sys, x), y, kClosedFormRelTol, "Y");
      EXPECT_EQ(control(sys, x)[0], 0.0);
    }
  }
}

// Vertically forced pendulum (Kapitza), x = [s, theta, s-dot, theta-dot]:
//   M = [[m_c + m, m l sin th], [m l sin th, I_o]],
//   M u-dot = [tau - (m_c + m) g - m l cos th th-dot^2; -m g l sin th].
TEST(SimbodySystem, SliderPendulumClosedForm) {
  const FlapModel model = buildFile(kSliderPendulum);
  const SwitchedMechanicalSystem sys = makeSwitchedSystem(model);
  ASSERT_EQ(sys.nq, 2);
  ASSERT_EQ(sys.nu, 2);
  EXPECT_EQ(sys.names, (std::vector<std::string>{"lift", "swing", "lift_dot", "swing_dot"}));
  EXPECT_EQ(sys.actuated_u, std::vector<int>{0});
  const double g = model.getGravity(), m = kArmMass, l = kArmLength, mt = kCartMass + kArmMass;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-2, 2), vel(-5, 5);
  for (int trial = 0; trial < 8; ++trial) {
    const double s = pos(rng), th = pos(rng), sd = vel(rng), thd = vel(rng);
    Eigen::Vector4d x(s, th, sd, thd);
    Eigen::Matrix2d M;
    M << mt, m * l * std::sin(th), m * l * std::sin(th), kArmIo;
    const Eigen::Vector2d rhs0(-mt * g - m * l * std::cos(th) * thd * thd,
                               -m * g * l * std::sin(th));
    const Eigen::Vector2d b = M.inverse() * Eigen::Vector2d(1, 0);  // M^-1 e_slider
    Eigen::Vector4d z, y;
    z << sd, thd, M.inverse() * rhs0;
    y << 0, 0, b;
    expectNear(drift(sys, x), z, kClosedFormRelTol, "Z trial " + std::to_string(trial));
    expectNear(control(sys, x), y, kClosedFormRelTol, "Y trial " + std::to_string(trial));
  }
}

// ---------------------------------------------------------------- hawkmoth

class HawkmothSystem : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new FlapModel(test::buildHawkmothAtEq19());
    sys_ = new SwitchedMechanicalSystem(makeSwitchedSystem(*model_));
  }
  static void TearDownTestSuite() {
    delete sys_;
    delete model_;
  }
  static const FlapModel& model() { return *model_; }
  static const SwitchedMechanicalSystem& sys() { return *sys_; }
  int at(const std::string& name) const { return findCoordinate(sys(), name); }

  /// Random state: positions in (-0.8, 0.8), flap rates in (-150, 150) rad/s, body rates
  /// 100x smaller.
  Eigen::VectorXd randomState(std::mt19937& rng) const {
    std::uniform_real_distribution<double> q(-0.8, 0.8), u(-150, 150);
    Eigen::VectorXd x(sys().size());
    for (int i = 0; i < sys().nq; ++i) x[i] = q(rng);
    for (int i = 0; i < sys().nu; ++i) x[sys().nq + i] = u(rng);
    x[at("heave_dot")] *= 0.01;
    x[at("body_pitch_dot")] *= 0.01;
    return x;
  }
  /// The reference: a State written by hand, branches set, constant input tau.
  SimTK::Vector udotByHand(const Eigen::VectorXd& x, const std::vector<int>& sigma, double tau,
                           double* eta_left = nullptr) const {
    SimTK::State s = model().getDefaultState();
    SimTK::Vector xs(static_cast<int>(x.size()));
    for (int i = 0; i < x.size(); ++i) xs[i] = x[i];
    model().setStateVector(s, xs);
    for (int w = 0; w < model().getNumWings(); ++w) model().setStrokeSign(s, w, sigma[w]);
    model().updInput(s).override_active = true;
    model().updInput(s).override_value = tau;
    model().getSystem().realize(s, SimTK::Stage::Acceleration);
    if (eta_left) *eta_left = model().getWingPitch(s, 0);
    return s.getUDot();
  }

  static FlapModel* model_;
  static SwitchedMechanicalSystem* sys_;
};
FlapModel* HawkmothSystem::model_ = nullptr;
SwitchedMechanicalSystem* HawkmothSystem::sys_ = nullptr;

TEST_F(HawkmothSystem, LayoutNamesSwitchesScales) {
  EXPECT_EQ(sys().names, model().getStateNames());
  EXPECT_EQ(sys().nq, 4);
  EXPECT_EQ(sys().nu, 4);
  EXPECT_EQ(sys().switch_u,
            (std::vector<int>{at("flap_left_dot") - sys().nq, at("flap_right_dot") - sys().nq}));
  EXPECT_EQ(sys().actuated_u, sys().switch_u);
  EXPECT_EQ(getSwitchWings(model()), (std::vector<int>{0, 1}));
  const double rate = calcHoverFigures(model()).flap_rate_amplitude;  // 172.0 rad/s
  const double R = model().getWing(0).description->length;            // 51.9 mm
  EXPECT_NEAR(rate, 172.0, 0.05);
  EXPECT_DOUBLE_EQ(sys().scale[at("heave")], R);
  EXPECT_DOUBLE_EQ(sys().scale[at("body_pitch")], 1.0);
  EXPECT_DOUBLE_EQ(sys().scale[at("flap_left")], 1.0);
  EXPECT_DOUBLE_EQ(sys().scale[at("heave_dot")], R * rate);
  EXPECT_DOUBLE_EQ(sys().scale[at("body_pitch_dot")], rate);
  EXPECT_DOUBLE_EQ(sys().scale[at("flap_right_dot")], rate);

  SimbodySystemOptions o;
  o.length_scale = 0.01;
  o.rate_scale = 10;
  const SwitchedMechanicalSystem custom = makeSwitchedSystem(model(), o);
  EXPECT_DOUBLE_EQ(custom.scale[at("heave")], 0.01);
  EXPECT_DOUBLE_EQ(custom.scale[at("heave_dot")], 0.1);
  EXPECT_DOUBLE_EQ(custom.scale[at("flap_left_dot")], 10);
}

TEST(SimbodySystem, WithoutWingsTheScalesArePendulumScales) {
  const FlapModel model = buildFile(kSliderPendulum);
  const SwitchedMechanicalSystem sys = makeSwitchedSystem(model);
  const double rate = std::sqrt(model.getGravity() / 1.0);  // L = 1 m
  EXPECT_DOUBLE_EQ(sys.scale[0], 1.0);
  EXPECT_DOUBLE_EQ(sys.scale[1], 1.0);
  EXPECT_DOUBLE_EQ(sys.scale[2], rate);
  EXPECT_DOUBLE_EQ(sys.scale[3], rate);
}

TEST(SimbodySystem, FixedAndFreeWingsHaveNoSwitch) {
  // --fix flap_left: only the right wing switches; its index follows the shorter u.
  const FlapModel fixed = test::buildHawkmothAtEq19({"flap_left"});
  const SwitchedMechanicalSystem a = makeSwitchedSystem(fixed);
  EXPECT_EQ(a.nu, 3);
  EXPECT_EQ(a.switch_u, std::vector<int>{findCoordinate(a, "flap_right_dot") - a.nq});
  EXPECT_EQ(a.actuated_u, a.switch_u);
  EXPECT_EQ(getSwitchWings(fixed), std::vector<int>{1});
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(a.size());
  EXPECT_TRUE(a.evaluate(x, {1}, 0.0, SpeedModel::Branch).allFinite());
  EXPECT_THROW(a.evaluate(x, {1, 1}, 0.0, SpeedModel::Physical), std::invalid_argument);

  // schedule="free" on the left wing: its pitch is a state, and it has no switch.
  ModelDescription d = readModelFile(test::hawkmothPath());
  d.wings[0].schedule = PitchSchedule::Free;
  const FlapModel free_pitch = FlapModel::build(d);
  const SwitchedMechanicalSystem b = makeSwitchedSystem(free_pitch);
  EXPECT_EQ(b.nq, 5);
  EXPECT_NO_THROW(findCoordinate(b, "wing_pitch_left"));
  EXPECT_EQ(b.switch_u, std::vector<int>{findCoordinate(b, "flap_right_dot") - b.nq});
  EXPECT_EQ(b.actuated_u.size(), 2u);
  Eigen::VectorXd xb = Eigen::VectorXd::Zero(b.size());
  xb[findCoordinate(b, "flap_left_dot")] = 100;
  xb[findCoordinate(b, "flap_right_dot")] = 100;
  EXPECT_TRUE(b.evaluate(xb, {1}, 0.0, SpeedModel::Branch).allFinite());
}

TEST_F(HawkmothSystem, ControlEqualsInputResponse) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 6; ++trial) {
    const Eigen::VectorXd x = randomState(rng);
    const std::vector<int> sigma = {trial % 2 ? 1 : -1, trial % 3 ? 1 : -1};
    const Eigen::VectorXd y = control(sys(), x, sigma);
    // Reference M^-1 B on a State written by hand with the same branches.
    SimTK::State s = model().getDefaultState();
    SimTK::Vector xs(static_cast<int>(x.size()));
    for (int i = 0; i < x.size(); ++i) xs[i] = x[i];
    model().setStateVector(s, xs);
    for (int w = 0; w < 2; ++w) model().setStrokeSign(s, w, sigma[w]);
    const SimTK::Vector b = calcInputResponse(model(), s);
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(sys().size());
    for (int i = 0; i < sys().nu; ++i) expected[sys().nq + i] = b[model().getFreeUIndices()[i]];
    expectNear(y, expected, kAffineRelTol, "trial " + std::to_string(trial));
    for (int i = 0; i < sys().nq; ++i) EXPECT_EQ(y[i], 0.0) << "q-dot does not depend on tau";
    EXPECT_GT(y.lpNorm<Eigen::Infinity>(), 1e6);  // b_phi ~ 2 / I_F ~ 1.4e7 per N m
  }
}

TEST_F(HawkmothSystem, ControlAffine) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::VectorXd x = randomState(rng);
    for (SpeedModel m : {SpeedModel::Physical, SpeedModel::Branch}) {
      const std::vector<int> sigma = {trial % 2 ? 1 : -1, 1};
      const Eigen::VectorXd z = drift(sys(), x, sigma, m);
      const Eigen::VectorXd y = control(sys(), x, sigma, m);
      for (double tau : {-3e-3, 2.1e-3, 0.5, -40.0}) {
        const Eigen::VectorXd dy = (sys().evaluate(x, sigma, tau, m) - z) / tau;
        expectNear(dy, y, kAffineRelTol, "tau " + std::to_string(tau));
      }
    }
  }
}

TEST_F(HawkmothSystem, DriftMatchesHandWrittenState) {
  std::mt19937 rng(13);
  const Eigen::VectorXd x = randomState(rng);
  const std::vector<int> sigma = {1, -1};
  const Eigen::VectorXd f = sys().evaluate(x, sigma, 1e-3, SpeedModel::Physical);
  const SimTK::Vector udot = udotByHand(x, sigma, 1e-3);
  for (int i = 0; i < sys().nu; ++i)
    EXPECT_NEAR(f[sys().nq + i], udot[model().getFreeUIndices()[i]],
                kClosedFormRelTol * f.lpNorm<Eigen::Infinity>());
  for (int i = 0; i < sys().nq; ++i) EXPECT_EQ(f[i], x[sys().nq + i]) << "q-dot = u";
}

TEST_F(HawkmothSystem, BranchEqualsPhysicalOnItsOwnSide) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> q(-0.8, 0.8), rate(20, 170);
  for (int trial = 0; trial < 6; ++trial) {
    // Pure flapping, body at rest: v_p = phi-dot r e_s on every strip.
    const int side = trial % 2 ? 1 : -1;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(sys().size());
    for (int i = 0; i < sys().nq; ++i) x[i] = q(rng);
    x[at("flap_left_dot")] = side * rate(rng);
    x[at("flap_right_dot")] = side * rate(rng);
    for (double tau : {0.0, 1e-3}) {
      const Eigen::VectorXd p = sys().evaluate(x, {side, side}, tau, SpeedModel::Physical);
      const Eigen::VectorXd b = sys().evaluate(x, {side, side}, tau, SpeedModel::Branch);
      expectNear(b, p, kSameBranchRelTol, "side " + std::to_string(side));
    }
  }
  // Where the signs disagree (the right wing flaps backward on the downstroke branch), the
  // Branch field flips that wing's aerodynamic force: a large difference.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(sys().size());
  x[at("flap_left_dot")] = 150;
  x[at("flap_right_dot")] = -150;
  const Eigen::VectorXd p = sys().evaluate(x, {1, 1}, 0.0, SpeedModel::Physical);
  const Eigen::VectorXd b = sys().evaluate(x, {1, 1}, 0.0, SpeedModel::Branch);
  EXPECT_GT((b - p).lpNorm<Eigen::Infinity>(), 1e-2 * p.lpNorm<Eigen::Infinity>());
  // Lift of the right wing flips sign: the heave acceleration changes by about 2 x its lift
  // (some 7 m/s^2 at 150 rad/s).
  EXPECT_GT(std::abs(b[at("heave_dot")] - p[at("heave_dot")]), 3.0);
}

/// Max residual of the least-squares quadratic through (t_k, f(t_k)), relative to the
/// variation max_k |f(t_k) - f(t_0)| (which leaves out parts constant along the line, such as
/// tau Y: b does not depend on u).
double quadraticResidual(const std::vector<double>& t, const std::vector<Eigen::VectorXd>& f) {
  const int n = static_cast<int>(t.size());
  Eigen::MatrixXd V(n, 3);
  for (int k = 0; k < n; ++k) V.row(k) << 1, t[k], t[k] * t[k];
  double worst = 0, scale = 0;
  for (const auto& v : f) scale = std::max(scale, (v - f[0]).lpNorm<Eigen::Infinity>());
  for (int i = 0; i < f[0].size(); ++i) {
    Eigen::VectorXd y(n);
    for (int k = 0; k < n; ++k) y[k] = f[k][i];
    const Eigen::VectorXd c = V.colPivHouseholderQr().solve(y);
    worst = std::max(worst, (V * c - y).lpNorm<Eigen::Infinity>());
  }
  return worst / scale;
}

TEST_F(HawkmothSystem, BranchFieldsAreExactlyQuadraticInVelocities) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> q(-0.8, 0.8);
  const std::vector<double> t = {-1.0, -0.6, -0.25, 0.1, 0.45, 0.8, 1.3};
  for (int trial = 0; trial < 3; ++trial) {
    // Through hover: every velocity crosses zero at t = 0 (flap rates up to 40 rad/s).
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(sys().size());
    for (int i = 0; i < sys().nq; ++i) x0[i] = q(rng);
    Eigen::VectorXd d = Eigen::VectorXd::Zero(sys().size());
    d[at("heave_dot")] = 0.3 * (trial + 1);
    d[at("body_pitch_dot")] = -2.0 + trial;
    d[at("flap_left_dot")] = 40;
    d[at("flap_right_dot")] = 25 + 5 * trial;
    const std::vector<int> sigma = {trial == 1 ? -1 : 1, 1};
    for (double tau : {0.0, 1.0}) {
      std::vector<Eigen::VectorXd> fb, fp;
      for (double tk : t) {
        fb.push_back(sys().evaluate(x0 + tk * d, sigma, tau, SpeedModel::Branch));
        fp.push_back(sys().evaluate(x0 + tk * d, sigma, tau, SpeedModel::Physical));
      }
      const double rb = quadraticResidual(t, fb), rp = quadraticResidual(t, fp);
      EXPECT_LT(rb, kQuadraticRelTol) << "Branch, trial " << trial << " tau " << tau;
      EXPECT_GT(rp, kNotQuadraticRelTol) << "Physical, trial " << trial << " tau " << tau;
      if (tau == 0.0)
        std::cout << "quadratic-fit residual (relative): Branch " << rb << ", Physical " << rp
                  << "\n";
    }
  }
}

TEST_F(HawkmothSystem, ForcedUpstrokeBranchPitchesTheWingToPiMinusAlpha) {
  const double alpha_m = model().getDescription().stroke->alpha_m;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(sys().size());
  x[at("flap_left_dot")] = 150;  // downstroke motion...
  x[at("flap_right_dot")] = 150;
  const double g = model().getGravity();
  double eta = 0;
  // ... with the upstroke branch forced: eta = pi - alpha_m, the plate meets the air
  // trailing edge first, and the lift points down.
  const Eigen::VectorXd up = sys().evaluate(x, {-1, -1}, 0.0, SpeedModel::Physical);
  const SimTK::Vector ref = udotByHand(x, {-1, -1}, 0.0, &eta);
  EXPECT_NEAR(eta, SimTK::Pi - alpha_m, 1e-15);
  for (int i = 0; i < sys().nu; ++i)
    EXPECT_NEAR(up[sys().nq + i], ref[model().getFreeUIndices()[i]],
                kClosedFormRelTol * up.lpNorm<Eigen::Infinity>());
  const Eigen::VectorXd down = sys().evaluate(x, {1, 1}, 0.0, SpeedModel::Physical);
  udotByHand(x, {1, 1}, 0.0, &eta);
  EXPECT_NEAR(eta, alpha_m, 1e-15);
  EXPECT_LT(up[at("heave_dot")], -g - 3.0);    // lift about -0.76 of the weight
  EXPECT_GT(down[at("heave_dot")], -g + 3.0);  // lift about +0.76 of the weight
  // The Branch model continues the upstroke's lift to phi-dot > 0: lift up again.
  const Eigen::VectorXd up_branch = sys().evaluate(x, {-1, -1}, 0.0, SpeedModel::Branch);
  EXPECT_GT(up_branch[at("heave_dot")], -g + 3.0);
}

TEST_F(HawkmothSystem, EvaluationLeavesNoTrace) {
  std::mt19937 rng(29);
  const Eigen::VectorXd xa = randomState(rng);
  const std::vector<int> sa = {1, -1};
  const double ta = 2e-3;
  const Eigen::VectorXd first = sys().evaluate(xa, sa, ta, SpeedModel::Branch);
  const Eigen::VectorXd again = sys().evaluate(xa, sa, ta, SpeedModel::Branch);
  EXPECT_EQ(first, again);
  const Eigen::VectorXd first_p = sys().evaluate(xa, sa, ta, SpeedModel::Physical);
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd x = randomState(rng);
    const std::vector<int> s = {k % 2 ? 1 : -1, k % 3 ? -1 : 1};
    sys().evaluate(x, s, 0.1 * k - 1.0, k % 2 ? SpeedModel::Branch : SpeedModel::Physical);
    if (k % 5 == 0) {
      EXPECT_EQ(sys().evaluate(xa, sa, ta, SpeedModel::Branch), first) << "after " << k;
      EXPECT_EQ(sys().evaluate(xa, sa, ta, SpeedModel::Physical), first_p) << "after " << k;
    }
  }
  // A fresh system (a fresh State) gives the same numbers.
  const SwitchedMechanicalSystem fresh = makeSwitchedSystem(model());
  EXPECT_EQ(fresh.evaluate(xa, sa, ta, SpeedModel::Branch), first);
  EXPECT_EQ(fresh.evaluate(xa, sa, ta, SpeedModel::Physical), first_p);
  // Sizes are checked.
  EXPECT_THROW(sys().evaluate(xa.head(3), sa, 0.0, SpeedModel::Physical), std::invalid_argument);
  EXPECT_THROW(sys().evaluate(xa, {1}, 0.0, SpeedModel::Physical), std::invalid_argument);
  EXPECT_THROW(sys().evaluate(xa, {1, 0}, 0.0, SpeedModel::Physical), std::invalid_argument);
}

TEST_F(HawkmothSystem, BranchChangeIsATimeStageChange) {
  // What evaluate() does on a branch change, on a realized State: the Instance stage
  // survives (no lock/unlock), so only Time and above are realized again.
  SimTK::State s = model().getDefaultState();
  model().getSystem().realize(s, SimTK::Stage::Acceleration);
  model().getWing(0).pitch_motion->setSign(s, -1);
  EXPECT_EQ(s.getSystemStage(), SimTK::Stage::Instance);
  model().setStrokeSign(s, 0, -1);
  EXPECT_GE(s.getSystemStage(), SimTK::Stage::Time);
  model().setAeroSpeedModel(s, AeroSpeedModel::Branch, {1, -1});
  EXPECT_GE(s.getSystemStage(), SimTK::Stage::Time);
  model().getSystem().realize(s, SimTK::Stage::Acceleration);
  model().setAeroSpeedModel(s, AeroSpeedModel::Branch, {1, -1});
  EXPECT_EQ(s.getSystemStage(), SimTK::Stage::Velocity);  // the speed model: Dynamics
}

TEST_F(HawkmothSystem, EvaluateCost) {
  // Timing (printed, not asserted: the machine may be loaded). The variants run interleaved,
  // best of several rounds each, so that load changes affect them alike.
  std::mt19937 rng(31);
  const Eigen::VectorXd x0 = randomState(rng);
  const int iq = at("flap_left");
  Eigen::VectorXd x = x0;
  SimTK::State s = model().getDefaultState();
  const SimTK::QIndex sq(model().getFreeQIndices()[iq]);
  volatile double sink = 0;
  const std::vector<std::pair<std::string, std::function<void(int)>>> variants = {
      {"plain realize(Acceleration) after a q change",
       [&](int k) {
         s.updQ()[sq] = x0[iq] + 1e-9 * k;
         model().getSystem().realize(s, SimTK::Stage::Acceleration);
         sink = sink + s.getUDot()[0];
       }},
      {"evaluate, same branch",
       [&](int k) {
         x[iq] = x0[iq] + 1e-9 * k;
         sink = sink + sys().evaluate(x, {1, 1}, 0.0, SpeedModel::Physical)[0];
       }},
      {"evaluate, both wings flip every call",
       [&](int k) {
         x[iq] = x0[iq] + 1e-9 * k;
         const int sg = k % 2 ? 1 : -1;
         sink = sink + sys().evaluate(x, {sg, sg}, 0.0, SpeedModel::Physical)[0];
       }},
      {"evaluate, Branch speed model",
       [&](int k) {
         x[iq] = x0[iq] + 1e-9 * k;
         sink = sink + sys().evaluate(x, {1, 1}, 0.0, SpeedModel::Branch)[0];
       }},
  };
  constexpr int kN = 1000, kRounds = 15;
  std::vector<double> best(variants.size(), 1e300);
  for (int round = 0; round < kRounds; ++round) {
    for (size_t v = 0; v < variants.size(); ++v) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < kN; ++k) variants[v].second(k);
      const auto t1 = std::chrono::steady_clock::now();
      best[v] = std::min(best[v], std::chrono::duration<double, std::micro>(t1 - t0).count() / kN);
    }
  }
  for (size_t v = 0; v < variants.size(); ++v) {
    std::cout << "cost: " << variants[v].first << ": " << best[v] << " us\n";
    RecordProperty("cost_us_" + std::to_string(v), std::to_string(best[v]));
  }
  EXPECT_GT(best[1], 0);
}

// ---------------------------------------------------------------- operating point

TEST_F(HawkmothSystem, OperatingPoint) {
  EXPECT_EQ(getOperatingPoint(sys()), Eigen::VectorXd::Zero(sys().size()));
  const Eigen::VectorXd x = getOperatingPoint(sys(), {{"flap_left", -0.5}, {"heave_dot", 2e-3}});
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(sys().size());
  expected[at("flap_left")] = -0.5;
  expected[at("heave_dot")] = 2e-3;
  EXPECT_EQ(x, expected);
  // Each refusal is a CoordinateError of its kind that names the coordinate as the operating
  // point's; an unknown one lists the state.
  auto refusal = [&](const CoordinateValues& at) {
    try {
      getOperatingPoint(sys(), at);
    } catch (const CoordinateError& e) {
      return std::make_pair(e.getKind(), std::string(e.what()));
    }
    ADD_FAILURE() << "no throw";
    return std::make_pair(CoordinateError::Kind::Fixed, std::string());
  };
  const auto [unknown, what] = refusal({{"flap", 0.1}});
  EXPECT_EQ(unknown, CoordinateError::Kind::Unknown);
  EXPECT_NE(what.find("operating point coordinate 'flap'"), std::string::npos) << what;
  for (const auto& n : sys().names) EXPECT_NE(what.find(n), std::string::npos) << what;
  // The locked pitch is not a coordinate.
  EXPECT_EQ(refusal({{"wing_pitch_left", 0.1}}).first, CoordinateError::Kind::Unknown);
  const auto [twice, twice_what] = refusal({{"flap_left", 1}, {"flap_left", 2}});
  EXPECT_EQ(twice, CoordinateError::Kind::GivenTwice);
  EXPECT_NE(twice_what.find("'flap_left'"), std::string::npos) << twice_what;
  const auto [infinite, infinite_what] = refusal({{"flap_left", INFINITY}});
  EXPECT_EQ(infinite, CoordinateError::Kind::NotFinite);
  EXPECT_NE(infinite_what.find("'flap_left'"), std::string::npos) << infinite_what;
  EXPECT_NE(infinite_what.find("inf"), std::string::npos) << infinite_what;
  EXPECT_EQ(refusal({{"flap_left", NAN}}).first, CoordinateError::Kind::NotFinite);
}

// ---------------------------------------------------------------- plugin speed model

TEST_F(HawkmothSystem, SpeedModelAccessors) {
  SimTK::State s = model().getDefaultState();
  EXPECT_EQ(model().getAeroSpeedModel(s).model, AeroSpeedModel::Physical);
  model().setAeroSpeedModel(s, AeroSpeedModel::Branch, {-1, 0});
  EXPECT_EQ(model().getAeroSpeedModel(s).model, AeroSpeedModel::Branch);
  EXPECT_EQ(model().getAeroSpeedModel(s).sigma, (std::vector<int>{-1, 0}));
  EXPECT_THROW(model().setAeroSpeedModel(s, AeroSpeedModel::Branch, {1}), std::invalid_argument);
  EXPECT_THROW(model().setAeroSpeedModel(s, AeroSpeedModel::Branch, {1, 2}), std::invalid_argument);
  // The wing loads follow the speed model: sigma = 0 is the physical speed for that wing.
  SimTK::Vector x = model().getStateVector(s);
  x[model().findStateIndex("flap_left_dot")] = 100;
  x[model().findStateIndex("flap_right_dot")] = 100;
  model().setStateVector(s, x);
  model().setAeroSpeedModel(s, AeroSpeedModel::Physical, {});
  model().getSystem().realize(s, SimTK::Stage::Velocity);
  const WingLoads left = model().calcWingLoads(s, 0), right = model().calcWingLoads(s, 1);
  EXPECT_GT(left.lift, 0);
  model().setAeroSpeedModel(s, AeroSpeedModel::Branch, {-1, 0});
  model().getSystem().realize(s, SimTK::Stage::Velocity);
  EXPECT_EQ(model().calcWingLoads(s, 1).lift, right.lift);
  // sigma = -1 against phi-dot > 0: the speed is -|v_p|, the force flips.
  EXPECT_NEAR(model().calcWingLoads(s, 0).lift, -left.lift, kSameBranchRelTol * left.lift);

  // A change of the speed model alone (no q or u written) reaches the forces: the discrete
  // variable lives on the matter subsystem, and the force subsystem's cache follows.
  model().setAeroSpeedModel(s, AeroSpeedModel::Physical, {});
  model().getSystem().realize(s, SimTK::Stage::Acceleration);
  const SimTK::Vector udot_physical = s.getUDot();
  model().setAeroSpeedModel(s, AeroSpeedModel::Branch, {-1, -1});
  model().getSystem().realize(s, SimTK::Stage::Acceleration);
  const SimTK::Vector udot_branch = s.getUDot();
  SimTK::State fresh = model().getDefaultState();
  model().setStateVector(fresh, x);
  model().setAeroSpeedModel(fresh, AeroSpeedModel::Branch, {-1, -1});
  model().getSystem().realize(fresh, SimTK::Stage::Acceleration);
  const int heave_u =
      model().getFreeUIndices()[model().findStateIndex("heave_dot") - model().getNumFreeQ()];
  EXPECT_GT(std::abs(udot_branch[heave_u] - udot_physical[heave_u]), 3.0);
  for (int i = 0; i < s.getNU(); ++i) EXPECT_EQ(udot_branch[i], fresh.getUDot()[i]) << i;
}

}  // namespace
}  // namespace flapbody::averaging
