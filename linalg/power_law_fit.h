#pragma once
// The observed order of a convergence: a least-squares line through (log x_i, log y_i).
// For an error that behaves like y = C x^p (x a step count, a frequency factor), the slope of
// log y against log x is p; the averaging theorem predicts p = -k for the distance between the
// order-k averaged system and the time-periodic one as omega grows at fixed U / omega
// (docs/theory/AVERAGING.md §9.5). A single slope hides a convergence that levels off, so the
// fit carries the slopes between successive points beside it: their spread shows whether the
// points follow one power law.
// Worked example: x = {2, 4, 8}, y = {1e-2, 2.5e-3, 6.25e-4} (y = 0.04 x^-2) gives slope -2,
// standard_error 0, successive {-2, -2}.
#include <vector>

namespace flapbody::linalg {

struct PowerLawFit {
  int points = 0;           ///< pairs used (x > 0, y > 0, finite)
  double slope = 0;         ///< p of y = C x^p, least squares in log-log
  double log_constant = 0;  ///< log C
  /// Standard error of the slope from the residuals (0 for two points or an exact fit).
  double standard_error = 0;
  /// log(y_{i+1} / y_i) / log(x_{i+1} / x_i) for successive used points (sorted by x).
  std::vector<double> successive;
};

/// Fits y = C x^p to the pairs with x > 0 and y > 0 (others are skipped). Throws
/// std::invalid_argument when x and y differ in length, when fewer than two pairs remain, or
/// when all used x are equal.
PowerLawFit fitPowerLaw(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace flapbody::linalg
