// Higher-order averaging by the exact pullback (exact_higher_order.h): the pullback jets against
// the first-order exact pullback's integrand and its finite differences (value, Jacobian and
// Hessian, across crossings of the switching surface), Lambda_1 against the exact pullback
// quadrature, Lambda_2 against eq. 11's integral form with numerical brackets, the series and
// the exact pullback at orders 1-3 on a smooth field quadratic in u with Y independent of u
// (values and Jacobians), mirror symmetry of a two-wing system at hover, the jet columns of A
// against differences of the values, and the one-sided differences on closed forms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "averaging/core/exact_higher_order.h"
#include "averaging/core/exact_pullback.h"
#include "averaging/core/higher_order_averaging.h"
#include "averaging/core/higher_order_series.h"
#include "averaging/core/numerical_derivative.h"
#include "averaging/core/one_sided_derivative.h"
#include "averaging/core/richardson_derivative.h"

namespace fa = flapbody::averaging;

namespace {

// The branch fields are fitted in q by polynomials (branch_jet_model.h): agreement of values
// computed from the fit with values from the fields themselves is limited by the fit.
constexpr double kFitTolerance = 1e-8;
// Numerical brackets of eq. 11's integral form (Richardson at every level), relative.
constexpr double kNumericalBracketTolerance = 1e-6;
// Two evaluations of the same quantity from the same fits (series against exact on a field the
// truncated series represents exactly), relative to the largest entry.
constexpr double kSameFitTolerance = 1e-9;
constexpr double kSymmetryTolerance = 1e-9;

// Two wings on a body with heave: x = [z, phi_L, phi_R, w, u_L, u_R], switches on u_L, u_R,
// each branch field exactly quadratic in u, Y = [0; b(q, sigma)] switching with both branches:
//   b = [0.1 (sigma_L + sigma_R) cos z; 1 + 0.05 sigma_R cos z + 0.1 sin phi_L;
//        1 + 0.05 sigma_L cos z + 0.1 sin phi_R],
//   w' = -2 + 0.3 (u_L^2 + u_R^2) - 0.5 w + 0.2 w^2 cos z,
//   u_k' = -0.8 sigma_k u_k^2 - 0.2 sigma_k w - 0.7 sin phi_k + 0.1 sigma_k cos phi_k + tau b_k.
// Mirror symmetric under L <-> R.
fa::SwitchedMechanicalSystem makeTwoWings() {
  fa::SwitchedMechanicalSystem sys;
  sys.nq = 3;
  sys.nu = 3;
  sys.names = {"z", "phi_L", "phi_R", "w", "phi_L_dot", "phi_R_dot"};
  sys.switch_u = {1, 2};
  sys.actuated_u = {1, 2};
  sys.evaluate = [](const Eigen::VectorXd& x, const std::vector<int>& sigma, double tau,
                    fa::SpeedModel) {
    const double sl = sigma[0], sr = sigma[1];
    const double z = x(0), pl = x(1), pr = x(2), w = x(3), ul = x(4), ur = x(5);
    const double cz = std::cos(z);
    const Eigen::Vector3d b(0.1 * (sl + sr) * cz, 1 + 0.05 * sr * cz + 0.1 * std::sin(pl),
                            1 + 0.05 * sl * cz + 0.1 * std::sin(pr));
    Eigen::VectorXd f(6);
    f << w, ul, ur, -2.0 + 0.3 * (ul * ul + ur * ur) - 0.5 * w + 0.2 * w * w * cz,
        -0.8 * sl * ul * ul - 0.2 * sl * w - 0.7 * std::sin(pl) + 0.1 * sl * std::cos(pl),
        -0.8 * sr * ur * ur - 0.2 * sr * w - 0.7 * std::sin(pr) + 0.1 * sr * std::cos(pr);
    f.tail(3) += tau * b;
    return f;
  };
  sys.scale = Eigen::VectorXd::Ones(6);
  return sys;
}

// The mechanical pullback system of the branch fields (no fit).
fa::MechanicalPullbackSystem makeBranchPullback(const fa::SwitchedMechanicalSystem& sys,
                                                double bias) {
  return fa::makePullbackSystem(sys, fa::SpeedModel::Branch, bias);
}

Eigen::MatrixXd mirrorMatrix() {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(6, 6);
  m(0, 0) = m(3, 3) = 1;
  m(1, 2) = m(2, 1) = m(4, 5) = m(5, 4) = 1;
  return m;
}

double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(a.cwiseAbs().maxCoeff(), 1e-300);
}

}  // namespace

