#include "periodic/core/floquet_jacobian.h"

namespace flapbody::periodic {

FloquetJacobian calcFloquetJacobian(const RealLogarithm& reported, const StepStudy& study,
                                    double period) {
  FloquetJacobian j;
  j.logarithm = reported;
  if (!reported.exists) return j;
  j.error = Eigen::MatrixXd::Zero(reported.A.rows(), reported.A.cols());
  if (study.entries.size() < 2) {
    j.error_source = "single step count";
    return j;
  }
  const RealLogarithm coarse =
      realLogarithm(study.entries[study.entries.size() - 2].monodromy.phi, period);
  if (!coarse.exists) {
    j.error_source = "coarser Phi has no real logarithm";
    return j;
  }
  j.error = (reported.A - coarse.A).cwiseAbs();
  j.error_source = "step study";
  return j;
}

}  // namespace flapbody::periodic
