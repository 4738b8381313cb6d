#pragma once
// Symmetric and antisymmetric coordinates of a mirror-symmetric two-wing model
// (docs/theory/AVERAGING.md §8.2; paper eq. 20: the 6 symmetric coordinates
// z, phi, theta, w, phi-dot, theta-dot with phi = (phi_L + phi_R) / 2).
//
// The mirror (left <-> right) maps x to M x: mirrored pairs (phi_L, phi_R) swap, coordinates in
// the plane of symmetry (body z, theta and their rates) stay, out-of-plane ones (roll, yaw,
// sway in a 3-D model) change sign. For every pair (x_L, x_R) the new coordinates are
//   x_s = (x_L + x_R) / 2  (symmetric: the paper's phi = (phi_L + phi_R) / 2),
//   x_a = (x_L - x_R) / 2  (antisymmetric: half the flap offset phi_L - phi_R),
// with x_L = x_s + x_a, x_R = x_s - x_a. y = T x orders them as
//   [symmetric coordinates in the caller's order; antisymmetric ones: the pairs' x_a in the
//    same order, then the self-antisymmetric coordinates].
// For a mirror-symmetric field the linearization commutes with M, so T A T^-1 is block
// diagonal: [A_ss 0; 0 A_aa]. The off-diagonal blocks (coupling) are reported with their norm
// relative to A, and whether they are zero within the error of A.
// Entries of A_ss in terms of A (mirror-symmetric A: A_LL = A_RR, A_LR = A_RL):
//   A_ss(phi, phi) = A_LL + A_LR (both wings),  A_ss(z, phi) = A_zL + A_zR = 2 A_zL,
//   A_ss(phi, z) = (A_Lz + A_Rz) / 2 = A_Lz,    A_aa(phi_a, phi_a) = A_LL - A_LR.
// Whether the antisymmetric flap offset phi_L - phi_R is neutral is a property of the model,
// not of this decomposition: A_aa's eigenvalues say it. On the free-pitch hawkmoth it is not
// neutral (averaged -3.7 and -35.5 1/s; Floquet multipliers 0.788 and 0.284: docs/FLOQUET.md,
// docs/theory/AVERAGING.md §8.2).
// Error propagation: |T A T^-1 - T A_exact T^-1| <= |T| A_error |T^-1| entrywise.
// Worked example (tests/averaging/test_stability.cpp, 8 states
// x = [z, phi_L, phi_R, theta, w, phi-dot_L, phi-dot_R, theta-dot]):
//   const auto spec = makePaperSymmetricCoordinates(8, 0, 1, 2, 3, 4, 5, 6, 7);
//   const SymmetricDecomposition d = decomposeSymmetric(a, spec);
//   d.symmetric_block.value (6 x 6, order z, phi, theta, w, phi-dot, theta-dot),
//   d.antisymmetric_stability.neutral_modes, d.coupling_relative.
#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "averaging/core/estimate.h"
#include "averaging/core/stability.h"