TEST(OneSidedDerivative, KinksAndJumpsOnClosedForms) {
  // g(t) = [|t| + t^2 sign t + sin t, (t > 0) + exp(t), t^3]: g'(0+) = [2, 1, 0],
  // g'(0-) = [0, 1, 0]; the second component jumps at 0.
  const fa::Path path = [](double t) {
    Eigen::Vector3d v(std::abs(t) + t * t * (t > 0 ? 1 : -1) + std::sin(t),
                      (t > 0 ? 1.0 : 0.0) + std::exp(t), t * t * t);
    return fa::FieldValue{v, Eigen::Vector3d::Zero()};
  };
  const fa::VectorEstimate plus = fa::calcOneSidedDerivative(path, 0.1, 1);
  const fa::VectorEstimate minus = fa::calcOneSidedDerivative(path, 0.1, -1);
  const Eigen::Vector3d dp(2, 1, 0), dm(0, 1, 0);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(plus.value[k], dp[k], 1e-9) << k;
    EXPECT_NEAR(minus.value[k], dm[k], 1e-9) << k;
    EXPECT_LE(std::abs(plus.value[k] - dp[k]), plus.error[k] + 1e-15) << k;
    EXPECT_LE(std::abs(minus.value[k] - dm[k]), minus.error[k] + 1e-15) << k;
  }
  EXPECT_THROW(fa::calcOneSidedDerivative(path, 0.1, 0), std::invalid_argument);
  EXPECT_THROW(fa::calcOneSidedDerivative(path, -0.1, 1), std::invalid_argument);
}

TEST(BranchJetModel, KeepsPositionsTheFieldsDependOnEvenly) {
  // b_L = 1 + 0.05 sigma_R cos z: even in z at z = 0, so the +-radius samples agree with each
  // other but not with the centre; d^2 b_L / dz^2 = -0.05 sigma_R.
  const fa::SwitchedMechanicalSystem sys = makeTwoWings();
  const fa::BranchJetModel m = fa::BranchJetModel::fit(sys, {1, 1}, Eigen::VectorXd::Zero(6));
  const std::vector<int>& relevant = m.getRelevantPositions();
  EXPECT_NE(std::find(relevant.begin(), relevant.end(), 0), relevant.end());
  const fa::JetSpace space(6, 2);
  const fa::JetField y = m.makeControlJet(space, Eigen::VectorXd::Zero(6), false);
  EXPECT_NEAR(y[4].derivative(0).derivative(0).getValue(), -0.05, kFitTolerance);
}

TEST(ExactHigherOrder, PullbackJetMatchesTheFlowAcrossCrossings) {
  // Off the surface, at instants where the flow crosses one or both switching surfaces: the
  // jet's value against the first-order integrand F (exact_pullback.h, the fields themselves),
  // its gradient against Richardson differences of F, and its Hessian against differences of
  // the jet gradient (one level of differences on exact jets).
  const fa::SwitchedMechanicalSystem sys = makeTwoWings();
  const fa::PeriodicInput input = fa::PeriodicInput::makeCosine(12.0, 10.0, 0.3);
  Eigen::VectorXd x(6);
  x << 0.2, 0.15, -0.1, 0.3, 0.25, -0.4;
  fa::ExactHigherOrderAveraging exact(sys, x);
  const fa::MechanicalPullbackSystem pullback = makeBranchPullback(sys, input.getMean());
  int crossed = 0;
  for (double t : {0.05, 0.21, 0.33, 0.47, 0.58}) {
    fa::SwitchedFlow probe(pullback, x, {});
    const double s = input.calcZeroMeanPrimitive(t);
    crossed += static_cast<int>(
        probe.calcFlow(s, probe.getStartBranches()[0], false)[0].crossing_k.size());
    const std::vector<int> start = probe.getStartBranches()[0];
    const fa::JetField F = exact.calcPullbackJet(3, x, input, t, start);
    const Eigen::VectorXd reference = fa::calcPullbackIntegrand(probe, input, t).pullback.value;
    EXPECT_LT(relative(fa::getJetValue(F), reference), kFitTolerance) << "t = " << t;
    const fa::VectorField field(6, [&](const Eigen::VectorXd& y) {
      fa::SwitchedFlow f(pullback, y, {});
      return fa::calcPullbackIntegrand(f, input, t).pullback.value;
    });
    const fa::MatrixEstimate J = fa::calcJacobian(field, x);
    const Eigen::MatrixXd jet = fa::getJetJacobian(F);
    EXPECT_LT((jet - J.value).cwiseAbs().maxCoeff(),
              J.error.maxCoeff() + kFitTolerance * J.value.cwiseAbs().maxCoeff())
        << "t = " << t << "\njet\n"
        << jet << "\ndifferences\n"
        << J.value;
    // Hessian column 4 (u_L) of component 3: differences of the jet gradient along u_L.
    const fa::Path gradient = [&](double h) {
      Eigen::VectorXd y = x;
      y[4] += h;
      return fa::FieldValue{exact.calcPullbackJet(3, y, input, t, start)[3].getGradient(),
                            Eigen::VectorXd::Zero(6)};
    };
    const fa::VectorEstimate hessian = fa::calcRichardsonDerivative(gradient, 0.01, 0.0);
    Eigen::VectorXd jet_hessian(6);
    for (int v = 0; v < 6; ++v) jet_hessian[v] = F[3].derivative(4).getGradient()[v];
    EXPECT_LT((jet_hessian - hessian.value).cwiseAbs().maxCoeff(),
              hessian.error.maxCoeff() + 1e-6 * hessian.value.cwiseAbs().maxCoeff())
        << "t = " << t << "\n"
        << jet_hessian.transpose() << "\n"
        << hessian.value.transpose();
  }
  EXPECT_GE(crossed, 3);  // the instants do exercise the crossing terms
}

