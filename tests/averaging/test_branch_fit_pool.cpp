// Branch fits shared through a BranchFitPool (branch_jet_model.h): a set that asks for a branch
// already fitted about the same centre takes it from the pool without evaluating the system, and
// its jets are those of a private fit, bit for bit, and of the closed-form field; other positions,
// other velocities, other fit options or another branch fit again.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "averaging/core/branch_jet_model.h"

namespace fa = flapbody::averaging;

namespace {

// The q-fit (degree 8 on a box of +-0.3) against the closed form.
constexpr double kFitTolerance = 1e-8;

// One flapping wing on a body with heave: x = [z, phi, w, u], the switch on u, each branch
// field exactly quadratic in u, Y = [0; 0; 0.1 sigma cos z; 1 + 0.1 sin phi]:
//   w' = -2 + 0.3 u^2 - 0.5 w + 0.2 w u cos z,   u' = -0.8 sigma u^2 - 0.7 sin phi + 0.1 sigma.
fa::SwitchedMechanicalSystem makeOneWing(long* evaluations) {
  fa::SwitchedMechanicalSystem sys;
  sys.nq = 2;
  sys.nu = 2;
  sys.names = {"z", "phi", "w", "phi_dot"};
  sys.switch_u = {1};
  sys.actuated_u = {1};
  sys.evaluate = [evaluations](const Eigen::VectorXd& x, const std::vector<int>& sigma, double tau,
                               fa::SpeedModel) {
    ++*evaluations;
    const double s = sigma[0], z = x(0), p = x(1), w = x(2), u = x(3);
    Eigen::VectorXd f(4);
    f << w, u, -2.0 + 0.3 * u * u - 0.5 * w + 0.2 * w * u * std::cos(z),
        -0.8 * s * u * u - 0.7 * std::sin(p) + 0.1 * s;
    f[2] += tau * 0.1 * s * std::cos(z);
    f[3] += tau * (1 + 0.1 * std::sin(p));
    return f;
  };
  sys.scale = Eigen::VectorXd::Ones(4);
  return sys;
}

Eigen::VectorXd state(double z, double phi, double w, double u) {
  Eigen::VectorXd x(4);
  x << z, phi, w, u;
  return x;
}

bool sameCoefficients(const fa::JetField& a, const fa::JetField& b) {
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].getCoefficients() != b[i].getCoefficients()) return false;
  return true;
}

}  // namespace

TEST(BranchFitPool, TheSameCentreSharesTheFit) {
  long evaluations = 0;
  const fa::SwitchedMechanicalSystem sys = makeOneWing(&evaluations);
  fa::BranchJetModelOptions shared;
  shared.pool = std::make_shared<fa::BranchFitPool>();
  const Eigen::VectorXd x1 = state(0.1, -0.2, 0.3, 0.5), x2 = x1;
  fa::BranchJetModelSet first(sys, x1, shared), second(sys, x2, shared);
  first.get({1});
  const long after_first = evaluations;
  EXPECT_GT(first.getEvaluations(), 0);
  EXPECT_EQ(first.getEvaluations(), after_first);
  const fa::BranchJetModel& pooled = second.get({1});
  EXPECT_EQ(evaluations, after_first);  // taken from the pool: no system evaluation
  EXPECT_EQ(second.getEvaluations(), 0);
  EXPECT_EQ(shared.pool->size(), 1u);

  // The jets of a private fit, and the closed form.
  fa::BranchJetModelSet alone(sys, x2, fa::BranchJetModelOptions{});
  const fa::BranchJetModel& own = alone.get({1});
  EXPECT_GT(alone.getEvaluations(), 0);
  const fa::JetSpace space(4, 3);
  const Eigen::VectorXd x = state(0.1, -0.2, -0.4, 0.7);
  for (bool check : {false, true}) {
    EXPECT_TRUE(
        sameCoefficients(own.makeDriftJet(space, x, check), pooled.makeDriftJet(space, x, check)));
    EXPECT_TRUE(sameCoefficients(own.makeControlJet(space, x, check),
                                 pooled.makeControlJet(space, x, check)));
  }
  const Eigen::VectorXd f = sys.evaluate(x, {1}, 0.0, fa::SpeedModel::Branch);
  const fa::JetField z = pooled.makeDriftJet(space, x, false);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(z[i].getValue(), f[i], kFitTolerance) << i;
}

TEST(BranchFitPool, OtherPositionsVelocitiesOptionsOrBranchesFitAgain) {
  long evaluations = 0;
  const fa::SwitchedMechanicalSystem sys = makeOneWing(&evaluations);
  fa::BranchJetModelOptions options;
  options.pool = std::make_shared<fa::BranchFitPool>();
  fa::BranchJetModelSet a(sys, state(0.1, -0.2, 0, 0), options);
  a.get({1});
  fa::BranchJetModelSet moved(sys, state(0.1, -0.25, 0, 0), options);
  moved.get({1});
  EXPECT_GT(moved.getEvaluations(), 0);
  fa::BranchJetModelSet other_velocities(sys, state(0.1, -0.2, 0.2, -0.1), options);
  other_velocities.get({1});
  EXPECT_GT(other_velocities.getEvaluations(), 0);
  fa::BranchJetModelOptions lower = options;
  lower.fit_degree = 7;
  fa::BranchJetModelSet other_degree(sys, state(0.1, -0.2, 0, 0), lower);
  other_degree.get({1});
  EXPECT_GT(other_degree.getEvaluations(), 0);
  fa::BranchJetModelSet other_branch(sys, state(0.1, -0.2, 0, 0), options);
  other_branch.get({-1});
  EXPECT_GT(other_branch.getEvaluations(), 0);
  EXPECT_EQ(options.pool->size(), 5u);
  // Each of them again: every one from the pool.
  const long before = evaluations;
  fa::BranchJetModelSet again(sys, state(0.1, -0.25, 0, 0), options);
  again.get({1});
  fa::BranchJetModelSet again_lower(sys, state(0.1, -0.2, 0, 0), lower);
  again_lower.get({1});
  EXPECT_EQ(evaluations, before);
}
