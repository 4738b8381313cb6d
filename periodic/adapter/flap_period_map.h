#pragma once
// The period map P(x0) = x(T; x0) of a FlapModel: fixed-step RK4 of the model's switched
// vector field (flap_vector_field.h) with located stroke-reversal events
// (periodic/core/switched_flow.h), started at t = 0 on the branches the flow leaves the
// surfaces to (initialBranches). Every run uses the same grid t_i = i T / steps, only the steps
// containing a reversal are split at the located crossing, so finite differences of P carry
// the saltation of the reversals and no step-size-control noise (docs/theory/AVERAGING.md §9.1).
//
//   FlapPeriodMap map(FlapVectorField(model), {.steps_per_period = 200, .threads = 2});
//   map.setAmplitude(U);
//   Eigen::VectorXd xT = map(x0);                      // one period
//   FlowResult r = map.run(x0, 3.0, true);             // three periods, sampled
//   VectorMapBatch b = map.batch();                    // points split over the threads
//
// Threads: the batch splits its list of points into `threads` contiguous chunks of (nearly)
// equal size and integrates each chunk on its own field, built from the same description on a
// separate FlapModel (Simbody systems are independent objects). Results are identical to the
// serial ones: every point runs the same deterministic scheme.
#include <Eigen/Dense>
#include <vector>

#include "periodic/adapter/flap_vector_field.h"
#include "periodic/core/switched_flow.h"
#include "periodic/core/vector_map.h"

namespace flapbody::periodic {

struct PeriodMapOptions {
  int steps_per_period = 200;           ///< RK4 steps per period (docs/theory/AVERAGING.md §9.1)
  double event_time_tolerance = 1e-13;  ///< event bracket width relative to the step
  double probe_time_fraction = 1e-6;    ///< initialBranches probe step, in periods
  int threads = 1;                      ///< fields used by batch() (>= 1)
};

class FlapPeriodMap {
 public:
  /// Throws std::invalid_argument for steps_per_period < 1 or threads < 1.
  FlapPeriodMap(const FlapVectorField& field, const PeriodMapOptions& options = {});

  FlapVectorField& getField();
  const PeriodMapOptions& getOptions() const;
  /// Changes the step count of later runs (a step study); throws for steps < 1.
  void setStepsPerPeriod(int steps);
  double getPeriod() const;
  int size() const;

  /// U per actuated joint on every field (all threads).
  void setAmplitude(double U);
  double getAmplitude() const;

  /// Integrates `periods` periods (steps_per_period each) from (t = 0, x0); branches at t = 0 by
  /// initialBranches. record: keep every sample_every-th grid state (and the event states).
  FlowResult run(const Eigen::VectorXd& x0, double periods = 1, bool record = false,
                 int sample_every = 1);
  /// Branches the flow starts on at (0, x0).
  std::vector<int> initialBranchesAt(const Eigen::VectorXd& x0);
  /// P(x0): one period.
  Eigen::VectorXd operator()(const Eigen::VectorXd& x0);
  /// P as a VectorMap on the main field (one thread).
  VectorMap map();
  /// P over a list of points, spread over options.threads fields (see the file comment).
  VectorMapBatch batch();

  long getEvaluations() const;  ///< model evaluations of all fields so far

 private:
  FlowResult runOn(int field, const Eigen::VectorXd& x0, double periods, bool record,
                   int sample_every);
  void ensureThreads();

  PeriodMapOptions options_;
  std::vector<FlapVectorField> fields_;
  std::vector<SwitchedOde> odes_;
};

}  // namespace flapbody::periodic
