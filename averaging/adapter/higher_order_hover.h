#pragma once
// Second- and third-order averaged trim and stability of a built FlapModel (paper Section IV.B,
// eqs. 21-24; docs/theory/AVERAGING.md §6, §7.4): the glue between the Simbody
// adapter and averaging/core/higher_order_series.h, as averaged_hover.h is for first order.
// `flapbody stability MODEL --order 2|3` is a thin wrapper around calcHigherOrderStability.
//
//   HigherOrderSettings s;  s.order = 2;  s.averaging.method = AveragingMethod::Series;
//   HigherOrderStability h = calcHigherOrderStability(model, s);
//     h.first_order_trim.U (eq. 19's balance at first order), h.trim.U (order-2 trim),
//     h.analysis.jacobian[k] (D Lambda_(k+1)), h.stability (A_2nd = D(Lambda_1 + Lambda_2)),
//     h.symmetric (the paper's 6 coordinates), h.analysis.magnus_condition
//
// Operating points (docs/theory/AVERAGING.md §6.6): `paper` = all positions 0 (and settings.at),
// the paper's choice: the averaged state at t = 0 of the orbit whose flap angle is zero at t = 0
// (mean +epsilon); `symmetric` = the flap positions at phi_bar = -epsilon_k
// (epsilon_k = U |b_phi_k| / omega^2, the flap excursion at that point and the paper point's
// trim U: a fixed point, iterated), the symmetric hover. It is not an equilibrium of the
// truncated averaged field (with the flaps frozen at -60 deg the first-order average has a
// pitching moment no U or velocity balances: the first-order trim there stalls at U / 12): U is
// solved from the balance row only, with the paper point's velocities, and the residual of the
// other rows is reported.
// Trim at order k >= 2 (the paper's second-order balance): the state stays at the first-order
// averaged equilibrium and U is solved from the balance row of Lambda_1 + .. + Lambda_k (the
// velocity row in which U acts most: the heave acceleration, lift against weight, for a hover);
// the residual of every other row is reported (Lambda_2 has position-row terms that no state
// with the given positions balances: solving for all velocities too drifts away to a flap rate
// of about 1 rad/s and U / 5 for the hawkmoth, no hover). The paper reports that the
// second-order trim equals the first (eq. 19): trim_relative_to_first_order says how closely.
// Methods at orders 2 and 3: series (one-sided or smoothed; higher_order_series.h) and exact
// (the exact pullback of the branch fields on jets; exact_higher_order.h). Both use the branch
// fields, exactly quadratic in u, which the jets need; the first-order trim of the exact method
// uses the physical speed model (the model as simulated), so its order-k balance is also
// reported against the order-1 balance of the branch fields (first_order_balance_U).
#include <optional>
#include <string>
#include <vector>

#include "averaging/adapter/averaged_hover.h"
#include "averaging/core/exact_higher_order.h"
#include "averaging/core/higher_order_series.h"

