#pragma once
// The control-affine mechanical system the averaging works on, as plain callables (Eigen
// only), with the stroke-reversal switch made explicit (docs/theory/AVERAGING.md
// §2 and §5.2).
//
//   x = [q; u] (dimension nq + nu), x-dot = Z(x) + Y(x) tau  (paper eq. 6),
//   Y(x) = [0; b(q)] with b = M^-1 B (independent of u),
// where the wing pitch, and with it Z and b, depends on the branch sigma: one entry +1/-1 per
// switching velocity (each wing's flap rate phi-dot). The physical model uses
// sigma_k = sign(u[switch_u[k]]); exactly on a switching surface (u[switch_u[k]] == 0) a
// quantity is the mean of its one-sided limits, and where several switches sit on their
// surfaces at once, the mean over all 2^m sign combinations of those m switches (this is
// the mean over the orders of the switches and keeps left-right symmetry).
//
// Two speed models (how the strip speed |v_p| of the aerodynamics is taken):
//   Physical: |v_p| itself (the model as simulated),
//   Branch:   sigma (v_p . e_s), e_s the strip's unit flapping direction: each branch field is
//             then exactly quadratic in u (docs/theory/AVERAGING.md §5.2), the basis of the
//             series method's
//             `one-sided` and `smoothed` constructions.
// The Simbody adapter (averaging/adapter) fills this from a FlapModel; tests fill it with
// analytic switched systems.
#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

namespace flapbody::averaging {

enum class SpeedModel { Physical, Branch };

struct SwitchedMechanicalSystem {
  int nq = 0;                      ///< positions
  int nu = 0;                      ///< velocities
  std::vector<std::string> names;  ///< nq + nu coordinate names (q names, then u names)
  std::vector<int> switch_u;       ///< indices into u (0..nu-1) of the switching velocities
  std::vector<int> actuated_u;     ///< indices into u of the actuated joints (information)

  /// f(x, sigma, tau, model): x-dot (dimension nq + nu) at state x with the branch sigma
  /// forced (size switch_u.size(), entries +1/-1, regardless of the signs in x), constant
  /// input tau on every actuated joint, and the given speed model. Need not be re-entrant
  /// (the Simbody adapter reuses one State): call it from one thread.
  std::function<Eigen::VectorXd(const Eigen::VectorXd& x, const std::vector<int>& sigma, double tau,
                                SpeedModel model)>
      evaluate;

  /// Per-coordinate scales (nq + nu, > 0) for finite-difference steps.
  Eigen::VectorXd scale;

  int size() const { return nq + nu; }
};

/// The branches that the surface rule averages over at x: sigma_k = sign(u[switch_u[k]]) off
/// the surfaces, and both signs for every switch sitting exactly on its surface (2^m branches
/// for m such switches). nq: positions in x; switch_u: indices into u.
std::vector<std::vector<int>> listSurfaceBranches(int nq, const std::vector<int>& switch_u,
                                                  const Eigen::VectorXd& x);

/// Z(x) of the physical model with sigma from the signs of x (means on the surfaces).
Eigen::VectorXd calcDrift(const SwitchedMechanicalSystem& sys, const Eigen::VectorXd& x,
                          SpeedModel model = SpeedModel::Physical);
/// Y(x) = f(x, tau = 1) - f(x, tau = 0), same branch rule.
Eigen::VectorXd calcControl(const SwitchedMechanicalSystem& sys, const Eigen::VectorXd& x);
/// The branch field Z_sigma (or Y_sigma with tau = 1 minus tau = 0) with sigma forced.
Eigen::VectorXd calcBranchDrift(const SwitchedMechanicalSystem& sys, const Eigen::VectorXd& x,
                                const std::vector<int>& sigma, SpeedModel model);
Eigen::VectorXd calcBranchControl(const SwitchedMechanicalSystem& sys, const Eigen::VectorXd& x,
                                  const std::vector<int>& sigma);

}  // namespace flapbody::averaging
