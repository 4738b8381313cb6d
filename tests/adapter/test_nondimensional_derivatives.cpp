// The nondimensional stability derivatives of the shipped hawkmoth, checked against the
// normalization written out per derivative (Sun & Xiong 2005), against the similarity identity
// eig(A+) = t_ref eig(A), and refused with the reason where they do not apply.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <string>

#include "../support/hawkmoth.h"
#include "averaging/adapter/nondimensional_derivatives.h"

namespace flapbody::averaging {
namespace {

// Rescaling is a product or quotient of a few doubles: a few ulps.
constexpr double kRoundingRelative = 1e-13;

const FlapModel& hawkmoth() {
  static const FlapModel m = FlapModel::build(readModelFile(test::hawkmothPath()));
  return m;
}

const AveragedStability& stability() {
  static const AveragedStability a = calcAveragedStability(hawkmoth(), AveragingSettings{});
  return a;
}

void expectRelative(double got, double want, const std::string& what) {
  EXPECT_NEAR(got, want, kRoundingRelative * std::max(1e-300, std::abs(want))) << what;
}

// Each derivative's normalization as the literature writes it (not through the state units):
// forces by 0.5 rho U_ref^2 S_t, moments by that times c, per unit of the coordinate made
// nondimensional by c (lengths), U_ref (speeds), 1/t_ref (angular rates) or 1 (angles).
TEST(nondimensional_derivatives, EachDerivativeFollowsTheLiteraturesNormalization) {
  const NondimensionalDerivatives n = calcNondimensionalDerivatives(hawkmoth(), stability());
  const NondimensionalReference& r = n.reference;
  const double half_rho_S = 0.5 * r.rho * r.S_t;
  const std::map<std::string, double> unit = {
      {"Z_z", half_rho_S * r.U_ref * r.U_ref / r.c},     {"Z_w", half_rho_S * r.U_ref},
      {"Z_theta", half_rho_S * r.U_ref * r.U_ref},       {"Z_q", half_rho_S * r.U_ref * r.c},
      {"M_z", half_rho_S * r.U_ref * r.U_ref},           {"M_w", half_rho_S * r.U_ref * r.c},
      {"M_theta", half_rho_S * r.U_ref * r.U_ref * r.c}, {"M_q", half_rho_S * r.U_ref * r.c * r.c}};
  int checked = 0;
  for (const StabilityDerivative& d : n.derivatives) {
    const auto u = unit.find(d.symbol);
    if (u == unit.end()) continue;
    expectRelative(d.nondimensional, d.dimensional / u->second, d.symbol);
    expectRelative(d.nondimensional_error, d.dimensional_error / u->second, d.symbol);
    ++checked;
  }
  EXPECT_EQ(checked, 8) << "the hawkmoth's symmetric block has z, w, theta and theta-dot";
  expectRelative(r.U_ref, 2 * r.Phi * r.f * r.r2, "U_ref = 2 Phi f r_2");
  expectRelative(r.t_ref, r.c / r.U_ref, "t_ref = c / U_ref");
  expectRelative(r.c, r.S / r.R, "c = S / R");
  EXPECT_DOUBLE_EQ(r.S_t, 2 * r.S) << "two equal wings";
}

// A+ = t_ref X^-1 A X is a similarity transform times t_ref: its eigenvalues are t_ref times
// the symmetric block's, whatever the units X are.
TEST(nondimensional_derivatives, EigenvaluesOfAPlusAreTRefTimesThoseOfA) {
  const NondimensionalDerivatives n = calcNondimensionalDerivatives(hawkmoth(), stability());
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(n.A_plus.value).eigenvalues();
  ASSERT_EQ(ev.size(), n.eigenvalues_plus.size());
  for (int i = 0; i < n.eigenvalues_plus.size(); ++i) {
    double nearest = INFINITY;
    for (int k = 0; k < ev.size(); ++k)
      nearest = std::min(nearest, std::abs(ev[k] - n.eigenvalues_plus[i]));
    EXPECT_LT(nearest, 1e-9 * std::max(1.0, std::abs(n.eigenvalues_plus[i]))) << i;
  }
}

TEST(nondimensional_derivatives, WithoutSymmetricCoordinatesTheReasonIsGiven) {
  AveragedStability a = stability();
  a.has_symmetric = false;
  a.symmetric_note = "the mirror pair is not verified";
  try {
    calcNondimensionalDerivatives(hawkmoth(), a);
    ADD_FAILURE() << "accepted without symmetric coordinates";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the mirror pair is not verified"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace flapbody::averaging