namespace flapbody::averaging {

enum class OperatingPointChoice { Paper, Symmetric };
/// "paper" | "symmetric" (the JSON's operating_point_choice).
std::string toString(OperatingPointChoice choice);

struct HigherOrderSettings {
  AveragingSettings averaging;
  int order = 2;  ///< 1, 2 or 3
  OperatingPointChoice operating_point = OperatingPointChoice::Paper;
  BranchJetModelOptions fit;
};

struct HigherOrderStability {
  int order = 2;
  OperatingPointChoice operating_point = OperatingPointChoice::Paper;
  /// The flap positions set for the symmetric operating point (-epsilon_k), by name.
  CoordinateValues operating_point_positions;
  AveragedTrim first_order_trim;  ///< the first-order trim at the same positions
  AveragedTrim trim;              ///< the order-k trim (or the given U): state, U, residual
  bool trimmed = true;
  AveragingMethod method = AveragingMethod::Series;
  /// U_k / U_1 - 1 (0 when not trimmed).
  double trim_relative_to_first_order = 0;
  /// U of the same balance row with Lambda_1 alone of this method's fields (equal to
  /// first_order_trim.U for the series; the branch-field exact pullback for the exact method),
  /// and U_k relative to it: what Lambda_2..k alone change.
  double first_order_balance_U = 0;
  double trim_relative_to_first_order_balance = 0;
  /// The state row U was solved from at order >= 2 (empty at order 1).
  std::string balance_row;
  HigherOrderAnalysis analysis;  ///< Lambda_k, D Lambda_k, terms, Magnus condition
  /// A of each cumulative order: A_by_order[k-1] = D(Lambda_1 + .. + Lambda_k).
  std::vector<MatrixEstimate> A_by_order;
  std::vector<StabilityResult> stability_by_order;
  StabilityResult stability;  ///< of A_by_order[order - 1]
  bool has_symmetric = false;
  std::vector<SymmetricDecomposition> symmetric_by_order;
  SymmetricDecomposition symmetric;  ///< of the requested order
  std::string symmetric_note;
  double fit_quadratic_deviation = 0;  ///< of the branch fields (rounding level expected)
  double fit_residual = 0;
  long system_evaluations = 0;
};

/// The symmetric operating point for the given settings: settings.at plus (FLAP, -epsilon_k) for
/// every switching wing, epsilon_k = |b_k| max |S(t)| at that point and the paper point's trim
/// U (returned in U), usable as AveragingSettings::at with AveragingSettings::U = U at any
/// order. positions receives the flap names and values. settings.at must not give a flap
/// position (the symmetric point sets them): CoordinateError of kind Fixed names it.
CoordinateValues findSymmetricOperatingPoint(const FlapModel& model,
                                             const AveragingSettings& settings, double& U,
                                             CoordinateValues* positions = nullptr);

/// Throws std::invalid_argument for bad settings (order outside 1-3, a smoothing construction
/// with the exact method, ...), CoordinateError for a flap position in settings.at at the
/// symmetric point, TrimError when a trim does not converge.
HigherOrderStability calcHigherOrderStability(const FlapModel& model,
                                              const HigherOrderSettings& settings);

/// The balance row of Lambda_1 + .. + Lambda_order (settings.order) at the first-order trim's
/// state as a function of U alone: the curve whose root the order-k trim is (trimByBalanceRow).
/// U = factor * U_1 for each factor given (U_1 the first-order trim's U). For the docs' curve
/// and for a brute-force check of the root the trim finds, or of its absence.
struct BalanceRowCurve {
  std::string row;               ///< the state row's name (the weight-bearing rate)
  double U_first_order = 0;      ///< U_1
  std::vector<double> U, value;  ///< the row at each U
};
BalanceRowCurve calcBalanceRowCurve(const FlapModel& model, const HigherOrderSettings& settings,
                                    const std::vector<double>& factors);

/// One order of calcHigherOrderStabilities: its result, or why that order alone has none (its
/// balance row has no root, say) while the others have theirs.
struct HigherOrderAtOrder {
  int order = 1;
  std::optional<HigherOrderStability> stability;
  std::string not_available;
};

/// Several orders at one operating point and method, sharing what does not depend on the order:
/// the first-order trim (or first_order_trim when given: it must come from calcAveragedTrim with
/// settings.averaging), the branch-field fits and their jets, and the first-order balance of the
/// branch fields. At a given U (settings.averaging.U, no balance) every order has the same state
/// and U, so one analysis of the highest order gives the lower ones (Lambda_k and D Lambda_k do
/// not depend on the order the series is truncated at); with a balance each order has its own U
/// and its analysis there. Each result equals calcHigherOrderStability at that order within its
/// error estimates, except system_evaluations (the shared total so far). orders: each 1-3,
/// ascending (settings.order is not used). Throws what calcHigherOrderStability throws for what
/// the orders share (the settings, the first-order trim, the fits).
std::vector<HigherOrderAtOrder> calcHigherOrderStabilities(
    const FlapModel& model, const HigherOrderSettings& settings, const std::vector<int>& orders,
    const AveragedTrim* first_order_trim = nullptr);

}  // namespace flapbody::averaging
