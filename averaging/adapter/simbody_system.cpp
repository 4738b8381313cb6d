#include "averaging/adapter/simbody_system.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <stdexcept>

#include "plugin/hover_figures.h"
#include "plugin/state_derivative.h"

namespace flapbody::averaging {

namespace sb = SimTK;  // never `using namespace SimTK` where Eigen is visible

namespace {

/// Position of system index `i` in `list`, or -1.
int indexIn(const std::vector<int>& list, int i) {
  const auto it = std::find(list.begin(), list.end(), i);
  return it == list.end() ? -1 : static_cast<int>(it - list.begin());
}

/// Which system q and u indices are translations (m, m/s) rather than angles.
void findTranslations(const FlapModel& model, std::set<int>& q_translation,
                      std::set<int>& u_translation) {
  const sb::State& s = model.getDefaultState();
  for (const JointDescription& j : model.getDescription().joints) {
    std::vector<int> offsets;  // translational mobilities of the joint, in q (= u) order
    switch (j.type) {
      case JointType::Prismatic:
        offsets = {0};
        break;
      case JointType::Planar:
        offsets = {1, 2};
        break;  // (rot, x, y)
      case JointType::Floating:
        offsets = {3, 4, 5};
        break;  // (rx, ry, rz, x, y, z), u = q-dot
      default:
        break;
    }
    if (offsets.empty()) continue;
    const sb::MobilizedBody& mb = model.getMatter().getMobilizedBody(model.findMobilizer(j.name));
    for (int k : offsets) {
      q_translation.insert(mb.getFirstQIndex(s) + k);
      u_translation.insert(mb.getFirstUIndex(s) + k);
    }
  }
}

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
  SimbodyScales scales;
  double longest_wing = 0;
  for (int w = 0; w < model.getNumWings(); ++w)
    longest_wing = std::max(longest_wing, model.getWing(w).description->length);
  scales.length =
      options.length_scale > 0 ? options.length_scale : (longest_wing > 0 ? longest_wing : 1.0);
  if (options.rate_scale > 0) {
    scales.rate = options.rate_scale;
  } else {
    const HoverFigures h = calcHoverFigures(model);
    const double g = model.getGravity();
    if (h.available && std::isfinite(h.flap_rate_amplitude) && h.flap_rate_amplitude > 0)
      scales.rate = h.flap_rate_amplitude;
    else if (g > 0)
      scales.rate = std::sqrt(g / scales.length);
    else
      scales.rate = 1;
  }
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

  SwitchedMechanicalSystem sys;
  const std::vector<int>& free_q = model.getFreeQIndices();
  const std::vector<int>& free_u = model.getFreeUIndices();
  sys.nq = model.getNumFreeQ();
  sys.nu = model.getNumFreeU();
  sys.names = model.getStateNames();
  for (int w : ev->switch_wing) sys.switch_u.push_back(indexIn(free_u, model.getWing(w).flap_u));
  for (sb::MobilizedBodyIndex ix : model.getActuated()) {
    const int u = model.getMatter().getMobilizedBody(ix).getFirstUIndex(ev->state);
    const int k = indexIn(free_u, u);
    if (k >= 0) sys.actuated_u.push_back(k);
  }

  const SimbodyScales ref = getScales(model, options);
  std::set<int> q_translation, u_translation;
  findTranslations(model, q_translation, u_translation);
  sys.scale.resize(sys.size());
  for (int i = 0; i < sys.nq; ++i) sys.scale[i] = q_translation.count(free_q[i]) ? ref.length : 1.0;
  for (int i = 0; i < sys.nu; ++i)
    sys.scale[sys.nq + i] = (u_translation.count(free_u[i]) ? ref.length : 1.0) * ref.rate;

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

std::pair<std::string, double> parseAssignment(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("'" + text + "' is not NAME=VALUE");
  const std::string name = text.substr(0, eq), value = text.substr(eq + 1);
  double v = 0;
  size_t used = 0;
  try {
    v = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size() || !std::isfinite(v))
    throw std::invalid_argument("'" + text + "': the value '" + value +
                                "' is not a finite number (SI units: rad, m, rad/s, m/s)");
  return {name, v};
}

Eigen::VectorXd getOperatingPoint(const SwitchedMechanicalSystem& sys,
                                  const std::vector<std::string>& at) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(sys.size());
  std::set<std::string> given;
  for (const std::string& a : at) {
    const auto [name, value] = parseAssignment(a);
    const int i = findCoordinate(sys, name);
    if (!given.insert(name).second)
      throw std::invalid_argument("coordinate '" + name + "' is set twice");
    x[i] = value;
  }
  return x;
}

}  // namespace flapbody::averaging
