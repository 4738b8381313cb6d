#pragma once
// Floquet multipliers of the periodic orbit beside the averaged Jacobians (docs/theory/AVERAGING.md
// §9.5: compared in multiplier space). Lives in apps/ because periodic/ must
// not depend on averaging/: this file is the one place where the two meet.
//
// Operating point. The averaged state and x coincide at the zeros of s(t), the zero-mean
// primitive of the input (averaging/core/periodic_input.h): for tau = U cos(omega t), s(0) = 0,
// so the orbit's state at t = 0 IS the stroboscopic / VOC image of the orbit. The matching
// averaged Jacobian is therefore A = D Lambda_1 at y = x*(0) (all coordinates, flap angle
// phi(0) = -U b_phi / omega^2 included) with U = U_orbit: operating point "orbit_t0". For
// reference the averaged trim (the paper's point: positions zero, or the positions the orbit's
// guess gives, such as an upright pendulum's; velocities trimmed, the averaged U) is compared
// too: operating point "averaged_trim".
// Per method (series one-sided, exact) and operating point: eigenvalues lambda_j of A, their
// multipliers exp(lambda_j T), matched to mu_i by minimum cost in multiplier space
// (periodic/core/floquet.h matchModes), and A beside A_floquet entry by entry.
// Orders: 1, 2 and 3 for every method, at the same U and operating point, A = D(Lambda_1 + .. +
// Lambda_k) (averaging/adapter/higher_order_hover.h; the exact method's higher orders are the
// exact pullback of the branch fields). The orders of one method and point are one computation
// (calcHigherOrderStabilities: one first-order trim, one set of branch fits and jets, and at
// the orbit's t = 0 state, where U is given, one third-order analysis for orders 2 and 3). Branch
// fits about the same state are made once (averaging/core/branch_jet_model.h BranchFitPool): the
// two methods at the orbit's t = 0 state share theirs; their averaged trims differ in the
// velocities, and each fits its own.
// Where a method refuses a point (std::invalid_argument from the higher-order analysis) the
// comparison carries the reason in not_available and no matrices.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "averaging/adapter/averaged_hover.h"
#include "averaging/core/branch_jet_model.h"
#include "periodic/adapter/hover_floquet.h"
#include "periodic/adapter/hover_orbit.h"

namespace flapbody::app {

struct AveragedComparison {
  int order = 1;
  std::string method;           ///< "series" or "exact"
  std::string operating_point;  ///< "orbit_t0" or "averaged_trim"
  double U = 0;                 ///< U of the averaged Jacobian
  Eigen::MatrixXd A, A_error;   ///< n x n
  Eigen::VectorXcd eigenvalues;
  Eigen::VectorXd eigenvalue_errors;
  std::vector<periodic::ModeMatch> matches;
  double max_distance = 0;    ///< max |mu - exp(lambda T)| over the matched pairs
  std::string verdict;        ///< of the averaged Jacobian
  std::string not_available;  ///< non-empty: why this comparison has no result
  /// Model evaluations this row added (the orders at one method and point share their trim,
  /// fits and jets: the first row computed counts them); the rows sum to the comparison's.
  long system_evaluations = 0;
};

/// The averaging orders compared (see the file comment).
std::vector<int> averagingOrders();

/// Comparisons for each method in `methods` ("series", "exact") and both operating points.
/// guesses: the orbit's guesses by coordinate name; those of positions are held at the averaged
/// trim. progress: one line per computation. fits: the branch fits of the higher orders, shared
/// where the fit's state is the same and kept for the caller's next call (a frequency study: the
/// averaged trim is the same state at every factor at a fixed U / omega, and the fields do not
/// depend on the frequency); null: a pool for this call alone.
std::vector<AveragedComparison> compareWithAveraging(
    const FlapModel& model, const periodic::HoverOrbit& orbit,
    const periodic::HoverFloquet& floquet, const std::vector<std::string>& methods,
    const CoordinateValues& guesses, const std::function<void(const std::string&)>& progress,
    std::shared_ptr<averaging::BranchFitPool> fits = nullptr);

nlohmann::json comparisonJson(const std::vector<AveragedComparison>& c,
                              const periodic::HoverFloquet& floquet);
/// The text tables: multipliers against exp(lambda T) per comparison, then A entries.
std::string formatComparison(const std::vector<AveragedComparison>& c,
                             const periodic::HoverFloquet& floquet,
                             const std::vector<std::string>& names);

}  // namespace flapbody::app
