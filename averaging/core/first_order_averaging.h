#pragma once
// First-order averaging after VOC of a SwitchedMechanicalSystem, one entry point for both
// methods of docs/theory/AVERAGING.md (§5.1-§5.3):
//   method exact  (exact_pullback.h): Lambda_1 = (1/T) int (D phi_s)^-1 Z_0(phi_s) dt, the model
//                  as simulated (SpeedModel::Physical by default); terms reported: the mean of
//                  Z_0 along the flow and the rest (the D phi_s^-1 part).
//   method series (branch_constructions.h, series_averaging.h): Lambda_1 = Z_0 + <s> [Y, Z_0] +
//                  <s^2/2> [Y, [Y, Z_0]] of a construction:
//                    one-sided: per branch, weighted by the time the flow spends on it;
//                    smoothed(n): the paper's atan smoothing of Z and Y.
//                  Terms reported: the Z_0 part, the single-bracket part, the double-bracket part
//                  (A = A_d + A_c of Section IV.A: Jacobians of the first and of the last).
// Every result carries an error estimate (quadrature and numerical derivatives; not the
// truncation of the series), the flap excursion epsilon_k = |b_k| max |S(t)| per switching
// velocity (S the zero-mean second primitive of the input: U |b_k| / omega^2 for the cosine
// input; not small for the hawkmoth: report it with every result), and the number of system
// evaluations (Simbody realizes) it cost.
// Wiring `flapbody stability --method exact|series --smoothing one-sided|smoothed --n N`:
//   FirstOrderOptions o;
//   o.method = parseAveragingMethod(method);               // "exact" | "series"
//   o.construction = parseSeriesConstruction(smoothing);   // "one-sided" | "smoothed"
//   o.smoothing = n_given ? n : calcDefaultSmoothing(phi_dot_ref);
//   FirstOrderAveraging averaging(sys, input, o);
//   FirstOrderAverage at = averaging.calcAverage(x);       // value, terms, errors, cost
//   MatrixEstimate a = calcJacobian(averaging.makeField(), x);          // A = D Lambda_1
//   (series: A_d = calcJacobian(averaging.makeTermField(0), x), A_c = ...(2))
#include <memory>
#include <string>
#include <vector>

#include "averaging/core/branch_constructions.h"
#include "averaging/core/estimate.h"
#include "averaging/core/exact_pullback.h"
#include "averaging/core/periodic_input.h"
#include "averaging/core/series_averaging.h"
#include "averaging/core/switched_mechanical_system.h"
#include "averaging/core/vector_field.h"

