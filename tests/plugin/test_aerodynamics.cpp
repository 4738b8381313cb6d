// The quasi-steady force element against the closed forms of docs/theory/MODEL.md §5.7 (hover,
// horizontal stroke plane, both wings at eta = alpha_m, phi-dot > 0, body at rest):
//   lift = 1/2 rho C_La sin cos I_21 phi-dot^2, flap drag torque per wing
//   = 1/4 rho C_La sin^2 I_31 phi-dot^2, dF_z/dw = -1/2 rho C_La cos^2 I_11 |phi-dot|.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/hawkmoth.h"

namespace flapbody {
namespace {

// docs/theory/MODEL.md §5.7: the closed-form checks hold to 1e-9 relative; the span quadrature
// itself is good to 1e-10 for the I_k1 moments, which is all these three figures use.
constexpr double kClosedFormRelTol = 1e-9;

struct HoverProbe {
  FlapModel model = test::buildHawkmothAtEq19();
  HoverFigures h = calcHoverFigures(model);
  SimTK::State s = model.getDefaultState();
  double rho = model.getAirDensity();
  double C = model.getWing(0).lift_slope;

  /// Both wings at phi = 0, eta = alpha_m, phi-dot = rate, body heave speed w.
  void set(double rate, double w = 0) {
    SimTK::Vector x = model.getStateVector(s);
    x = 0;
    x[model.findStateIndex("flap_left_dot")] = rate;
    x[model.findStateIndex("flap_right_dot")] = rate;
    x[model.findStateIndex("heave_dot")] = w;
    model.setStateVector(s, x);
    for (int i = 0; i < model.getNumWings(); ++i) model.setStrokeSign(s, i, +1);
    model.getSystem().realize(s, SimTK::Stage::Velocity);
  }
  double totalLift() {
    double L = 0;
    for (int i = 0; i < model.getNumWings(); ++i) L += model.calcWingLoads(s, i).lift;
    return L;
  }
};

TEST(Aerodynamics, LiftMatchesClosedForm) {
  HoverProbe p;
  const double a = p.h.alpha_m;
  for (double rate : {50.0, 172.0, 400.0}) {
    p.set(rate);
    const double expected = 0.5 * p.rho * p.C * std::sin(a) * std::cos(a) * p.h.I_21 * rate * rate;
    EXPECT_NEAR(p.totalLift(), expected, kClosedFormRelTol * expected) << "phi-dot " << rate;
  }
}

TEST(Aerodynamics, FlapDragTorqueMatchesClosedForm) {
  HoverProbe p;
  const double a = p.h.alpha_m;
  const double rate = 172.0;
  p.set(rate);
  // Per wing: I_31 of one wing is half of the both-wing figure.
  const double expected = 0.25 * p.rho * p.C * std::pow(std::sin(a), 2) * p.h.I_31 * rate * rate;
  for (int i = 0; i < p.model.getNumWings(); ++i) {
    const WingLoads l = p.model.calcWingLoads(p.s, i);
    EXPECT_NEAR(l.flap_moment, -expected, kClosedFormRelTol * expected) << p.model.getWing(i).name;
    EXPECT_GT(l.drag, 0) << "drag opposes the flapping motion";
  }
}

TEST(Aerodynamics, HeaveDampingDerivativeMatchesClosedForm) {
  HoverProbe p;
  const double a = p.h.alpha_m;
  const double rate = 172.0;
  const double expected = -0.5 * p.rho * p.C * std::pow(std::cos(a), 2) * p.h.I_11 * rate;
  // Central differences with Richardson extrapolation. F_z of a strip is smooth in w only
  // for |w| well below its flapping speed r phi-dot, which vanishes at the root, so the
  // step must stay small: strips with r phi-dot < h (r < 1e-6 m) carry negligible weight.
  // O(h^2) is removed; the remainder and rounding (eps F / h ~ 1e-14) are far below 1e-9.
  auto central = [&](double h) {
    p.set(rate, h);
    const double up = p.totalLift();
    p.set(rate, -h);
    const double down = p.totalLift();
    return (up - down) / (2 * h);
  };
  const double h = 1e-4;
  const double d1 = central(h), d2 = central(h / 2);
  const double richardson = (4 * d2 - d1) / 3;
  EXPECT_NEAR(richardson, expected, kClosedFormRelTol * std::abs(expected));
}

TEST(Aerodynamics, ZeroVelocityGivesZeroForce) {
  HoverProbe p;
  p.set(0.0);
  for (int i = 0; i < p.model.getNumWings(); ++i) {
    const WingLoads l = p.model.calcWingLoads(p.s, i);
    EXPECT_EQ(l.force_in_ground.norm(), 0.0);
    EXPECT_EQ(l.moment_about_wing_origin.norm(), 0.0);
  }
}

TEST(Aerodynamics, UpstrokeMirrorsDownstroke) {
  // eta = pi - alpha_m with phi-dot < 0 gives the same lift, drag torque of opposite sign.
  HoverProbe p;
  p.set(172.0);
  const double lift_down = p.totalLift();
  const double m_down = p.model.calcWingLoads(p.s, 0).flap_moment;
  p.set(-172.0);
  for (int i = 0; i < p.model.getNumWings(); ++i) p.model.setStrokeSign(p.s, i, -1);
  p.model.getSystem().realize(p.s, SimTK::Stage::Velocity);
  EXPECT_NEAR(p.totalLift(), lift_down, 1e-12 * lift_down);
  EXPECT_NEAR(p.model.calcWingLoads(p.s, 0).flap_moment, -m_down, 1e-12 * std::abs(m_down));
}

TEST(Aerodynamics, ElementForceEqualsReportedLoads) {
  // The generalized aerodynamic force Simbody applies equals the reported flap moment.
  HoverProbe p;
  p.set(172.0);
  const auto& model = p.model;
  SimTK::State s = p.s;
  model.getSystem().realize(s, SimTK::Stage::Dynamics);
  // Mobility forces from all body forces: J^T F for the aero element alone, via the
  // difference of two models (with and without aerodynamics) at the same state.
  FlapModel dry = test::buildHawkmothAtEq19({}, false);
  SimTK::State sd = dry.getDefaultState();
  dry.setStateVector(sd, model.getStateVector(s));
  for (int i = 0; i < dry.getNumWings(); ++i) dry.setStrokeSign(sd, i, +1);
  model.updInput(s).override_active = true;
  dry.updInput(sd).override_active = true;
  model.getSystem().realize(s, SimTK::Stage::Acceleration);
  dry.getSystem().realize(sd, SimTK::Stage::Acceleration);
  SimTK::Vector M_dudot, dudot = s.getUDot() - sd.getUDot();
  model.getMatter().multiplyByM(s, dudot, M_dudot);
  const int u = model.getWing(0).flap_u;
  const double m = model.calcWingLoads(s, 0).flap_moment;
  EXPECT_NEAR(M_dudot[u], m, 1e-9 * std::abs(m));
}

}  // namespace
}  // namespace flapbody
