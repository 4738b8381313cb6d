#pragma once
// First-order averaged trim and stability of a built FlapModel (paper Section IV.A,
// docs/theory/AVERAGING.md §7 and §8): the glue between the
// Simbody adapter (simbody_system.h) and the Eigen-only algorithms (first_order_averaging.h,
// trim.h, stability.h, symmetric_coordinates.h). The commands `flapbody trim` and
// `flapbody stability` are thin wrappers around these two calls.
//
//   AveragingSettings s;                 // method exact (default) or series + construction
//   s.at = {{"body_pitch", 0.1}};        // the operating point's given coordinates [SI]
//   AveragedTrim t = calcAveragedTrim(model, s);
//     t.U (per actuated joint), t.U_eq19, t.state (the averaged equilibrium x*), t.trim.residual
//   AveragedStability a = calcAveragedStability(model, s);   // trims first unless s.U is set
//     a.stability.jacobian (A, A_error), a.stability.modes, a.symmetric (two-wing models)
//
// Trim solves Lambda_1(x*; U) = 0 for U and every free velocity with the positions given
// (zero, or given in settings.at): the mean of s(t) b over a cycle is not zero where b = M^-1 B
// switches with the wing pitch, so the averaged equilibrium has small mean velocities. Where
// that leaves a residual and the model has flaps (the lift's moment about the centre of mass
// of a hinge ahead of it), the trim is solved again with the bias tau_0 and the mean flap
// angles as unknowns too, the way insects shift their stroke to put the lift over the centre
// of mass; the result says so (moment_balanced, balance_note).
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "averaging/adapter/simbody_system.h"
#include "averaging/adapter/trim_unknowns.h"
#include "averaging/core/first_order_averaging.h"
#include "averaging/core/stability.h"
#include "averaging/core/symmetric_coordinates.h"
#include "averaging/core/trim.h"
#include "plugin/flap_model.h"

namespace flapbody::averaging {

struct AveragingSettings {
  AveragingMethod method = AveragingMethod::Exact;
  /// The series construction; unset: one-sided, or smoothed when a smoothing time is given.
  /// Setting it with the exact method is an error (the exact pullback has no construction).
  std::optional<SeriesConstruction> construction;
  std::optional<double> smoothing;  ///< the smoothing time n [s]; implies the smoothed construction
  CoordinateValues at;              ///< the operating point's given coordinates (others zero)
  std::optional<double> U;          ///< evaluate at this U per wing instead of trimming
  /// The trim's unknowns besides the mean velocities, solved once (trim_unknowns.h); with U
  /// set and not among them, the trim holds U there. Unset: U against the weight, and the
  /// moment balance where a residual is left.
  std::optional<TrimUnknowns> unknowns;
  /// Told each stage of a long analysis (trim, Jacobian, term split), for progress on stderr.
  std::function<void(const std::string&)> progress;
};

/// Calls settings.progress with `stage` when one is set.
void tellProgress(const AveragingSettings& settings, const std::string& stage);

/// Validates the combination (n > 0, a construction or smoothing time only with the series
/// method, a smoothing time only with the smoothed construction) and returns the core options;
/// throws std::invalid_argument naming the offending setting.
FirstOrderOptions makeFirstOrderOptions(const FlapModel& model, const AveragingSettings& s);

/// The periodic input of the model's stroke with amplitude U per actuated joint.
PeriodicInput makeInput(const FlapModel& model, double U);
/// The same with the bias tau_0 [N m] given instead of the model's.
PeriodicInput makeInput(const FlapModel& model, double U, double bias);

/// A trim of U against the weight asked of a model without lift (no wings, or k_L = 0 at its
/// alpha_m) that has no amplitude of its own: there is nothing to solve U from. what() names
/// the model file, the reason and the two remedies in the library's terms (an evaluation at a
/// given U, or <flapbody:stroke amplitude>); a front end words its own remedy from getFile()
/// and kReason.
class NoLiftError : public std::invalid_argument {
 public:
  static constexpr const char* kReason =
      "the model has no lift (no wings, or k_L = 0 at this alpha_m), so U cannot be trimmed "
      "against the weight";
  explicit NoLiftError(const std::string& file)
      : std::invalid_argument(file + ": " + kReason +
                              ": evaluate at a given amplitude (the settings' U) or give the "
                              "model one (<flapbody:stroke amplitude>)"),
        file_(file) {}
  const std::string& getFile() const { return file_; }

