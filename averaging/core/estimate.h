#pragma once
// Results of numerical derivatives and Lie brackets: a value with an error estimate of the same
// shape beside it (docs/theory/AVERAGING.md §3.2: every derivative comes with an error
// estimate). error(i) estimates a bound of |value(i) - exact(i)|; it is designed (and tested) to
// be on the safe side: on smooth fields it exceeds the true error, on piecewise-smooth fields
// whose differences converge only like O(h) it is large and the entry is counted in
// low_order_entries.
#include <Eigen/Dense>

namespace flapbody::averaging {

/// A vector result (dimension n) with its componentwise absolute error estimate (dimension n).
struct VectorEstimate {
  Eigen::VectorXd value;
  Eigen::VectorXd error;
  /// Calls of the differentiated field itself (not counting evaluations nested inside it).
  int field_evaluations = 0;
  /// Entries whose finite differences converged slower than O(h^1.5): the Richardson
  /// extrapolation did not apply and the error estimate comes from the observed convergence.
  int low_order_entries = 0;
  /// Entries along declared quadratic coordinates whose full- and half-step central differences
  /// disagree beyond rounding: the field is not quadratic there (wrong declaration).
  int nonquadratic_entries = 0;
};

/// A matrix result (n x m) with its entrywise absolute error estimate (n x m).
struct MatrixEstimate {
  Eigen::MatrixXd value;
  Eigen::MatrixXd error;
  int field_evaluations = 0;
  int low_order_entries = 0;
  int nonquadratic_entries = 0;
};

}  // namespace flapbody::averaging
