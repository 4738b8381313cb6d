// The paper's pitch entries found by name (averaging/core/symmetric_coordinates.h), against
// the closed forms of the transform: for single coordinates A_ss(i, k) = A(i, k), and for the
// flap pair's column d/d(phi) = d/d(phi_L) + d/d(phi_R) (x_L = x_s + x_a, x_R = x_s - x_a).
// A surge ahead of the paper's six moves every index by one; the entries must not move.
#include <gtest/gtest.h>

#include <random>

#include "averaging/core/symmetric_coordinates.h"

namespace {

namespace fa = flapbody::averaging;

constexpr double kRoundingTolerance = 1e-12;  // relative, a sum of two entries

/// x = [x, z, phi_L, phi_R, theta, x-dot, w, phi-dot_L, phi-dot_R, theta-dot].
fa::SymmetricCoordinateSpec surgeFirstSpec() {
  fa::SymmetricCoordinateSpec spec;
  spec.dimension = 10;
  spec.symmetric = {{"x", 0, -1, ""},
                    {"z", 1, -1, ""},
                    {"phi", 2, 3, "phi_a"},
                    {"theta", 4, -1, ""},
                    {"x-dot", 5, -1, ""},
                    {"w", 6, -1, ""},
                    {"phi-dot", 7, 8, "phi-dot_a"},
                    {"theta-dot", 9, -1, ""}};
  return spec;
}

fa::MatrixEstimate randomJacobian(int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  fa::MatrixEstimate a;
  a.value = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return u(gen); });
  a.error = a.value.cwiseAbs() * 1e-6;
  return a;
}

TEST(SymmetricEntries, PitchEntriesAreFoundWhereverThePitchStands) {
  const fa::MatrixEstimate a = randomJacobian(10, 7);
  const fa::SymmetricDecomposition d = fa::decomposeSymmetric(a, surgeFirstSpec());
  const auto p = fa::findPaperPitchEntries(d);
  ASSERT_TRUE(p.has_value());
  const double scale = a.value.cwiseAbs().maxCoeff();
  EXPECT_NEAR(p->A63.value, a.value(9, 4), kRoundingTolerance * scale);
  EXPECT_NEAR(p->A66.value, a.value(9, 9), kRoundingTolerance * scale);
  ASSERT_TRUE(p->A62.has_value());
  EXPECT_NEAR(p->A62->value, a.value(9, 2) + a.value(9, 3), kRoundingTolerance * scale);
  // The propagated errors: a single's is the entry's own (plus rounding), the pair's the sum.
  EXPECT_NEAR(p->A63.error, a.error(9, 4), kRoundingTolerance * scale);
  EXPECT_NEAR(p->A62->error, a.error(9, 2) + a.error(9, 3), kRoundingTolerance * scale);
  // By index in the paper's six (row 6, column 3) the surge model gives another entry.
  EXPECT_NE(d.symmetric_block.value(5, 2), p->A63.value);
}

TEST(SymmetricEntries, PaperOrderGivesTheIndexedEntries) {
  const fa::MatrixEstimate a = randomJacobian(8, 11);
  const auto d =
      fa::decomposeSymmetric(a, fa::makePaperSymmetricCoordinates(8, 0, 1, 2, 3, 4, 5, 6, 7));
  const auto p = fa::findPaperPitchEntries(d);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->A63.value, d.symmetric_block.value(5, 2));
  EXPECT_EQ(p->A66.value, d.symmetric_block.value(5, 5));
  EXPECT_EQ(p->A66.error, d.symmetric_block.error(5, 5));
  EXPECT_EQ(p->A62->value, d.symmetric_block.value(5, 1));
}

TEST(SymmetricEntries, NoPitchNoEntriesAndUnknownNamesAreAbsent) {
  fa::SymmetricCoordinateSpec spec;
  spec.dimension = 4;
  spec.symmetric = {{"z", 0, -1, ""}, {"phi", 1, 2, "phi_a"}, {"w", 3, -1, ""}};
  const auto d = fa::decomposeSymmetric(randomJacobian(4, 3), spec);
  EXPECT_FALSE(fa::findPaperPitchEntries(d).has_value());
  EXPECT_FALSE(fa::findSymmetricEntry(d, "w", "phi_a").has_value());  // antisymmetric: not in A_ss
  EXPECT_TRUE(fa::findSymmetricEntry(d, "w", "phi").has_value());
}

}  // namespace