TEST(ExactHigherOrder, FirstOrderEqualsTheExactPullbackQuadrature) {
  const fa::SwitchedMechanicalSystem sys = makeTwoWings();
  const fa::PeriodicInput input = fa::PeriodicInput::makeCosine(12.0, 10.0, 0.3);
  for (const Eigen::VectorXd& x :
       {Eigen::VectorXd(Eigen::VectorXd::Zero(6)),
        Eigen::VectorXd((Eigen::VectorXd(6) << 0.2, 0.15, -0.1, 0.3, 0.25, -0.4).finished())}) {
    fa::ExactHigherOrderAveraging exact(sys, x);
    const fa::FieldValue jets = exact.calcValue(x, input, 1);
    const fa::ExactPullbackResult reference =
        fa::calcExactPullbackAverage(makeBranchPullback(sys, input.getMean()), input, x);
    std::cout << "Lambda_1 jets " << jets.value.transpose() << " +- " << jets.error.maxCoeff()
              << "\n    quadrature " << reference.average.value.transpose() << "\n";
    EXPECT_LT(relative(jets.value, reference.average.value), kFitTolerance);
    EXPECT_LT(jets.error.maxCoeff(), kFitTolerance * jets.value.cwiseAbs().maxCoeff());
  }
}

TEST(ExactHigherOrder, SecondOrderEqualsTheIntegralFormWithNumericalBrackets) {
  // Off the surface: eq. 11 on makeExactPullbackField (G by nested quadrature, brackets by
  // Richardson differences of the fields themselves). Where the flow never crosses a surface
  // (flap rates larger than the flow's sweep |s b| <= 1.4) F is smooth in x at every t and the
  // reference is accurate; where it crosses, the numerical brackets at nodes next to a crossing
  // instant straddle it (their own estimate shows it) and agreement is within that estimate.
  const fa::SwitchedMechanicalSystem sys = makeTwoWings();
  const fa::PeriodicInput input = fa::PeriodicInput::makeCosine(12.0, 10.0, 0.3);
  Eigen::VectorXd smooth(6), crossing(6);
  smooth << 0.2, 0.15, -0.1, 0.3, 2.5, -2.8;
  crossing << 0.2, 0.15, -0.1, 0.3, 0.25, -0.4;
  for (const Eigen::VectorXd& x : {smooth, crossing}) {
    const fa::MechanicalPullbackSystem pullback = makeBranchPullback(sys, input.getMean());
    fa::SwitchedFlow flow(pullback, x, {});
    const auto range = fa::calcPrimitiveRange(input);
    const std::vector<double> levels = flow.calcCrossingLevels(range.first, range.second);
    fa::IntegralFormOptions io;
    io.nodes = 10;
    io.subdivisions = 4;
    const std::vector<double> bps = fa::calcPrimitiveBreakpoints(input, levels);
    io.breakpoints.assign(bps.begin() + 1, bps.end() - 1);
    const fa::IntegralFormAverages reference = fa::calcIntegralFormAverages(
        fa::makeExactPullbackField(pullback, input), input.getPeriod(), x, 2, io);
    fa::ExactHigherOrderAveraging exact(sys, x);
    const Eigen::VectorXd lambda2 =
        exact.calcValue(x, input, 2).value - exact.calcValue(x, input, 1).value;
    std::cout << levels.size() << " crossing levels: Lambda_2 jets " << lambda2.transpose()
              << "\n  integral form " << reference.lambda2.value.transpose() << " +- "
              << reference.lambda2.error.maxCoeff() << "\n";
    if (levels.empty()) {
      EXPECT_LT(relative(lambda2, reference.lambda2.value), kNumericalBracketTolerance);
    } else {
      for (int i = 0; i < 6; ++i)
        EXPECT_LE(std::abs(lambda2[i] - reference.lambda2.value[i]), reference.lambda2.error[i])
            << i;
    }
    if (levels.empty()) continue;
    // Off the surface the crossing instants move with the positions and the off-surface flap
    // rates: those columns of A come from central differences of the values (the branch fits
    // re-expanded at the moved positions), the others from the jets. Against central Richardson
    // differences of the values along every coordinate.
    const fa::HigherOrderAnalysis a = exact.analyze(x, input, 2);
    for (int j = 0; j < 6; ++j) {
      const fa::Path path = [&](double h) {
        Eigen::VectorXd y = x;
        y[j] += h;
        return exact.calcValue(y, input, 2, false);
      };
      const fa::VectorEstimate column = fa::calcRichardsonDerivative(path, 0.02, 0.0);
      EXPECT_LT((a.total_jacobian.value.col(j) - column.value).cwiseAbs().maxCoeff(),
                column.error.maxCoeff() + a.total_jacobian.error.col(j).maxCoeff() +
                    1e-8 * a.total_jacobian.value.cwiseAbs().maxCoeff())
          << "column " << j << "\n"
          << a.total_jacobian.value.col(j).transpose() << "\n"
          << column.value.transpose();
    }
  }
}

