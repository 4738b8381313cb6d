#pragma once
// One-sided derivatives g'(0+) and g'(0-) of a vector path that is smooth on each side of t = 0
// but may have a kink or a jump at 0: the derivative of an averaged field along a switching
// velocity, where the instants at which the flow of s(t) Y crosses the switching surface move
// with x (docs/theory/AVERAGING.md §2.2: on the surface a quantity is the mean of its one-sided
// limits; the exact pullback of exact_higher_order.h jumps across phi-dot = 0, so central
// differences, which see jump / 2h, cannot be used there).
//
// How it works. The path is sampled on one side only, at t_i = d h_0 / 2^i (d = +1 or -1,
// i = 0..levels), never at t = 0 itself (its value there is a mean over both sides, not the
// limit from either). Neighbouring samples give the quotients
//   D_i = (g(t_i) - g(t_(i+1))) / (t_i - t_(i+1)) = g'(0+) + c_1 t_i + c_2 t_i^2 + ...,
// whose expansion has every power of t, so column j of the tableau removes t^j:
//   R(i, 0) = D_i,   R(i, j) = (2^j R(i, j-1) - R(i-1, j-1)) / (2^j - 1).
// Per component the entry with the smallest spread (largest distance to the two entries it is
// built from) is kept; error = safety_factor * spread + rounding floor, the floor being the
// path's value error (relative_noise |g| plus what the path reports) over the step, times 2^j
// for the extrapolation weights.
// Example: g(t) = |t| + t^2 sign(t) has g'(0+) = 1 and g'(0-) = -1; central differences give 0.
//   VectorEstimate d = calcOneSidedDerivative(path, 0.1, +1);   // d.value ~ 1
// Cost: levels + 1 path evaluations per side.
#include "averaging/core/estimate.h"
#include "averaging/core/richardson_derivative.h"

namespace flapbody::averaging {

struct OneSidedDerivativeOptions {
  /// Samples t_0 .. t_levels (>= 2): levels quotients, levels - 1 extrapolations.
  int levels = 6;
  double safety_factor = 2.0;
  /// Assumed relative rounding noise of every path value.
  double relative_noise = 1e-15;
};

/// g'(0+) (direction = +1) or g'(0-) (direction = -1) with an error estimate. initial_step h_0
/// > 0 in units of t. field_evaluations counts the path calls.
VectorEstimate calcOneSidedDerivative(const Path& path, double initial_step, int direction,
                                      const OneSidedDerivativeOptions& options = {});

}  // namespace flapbody::averaging
