#include "averaging/adapter/simbody_system.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <stdexcept>

#include "plugin/model_structure.h"
#include "plugin/state_derivative.h"

namespace flapbody::averaging {

namespace sb = SimTK;  // never `using namespace SimTK` where Eigen is visible

namespace {

/// The State and bookkeeping behind evaluate().
struct Evaluator {
  FlapModel model;  // a shared handle: keeps the system alive
  sb::State state;
  std::vector<int> switch_wing;  // wing of each switch
  std::vector<int> speed_sigma;  // per wing for the Branch speed model (0: |v_p|)

  Eigen::VectorXd evaluate(const Eigen::VectorXd& x, const std::vector<int>& sigma, double tau,
                           SpeedModel speed_model) {
    // Free q and u (written only where they differ: the callers move u at fixed q most of the
    // time, the exact pullback's flow, Y = f(tau = 1) - f(tau = 0) at one x), then the
    // branches (only a change re-prescribes the pitch q, once for all wings).
    setFreeState(model, state, x);
    setSwitchBranches(model, state, switch_wing, sigma);
    for (size_t k = 0; k < sigma.size(); ++k) speed_sigma[switch_wing[k]] = sigma[k];
    // Constant input and speed model (Stage::Dynamics).
    InputSettings& input = model.updInput(state);
    input.override_active = true;
    input.override_value = tau;
    model.setAeroSpeedModel(
        state,
        speed_model == SpeedModel::Branch ? AeroSpeedModel::Branch : AeroSpeedModel::Physical,
        speed_sigma);
    return calcFreeStateDerivative(model, state);
  }
};

}  // namespace

std::vector<int> getSwitchWings(const FlapModel& model) { return getReversalWings(model); }

SimbodyScales getScales(const FlapModel& model, const SimbodySystemOptions& options) {
  const ModelStructure& st = model.getStructure();
  SimbodyScales scales;
  scales.length = options.length_scale > 0 ? options.length_scale : st.length_scale;
  scales.rate = options.rate_scale > 0 ? options.rate_scale : st.rate_scale;
  return scales;
}

SwitchedMechanicalSystem makeSwitchedSystem(const FlapModel& model,
                                            const SimbodySystemOptions& options) {
  auto ev = std::make_shared<Evaluator>();
  ev->model = model;
  ev->state = model.getDefaultState();
  ev->switch_wing = getSwitchWings(model);
  ev->speed_sigma.assign(model.getNumWings(), 0);
  // The override stays on for the State's lifetime; realize once so that the first
  // evaluate starts from a realized State like every later one.
  model.updInput(ev->state).override_active = true;
  model.getSystem().realize(ev->state, sb::Stage::Acceleration);

  // Indices, units and scales from the model's structure (plugin/model_structure.h).
  const ModelStructure& st = model.getStructure();
  SwitchedMechanicalSystem sys;
  sys.nq = st.nq;
  sys.nu = st.nu;
  sys.names = model.getStateNames();
  for (const SwitchStructure& sw : st.switches) sys.switch_u.push_back(sw.flap_u - st.nq);
  for (const ActuatedStructure& a : st.actuated)
    if (a.u >= 0) sys.actuated_u.push_back(a.u - st.nq);
  const SimbodyScales ref = getScales(model, options);
  sys.scale = st.calcScales(ref.length, ref.rate);

  sys.evaluate = [ev](const Eigen::VectorXd& x, const std::vector<int>& sigma, double tau,
                      SpeedModel speed_model) { return ev->evaluate(x, sigma, tau, speed_model); };
  return sys;
}

int findCoordinate(const SwitchedMechanicalSystem& sys, const std::string& name) {
  for (size_t i = 0; i < sys.names.size(); ++i)
    if (sys.names[i] == name) return static_cast<int>(i);
  std::string all;
  for (const auto& n : sys.names) all += (all.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown coordinate '" + name + "' (the state is: " + all + ")");
}

Eigen::VectorXd getOperatingPoint(const SwitchedMechanicalSystem& sys, const CoordinateValues& at) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(sys.size());
  const std::vector<int> index = resolveCoordinates(at, sys.names, "operating point");
  for (size_t k = 0; k < at.size(); ++k) x[index[k]] = at[k].second;
  return x;
}

}  // namespace flapbody::averaging