TEST(ExactHigherOrder, SeriesAndExactAgreeOnSmoothQuadraticFieldAtOrdersOneToThree) {
  // x = [q; u], q' = u, u' = -2 sin q - 0.3 u + 0.25 u^2 cos q + 0.5 + b(q) tau,
  // b(q) = 1 + 0.4 sin q: no switch, the truncated pullback is the exact one (Y independent of
  // u, Z quadratic in u), so the series' Lambda_k and the exact method's must agree, values and
  // Jacobians, from the same fitted fields.
  fa::SwitchedMechanicalSystem sys;
  sys.nq = 1;
  sys.nu = 1;
  sys.names = {"q", "u"};
  sys.actuated_u = {0};
  sys.evaluate = [](const Eigen::VectorXd& x, const std::vector<int>&, double tau, fa::SpeedModel) {
    return Eigen::Vector2d(x[1], -2 * std::sin(x[0]) - 0.3 * x[1] +
                                     0.25 * x[1] * x[1] * std::cos(x[0]) + 0.5 +
                                     (1 + 0.4 * std::sin(x[0])) * tau)
        .eval();
  };
  sys.scale = Eigen::VectorXd::Ones(2);
  const Eigen::Vector2d x(0.4, 0.3);
  fa::HigherOrderSeriesAveraging series(sys, x, {});
  fa::ExactHigherOrderAveraging exact(sys, x);
  // The cosine input of eq. 7, and a general one (a bias, two harmonics with sine terms: s(t)
  // has no mirror symmetry and a nonzero mean of its raw primitive).
  const fa::PeriodicInput cosine = fa::PeriodicInput::makeCosine(30.0, 12.0);
  const fa::PeriodicInput general(12.0, 0.4, Eigen::Vector2d(20.0, 6.0),
                                  Eigen::Vector2d(9.0, -4.0));
  for (const fa::PeriodicInput* in : {&cosine, &general})
    for (int order = 1; order <= 3; ++order) {
      const fa::PeriodicInput& input = *in;
      const fa::HigherOrderAnalysis s = series.analyze(x, input, order);
      const fa::HigherOrderAnalysis e = exact.analyze(x, input, order);
      for (int k = 0; k < order; ++k) {
        std::cout << "order " << order << " Lambda_" << k + 1 << ": series "
                  << s.lambda[k].value.transpose() << ", exact " << e.lambda[k].value.transpose()
                  << " +- " << e.lambda[k].error.maxCoeff() << "\n";
        const double size = std::max(e.lambda[0].value.cwiseAbs().maxCoeff(), 1.0);
        EXPECT_LT((s.lambda[k].value - e.lambda[k].value).cwiseAbs().maxCoeff(),
                  kSameFitTolerance * size)
            << "order " << order << " Lambda_" << k + 1;
        EXPECT_LT((s.jacobian[k].value - e.jacobian[k].value).cwiseAbs().maxCoeff(),
                  kSameFitTolerance * std::max(e.jacobian[0].value.cwiseAbs().maxCoeff(), 1.0))
            << "order " << order << " A_" << k + 1 << "\nseries\n"
            << s.jacobian[k].value << "\nexact\n"
            << e.jacobian[k].value;
      }
    }
}