namespace flapbody::averaging {

/// One coordinate of the new set: a pair (left != right, both >= 0): its mean, with the
/// antisymmetric partner named antisymmetric_name; or a single coordinate x_left (right < 0).
struct MirrorCoordinate {
  std::string name;
  int left = -1;
  int right = -1;
  /// Name of (x_L - x_R) / 2 for a pair; empty: name + "_a".
  std::string antisymmetric_name;
  /// -1 where the mirror maps x_L to -x_R (axes of opposite sense): the pair's coordinates
  /// are then (x_L - x_R) / 2 (symmetric) and (x_L + x_R) / 2 (antisymmetric).
  int right_sign = 1;
  bool isPair() const { return right >= 0 && right != left; }
};

struct SymmetricCoordinateSpec {
  int dimension = 0;  ///< n of x
  /// The symmetric coordinates (pairs and in-plane singles), in the order wanted.
  std::vector<MirrorCoordinate> symmetric;
  /// Single coordinates that change sign under the mirror (roll, yaw, sway), right < 0.
  std::vector<MirrorCoordinate> antisymmetric;
};

/// The paper's 6 symmetric coordinates, in its order z, phi, theta, w, phi-dot, theta-dot, for
/// the indices in x of z, phi_L, phi_R, theta, w, phi-dot_L, phi-dot_R, theta-dot. Every other
/// coordinate of x must be added to the spec by the caller (n = 8 covers all).
SymmetricCoordinateSpec makePaperSymmetricCoordinates(int dimension, int z, int phi_left,
                                                      int phi_right, int theta, int w,
                                                      int phi_dot_left, int phi_dot_right,
                                                      int theta_dot);

struct SymmetricDecomposition {
  Eigen::MatrixXd transform;          ///< T (n x n), y = T x
  Eigen::MatrixXd inverse_transform;  ///< T^-1
  std::vector<std::string> names;     ///< names of y (symmetric, then antisymmetric)
  int symmetric_count = 0;
  int antisymmetric_count = 0;
  MatrixEstimate transformed;                        ///< T A T^-1 with |T| A_error |T^-1|
  MatrixEstimate symmetric_block;                    ///< A_ss (rows, cols symmetric)
  MatrixEstimate antisymmetric_block;                ///< A_aa
  Eigen::MatrixXd coupling_symmetric_antisymmetric;  ///< rows symmetric, cols antisymmetric
  Eigen::MatrixXd coupling_antisymmetric_symmetric;  ///< rows antisymmetric, cols symmetric
  /// max of the two coupling blocks' Frobenius norms, and that over |A|_F.
  double coupling_norm = 0;
  double coupling_relative = 0;
  /// Every coupling entry within its propagated error (+ rounding): block diagonal up to the
  /// accuracy of A.
  bool coupling_within_error = true;
  StabilityResult symmetric_stability;      ///< eigen-analysis of A_ss (names from the spec)
  StabilityResult antisymmetric_stability;  ///< of A_aa (whether the flap offset is neutral)
};

/// T, T A T^-1, its blocks and their eigenvalues. a: n x n (error may be empty). options: as
/// for analyzeJacobian; coordinate_names are replaced by the spec's names, label_scale (n, of
/// x; optional) is carried to the new coordinates (a pair gets the mean of its two scales).
/// Throws std::invalid_argument unless every coordinate of x is used exactly once (as a single
/// or in one pair).
SymmetricDecomposition decomposeSymmetric(const MatrixEstimate& a,
                                          const SymmetricCoordinateSpec& spec,
                                          const StabilityOptions& options = {});

/// One entry of a block with its error estimate.
struct BlockEntry {
  double value = 0;
  double error = 0;
};

/// A_ss(row, column), the symmetric coordinates named as in d.names; nullopt where either name
/// is not a symmetric coordinate.
std::optional<BlockEntry> findSymmetricEntry(const SymmetricDecomposition& d,
                                             const std::string& row, const std::string& column);

/// The paper's pitch entries of A_ss (its eq. 24 and Figures 1 and 2), in its numbering of
/// z, phi, theta, w, phi-dot, theta-dot: the pitch stiffness A_63 = d(theta-ddot)/d(theta), the
/// pitch damping A_66 = d(theta-ddot)/d(theta-dot) and the flap coupling A_62 =
/// d(theta-ddot)/d(phi). They are found by the symbols of the pitch and flap coordinates, so
/// they are the same entries wherever these stand in the block (a surge ahead of them shifts
/// every index).
struct PaperPitchEntries {
  BlockEntry A63;
  BlockEntry A66;
  std::optional<BlockEntry> A62;  ///< without a symmetric flap phi: none
};

/// nullopt where theta or theta-dot is not a symmetric coordinate (no body pitch).
std::optional<PaperPitchEntries> findPaperPitchEntries(const SymmetricDecomposition& d);

/// Multi-line report of the blocks, their eigenvalues and the coupling check.
std::string formatSymmetricDecomposition(const SymmetricDecomposition& d);

}  // namespace flapbody::averaging
