// The averaging theorem, numerically: the first-order
// averaged trajectory (exact pullback, VOC then averaging: paper Theorem 2) tracks the full
// time-periodic simulation stroboscopically, at t = nT where s(t) = 0 and the VOC variable
// equals x, and the tracking error falls like epsilon ~ 1/omega when omega grows with U
// re-trimmed (U ~ omega keeps the flap-rate amplitude, so the flap excursion
// epsilon = U b / omega^2 falls like 1/omega).
//
// The system: a hovering flapper with quadratic drag and lift,
//   phi' = u,  u' = -c |u| u + tau / I,      (flap, switching at u = 0 through |u|)
//   z'   = w,  w' = k u^2 - g - d w,         (heave: lift ~ u^2, linear heave damping)
// tau = U cos(omega t). Trim (Lambda_1 = 0) fixes U and the mean velocities.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "averaging/core/first_order_averaging.h"
#include "averaging/core/periodic_input.h"
#include "averaging/core/switched_mechanical_system.h"
#include "averaging/core/trim.h"

namespace flapbody::averaging {
namespace {

constexpr double kI = 1.0, kC = 0.02, kK = 1e-3, kG = 9.81, kD = 2.0;

// x = [z, phi, w, u].
Eigen::VectorXd rhs(const Eigen::VectorXd& x, int sigma, double tau, SpeedModel model) {
  const double u = x[3];
  const double speed = model == SpeedModel::Branch ? sigma * u : std::abs(u);
  Eigen::VectorXd f(4);
  f << x[2], u, kK * u * u - kG - kD * x[2], -kC * speed * u + tau / kI;
  return f;
}

SwitchedMechanicalSystem makeFlapper() {
  SwitchedMechanicalSystem sys;
  sys.nq = 2;
  sys.nu = 2;
  sys.names = {"z", "phi", "w", "u"};
  sys.switch_u = {1};
  sys.actuated_u = {1};
  sys.evaluate = [](const Eigen::VectorXd& x, const std::vector<int>& sigma, double tau,
                    SpeedModel model) { return rhs(x, sigma[0], tau, model); };
  sys.scale = Eigen::Vector4d(1.0, 1.0, 1.0, 100.0);
  return sys;
}

Eigen::VectorXd rk4(const std::function<Eigen::VectorXd(double, const Eigen::VectorXd&)>& f,
                    Eigen::VectorXd x, double t, double h) {
  const Eigen::VectorXd k1 = f(t, x);
  const Eigen::VectorXd k2 = f(t + h / 2, x + h / 2 * k1);
  const Eigen::VectorXd k3 = f(t + h / 2, x + h / 2 * k2);
  const Eigen::VectorXd k4 = f(t + h, x + h * k3);
  return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
}

struct Tracking {
  double omega = 0, U = 0, epsilon = 0, max_error = 0;
  double component_error[4] = {0, 0, 0, 0};
};

// Trims at omega, perturbs the heave velocity, and compares z(nT) with z_bar(nT) over 1 s.
Tracking track(double omega) {
  const SwitchedMechanicalSystem sys = makeFlapper();
  FirstOrderOptions o;
  o.method = AveragingMethod::Exact;
  TrimProblem p;
  p.function = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& P) {
    return FirstOrderAveraging(sys, PeriodicInput::makeCosine(P[0], omega), o)
        .calcAverage(x)
        .average.value;
  };
  p.position_count = 2;
  p.velocity_count = 2;
  p.operating_point = Eigen::Vector4d::Zero();
  const double U0 = kI * omega * std::sqrt(2 * kG / kK);  // lift balance without drag
  p.parameters = Eigen::VectorXd::Constant(1, U0);
  p.parameter_names = {"U"};
  p.state_scale = sys.scale;
  p.parameter_scale = Eigen::VectorXd::Constant(1, U0);
  p.residual_scale = Eigen::Vector4d(1.0, 1.0, 1.0, 1.0);
  const TrimResult trim = solveTrimOrThrow(p);
  Tracking out;
  out.omega = omega;
  out.U = trim.parameters[0];
  out.epsilon = out.U / (kI * omega * omega);

  const FirstOrderAveraging avg(sys, PeriodicInput::makeCosine(out.U, omega), o);
  Eigen::VectorXd x0 = trim.state;
  x0[2] += 0.5;  // a heave-velocity perturbation to track
  const double T = 2 * M_PI / omega;
  const int cycles = static_cast<int>(std::ceil(1.0 / T));
  // Full system: fixed RK4 steps, T/400 (the |u| kink costs order, not convergence).
  Eigen::VectorXd x = x0;
  auto full = [&](double t, const Eigen::VectorXd& y) {
    return rhs(y, y[3] >= 0 ? 1 : -1, out.U * std::cos(omega * t), SpeedModel::Physical);
  };
  // Averaged system: RK4 on Lambda_1, steps of T (it is autonomous and slow).
  Eigen::VectorXd xbar = x0;
  auto averaged = [&](double, const Eigen::VectorXd& y) {
    return Eigen::VectorXd(avg.calcAverage(y).average.value);
  };
  double t = 0;
  for (int n = 0; n < cycles; ++n) {
    for (int k = 0; k < 400; ++k, t += T / 400) x = rk4(full, x, t, T / 400);
    xbar = rk4(averaged, xbar, n * T, T);
    out.max_error = std::max(out.max_error, std::abs(x[2] - xbar[2]));
    for (int i = 0; i < 4; ++i)
      out.component_error[i] = std::max(out.component_error[i], std::abs(x[i] - xbar[i]));
  }
  return out;
}

double fitSlope(const std::vector<double>& omega, const std::vector<double>& error) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < omega.size(); ++i) {
    const double lx = std::log(omega[i]), ly = std::log(error[i]);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
  }
  const double n = omega.size();
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

TEST(AveragingTheorem, StroboscopicTrackingErrorFallsLikeOneOverOmega) {
  std::vector<double> omegas = {40.0, 80.0, 160.0, 320.0}, state_err, heave_err;
  for (double omega : omegas) {
    const Tracking r = track(omega);
    // The state error in scaled coordinates (u relative to its scale, 100 rad/s): the flap
    // angle dominates it, and it is O(epsilon), epsilon = U / (I omega^2).
    double e = 0;
    const double scale[4] = {1, 1, 1, 100};
    for (int i = 0; i < 4; ++i) e = std::max(e, r.component_error[i] / scale[i]);
    state_err.push_back(e);
    heave_err.push_back(r.component_error[2]);
    std::printf(
        "omega %g: epsilon %.3g, scaled state error %.3g (phi %.3g), heave-rate error %.3g\n",
        omega, r.epsilon, e, r.component_error[1], r.component_error[2]);
    EXPECT_LT(e, r.epsilon) << "tracking within O(epsilon), omega " << omega;
  }
  const double slope = fitSlope(omegas, state_err), heave_slope = fitSlope(omegas, heave_err);
  std::printf("slopes: state %.3f, heave rate %.3f\n", slope, heave_slope);
  // Theorem 2: x - x_bar = O(epsilon) = O(1/omega): the measured slope is -1 (four points,
  // each a max over one second; 0.15 allows their scatter).
  EXPECT_NEAR(slope, -1.0, 0.15);
  // The heave rate tracks better (its O(epsilon) term averages out here: measured -2).
  EXPECT_LT(heave_slope, -0.85);
}

}  // namespace
}  // namespace flapbody::averaging