TEST(ExactHigherOrder, TwoWingsAtHoverKeepMirrorSymmetryAndJetColumnsMatchDifferences) {
  const fa::SwitchedMechanicalSystem sys = makeTwoWings();
  const fa::PeriodicInput input = fa::PeriodicInput::makeCosine(12.0, 10.0, 0.3);
  const Eigen::VectorXd hover = Eigen::VectorXd::Zero(6);
  const Eigen::MatrixXd mirror = mirrorMatrix();
  fa::ExactHigherOrderAveraging exact(sys, hover);
  for (int order = 2; order <= 3; ++order) {
    const fa::HigherOrderAnalysis a = exact.analyze(hover, input, order);
    const Eigen::VectorXd& v = a.total.value;
    const Eigen::MatrixXd& A = a.total_jacobian.value;
    std::cout << "order " << order << ": Lambda " << v.transpose() << "\nA\n"
              << A << "\nerror " << a.total_jacobian.error.maxCoeff() << ", Magnus "
              << a.magnus_condition << ", pullback jets " << exact.getPullbackEvaluations() << "\n";
    EXPECT_TRUE(A.allFinite());
    EXPECT_LT((v - mirror * v).cwiseAbs().maxCoeff(), kSymmetryTolerance * v.norm());
    EXPECT_LT((A - mirror * A * mirror).cwiseAbs().maxCoeff(),
              kSymmetryTolerance * A.cwiseAbs().maxCoeff() + a.total_jacobian.error.maxCoeff());
    // The w column (a velocity that does not switch: no crossing moves) from the jets against
    // Richardson central differences of the values along w.
    const fa::Path path = [&](double h) {
      Eigen::VectorXd y = hover;
      y[3] += h;
      return exact.calcValue(y, input, order, false);
    };
    const fa::VectorEstimate column = fa::calcRichardsonDerivative(path, 0.05, 0.0);
    EXPECT_LT((A.col(3) - column.value).cwiseAbs().maxCoeff(),
              column.error.maxCoeff() + a.total_jacobian.error.col(3).maxCoeff() +
                  1e-9 * A.cwiseAbs().maxCoeff())
        << A.col(3).transpose() << "\n"
        << column.value.transpose();
    // Sum of the terms is A.
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(6, 6);
    for (const fa::HigherOrderTerm& t : a.terms) sum += t.jacobian;
    EXPECT_LT((sum - A).cwiseAbs().maxCoeff(), 1e-12 * A.cwiseAbs().maxCoeff());
  }
}

TEST(ExactHigherOrder, FirstOrderJacobianAtHoverMatchesTheExactPullbackDifferences) {
  // A_1 at hover: jets (non-switching columns) and the mean one-sided differences (switching
  // columns) against central Richardson differences of the first-order exact pullback of the
  // branch fields (first_order_averaging.h), where those converge.
  const fa::SwitchedMechanicalSystem sys = makeTwoWings();
  const fa::PeriodicInput input = fa::PeriodicInput::makeCosine(12.0, 10.0, 0.3);
  const Eigen::VectorXd hover = Eigen::VectorXd::Zero(6);
  fa::ExactHigherOrderAveraging exact(sys, hover);
  const fa::HigherOrderAnalysis a = exact.analyze(hover, input, 1);
  const fa::VectorField field(6, [&](const Eigen::VectorXd& y) {
    return fa::calcExactPullbackAverage(makeBranchPullback(sys, input.getMean()), input, y)
        .average.value;
  });
  const fa::MatrixEstimate reference = fa::calcJacobian(field, hover);
  std::cout << "A_1 jets\n"
            << a.jacobian[0].value << "\nerror\n"
            << a.jacobian[0].error << "\nexact pullback differences\n"
            << reference.value << "\nerror\n"
            << reference.error << "\n";
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      if (reference.error(i, j) > 1e-6 * reference.value.cwiseAbs().maxCoeff()) continue;
      EXPECT_NEAR(a.jacobian[0].value(i, j), reference.value(i, j),
                  a.jacobian[0].error(i, j) + reference.error(i, j) +
                      kFitTolerance * reference.value.cwiseAbs().maxCoeff())
          << i << ", " << j;
    }
}
