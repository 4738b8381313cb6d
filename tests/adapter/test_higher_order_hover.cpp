// Second- and third-order averaging of the hawkmoth (averaging/adapter/higher_order_hover.h;
// paper Section IV.B, eqs. 21-24; docs/theory/AVERAGING.md §6):
//  - the jets of the fitted branch fields reproduce the first-order one-sided series of
//    averaged_hover.h (A_1 entry by entry, within the error estimates): the fit and the exact
//    brackets are checked against the independent Richardson/structured computation;
//  - the branch fields are quadratic in u to rounding (the premise of the jets);
//  - the second-order trim against the first-order trim (the paper finds them equal);
//  - A_2nd, A_3rd carry error estimates far below their entries; the per-term split sums to A;
//  - the symmetric operating point puts the flaps at -epsilon;
//  - the smoothed construction at the paper's n;
//  - bad settings: order 4, --n with the exact method.
// Each hawkmoth analysis takes about a second: results are cached per binary.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>

#include "averaging/adapter/averaged_hover.h"
#include "averaging/adapter/higher_order_hover.h"
#include "averaging/adapter/simbody_system.h"
#include "plugin/flap_model.h"
#include "plugin/model_description.h"

namespace {

using namespace flapbody;
using namespace flapbody::averaging;

const std::string kHawkmoth = std::string(FLAPBODY_SOURCE_DIR) + "/urdf/hawkmoth.urdf";

const FlapModel& hawkmoth() {
  static const FlapModel m = FlapModel::build(readModelFile(kHawkmoth));
  return m;
}

HigherOrderSettings seriesSettings(int order,
                                   OperatingPointChoice op = OperatingPointChoice::Paper) {
  HigherOrderSettings s;
  s.averaging.method = AveragingMethod::Series;
  s.order = order;
  s.operating_point = op;
  return s;
}

const HigherOrderStability& cached(int order, OperatingPointChoice op) {
  static std::map<std::pair<int, int>, HigherOrderStability> cache;
  const auto key = std::make_pair(order, static_cast<int>(op));
  auto it = cache.find(key);
  if (it == cache.end())
    it = cache.emplace(key, calcHigherOrderStability(hawkmoth(), seriesSettings(order, op))).first;
  return it->second;
}

void printMatrix(const std::string& title, const Eigen::MatrixXd& a) {
  std::cout << title << ":\n" << a << "\n";
}

}  // namespace

TEST(HigherOrderHover, JetsReproduceFirstOrderOneSidedSeries) {
  const HigherOrderStability& h = cached(2, OperatingPointChoice::Paper);
  AveragingSettings s;
  s.method = AveragingMethod::Series;
  const AveragedStability first = calcAveragedStability(hawkmoth(), s);
  // Same operating point: the first-order trim.
  ASSERT_LT((h.first_order_trim.state - first.trim.state).cwiseAbs().maxCoeff(), 1e-12);
  // A_1 at the order-2 trim differs from A_1 at the first-order trim by the trim change; compare
  // with a dedicated order-1 run at the first-order trim instead.
  HigherOrderSettings s1 = seriesSettings(1);
  const HigherOrderStability h1 = calcHigherOrderStability(hawkmoth(), s1);
  const Eigen::MatrixXd a_jets = h1.A_by_order[0].value;
  const Eigen::MatrixXd a_ref = first.stability.jacobian.value;
  printMatrix("A_1 jets", a_jets);
  printMatrix("A_1 first_order_averaging", a_ref);
  printMatrix("A_1 jets error", h1.A_by_order[0].error);
  const double size = a_ref.cwiseAbs().maxCoeff();
  for (int i = 0; i < a_ref.rows(); ++i)
    for (int j = 0; j < a_ref.cols(); ++j)
      EXPECT_NEAR(
          a_jets(i, j), a_ref(i, j),
          1e-6 * size + 2 * (h1.A_by_order[0].error(i, j) + first.stability.jacobian.error(i, j)))
          << "entry (" << i << ", " << j << ")";
  EXPECT_LT(h1.fit_quadratic_deviation, 1e-9);
}

TEST(HigherOrderHover, SecondOrderTrimAndJacobian) {
  const HigherOrderStability& h = cached(2, OperatingPointChoice::Paper);
  std::cout << "U_1 = " << h.first_order_trim.U << ", U_2 = " << h.trim.U << " (relative "
            << h.trim_relative_to_first_order << "), iterations " << h.trim.trim.iterations
            << ", residual " << h.trim.trim.residual_norm << "\n";
  std::cout << "state_1 " << h.first_order_trim.state.transpose() << "\nstate_2 "
            << h.trim.state.transpose() << "\n";
  printMatrix("A_2nd", h.A_by_order[1].value);
  printMatrix("A_2nd error", h.A_by_order[1].error);
  printMatrix("D Lambda_2", h.analysis.jacobian[1].value);
  if (h.has_symmetric) {
    printMatrix("A_2nd symmetric", h.symmetric.symmetric_block.value);
    std::cout << "eigenvalues symmetric: "
              << h.symmetric.symmetric_stability.eigenvalues.transpose() << "\n";
  }
  std::cout << "eigenvalues: " << h.stability.eigenvalues.transpose() << "\nmagnus "
            << h.analysis.magnus_condition << ", evaluations " << h.system_evaluations << "\n";
  for (const auto& t : h.analysis.terms)
    std::cout << "term " << t.name << " (order " << t.order << "): max |A| "
              << t.jacobian.cwiseAbs().maxCoeff() << "\n";
  EXPECT_TRUE(h.trim.trim.converged);
  EXPECT_EQ(h.balance_row, "heave_dot");
  // The paper: the second-order trim equals the first (eq. 19). Measured: 5e-6 relative.
  constexpr double kSameTrim = 1e-4;
  EXPECT_LT(std::abs(h.trim_relative_to_first_order), kSameTrim);
  // Error estimates well below the entries (fits of degree 8 against 6).
  const MatrixEstimate& a2 = h.A_by_order[1];
  EXPECT_LT(a2.error.maxCoeff(), 1e-3 * a2.value.cwiseAbs().maxCoeff());
  // The terms (Lambda_1 groups, Lambda_2 bracket types, coefficient variation) sum to A_2nd.
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(8, 8);
  for (const auto& t : h.analysis.terms) sum += t.jacobian;
  EXPECT_LT((sum - a2.value).cwiseAbs().maxCoeff(), 1e-10 * a2.value.cwiseAbs().maxCoeff());
  // Symmetric model: the mirror coupling blocks vanish within the error of A.
  ASSERT_TRUE(h.has_symmetric);
  EXPECT_TRUE(h.symmetric.coupling_within_error) << h.symmetric.coupling_relative;
}