 private:
  std::string file_;
};

struct AveragedTrim {
  std::vector<std::string> state_names;
  Eigen::VectorXd operating_point;  ///< positions as given, velocities zero (dimension n)
  Eigen::VectorXd state;            ///< x*: positions as given, trimmed velocities
  double U = 0;                     ///< per actuated joint [N m]
  double U_total = 0;               ///< over all actuated joints (the paper's U)
  double U_eq19 = 0;                ///< eq. 19 per actuated joint
  double relative_difference = 0;   ///< U / U_eq19 - 1
  std::vector<double> epsilon;      ///< flap excursion per switch [rad]
  TrimResult trim;                  ///< residual, iterations, history
  /// The bias tau_0 per actuated joint [N m] of this trim: the model's, or solved for when
  /// the trim balances a moment (moment_balanced).
  double bias = 0;
  /// The trim also solved for the bias and the mean flap angles: U and the mean velocities
  /// alone left a residual (the lift's moment about the centre of mass); balance_note says so.
  bool moment_balanced = false;
  std::string balance_note;
  /// What the trim solved for when the settings chose its unknowns (listTrimUnknowns); empty
  /// for the default rule.
  std::vector<std::string> unknowns;
  /// False when the point was given (settings.U), not solved for: then trim.residual is
  /// Lambda at that point and `equilibrium` says whether it happens to vanish there.
  bool solved = true;
  /// Every |Lambda_i| <= kEquilibriumTolerance * residual_scale_i + its error.
  bool equilibrium = true;
  FirstOrderOptions options;
  long system_evaluations = 0;
};

/// Relative to the residual scale (a coordinate's scale times the flapping rate): what the trim
/// itself converges to, so that an evaluated point that passes is as good as a trim.
inline constexpr double kEquilibriumTolerance = 1e-9;

/// Marks t as evaluated at a given point (not solved) with Lambda(x) = value +- error there;
/// residual_scale: dimension n, the scale of each component of Lambda.
void setEvaluatedResidual(AveragedTrim& t, const Eigen::VectorXd& value,
                          const Eigen::VectorXd& error, const Eigen::VectorXd& residual_scale);

/// The input of a trim: its U and its bias.
PeriodicInput makeInput(const FlapModel& model, const AveragedTrim& trim);

/// Throws TrimError (with the last residual) when Newton does not converge, and
/// std::invalid_argument for a model without actuated joints or bad settings.
AveragedTrim calcAveragedTrim(const FlapModel& model, const AveragingSettings& settings);

struct AveragedStability {
  AveragedTrim trim;  ///< the operating point (trimmed unless settings.U)
  bool trimmed = true;
  FirstOrderAverage average;  ///< Lambda_1 at the operating point, with its terms
  StabilityResult stability;  ///< A = D Lambda_1 and its eigen-analysis
  TermJacobians terms;        ///< series: A_d (drift) + single + A_c (double bracket);
                              ///< exact: mean drift along the flow + the rest
  bool has_symmetric = false;
  SymmetricDecomposition symmetric;  ///< the paper's 6 coordinates (two-wing models)
  std::string symmetric_note;        ///< why it is missing, if it is
  long system_evaluations = 0;
};

AveragedStability calcAveragedStability(const FlapModel& model, const AveragingSettings& settings);

}  // namespace flapbody::averaging
