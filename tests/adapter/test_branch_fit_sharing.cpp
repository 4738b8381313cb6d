// Branch fits shared between stroke frequencies (averaging/core/branch_jet_model.h BranchFitPool,
// as `flapbody convergence` shares them between its factors): the hawkmoth's branch fields Z and
// Y do not depend on the stroke frequency (only the input does), so the exact second-order
// analysis at the paper point at twice the frequency, with the fits of the first frequency from
// the pool (the paper point's trimmed velocities are the same at a fixed U / omega), makes no fit
// evaluation and gives the trim U and A_2nd of a private fit.
#include <gtest/gtest.h>

#include <memory>

#include "averaging/adapter/higher_order_hover.h"
#include "averaging/adapter/simbody_system.h"
#include "plugin/flap_model.h"
#include "plugin/model_description.h"

namespace {

using namespace flapbody;
using namespace flapbody::averaging;

const std::string kHawkmoth = std::string(FLAPBODY_SOURCE_DIR) + "/urdf/hawkmoth.urdf";
// The same Simbody computation at two frequencies: equal to rounding, relative.
constexpr double kSameFieldTolerance = 1e-13;
// The order-2 balance from two fits equal to rounding, relative.
constexpr double kSameBalanceTolerance = 1e-9;

// The hawkmoth with its stroke frequency and its given amplitudes times k (U / omega fixed).
FlapModel hawkmothAtFactor(double k) {
  ModelDescription d = readModelFile(kHawkmoth);
  d.stroke->frequency *= k;
  if (d.stroke->amplitude) *d.stroke->amplitude *= k;
  for (double& a : d.stroke->harmonics_cos) a *= k;
  for (double& b : d.stroke->harmonics_sin) b *= k;
  return FlapModel::build(d);
}

HigherOrderSettings exactOrder2(std::shared_ptr<BranchFitPool> pool) {
  HigherOrderSettings s;
  s.averaging.method = AveragingMethod::Exact;
  s.fit.pool = std::move(pool);
  return s;
}

HigherOrderStability order2(const FlapModel& model, const HigherOrderSettings& s) {
  const std::vector<HigherOrderAtOrder> r = calcHigherOrderStabilities(model, s, {2});
  EXPECT_TRUE(r.at(0).stability) << r.at(0).not_available;
  return *r.at(0).stability;
}

}  // namespace

TEST(BranchFitSharing, BranchFieldsDoNotDependOnTheStrokeFrequency) {
  const FlapModel m1 = hawkmothAtFactor(1), m4 = hawkmothAtFactor(4);
  const SwitchedMechanicalSystem s1 = makeSwitchedSystem(m1), s4 = makeSwitchedSystem(m4);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(s1.size());
  for (int i = 0; i < x.size(); ++i) x[i] = 0.05 * (i + 1) * s1.scale[i];
  for (const std::vector<int>& sigma : {std::vector<int>{1, 1}, std::vector<int>{1, -1}})
    for (double tau : {0.0, 1.0}) {
      const Eigen::VectorXd f1 = s1.evaluate(x, sigma, tau, SpeedModel::Branch);
      const Eigen::VectorXd f4 = s4.evaluate(x, sigma, tau, SpeedModel::Branch);
      EXPECT_LE((f1 - f4).cwiseAbs().maxCoeff(), kSameFieldTolerance * f1.cwiseAbs().maxCoeff())
          << "tau " << tau;
    }
}

TEST(BranchFitSharing, SharedFitGivesThePrivateFitsAnalysis) {
  const FlapModel m1 = hawkmothAtFactor(1), m2 = hawkmothAtFactor(2);
  const auto pool = std::make_shared<BranchFitPool>();
  const HigherOrderStability first = order2(m1, exactOrder2(pool));
  EXPECT_GT(first.system_evaluations, first.first_order_trim.system_evaluations);
  const HigherOrderStability shared = order2(m2, exactOrder2(pool));
  const HigherOrderStability own = order2(m2, exactOrder2(nullptr));
  // The fits came from the pool: only the first-order trim evaluated the model.
  EXPECT_EQ(shared.system_evaluations, shared.first_order_trim.system_evaluations);
  EXPECT_GT(own.system_evaluations, own.first_order_trim.system_evaluations);
  // The trim and A_2nd of the private fit (the same fit: bit for bit; at most within A's error
  // estimates).
  EXPECT_NEAR(shared.trim.U, own.trim.U, kSameBalanceTolerance * own.trim.U);
  const Eigen::MatrixXd& A = own.A_by_order[1].value;
  const Eigen::MatrixXd& E = own.A_by_order[1].error;
  const Eigen::MatrixXd d = (shared.A_by_order[1].value - A).cwiseAbs();
  for (int i = 0; i < A.rows(); ++i)
    for (int j = 0; j < A.cols(); ++j) EXPECT_LE(d(i, j), E(i, j)) << i << ", " << j;
  // The pool carries fits, not trims: U scales with omega (twice the first one's, to the
  // order-2 correction).
  EXPECT_NEAR(shared.trim.U / first.trim.U, 2.0, 0.1);
}
