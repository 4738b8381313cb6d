#pragma once
// First-order averaging after the variation of constants, series method (paper Section III.C-D,
// eqs. 17-18; docs/theory/AVERAGING.md §5.1).
// For x-dot = Z(x) + Y(x) tau(t) with tau = tau_0 + tau~ (periodic_input.h), the bias joins the
// drift, Z_0 = Z + tau_0 Y, and the pullback of Z_0 along the flow of s(t) Y is
//   F(x, t) = Z_0 + s(t) [Y, Z_0] + (s(t)^2 / 2) [Y, [Y, Z_0]] + ...                 (eq. 17)
// (the series of ad_Y^k Z_0 s^k / k!). Its period average, truncated after the double bracket,
//   Lambda_1^series(x) = Z_0 + <s> [Y, Z_0] + <s^2/2> [Y, [Y, Z_0]]                  (eq. 18)
// with <s> = 0 by construction of the zero-mean primitive and, for tau = U cos(omega t),
// <s^2/2> = U^2 / (4 omega^2). The truncation is exact when ad_Y^3 Z_0 = 0, as for a
// mechanical system x = [q; u] with Y = [0; b(q)] and Z_0 quadratic in u; otherwise it drops
// <s^3/6> ad_Y^3 Z_0 + <s^4/24> ad_Y^4 Z_0 + ... . The error estimates returned here cover the
// numerical differentiation only, not that truncation.
// The split of the Jacobian A = A_d + A_c (Section IV.A): A_d = D Z_0 (calcJacobian of
// fields.biased_drift), A_c = <s^2/2> D [Y, [Y, Z_0]] (calcJacobian of fields.double_bracket).
// Worked example (tests/averaging/series_averaging.cpp): Kapitza's pendulum, theta from the
// upright position, x = [theta; v], pivot acceleration tau = U cos(w t):
//   Z = [v; (g/l) sin theta - c v],  Y = [0; sin(theta) / l],
//   [Y, [Y, Z]] = [0; -2 sin theta cos theta / l^2],
//   Lambda_1 = [v; (g/l - (U^2 / (2 w^2 l^2)) cos theta) sin theta - c v],
// so the upright position is stable when U^2 / (2 w^2 l^2) > g/l.
#include <vector>

#include "averaging/core/estimate.h"
#include "averaging/core/lie_bracket.h"
#include "averaging/core/periodic_input.h"
#include "averaging/core/time_varying_field.h"
#include "averaging/core/vector_field.h"

namespace flapbody::averaging {

struct SeriesOptions {
  LieBracketOptions bracket;
  /// Quadratic coordinates declared for [Y, Z_0] and [Y, [Y, Z_0]]. For a mechanical system
  /// with Y = [0; b(q)] and Z_0 quadratic in u, pass the velocity indices (lie_bracket.h).
  std::vector<int> bracket_quadratic_coordinates;
};

/// The fields of Lambda_1^series, built once, evaluated (and differentiated) anywhere.
struct FirstOrderSeriesFields {
  VectorField biased_drift;               ///< Z_0 = Z + tau_0 Y
  VectorField control;                    ///< Y
  VectorField single_bracket;             ///< [Y, Z_0]
  VectorField double_bracket;             ///< [Y, [Y, Z_0]], the symmetric product of Y (eq. 18)
  double mean_primitive = 0;              ///< <s>
  double mean_half_square_primitive = 0;  ///< <s^2/2>
  VectorField average;                    ///< Lambda_1^series, values with error estimates
};

/// Z_0 = Z + bias Y. drift, control: fields of one dimension n.
VectorField makeBiasedDrift(const VectorField& drift, const VectorField& control, double bias);

/// The fields of Lambda_1^series for x-dot = Z + Y tau(t). drift is Z (tau = 0, NO bias): the
/// bias is taken from input.getMean(). If you hold Z_0 already, pass an input with mean 0.
FirstOrderSeriesFields makeFirstOrderSeriesFields(const VectorField& drift,
                                                  const VectorField& control,
                                                  const PeriodicInput& input,
                                                  const SeriesOptions& options = {});

/// Every term of Lambda_1^series at one point (docs/theory/AVERAGING.md §5.4).
struct FirstOrderSeriesTerms {
  VectorEstimate biased_drift;            ///< Z_0(x)
  VectorEstimate single_bracket;          ///< [Y, Z_0](x)
  VectorEstimate double_bracket;          ///< [Y, [Y, Z_0]](x)
  double mean_primitive = 0;              ///< <s>
  double mean_half_square_primitive = 0;  ///< <s^2/2>
  /// Lambda_1^series(x) = Z_0 + <s> [Y, Z_0] + <s^2/2> [Y, [Y, Z_0]], error propagated.
  VectorEstimate average;
};

/// The terms at x (dimension n).
FirstOrderSeriesTerms calcFirstOrderSeriesTerms(const FirstOrderSeriesFields& fields,
                                                const Eigen::VectorXd& x);

/// The truncated pullback F(x, t) = Z_0 + s(t) [Y, Z_0] + (s(t)^2/2) [Y, [Y, Z_0]] (eq. 17)
/// for the input the fields were built with (pass the same input), for G = integral F of eq. 11.
TimeVaryingVectorField makeTruncatedPullbackField(const FirstOrderSeriesFields& fields,
                                                  const PeriodicInput& input);

}  // namespace flapbody::averaging
