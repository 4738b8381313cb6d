#pragma once
// Minimum-cost assignment (the Hungarian method with potentials, shortest augmenting paths):
// rows are paired with columns, each at most once, so that the summed cost is least. Used to
// pair Floquet multipliers with averaged eigenvalues and, in eigenvalue_bounds.h, the
// eigenvalues of a perturbed matrix with the unperturbed ones (a cluster of m eigenvalues gets m
// partners, never one partner twice).
// Worked example: cost = [[4, 1], [2, 3]] gives assignment {1, 0} (total 3, not 7).
#include <Eigen/Dense>
#include <vector>

namespace flapbody::linalg {

/// For a rectangular cost matrix (rows n, columns m; finite entries): assignment[i] = the
/// column of row i, or -1 when n > m and row i is left out. Exact. Throws
/// std::invalid_argument on a non-finite cost.
std::vector<int> minimumCostAssignment(const Eigen::MatrixXd& cost);

}  // namespace flapbody::linalg
