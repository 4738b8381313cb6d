#include "averaging/core/switched_mechanical_system.h"

#include <stdexcept>
#include <string>

namespace flapbody::averaging {

namespace {

void checkSystem(const SwitchedMechanicalSystem& sys, const Eigen::VectorXd& x) {
  if (!sys.evaluate) throw std::invalid_argument("SwitchedMechanicalSystem: no evaluate function");
  if (sys.nq < 0 || sys.nu < 1) {
    throw std::invalid_argument("SwitchedMechanicalSystem: need nq >= 0 and nu >= 1");
  }
  if (x.size() != sys.size()) {
    throw std::invalid_argument("SwitchedMechanicalSystem: state has size " +
                                std::to_string(x.size()) + ", expected " +
                                std::to_string(sys.size()));
  }
  for (int k : sys.switch_u) {
    if (k < 0 || k >= sys.nu) {
      throw std::invalid_argument("SwitchedMechanicalSystem: switch index " + std::to_string(k) +
                                  " out of range");
    }
  }
}

void checkBranch(const SwitchedMechanicalSystem& sys, const std::vector<int>& sigma) {
  if (sigma.size() != sys.switch_u.size()) {
    throw std::invalid_argument("SwitchedMechanicalSystem: branch has " +
                                std::to_string(sigma.size()) + " entries, expected " +
                                std::to_string(sys.switch_u.size()));
  }
  for (int s : sigma) {
    if (s != 1 && s != -1) {
      throw std::invalid_argument("SwitchedMechanicalSystem: branch entries must be +1 or -1");
    }
  }
}

Eigen::VectorXd evaluateChecked(const SwitchedMechanicalSystem& sys, const Eigen::VectorXd& x,
                                const std::vector<int>& sigma, double tau, SpeedModel model) {
  Eigen::VectorXd f = sys.evaluate(x, sigma, tau, model);
  if (f.size() != sys.size()) {
    throw std::runtime_error("SwitchedMechanicalSystem: evaluate returned size " +
                             std::to_string(f.size()) + ", expected " + std::to_string(sys.size()));
  }
  return f;
}

// Mean over the branches of listSurfaceBranches.
template <typename BranchFunction>
Eigen::VectorXd calcSurfaceMean(const SwitchedMechanicalSystem& sys, const Eigen::VectorXd& x,
                                BranchFunction&& branch_value) {
  const auto branches = listSurfaceBranches(sys.nq, sys.switch_u, x);
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(sys.size());
  for (const auto& sigma : branches) sum += branch_value(sigma);
  return sum / static_cast<double>(branches.size());
}

}  // namespace

std::vector<std::vector<int>> listSurfaceBranches(int nq, const std::vector<int>& switch_u,
                                                  const Eigen::VectorXd& x) {
  const int m = static_cast<int>(switch_u.size());
  std::vector<int> sigma(m, 1);
  std::vector<int> on_surface;
  for (int k = 0; k < m; ++k) {
    const double v = x(nq + switch_u[k]);
    if (v > 0) {
      sigma[k] = 1;
    } else if (v < 0) {
      sigma[k] = -1;
    } else {
      on_surface.push_back(k);
    }
  }
  std::vector<std::vector<int>> branches;
  const int combinations = 1 << on_surface.size();
  for (int c = 0; c < combinations; ++c) {
    for (size_t i = 0; i < on_surface.size(); ++i) sigma[on_surface[i]] = ((c >> i) & 1) ? -1 : 1;
    branches.push_back(sigma);
  }
  return branches;
}

Eigen::VectorXd calcDrift(const SwitchedMechanicalSystem& sys, const Eigen::VectorXd& x,
                          SpeedModel model) {
  checkSystem(sys, x);
  return calcSurfaceMean(sys, x, [&](const std::vector<int>& sigma) {
    return evaluateChecked(sys, x, sigma, 0.0, model);
  });
}

Eigen::VectorXd calcControl(const SwitchedMechanicalSystem& sys, const Eigen::VectorXd& x) {
  checkSystem(sys, x);
  return calcSurfaceMean(sys, x, [&](const std::vector<int>& sigma) {
    return Eigen::VectorXd(evaluateChecked(sys, x, sigma, 1.0, SpeedModel::Physical) -
                           evaluateChecked(sys, x, sigma, 0.0, SpeedModel::Physical));
  });
}

Eigen::VectorXd calcBranchDrift(const SwitchedMechanicalSystem& sys, const Eigen::VectorXd& x,
                                const std::vector<int>& sigma, SpeedModel model) {
  checkSystem(sys, x);
  checkBranch(sys, sigma);
  return evaluateChecked(sys, x, sigma, 0.0, model);
}

Eigen::VectorXd calcBranchControl(const SwitchedMechanicalSystem& sys, const Eigen::VectorXd& x,
                                  const std::vector<int>& sigma) {
  checkSystem(sys, x);
  checkBranch(sys, sigma);
  return evaluateChecked(sys, x, sigma, 1.0, SpeedModel::Physical) -
         evaluateChecked(sys, x, sigma, 0.0, SpeedModel::Physical);
}

}  // namespace flapbody::averaging