namespace flapbody::averaging {

enum class AveragingMethod { Exact, Series };
enum class SeriesConstruction { OneSided, Smoothed };

/// "exact" | "series"; std::invalid_argument otherwise.
AveragingMethod parseAveragingMethod(const std::string& name);
/// "one-sided" | "smoothed"; std::invalid_argument otherwise.
SeriesConstruction parseSeriesConstruction(const std::string& name);
std::string toString(AveragingMethod method);
std::string toString(SeriesConstruction construction);

struct FirstOrderOptions {
  AveragingMethod method = AveragingMethod::Exact;
  /// Used by the series method only.
  SeriesConstruction construction = SeriesConstruction::OneSided;
  /// n [s] of the smoothed construction (> 0; calcDefaultSmoothing gives the paper's rule).
  double smoothing = 0.0;
  /// Speed model of Z_0 in the exact method (Branch: the exact pullback of the branch model).
  SpeedModel exact_speed_model = SpeedModel::Physical;
  /// Bracket options of the series (the quadratic coordinates are set by the construction).
  SeriesOptions series;
  /// Quadrature and flow options of the exact method (the flow options also serve one-sided).
  ExactPullbackOptions exact;
  /// One-sided series: the cache of D b(q) per branch and q. It depends on the system only (not
  /// on the input), so averagings of one system at different U (a trim) may share one: set it
  /// (std::make_shared<OneSidedSeriesFields::ControlDerivativeCache>()) in the options they
  /// copy. Empty: each FirstOrderAveraging has its own.
  std::shared_ptr<OneSidedSeriesFields::ControlDerivativeCache> control_derivative_cache;
  /// b(q) and D b(q) of the flows (exact pullback and the one-sided weights), shared the same
  /// way (MechanicalPullbackSystem::makeControlCache()). Empty: each averaging has its own.
  std::shared_ptr<MechanicalPullbackSystem::ControlCache> pullback_control_cache;
};

struct FirstOrderAverage {
  AveragingMethod method = AveragingMethod::Exact;
  SeriesConstruction construction = SeriesConstruction::OneSided;
  double smoothing = 0.0;  ///< n (smoothed series only)
  VectorEstimate average;  ///< Lambda_1(x)
  // Series method: average = drift_term + single_bracket_term + double_bracket_term.
  VectorEstimate drift_term;
  VectorEstimate single_bracket_term;
  VectorEstimate double_bracket_term;
  // Exact method: average = mean_drift_along_flow + pullback_correction.
  VectorEstimate mean_drift_along_flow;
  VectorEstimate pullback_correction;
  int quadrature_pieces = 0;   ///< exact: smooth pieces of [0, T]
  int quadrature_nodes = 0;    ///< exact: instants at which F was evaluated
  int unconverged_pieces = 0;  ///< exact: pieces that hit the depth limit
  /// epsilon_k = |b_k(x)| max_t |S(t)| per switching velocity (b from calcControl).
  std::vector<double> flap_excursion;
  /// Calls of SwitchedMechanicalSystem::evaluate for this result.
  long system_evaluations = 0;
};

/// The fields of one method/construction, built once, evaluated anywhere.
class FirstOrderAveraging {
 public:
  FirstOrderAveraging(const SwitchedMechanicalSystem& sys, const PeriodicInput& input,
                      const FirstOrderOptions& options);

  /// Lambda_1(x) and its terms. x: dimension nq + nu.
  FirstOrderAverage calcAverage(const Eigen::VectorXd& x) const;
  /// x -> Lambda_1(x) with error estimates (scale sys.scale), for calcJacobian.
  VectorField makeField() const;
  /// One term as a field: series: 0 drift, 1 single bracket, 2 double bracket (each with its
  /// coefficient); exact: 0 mean drift along the flow, 1 the rest.
  VectorField makeTermField(int term) const;

  /// Calls of SwitchedMechanicalSystem::evaluate by this object so far (all fields made here).
  long getSystemEvaluations() const { return *evaluations_; }
  const FirstOrderOptions& getOptions() const { return options_; }

  /// The terms at one x, as makeField and makeTermField see them: [0] the average, then the
  /// terms in makeTermField order (exact and one-sided series; empty otherwise).
  struct PointTerms {
    std::vector<FieldValue> fields;
  };

 private:
  // Exact and one-sided: every field made here reads its value from a cache keyed on x
  // (bitwise), so Lambda_1 and its terms at one x cost one evaluation: the term Jacobians
  // visit the same points as the Jacobian of Lambda_1 (the same steps along the same columns).
  struct TermCache;
  const PointTerms& getPointTerms(const Eigen::VectorXd& x) const;
  VectorField makeCachedField(int index) const;
  std::shared_ptr<TermCache> cache_;

  FirstOrderOptions options_;
  SwitchedMechanicalSystem sys_;  // evaluate wrapped with a counter
  PeriodicInput input_;
  std::shared_ptr<long> evaluations_;
  MechanicalPullbackSystem pullback_;
  std::shared_ptr<const OneSidedSeriesFields> one_sided_;
  std::shared_ptr<const SmoothedSeriesFields> smoothed_;
};

/// One-shot forms of the above.
FirstOrderAverage calcFirstOrderAverage(const SwitchedMechanicalSystem& sys,
                                        const PeriodicInput& input, const Eigen::VectorXd& x,
                                        const FirstOrderOptions& options = {});
VectorField makeFirstOrderAverageField(const SwitchedMechanicalSystem& sys,
                                       const PeriodicInput& input,
                                       const FirstOrderOptions& options = {});

/// max_t |S(t)|, S the zero-mean primitive of s (sampled; relative accuracy ~1e-4 or better).
double calcSecondPrimitiveAmplitude(const PeriodicInput& input);

}  // namespace flapbody::averaging
