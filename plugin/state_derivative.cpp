#include "plugin/state_derivative.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

namespace flapbody {

namespace sb = SimTK;  // never `using namespace SimTK` where Eigen is visible

std::vector<int> getReversalWings(const FlapModel& model) {
  const std::vector<int>& free_u = model.getFreeUIndices();
  std::vector<int> wings;
  for (int w = 0; w < model.getNumWings(); ++w) {
    const WingInfo& wing = model.getWing(w);
    if (wing.pitch_motion && std::find(free_u.begin(), free_u.end(), wing.flap_u) != free_u.end())
      wings.push_back(w);
  }
  return wings;
}

void setFreeState(const FlapModel& model, sb::State& s, const Eigen::VectorXd& x) {
  const int nq = model.getNumFreeQ(), nu = model.getNumFreeU();
  if (x.size() != nq + nu)
    throw std::invalid_argument("setFreeState: x has " + std::to_string(x.size()) +
                                " entries, the model's state " + std::to_string(nq + nu));
  const std::vector<int>& free_q = model.getFreeQIndices();
  const std::vector<int>& free_u = model.getFreeUIndices();
  auto differs = [](double a, double b) { return std::memcmp(&a, &b, sizeof(double)) != 0; };
  const sb::Vector& q_now = s.getQ();
  bool q_changed = false;
  for (int i = 0; i < nq && !q_changed; ++i) q_changed = differs(q_now[free_q[i]], x[i]);
  if (q_changed) {
    sb::Vector& q = s.updQ();
    for (int i = 0; i < nq; ++i) q[free_q[i]] = x[i];
  }
  const sb::Vector& u_now = s.getU();
  bool u_changed = false;
  for (int i = 0; i < nu && !u_changed; ++i) u_changed = differs(u_now[free_u[i]], x[nq + i]);
  if (u_changed) {
    sb::Vector& u = s.updU();
    for (int i = 0; i < nu; ++i) u[free_u[i]] = x[nq + i];
  }
}

void setSwitchBranches(const FlapModel& model, sb::State& s, const std::vector<int>& wings,
                       const std::vector<int>& sigma) {
  if (sigma.size() != wings.size())
    throw std::invalid_argument("setSwitchBranches: sigma has " + std::to_string(sigma.size()) +
                                " entries, the model " + std::to_string(wings.size()) +
                                " switches");
  std::vector<int> sign(model.getNumWings(), 0);
  for (size_t k = 0; k < sigma.size(); ++k) {
    if (sigma[k] != 1 && sigma[k] != -1)
      throw std::invalid_argument("setSwitchBranches: sigma entry " + std::to_string(sigma[k]) +
                                  " is not +1 or -1");
    sign[wings[k]] = sigma[k];
  }
  model.setStrokeSigns(s, sign);
}

Eigen::VectorXd calcFreeStateDerivative(const FlapModel& model, sb::State& s) {
  model.getSystem().realize(s, sb::Stage::Acceleration);
  const int nq = model.getNumFreeQ(), nu = model.getNumFreeU();
  const std::vector<int>& free_q = model.getFreeQIndices();
  const std::vector<int>& free_u = model.getFreeUIndices();
  Eigen::VectorXd f(nq + nu);
  const sb::Vector& qdot = s.getQDot();
  for (int i = 0; i < nq; ++i) f[i] = qdot[free_q[i]];
  const sb::Vector& udot = s.getUDot();
  for (int i = 0; i < nu; ++i) f[nq + i] = udot[free_u[i]];
  return f;
}

}  // namespace flapbody
