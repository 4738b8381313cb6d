#pragma once
// The derivative g'(0) of a vector-valued path t -> g(t) in R^n by central differences and
// Richardson extrapolation in a Ridders tableau, with an error estimate for every entry.
// This is the engine behind every numerical derivative of a field (docs/theory/AVERAGING.md
// §3.2: central differences, Richardson extrapolation, error estimate beside each result);
// numerical_derivative.h applies it to g(t) = V(x + t v).
//
// How it works. Row i uses the step h_i = h_0 / c^i (c = step_ratio) and the central difference
//   A(i, 0) = (g(h_i) - g(-h_i)) / (2 h_i) = g'(0) + a_1 h_i^2 + a_2 h_i^4 + ...   (smooth g)
// Column j removes the h^(2j) term: A(i, j) = (c^(2j) A(i, j-1) - A(i-1, j-1)) / (c^(2j) - 1).
// Each entry's spread is its largest distance to its neighbours: the two lower-order entries it
// is built from (Ridders' estimate) and the same-order entries one row up and one row down (two
// neighbours can agree by chance, four rarely do). Per component the entry with the smallest
// max(spread, rounding floor) is kept and reported with
//   error = max(safety_factor * spread, rounding floor),
// the floor being the field's own value noise (relative_noise * |g| plus any error the path
// reports) divided by the step and amplified by the extrapolation weights. Rows stop when every
// component has met its tolerance, or its diagonal error grows (Ridders' stop) AND rounding can
// explain the growth (within noise_margin of the floor), or the best entry so far is limited by
// its rounding floor (stop_at_floor); a kink inside the coarse steps also makes the diagonal
// grow, and there smaller steps do help. With RichardsonExpansion::AllPowers rows also stop when
// the best entry has stagnated (stagnation_rows).
//
// Piecewise-smooth paths. Across a switching surface (hover at phi-dot = 0) the expansion has
// odd powers: A(i, 0) = g'(0) + b h_i + ... Every column then converges only like O(h), and the
// spread underestimates the error by a factor of about 1 / (c - 1). So the order is tested: in
// the column the kept entry was extrapolated from (m = its column - 1, at most rows - 4), the
// differences d_r = A(r, m) - A(r-1, m) should fall like c^-(2m+2) per row; when either of the
// last two ratios |d_r| / |d_(r-1)| clear of rounding exceeds c^(-low_order_threshold) (O(h):
// c^-1), the entry counts as low order and its error is raised to safety_factor times the
// geometric tail bound |d_K| rho / (1 - rho) + |kept - A(K, m)| (rho the larger ratio, capped at
// max_tail_ratio). At a kink lying exactly at t = 0 central differences return the mean of the
// two one-sided derivatives (+ O(h)), the convention of docs/theory/AVERAGING.md §2.2 for
// quantities on the switching surface. A kink closer to 0 than the finest step
// h_min = h_0 / c^(max_levels - 1) cannot be told apart from one at 0: the result is that mean,
// flagged low order. include_one_sided_gap widens the estimate by |D+ - D-| for that case
// (also for C^1 kinks, jumps of g'', near the finest step, which the order test can miss).
// A path known to be smooth on each side of t = 0 but not across it (x on a switching surface,
// the direction crossing it): RichardsonExpansion::AllPowers. With g(t) = g0 + a_1+ t + a_2+ t^2
// + ... for t > 0 and a_k- for t < 0, the central difference is
//   A(i, 0) = (a_1+ + a_1-)/2 + (a_2+ - a_2-)/2 h_i + (a_3+ + a_3-)/2 h_i^2 + ...
// a series in every power of h whose limit is the mean of the one-sided derivatives (the
// convention on the switching surface). Column j then removes the h^j term, f = c^j instead of
// c^(2j); the order test expects column m to fall like c^-(m+1) and flags an entry below order
// m + 0.5 (capped at low_order_threshold). The even tableau on such a path converges only like
// O(h) and runs every row (the hawkmoth's flap-rate columns of A: 10 rows, estimates 1e-2).
// Worked example: g(t) = t + t |t| (a kink of g'): central differences 1 + h_i, O(h); all powers:
// column 1 is exact (1 to rounding from the second row on).
// Limits: the rounding floor assumes values accurate to relative_noise; a badly conditioned
// field (large cancelling terms, large arguments of periodic functions) needs a larger value.
// Cost: 2 path evaluations per row, at most 2 * max_levels (+1 with include_one_sided_gap).
#include <functional>

