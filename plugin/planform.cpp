// Beta-chord wing planform, its chord moments, the span quadrature and the exact thin-plate
// mass properties (docs/theory/MODEL.md §4; docs/MORPHOLOGY.md).
#include "plugin/planform.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "plugin/model_error.h"

namespace flapbody {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string formatValue(double v) { return formatNumber(v); }

[[noreturn]] void throwInvalid(const std::string& what) { throw std::invalid_argument(what); }

// Euler Beta function B(a, b) for a, b > 0. tgamma is exact to a few ulp and thread-safe
// (std::lgamma writes the global signgam); it overflows above about 171, where the
// lgamma form takes over.
double betaFunction(double a, double b) {
  if (a + b < 150.0) return std::tgamma(a) * std::tgamma(b) / std::tgamma(a + b);
  return std::exp(std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// BetaPlanform

BetaPlanform::BetaPlanform(double length, double area, double r1_hat, double r2_hat)
    : length_(length), area_(area), r1_hat_(r1_hat), r2_hat_(r2_hat) {
  const std::string where = "BetaPlanform: ";
  if (!(std::isfinite(length) && length > 0.0))
    throwInvalid(where + "length = " + formatValue(length) + " m must be positive and finite");
  if (!(std::isfinite(area) && area > 0.0))
    throwInvalid(where + "area = " + formatValue(area) + " m^2 must be positive and finite");
  if (!(r1_hat > 0.0 && r1_hat < 1.0))
    throwInvalid(where + "r1_hat = " + formatValue(r1_hat) + " must satisfy 0 < r1_hat < 1");
  if (!(r2_hat > r1_hat))
    throwInvalid(where + "r2_hat = " + formatValue(r2_hat) +
                 " must be greater than r1_hat = " + formatValue(r1_hat));
  if (!(r2_hat < 1.0))
    throwInvalid(where + "r2_hat = " + formatValue(r2_hat) + " must be less than 1");
  // r2_hat^2 > r1_hat^2 holds here (0 < r1_hat < r2_hat); the Beta parameters share the sign of
  // the bracket, which is positive exactly when r2_hat^2 < r1_hat.
  const double bracket = r1_hat * (1.0 - r1_hat) / (r2_hat * r2_hat - r1_hat * r1_hat) - 1.0;
  lambda_ = r1_hat * bracket;
  gamma_ = (1.0 - r1_hat) * bracket;
  if (!(lambda_ > 0.0 && gamma_ > 0.0))
    throwInvalid(where + "Beta parameters lambda = " + formatValue(lambda_) + ", gamma = " +
                 formatValue(gamma_) + " are not positive: r2_hat = " + formatValue(r2_hat) +
                 " is too large for r1_hat = " + formatValue(r1_hat) + " (need r2_hat^2 < r1_hat)");
  beta_ = betaFunction(lambda_, gamma_);
}

double BetaPlanform::calcChordFromFractions(double r_hat, double one_minus_r_hat) const {
  return getMeanChord() / beta_ * std::pow(r_hat, lambda_ - 1.0) *
         std::pow(one_minus_r_hat, gamma_ - 1.0);
}

double BetaPlanform::calcChord(double r) const {
  if (!(r >= 0.0 && r <= length_)) return 0.0;
  // R - r is exact near the tip (Sterbenz), so 1 - r_hat keeps its relative accuracy there.
  return calcChordFromFractions(r / length_, (length_ - r) / length_);
}

double BetaPlanform::calcChordMoment(double k, double l) const {
  if (!(std::isfinite(k) && k >= 0.0))
    throwInvalid("BetaPlanform::calcChordMoment: k = " + formatValue(k) + " must be >= 0");
  if (!(std::isfinite(l) && l >= 0.0))
    throwInvalid("BetaPlanform::calcChordMoment: l = " + formatValue(l) + " must be >= 0");
  const double a = k + l * (lambda_ - 1.0) + 1.0;                             // root exponent + 1
  const double b = l * (gamma_ - 1.0) + 1.0;                                  // tip exponent + 1
  if (!(a > 0.0 && b > 0.0)) return std::numeric_limits<double>::infinity();  // diverges
  return 2.0 * std::pow(getMeanChord() / beta_, l) * std::pow(length_, k + 1.0) *
         betaFunction(a, b);
}

double BetaPlanform::calcMinEndpointExponent() const {
  // Integrand r^k c^l behaves as r_hat^(k + l(lambda-1)) at the root and
  // (1-r_hat)^(l(gamma-1)) at the tip; the smallest "exponent + 1" over k >= 0, l = 1..3 is
  // attained at k = 0 and l = 1 or l = 3 (it is linear in l).
  return std::min({lambda_, gamma_, 3.0 * lambda_ - 2.0, 3.0 * gamma_ - 2.0});
}

// ---------------------------------------------------------------------------------------------
// Span quadrature
//
// Why the nodes are computed here and not by Boost.Math: the aerodynamic force element
// evaluates the strip sum on every force evaluation with the same stations r_i (it caches
// c(r_i) and per-station kinematic offsets) and needs the fixed nodes and weights of one rule.
// boost::math::quadrature::tanh_sinh is an adaptive integrator that refines until its error
// estimate is met and does not expose its abscissae and weights, so the rule is built by hand.
//
// The rule: on [0, R], r = R (1 + x)/2 with x = tanh(u), u = (pi/2) sinh(t), and the trapezoidal
// rule in t with step h at t_j = (j - (N-1)/2) h, j = 0..N-1 (symmetric about t = 0 for any N).
// With E = exp(-2|u|):
//   r_hat = 1/(1 + E), 1 - r_hat = E/(1 + E)          for u >= 0,
//   r_hat = E/(1 + E), 1 - r_hat = 1/(1 + E)          for u < 0,
// so neither r_hat nor 1 - r_hat is formed by a subtraction (no cancellation near the
// endpoints, where the Beta chord is singular or vanishes), and the weight
//   w = h R (dr_hat/du)(du/dt) = h R pi cosh(t) r_hat (1 - r_hat)
// is a product of accurate factors (no overflowing cosh(u)^2).
//
// Choice of h for N nodes (t_max = n h, n = (N-1)/2). An integrand r^k c^l that behaves as
// r_hat^(a-1) at an endpoint decays in t like exp(-a (pi/2) e^|t|), so truncating at t_max
// costs about exp(-a (pi/2) e^t_max); the discretization error of the trapezoidal rule was
// measured to fall like exp(-pi^2 / (2h)) for these Beta integrands. Balancing the two gives
//   e^(n h) = pi / (a h),
// solved for h by bisection (the left side minus the right is increasing in h). a is the
// planform's smallest endpoint exponent over the powers c, c^2, c^3 the force element uses
// (calcMinEndpointExponent), floored at kMinDesignExponent. A blunt chord (small a) thus gets
// long tails and a peaked chord (large a) a fine step. t_max is capped so that the outermost
// r_hat stays far above the smallest normal double.
//
// Measured at N = 40 (tests/plugin/test_planform.cpp): for the hawkmoth (a = 3 lambda - 2 =
// 0.645, h = 0.1716) the strip sums reproduce I_k1 (k = 0..3) to about 1e-15 and I_k2, I_k3 to
// about 1e-14 relative; the tolerances (1e-10 and 1e-8) are met for the hawkmoth from N = 26 on.

namespace {
constexpr double kMinDesignExponent = 0.05;  // c^3 moments diverge as a -> 0; stay finite
constexpr double kMaxTanhSinhT = 6.0;        // r_hat >= exp(-pi sinh 6) ~ 1e-275 at the root
}  // namespace

double calcTanhSinhStep(int nodes, double endpoint_exponent) {
  if (nodes < 3)
    throwInvalid("calcTanhSinhStep: nodes = " + std::to_string(nodes) + " must be >= 3");
  const double a = std::max(endpoint_exponent, kMinDesignExponent);
  if (!std::isfinite(a))
    throwInvalid("calcTanhSinhStep: endpoint_exponent = " + formatValue(endpoint_exponent) +
                 " must be finite");
  const double n = 0.5 * (nodes - 1);
  // g(h) = n h - log(pi / (a h)) is increasing, g -> -inf as h -> 0 and g(pi/a) > 0.
  double lo = 0.0, hi = kPi / a + kMaxTanhSinhT;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    const double g = n * mid - std::log(kPi / (a * mid));
    (g > 0.0 ? hi : lo) = mid;
  }
  const double h = 0.5 * (lo + hi);
  return std::min(h, kMaxTanhSinhT / n);
}

SpanQuadrature makeSpanQuadrature(const BetaPlanform& planform, int nodes) {
  if (nodes < 3)
    throwInvalid("makeSpanQuadrature: nodes = " + std::to_string(nodes) + " must be >= 3");
  const double h = calcTanhSinhStep(nodes, planform.calcMinEndpointExponent());
  const double R = planform.getLength();
  // The largest double below R: a tip node whose 1 - r_hat is below the rounding of R is stored
  // just inside the interval (its chord comes from the exact 1 - r_hat).
  const double r_max = std::nextafter(R, 0.0);

  SpanQuadrature q;
  q.r.resize(nodes);
  q.weight.resize(nodes);
  q.chord.resize(nodes);
  for (int j = 0; j < nodes; ++j) {
    const double t = (j - 0.5 * (nodes - 1)) * h;
    const double u = 0.5 * kPi * std::sinh(t);
    const double e = std::exp(-2.0 * std::abs(u));
    const double near = e / (1.0 + e);  // distance (in r_hat) to the nearer endpoint
    const double far = 1.0 / (1.0 + e);
    const double r_hat = u >= 0.0 ? far : near;
    const double one_minus_r_hat = u >= 0.0 ? near : far;
    q.r[j] = std::min(R * r_hat, r_max);
    q.weight[j] = h * R * kPi * std::cosh(t) * r_hat * one_minus_r_hat;
    q.chord[j] = planform.calcChordFromFractions(r_hat, one_minus_r_hat);
  }
  return q;
}

// ---------------------------------------------------------------------------------------------

double calcLiftingLineLiftSlope(double aspect_ratio) {
  if (!(std::isfinite(aspect_ratio) && aspect_ratio > 0.0))
    throwInvalid("calcLiftingLineLiftSlope: aspect_ratio = " + formatValue(aspect_ratio) +
                 " must be positive");
  constexpr double a0 = 2.0 * kPi;  // 2-D lift slope of a thin airfoil
  const double x = kPi * aspect_ratio;
  return x / (1.0 + std::sqrt((x / a0) * (x / a0) + 1.0));
}

// Thin plate of areal density m' = mass / S over one wing, in W. At span station r the plate
// covers -(1-x0) c <= x <= x0 c, so per unit span
//   int dx = c,  int x dx = (x0^2 - (1-x0)^2)/2 c^2 = (2 x0 - 1)/2 c^2,
//   int x^2 dx = (x0^3 + (1-x0)^3)/3 c^3,
// and the one-wing span integrals are int r^k c^l dr = I_kl / 2. About the origin of W (z = 0):
//   Ixx = m' int r^2 c dr,  Iyy = m' (x0^3 + (1-x0)^3)/3 int c^3 dr,  Izz = Ixx + Iyy,
//   Ixy = -m' (2 x0 - 1)/2 int r c^2 dr,  Ixz = Iyz = 0,
//   com = ((2 x0 - 1)/2 int c^2 dr / S, int r c dr / S, 0) = (..., R r1_hat, 0);
// then the parallel-axis theorem moves the tensor to the centre of mass.
PlateMassProperties calcPlateMassProperties(const BetaPlanform& planform, double mass,
                                            double pitch_axis) {
  if (!(std::isfinite(mass) && mass > 0.0))
    throwInvalid("calcPlateMassProperties: mass = " + formatValue(mass) +
                 " kg must be positive and finite");
  if (!(pitch_axis >= 0.0 && pitch_axis <= 1.0))
    throwInvalid("calcPlateMassProperties: pitch_axis = " + formatValue(pitch_axis) +
                 " must lie in [0, 1]");
  const double I03 = planform.calcChordMoment(0, 3);
  if (!std::isfinite(I03))
    throwInvalid(
        "calcPlateMassProperties: the plate's chordwise inertia int c^3 dr diverges "
        "for lambda = " +
        formatValue(planform.getLambda()) + ", gamma = " + formatValue(planform.getGamma()) +
        " (both must exceed 2/3)");
  const double x0 = pitch_axis;
  const double S = planform.getArea();
  const double md = mass / S;  // m' [kg/m^2]
  // One-wing span integrals int r^k c^l dr.
  const double J11 = 0.5 * planform.calcChordMoment(1, 1);
  const double J21 = 0.5 * planform.calcChordMoment(2, 1);
  const double J02 = 0.5 * planform.calcChordMoment(0, 2);
  const double J12 = 0.5 * planform.calcChordMoment(1, 2);
  const double J03 = 0.5 * I03;
  const double first_x = 0.5 * (2.0 * x0 - 1.0);                                  // int x dx / c^2
  const double second_x = (x0 * x0 * x0 + (1 - x0) * (1 - x0) * (1 - x0)) / 3.0;  // / c^3

  PlateMassProperties p{};
  p.mass = mass;
  p.com[0] = first_x * J02 / S;
  p.com[1] = J11 / S;
  p.com[2] = 0.0;
  const double ixx_o = md * J21;
  const double iyy_o = md * second_x * J03;
  const double ixy_o = -md * first_x * J12;
  const double cx = p.com[0], cy = p.com[1];
  p.inertia_com[0] = ixx_o - mass * cy * cy;               // xx
  p.inertia_com[1] = iyy_o - mass * cx * cx;               // yy
  p.inertia_com[2] = p.inertia_com[0] + p.inertia_com[1];  // zz: lamina in the x-y plane
  p.inertia_com[3] = ixy_o + mass * cx * cy;               // xy
  p.inertia_com[4] = 0.0;                                  // xz
  p.inertia_com[5] = 0.0;                                  // yz
  return p;
}

}  // namespace flapbody
