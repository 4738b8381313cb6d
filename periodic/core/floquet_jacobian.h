#pragma once
// A_floquet = (1/T) log Phi with an entrywise error estimate (docs/theory/AVERAGING.md §9.4).
//
// The real logarithm of the reported (finest) monodromy matrix is the time-invariant Jacobian
// whose flow over one period is the periodic system's, the figure that the averaged Jacobians
// are compared with. Its error is taken from the step study, as Phi's own is: the logarithm of
// the next-coarser Phi differs from the reported one by the integration error's image under
// log, so
//
//   error_ij = | A(N_last)_ij - A(N_last-1)_ij |,
//
// which over-states the error of the finer one by the factor 2^p - 1 >= 1 (p the observed
// order; the study's ratio is 2). With a single step count, or when the coarser Phi has no real
// logarithm, nothing is known beyond rounding and the error is zero (`error_source` says which).
//
//   FloquetJacobian j = calcFloquetJacobian(analysis.logarithm, study, period);
//   if (j.logarithm.exists) use(j.logarithm.A, j.error);
#include <Eigen/Dense>
#include <string>

#include "periodic/core/floquet.h"
#include "periodic/core/monodromy.h"

namespace flapbody::periodic {

struct FloquetJacobian {
  RealLogarithm logarithm;  ///< of the reported Phi (A: n x n when it exists)
  Eigen::MatrixXd error;    ///< n x n entrywise estimate of |A - exact| (zero: see error_source)
  /// "step study" (two finest step counts), "single step count" or "coarser Phi has no real
  /// logarithm".
  std::string error_source;
};

/// A_floquet of the reported logarithm with its error from `study` (entries in increasing
/// step order; the last is the reported Phi). An empty study gives a zero error.
FloquetJacobian calcFloquetJacobian(const RealLogarithm& reported, const StepStudy& study,
                                    double period);

}  // namespace flapbody::periodic