#include "averaging/core/estimate.h"
#include "averaging/core/vector_field.h"

namespace flapbody::averaging {

/// The expansion of the central difference in the step h (see the file comment).
///  Even:      g smooth at 0: h^2, h^4, ... (the classical tableau).
///  AllPowers: g smooth on each side of 0 only: h, h^2, h^3, ...; the limit is the mean of the
///             one-sided derivatives.
enum class RichardsonExpansion { Even, AllPowers };

struct RichardsonOptions {
  /// Powers of h the tableau removes.
  RichardsonExpansion expansion = RichardsonExpansion::Even;
  /// c > 1: h_(i+1) = h_i / c. Ridders' classic value 1.4.
  double step_ratio = 1.4;
  /// Rows of the tableau (>= 2). Each costs two path evaluations.
  int max_levels = 10;
  /// Rows always computed before stopping (>= 2; >= 4 lets the low-order test see two ratios).
  int min_levels = 4;
  /// A component is done when error <= absolute_tolerance + relative_tolerance * |value|.
  double relative_tolerance = 1e-12;
  double absolute_tolerance = 0.0;
  /// Ridders' SAFE: stop when the highest-order error exceeds this times the best so far.
  double divergence_factor = 2.0;
  /// A component is also done when the best entry so far is limited by its rounding floor
  /// (spread <= floor): later rows only raise the floor (it grows like 1 / h). This is what
  /// stops the tableau for entries that are zero (a coordinate the field does not depend on)
  /// or at rounding level, where a relative tolerance can never be met.
  bool stop_at_floor = true;
  /// Multiplies the tableau's error estimate in the reported error.
  double safety_factor = 2.0;
  /// Assumed relative rounding noise of every path value (a few machine epsilons).
  double relative_noise = 1e-15;
  /// Observed convergence order below which an entry counts as low order.
  double low_order_threshold = 1.5;
  /// A column-0 difference is used for the order test only when it exceeds this many times the
  /// rounding floor.
  double noise_margin = 10.0;
  /// Cap of the observed ratio rho in the tail bound rho / (1 - rho) (0.9: factor 9).
  double max_tail_ratio = 0.9;
  /// AllPowers only: a component is also done when its best max(spread, floor) has not fallen
  /// below stagnation_factor times its value stagnation_rows rows earlier. The path is smooth on
  /// each side of 0, so no kink can hide inside the coarse steps (which is why the even tableau
  /// has no such stop): a best entry that stopped improving is at its rounding limit, and later
  /// rows only raise the floor. 0 rows: off.
  int stagnation_rows = 2;
  double stagnation_factor = 0.5;
  /// > 0: a component whose path values g(+-h_i) of the first constant_stop_levels rows are all
  /// bitwise equal is done after those rows, with derivative exactly 0 (the field does not
  /// depend on the direction there, e.g. a cyclic coordinate: detected from the field's values
  /// at 2 * constant_stop_levels points over that many step sizes, not declared). 0: off (such a
  /// component then stops at the floor after min_levels rows).
  int constant_stop_levels = 0;
  /// false (default): the target at a kink is the mean of the one-sided derivatives (the
  /// convention on the switching surface). true: one more path evaluation, g(0), gives the
  /// one-sided gap |g(h) - 2 g(0) + g(-h)| / h of every row; where it does not fall like h over
  /// the last three rows (a kink inside the stencil), or the entry is low order, the gap at the
  /// finest step is added to the error. The estimate then also covers a point lying off a kink
  /// by less than the finest step, where the derivative at the point is a one-sided one.
  bool include_one_sided_gap = false;
};

/// t -> g(t) (dimension n, the same for every t) with its value error bound (dimension n).
using Path = std::function<FieldValue(double t)>;

/// g'(0) with an error estimate. initial_step: h_0 > 0 in units of t. step_noise: uncertainty of
/// the step itself in units of t (rounding of x + t v; 0 for an exact parameterization); it
/// adds |A(i, 0)| * step_noise / h_i to the rounding floor.
VectorEstimate calcRichardsonDerivative(const Path& path, double initial_step, double step_noise,
                                        const RichardsonOptions& options = {});

}  // namespace flapbody::averaging
