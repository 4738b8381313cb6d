// Second- and third-order averaging of the hawkmoth by the exact pullback of the branch fields
// (averaging/core/exact_higher_order.h through averaging/adapter/higher_order_hover.h):
//  - Lambda_1 of the jets equals the first-order exact pullback of the branch fields
//    (FirstOrderAveraging, SpeedModel::Branch: quadrature of the closed-form flow, Richardson
//    D b) at the trim, and A_1 entry by entry within the two error estimates where the
//    first-order differences converge;
//  - the order-2 balance against the order-1 balance of the same fields (the paper: equal);
//  - A_2nd, A_3rd: finite, left-right mirror symmetric, error estimates small against the
//    entries, terms summing to A, the Magnus figure reported;
//  - the symmetric operating point.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "averaging/adapter/averaged_hover.h"
#include "averaging/adapter/higher_order_hover.h"
#include "averaging/adapter/simbody_system.h"
#include "averaging/core/first_order_averaging.h"
#include "averaging/core/numerical_derivative.h"
#include "plugin/flap_model.h"
#include "plugin/model_description.h"

namespace {

using namespace flapbody;
using namespace flapbody::averaging;

const std::string kHawkmoth = std::string(FLAPBODY_SOURCE_DIR) + "/urdf/hawkmoth.urdf";
// Fit of the branch fields in q (degree 8 against 6) against Simbody's own fields.
constexpr double kFitTolerance = 1e-7;
// Mirror symmetry of A (L <-> R), relative to its largest entry, beyond the error estimates.
constexpr double kSymmetryTolerance = 1e-8;
// Error estimates of A against its largest entry: second order at the paper point; third order
// and the symmetric point (phi_bar = -1.05 rad), where the q-fit's truncation in the third and
// fourth position derivatives dominates (degree-8 against degree-6 fit: 3e-2 of the pitch row's
// flap-angle entries at third order, 0.6 % of the largest entry).
constexpr double kRelativeErrorBound = 1e-3;
constexpr double kRelativeErrorBoundHighDerivatives = 5e-2;

const FlapModel& hawkmoth() {
  static const FlapModel m = FlapModel::build(readModelFile(kHawkmoth));
  return m;
}

HigherOrderSettings exactSettings(int order,
                                  OperatingPointChoice op = OperatingPointChoice::Paper) {
  HigherOrderSettings s;
  s.averaging.method = AveragingMethod::Exact;
  s.order = order;
  s.operating_point = op;
  return s;
}

// L <-> R on the hawkmoth's state (z, phi_L, phi_R, theta; their rates).
Eigen::MatrixXd mirror(const SwitchedMechanicalSystem& sys) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(sys.size(), sys.size());
  const int l = sys.switch_u[0], r = sys.switch_u[1];
  for (int off : {0, sys.nq}) {
    m(off + l, off + l) = m(off + r, off + r) = 0;
    m(off + l, off + r) = m(off + r, off + l) = 1;
  }
  return m;
}

}  // namespace

TEST(ExactHigherOrderHover, SecondOrderOnTheHawkmoth) {
  const SwitchedMechanicalSystem sys = makeSwitchedSystem(hawkmoth());
  const HigherOrderStability h = calcHigherOrderStability(hawkmoth(), exactSettings(2));
  const Eigen::MatrixXd& A = h.A_by_order[1].value;
  const Eigen::MatrixXd& E = h.A_by_order[1].error;
  std::cout.precision(6);
  std::cout << "first-order trim (physical speed) U = " << h.first_order_trim.U
            << ", order-1 balance of the branch fields U = " << h.first_order_balance_U
            << ", order-2 balance U = " << h.trim.U << " ("
            << h.trim_relative_to_first_order_balance << " against the order-1 balance, "
            << h.trim_relative_to_first_order
            << " against the first-order trim)\nA_1 (branch fields)\n"
            << h.A_by_order[0].value << "\nA_2nd\n"
            << A << "\nerror\n"
            << E << "\nMagnus " << h.analysis.magnus_condition << "\neigenvalues:";
  std::cout << h.stability.eigenvalues.transpose() << "\n";
  if (h.has_symmetric)
    std::cout << "symmetric A_2nd\n"
              << h.symmetric.symmetric_block.value << "\neigenvalues "
              << h.symmetric.symmetric_stability.eigenvalues.transpose() << "\nantisymmetric "
              << h.symmetric.antisymmetric_stability.eigenvalues.transpose() << "\n";
  EXPECT_TRUE(A.allFinite());
  EXPECT_TRUE(E.allFinite());
  const double size = A.cwiseAbs().maxCoeff();
  const Eigen::MatrixXd M = mirror(sys);
  EXPECT_LT((A - M * A * M).cwiseAbs().maxCoeff(), kSymmetryTolerance * size + E.maxCoeff());
  // The estimates are small against the largest entries (the fit's q-truncation dominates:
  // about 3e-4 of the pitch-flap coupling).
  EXPECT_LT(E.maxCoeff(), kRelativeErrorBound * size);
  // The balance: Lambda_2 changes the order-1 balance of the same fields by little (the paper:
  // not at all). The figure is printed; here only that it is a small change.
  EXPECT_LT(std::abs(h.trim_relative_to_first_order_balance), 0.05);
  EXPECT_GT(h.analysis.magnus_condition, 0);
}

