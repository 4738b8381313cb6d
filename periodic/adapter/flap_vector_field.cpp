#include "periodic/adapter/flap_vector_field.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "plugin/hover_figures.h"
#include "plugin/state_derivative.h"

namespace flapbody::periodic {

namespace sb = SimTK;  // never `using namespace SimTK` where Eigen is visible

namespace {

int indexIn(const std::vector<int>& list, int i) {
  const auto it = std::find(list.begin(), list.end(), i);
  return it == list.end() ? -1 : static_cast<int>(it - list.begin());
}

/// System q indices of translational mobilities (m rather than rad); u indices equal q's
/// offsets within a joint for the joints used here (prismatic, planar, floating: u = q-dot).
void findTranslations(const FlapModel& model, std::set<int>& q_translation,
                      std::set<int>& u_translation) {
  const sb::State& s = model.getDefaultState();
  for (const JointDescription& j : model.getDescription().joints) {
    std::vector<int> offsets;
    switch (j.type) {
      case JointType::Prismatic:
        offsets = {0};
        break;
      case JointType::Planar:
        offsets = {1, 2};
        break;
      case JointType::Floating:
        offsets = {3, 4, 5};
        break;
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

}  // namespace

struct FlapVectorField::Impl {
  FlapModel model;
  FlapFieldOptions options;
  sb::State state;
  std::vector<int> free_q, free_u;
  std::vector<int> switch_wing, switch_x, switch_q, actuated_q;
  std::vector<std::string> names;
  Eigen::VectorXd scale;
  int nq = 0, nu = 0;
  double omega = 0;
  double rate = 1;
  long evaluations = 0;

  void set(double t, const Eigen::VectorXd& x, const std::vector<int>& sigma) {
    state.setTime(t);
    setFreeState(model, state, x);
    // Only a change re-prescribes the pitch q (once for all wings, Stage::Time).
    setSwitchBranches(model, state, switch_wing, sigma);
  }

  Eigen::VectorXd derivative() {
    ++evaluations;
    return calcFreeStateDerivative(model, state);
  }
};

FlapVectorField::FlapVectorField(const FlapModel& model, const FlapFieldOptions& options)
    : impl_(std::make_shared<Impl>()) {
  Impl& m = *impl_;
  const auto& desc = model.getDescription();
  if (!desc.stroke || !(desc.stroke->frequency > 0))
    throw std::invalid_argument(
        "model '" + desc.name +
        "' has no stroke frequency (flapbody:stroke): no period to analyse");
  m.model = model;
  m.options = options;
  m.state = model.getDefaultState();
  m.free_q = model.getFreeQIndices();
  m.free_u = model.getFreeUIndices();
  m.nq = model.getNumFreeQ();
  m.nu = model.getNumFreeU();
  m.names = model.getStateNames();
  m.omega = 2 * sb::Pi * desc.stroke->frequency;
  // The model's own schedule: no override (the averaging adapter's constant-input trick is
  // not wanted here), the physical strip speed (the default).
  model.updInput(m.state).override_active = false;
  m.switch_wing = getReversalWings(model);
  for (int w : m.switch_wing) {
    const WingInfo& wing = model.getWing(w);
    m.switch_x.push_back(m.nq + indexIn(m.free_u, wing.flap_u));
    const int q = model.getMatter().getMobilizedBody(wing.flap_mobilizer).getFirstQIndex(m.state);
    m.switch_q.push_back(indexIn(m.free_q, q));
  }
  for (sb::MobilizedBodyIndex ix : model.getActuated()) {
    const int q = model.getMatter().getMobilizedBody(ix).getFirstQIndex(m.state);
    const int k = indexIn(m.free_q, q);
    if (k >= 0) m.actuated_q.push_back(k);
  }
  model.getSystem().realize(m.state, sb::Stage::Acceleration);

  // Scales (file comment).
  double longest_wing = 0;
  for (int w = 0; w < model.getNumWings(); ++w)
    longest_wing = std::max(longest_wing, model.getWing(w).description->length);
  const double L =
      options.length_scale > 0 ? options.length_scale : (longest_wing > 0 ? longest_wing : 1.0);
  double rate = 1;
  if (options.rate_scale > 0) {
    rate = options.rate_scale;
  } else {
    const HoverFigures h = calcHoverFigures(model);
    const double g = model.getGravity();
    if (h.available && std::isfinite(h.flap_rate_amplitude) && h.flap_rate_amplitude > 0)
      rate = h.flap_rate_amplitude;
    else if (g > 0)
      rate = std::sqrt(g / L);
  }
  m.rate = rate;
  std::set<int> q_translation, u_translation;
  findTranslations(model, q_translation, u_translation);
  m.scale.resize(m.nq + m.nu);
  for (int i = 0; i < m.nq; ++i) m.scale[i] = q_translation.count(m.free_q[i]) ? L : 1.0;
  for (int i = 0; i < m.nu; ++i)
    m.scale[m.nq + i] = (u_translation.count(m.free_u[i]) ? L : 1.0) * rate;
}

const FlapModel& FlapVectorField::getModel() const { return impl_->model; }
int FlapVectorField::size() const { return impl_->nq + impl_->nu; }
int FlapVectorField::getNumFreeQ() const { return impl_->nq; }
const std::vector<std::string>& FlapVectorField::getNames() const { return impl_->names; }
const Eigen::VectorXd& FlapVectorField::getScale() const { return impl_->scale; }
double FlapVectorField::getRateScale() const { return impl_->rate; }
double FlapVectorField::getOmega() const { return impl_->omega; }
double FlapVectorField::getPeriod() const { return 2 * sb::Pi / impl_->omega; }
double FlapVectorField::getAmplitude() const {
  return impl_->model.getInput(impl_->state).amplitude;
}
void FlapVectorField::setAmplitude(double U) {
  if (!std::isfinite(U))
    throw std::invalid_argument("FlapVectorField: the input amplitude U is not finite");
  impl_->model.updInput(impl_->state).amplitude = U;
}
double FlapVectorField::getTorque(double t) const {
  return impl_->model.getInput(impl_->state).calcTorque(t);
}
int FlapVectorField::getNumSwitches() const { return static_cast<int>(impl_->switch_wing.size()); }
const std::vector<int>& FlapVectorField::getSwitchWings() const { return impl_->switch_wing; }
const std::vector<int>& FlapVectorField::getSwitchIndex() const { return impl_->switch_x; }
const std::vector<int>& FlapVectorField::getSwitchAngleIndex() const { return impl_->switch_q; }
const std::vector<int>& FlapVectorField::getActuatedQIndex() const { return impl_->actuated_q; }

Eigen::VectorXd FlapVectorField::evaluate(double t, const Eigen::VectorXd& x,
                                          const std::vector<int>& sigma) {
  impl_->set(t, x, sigma);
  return impl_->derivative();
}

double FlapVectorField::switching(int k, double, const Eigen::VectorXd& x) const {
  return x[impl_->switch_x.at(k)];
}

sb::State FlapVectorField::makeState(double t, const Eigen::VectorXd& x,
                                     const std::vector<int>& sigma) const {
  Impl& m = *impl_;
  sb::State saved = m.state;  // keep this field's State as it was
  m.set(t, x, sigma);
  m.model.getSystem().realize(m.state, sb::Stage::Velocity);
  sb::State out = m.state;
  m.state = saved;
  return out;
}

long FlapVectorField::getEvaluations() const { return impl_->evaluations; }

FlapVectorField FlapVectorField::cloneForThread() const {
  const FlapModel copy = FlapModel::build(impl_->model.getDescription(), impl_->model.getOptions());
  FlapVectorField field(copy, impl_->options);
  field.setAmplitude(getAmplitude());
  return field;
}

SwitchedOde makeSwitchedOde(const FlapVectorField& field) {
  SwitchedOde ode;
  ode.dimension = field.size();
  ode.switches = field.getNumSwitches();
  FlapVectorField f = field;  // shares the Impl (and its State)
  ode.derivative = [f](double t, const Eigen::VectorXd& x, const std::vector<int>& sigma,
                       Eigen::VectorXd& xdot) mutable { xdot = f.evaluate(t, x, sigma); };
  ode.switching_function = [f](int k, double t, const Eigen::VectorXd& x) {
    return f.switching(k, t, x);
  };
  return ode;
}

}  // namespace flapbody::periodic