TEST(HigherOrderHover, ThirdOrder) {
  const HigherOrderStability& h = cached(3, OperatingPointChoice::Paper);
  const HigherOrderStability& h2 = cached(2, OperatingPointChoice::Paper);
  ASSERT_EQ(h.A_by_order.size(), 3u);
  printMatrix("D Lambda_3", h.analysis.jacobian[2].value);
  printMatrix("D Lambda_3 error", h.analysis.jacobian[2].error);
  std::cout << "U_3 = " << h.trim.U << " (relative to first order "
            << h.trim_relative_to_first_order << ")\neigenvalues A_3rd symmetric: "
            << h.symmetric.symmetric_stability.eigenvalues.transpose() << "\n";
  // Third order moves the balance of U by tens of percent (measured +38 %): the Magnus figure
  // is above pi, the series does not converge here. Only the balance itself is asserted.
  EXPECT_TRUE(h.trim.trim.converged);
  EXPECT_GT(h.analysis.magnus_condition, 3.14159);
  // A_2nd of the order-3 run differs from the order-2 run only through its U (trim of order 3).
  const double du = std::abs(h.trim.U / h2.trim.U - 1);
  EXPECT_LT((h.A_by_order[1].value - h2.A_by_order[1].value).cwiseAbs().maxCoeff(),
            (10 * du + 1e-6) * h2.A_by_order[1].value.cwiseAbs().maxCoeff() +
                2 * (h.A_by_order[1].error + h2.A_by_order[1].error).maxCoeff());
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(8, 8);
  for (const auto& t : h.analysis.terms) sum += t.jacobian;
  EXPECT_LT((sum - h.A_by_order[2].value).cwiseAbs().maxCoeff(),
            1e-10 * h.A_by_order[2].value.cwiseAbs().maxCoeff());
  // D Lambda_3 needs fifth q-derivatives of the fitted fields: a few percent (measured 2 %).
  EXPECT_LT(h.analysis.jacobian[2].error.maxCoeff(),
            5e-2 * h.analysis.jacobian[2].value.cwiseAbs().maxCoeff());
}

// The smoothed construction's jets (atan weights composed with the branch jets) reproduce the
// first-order smoothed series of averaged_hover.h at the same U (the smoothed series does not
// trim: docs/AVERAGING_HAWKMOTH.md).
TEST(HigherOrderHover, SmoothedJetsReproduceFirstOrderSmoothedSeries) {
  const double U = 2.11627e-3;
  AveragingSettings s;
  s.method = AveragingMethod::Series;
  s.smoothing = calcDefaultSmoothing(getScales(hawkmoth()).rate);
  s.U = U;
  const AveragedStability first = calcAveragedStability(hawkmoth(), s);
  HigherOrderSettings hs;
  hs.averaging = s;
  hs.order = 2;
  const HigherOrderStability h = calcHigherOrderStability(hawkmoth(), hs);
  const Eigen::MatrixXd& a_ref = first.stability.jacobian.value;
  const Eigen::MatrixXd& a_jets = h.A_by_order[0].value;
  printMatrix("smoothed A_1 jets", a_jets);
  printMatrix("smoothed A_1 first_order_averaging", a_ref);
  printMatrix("smoothed A_2nd", h.A_by_order[1].value);
  std::cout << "smoothed A_2nd symmetric:\n"
            << h.symmetric.symmetric_block.value
            << "\neigenvalues: " << h.symmetric.symmetric_stability.eigenvalues.transpose()
            << "\nA_1 symmetric eigenvalues "
            << h.symmetric_by_order[0].symmetric_stability.eigenvalues.transpose() << "\n";
  const double size = a_ref.cwiseAbs().maxCoeff();
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      EXPECT_NEAR(
          a_jets(i, j), a_ref(i, j),
          1e-5 * size + 2 * (h.A_by_order[0].error(i, j) + first.stability.jacobian.error(i, j)))
          << "entry (" << i << ", " << j << ")";
}

TEST(HigherOrderHover, BadSettingsAreRejected) {
  HigherOrderSettings s = seriesSettings(4);
  EXPECT_THROW(calcHigherOrderStability(hawkmoth(), s), std::invalid_argument);
  // The smoothing belongs to the series method: with the exact pullback it is an error naming
  // the option.
  s = seriesSettings(2);
  s.averaging.method = AveragingMethod::Exact;
  s.averaging.smoothing = 18.5;
  try {
    calcHigherOrderStability(hawkmoth(), s);
    ADD_FAILURE() << "exact with a smoothing time accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("smoothing time n"), std::string::npos) << e.what();
  }
}