TEST(ExactHigherOrderHover, FirstOrderJetsEqualTheExactPullbackOfTheBranchFields) {
  // At the trim: Lambda_1 and A_1 of the jets against FirstOrderAveraging with the exact method
  // and the branch speed model (quadrature of the closed-form flow, Richardson D b, Richardson
  // Jacobian), entry by entry within the two error estimates where the latter converged (the
  // flap-rate columns cross the surface, where that Lambda_1 jumps and central differences do
  // not converge; the jets take the mean of one-sided derivatives there).
  const FlapModel& model = hawkmoth();
  const SwitchedMechanicalSystem sys = makeSwitchedSystem(model);
  const HigherOrderStability h = calcHigherOrderStability(model, exactSettings(1));
  const Eigen::VectorXd& x = h.trim.state;
  FirstOrderOptions o;
  o.method = AveragingMethod::Exact;
  o.exact_speed_model = SpeedModel::Branch;
  const FirstOrderAveraging reference(sys, makeInput(model, h.trim.U), o);
  const FirstOrderAverage r = reference.calcAverage(x);
  const Eigen::VectorXd scale = sys.scale * getScales(model).rate;
  for (int i = 0; i < sys.size(); ++i)
    EXPECT_NEAR(h.analysis.total.value[i], r.average.value[i],
                kFitTolerance * scale[i] + r.average.error[i] + h.analysis.total.error[i])
        << sys.names[i];
  RichardsonOptions ro;
  ro.max_levels = 6;
  DerivativeOptions d;
  d.richardson = ro;
  const MatrixEstimate J = calcJacobian(reference.makeField(), x, d);
  const Eigen::MatrixXd& A = h.A_by_order[0].value;
  const Eigen::MatrixXd& E = h.A_by_order[0].error;
  int compared = 0;
  for (int i = 0; i < sys.size(); ++i)
    for (int j = 0; j < sys.size(); ++j) {
      if (J.error(i, j) > 1e-6 * J.value.cwiseAbs().maxCoeff()) continue;
      ++compared;
      EXPECT_NEAR(A(i, j), J.value(i, j),
                  E(i, j) + J.error(i, j) + kFitTolerance * A.cwiseAbs().maxCoeff())
          << sys.names[i] << " / " << sys.names[j];
    }
  std::cout << compared << " entries compared; A_1 jets\n"
            << A << "\nfirst-order exact (branch)\n"
            << J.value << "\nits error\n"
            << J.error << "\n";
  EXPECT_GE(compared, sys.size() * (sys.size() - 2));
}

TEST(ExactHigherOrderHover, ThirdOrderAndTheSymmetricOperatingPoint) {
  const SwitchedMechanicalSystem sys = makeSwitchedSystem(hawkmoth());
  const Eigen::MatrixXd M = mirror(sys);
  for (const auto& [order, op] : {std::make_pair(3, OperatingPointChoice::Paper),
                                  std::make_pair(2, OperatingPointChoice::Symmetric)}) {
    const HigherOrderStability h = calcHigherOrderStability(hawkmoth(), exactSettings(order, op));
    const Eigen::MatrixXd& A = h.stability.jacobian.value;
    const double size = A.cwiseAbs().maxCoeff();
    std::cout << "order " << order << " " << toString(op) << ": U = " << h.trim.U << " ("
              << h.trim_relative_to_first_order_balance
              << " against the order-1 balance), eigenvalues "
              << h.stability.eigenvalues.transpose() << ", max error "
              << h.stability.jacobian.error.maxCoeff() << ", Magnus " << h.analysis.magnus_condition
              << "\nA\n"
              << A << "\nerror\n"
              << h.stability.jacobian.error << "\n";
    EXPECT_TRUE(A.allFinite());
    EXPECT_LT((A - M * A * M).cwiseAbs().maxCoeff(),
              kSymmetryTolerance * size + h.stability.jacobian.error.maxCoeff());
    EXPECT_LT(h.stability.jacobian.error.maxCoeff(), kRelativeErrorBoundHighDerivatives * size);
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(sys.size(), sys.size());
    for (const HigherOrderTerm& t : h.analysis.terms) sum += t.jacobian;
    EXPECT_LT((sum - A).cwiseAbs().maxCoeff(), 1e-12 * size);
    if (op == OperatingPointChoice::Symmetric) {
      ASSERT_EQ(h.operating_point_positions.size(), 2u);
      for (const auto& [name, value] : h.operating_point_positions)
        EXPECT_LT(value, -0.5) << name;  // phi_bar = -epsilon, epsilon about 1 rad
    }
  }
}
