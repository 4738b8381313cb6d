#pragma once
// Wing planform of Ellington's method of moments (Hassan & Taha, Part II, Appendix A;
// docs/theory/MODEL.md §4).
//
// One wing of length R and area S has the Beta-shaped chord
//   c(r) = (c_bar / beta) r_hat^(lambda-1) (1 - r_hat)^(gamma-1),  r_hat = r / R,
// with lambda, gamma from the nondimensional moments r1_hat, r2_hat and c_bar = S / R.
// The chord moments of BOTH wings, I_kl = 2 int_0^R r^k c(r)^l dr, have the closed form
//   I_kl = 2 (c_bar/beta)^l R^(k+1) B(k + l(lambda-1) + 1, l(gamma-1) + 1),
// which is what mass properties and reported figures use. The aerodynamic force element
// integrates over the span with the fixed-node quadrature of SpanQuadrature, whose strip sum
// must reproduce I_k1 to 1e-10 and I_k2, I_k3 to 1e-8 relative.
#include <string>
#include <vector>

namespace flapbody {

/// Beta-chord planform of one wing. Immutable after construction.
class BetaPlanform {
public:
  /// Throws std::invalid_argument naming the offending parameter and its value when
  /// length <= 0, area <= 0, not 0 < r1_hat < r2_hat < 1, r2_hat^2 <= r1_hat^2, or the
  /// Beta parameters lambda, gamma are not positive (r2_hat too large for r1_hat).
  BetaPlanform(double length, double area, double r1_hat, double r2_hat);

  double getLength() const { return length_; }          ///< R [m]
  double getArea() const { return area_; }              ///< S of one wing [m^2]
  double getMeanChord() const { return area_ / length_; } ///< c_bar = S/R [m]
  double getR1Hat() const { return r1_hat_; }
  double getR2Hat() const { return r2_hat_; }
  double getLambda() const { return lambda_; }
  double getGamma() const { return gamma_; }
  double getBeta() const { return beta_; }              ///< B(lambda, gamma)
  double getAspectRatio() const { return length_ * length_ / area_; } ///< AR = R^2/S

  /// c(r) [m] for 0 <= r <= R (0 outside; +inf at r = 0 when lambda < 1).
  double calcChord(double r) const;
  /// I_kl of BOTH wings in closed form [m^(k+l+1)]; k >= 0, l >= 0 (real k allowed).
  double calcChordMoment(double k, double l) const;
  /// c [m] from r_hat and 1 - r_hat given separately (both in [0, 1]), so that callers that
  /// know 1 - r_hat accurately near the tip (the span quadrature) do not lose it to rounding.
  double calcChordFromFractions(double r_hat, double one_minus_r_hat) const;
  /// Smallest endpoint exponent a (integrand ~ s^(a-1), s = distance to the endpoint) of
  /// r^k c^l over k >= 0 and l = 1, 2, 3: min(lambda, gamma, 3 lambda - 2, 3 gamma - 2).
  /// The c^3 moments diverge when it is <= 0.
  double calcMinEndpointExponent() const;

private:
  double length_, area_, r1_hat_, r2_hat_, lambda_, gamma_, beta_;
};

/// Fixed nodes r_i in (0, R) and weights w_i [m] such that sum_i w_i f(r_i) approximates
/// int_0^R f(r) dr for integrands with algebraic endpoint singularities (tanh-sinh rule on
/// [0, R]; nodes never touch the endpoints). Built once per wing, used in every force evaluation.
struct SpanQuadrature {
  std::vector<double> r;       ///< span stations [m], increasing
  std::vector<double> weight;  ///< weights [m]
  std::vector<double> chord;   ///< c(r_i) [m], cached
};

/// Tanh-sinh span quadrature with `nodes` nodes (nodes >= 3); the step is chosen for that
/// node count (and the planform's endpoint exponents, calcTanhSinhStep) so that I_k1 is
/// reproduced to 1e-10 and I_k2, I_k3 to 1e-8 relative for planforms like the hawkmoth's
/// (lambda about 0.88) at the default 40 nodes. Throws std::invalid_argument for nodes < 3.
/// A tip node whose R r_hat rounds to R is stored as the largest double below R; its cached
/// chord comes from the exact 1 - r_hat.
SpanQuadrature makeSpanQuadrature(const BetaPlanform& planform, int nodes);

/// Step h of the tanh-sinh rule with `nodes` nodes for integrands whose smallest endpoint
/// exponent is `endpoint_exponent` (see planform.cpp for the derivation; makeSpanQuadrature
/// passes BetaPlanform::calcMinEndpointExponent()). Throws std::invalid_argument for nodes < 3.
double calcTanhSinhStep(int nodes, double endpoint_exponent);

/// Lift slope of the extended lifting line: C_La = pi AR / (1 + sqrt((pi AR / a0)^2 + 1)),
/// a0 = 2 pi (docs/theory/MODEL.md §5.4). Hawkmoth AR = 2.842 gives 3.2614 /rad.
double calcLiftingLineLiftSlope(double aspect_ratio);

/// Thin flat plate of uniform areal density over the planform, in the wing frame W
/// (origin on the pitch axis at the root, y_W span, x_W toward the leading edge, plate in
/// the x_W-y_W plane; leading edge at x = x0 c(r), trailing edge at x = -(1-x0) c(r)).
struct PlateMassProperties {
  double mass;             ///< [kg]
  double com[3];           ///< centre of mass in W [m]
  double inertia_com[6];   ///< about the centre of mass in W axes: xx, yy, zz, xy, xz, yz [kg m^2]
                           ///< (products of inertia with the tensor sign: I_xy = -int x y dm)
};

/// Exact thin-plate mass properties from the closed-form chord moments.
/// Throws std::invalid_argument for mass <= 0 or pitch_axis outside [0, 1].
PlateMassProperties calcPlateMassProperties(const BetaPlanform& planform, double mass,
                                            double pitch_axis);

}  // namespace flapbody
