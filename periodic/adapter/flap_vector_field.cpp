#include "periodic/adapter/flap_vector_field.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "plugin/model_structure.h"
#include "plugin/state_derivative.h"

namespace flapbody::periodic {

namespace sb = SimTK;  // never `using namespace SimTK` where Eigen is visible

struct FlapVectorField::Impl {
  FlapModel model;
  FlapFieldOptions options;
  sb::State state;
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
  m.nq = model.getNumFreeQ();
  m.nu = model.getNumFreeU();
  m.names = model.getStateNames();
  m.omega = 2 * sb::Pi * desc.stroke->frequency;
  // The model's own schedule: no override (the averaging adapter's constant-input trick is
  // not wanted here), the physical strip speed (the default).
  model.updInput(m.state).override_active = false;
  // Indices and scales from the model's structure (plugin/model_structure.h).
  const ModelStructure& st = model.getStructure();
  for (const SwitchStructure& sw : st.switches) {
    m.switch_wing.push_back(sw.wing);
    m.switch_x.push_back(sw.flap_u);
    m.switch_q.push_back(sw.flap_q);
  }
  for (const ActuatedStructure& a : st.actuated)
    if (a.u >= 0) m.actuated_q.push_back(st.findPartner(a.u));
  model.getSystem().realize(m.state, sb::Stage::Acceleration);
  m.rate = options.rate_scale > 0 ? options.rate_scale : st.rate_scale;
  m.scale =
      st.calcScales(options.length_scale > 0 ? options.length_scale : st.length_scale, m.rate);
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
