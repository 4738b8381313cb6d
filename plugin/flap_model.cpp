#include "plugin/flap_model.h"

#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>

#include "plugin/model_error.h"
#include "plugin/model_structure.h"

namespace flapbody {

namespace sb = SimTK;

struct FlapModel::Impl {
  ModelDescription description;
  BuildOptions options;
  sb::MultibodySystem system;
  sb::SimbodyMatterSubsystem matter{system};
  sb::GeneralForceSubsystem forces{system};
  sb::State default_state;

  std::map<std::string, sb::MobilizedBodyIndex> joint_mobilizer;
  std::vector<std::pair<std::string, int>> all_q_names;
  std::vector<std::string> state_names;
  std::vector<int> free_q, free_u;
  std::vector<WingInfo> wings;
  std::vector<const StrokeReversalHandler*> handlers;
  std::vector<sb::MobilizedBodyIndex> actuated;
  std::vector<std::string> actuated_names;
  const InputTorqueImpl* input = nullptr;
  const QuasiSteadyAeroImpl* aero = nullptr;
  double total_mass = 0;
  std::once_flag structure_once;
  std::unique_ptr<const ModelStructure> structure;

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
};

namespace {

std::string quote(const std::string& s) { return "'" + s + "'"; }

sb::Transform toTransform(const PoseDescription& p) {
  const auto& q = p.quaternion_wxyz;
  return sb::Transform(sb::Rotation(sb::Quaternion(q[0], q[1], q[2], q[3])),
                       sb::Vec3(p.xyz[0], p.xyz[1], p.xyz[2]));
}

sb::MassProperties toMassProperties(const LinkDescription& l) {
  if (!l.inertial) return sb::MassProperties(0, sb::Vec3(0), sb::Inertia(0));
  const InertialDescription& in = *l.inertial;
  const sb::Transform X_BC = toTransform(in.origin);
  const auto& I = in.inertia;
  // SimTK::Inertia takes (xx, yy, zz, xy, xz, yz), which is how we store it; URDF gives it
  // about the COM in the inertial frame C: re-express in B, then shift to the B origin.
  const sb::Inertia I_C(I[0], I[1], I[2], I[3], I[4], I[5]);
  const sb::Inertia I_Bc = I_C.reexpress(~X_BC.R());
  const sb::Inertia I_Bo = I_Bc.shiftFromMassCenter(X_BC.p(), in.mass);
  return sb::MassProperties(in.mass, X_BC.p(), I_Bo);
}

/// A rotation whose given axis (ZAxis or XAxis) is `axis`, with the remaining axes chosen
/// from the joint frame (first of x, y, z not parallel to the axis) so that the result
/// is deterministic and, for the planar joint, documented.
sb::Rotation alignAxis(const std::array<double, 3>& a, sb::CoordinateAxis which) {
  const sb::UnitVec3 n(a[0], a[1], a[2]);
  sb::Vec3 e1(0);
  for (int k = 0; k < 3; ++k) {
    sb::Vec3 c(0);
    c[k] = 1;
    sb::Vec3 t = c - sb::dot(c, sb::Vec3(n)) * sb::Vec3(n);
    if (t.norm() > 1e-6) {
      e1 = t / t.norm();
      break;
    }
  }
  const sb::Vec3 e2 = sb::cross(sb::Vec3(n), e1);
  sb::Mat33 m;
  if (which == sb::ZAxis) {  // columns: e1, e2 = n x e1, n
    m.col(0) = e1;
    m.col(1) = e2;
    m.col(2) = sb::Vec3(n);
  } else {  // X along n: columns n, e1, n x e1
    m.col(0) = sb::Vec3(n);
    m.col(1) = e1;
    m.col(2) = e2;
  }
  return sb::Rotation(m, true);
}

}  // namespace

FlapModel FlapModel::build(const ModelDescription& d, const BuildOptions& options) {
  FlapModel model;
  model.impl_ = std::make_shared<Impl>();
  Impl& m = *model.impl_;
  m.description = d;
  m.options = options;
  const ModelDescription& desc = m.description;
  const std::string& file = desc.file;

  for (const auto& f : options.fixed_joints)
    if (!desc.findJoint(f))
      throw ModelError(file, "--fix " + quote(f), "no joint of that name in the model");

  // The schedule per pitch joint, and the stroke parameters.
  std::map<std::string, const WingDescription*> pitch_of;
  for (const auto& w : desc.wings)
    if (w.schedule == PitchSchedule::Reversal) pitch_of[w.pitch_joint] = &w;
  const double alpha_m = desc.stroke ? desc.stroke->alpha_m : 0.0;

  // Tree: children of each link in file order.
  std::map<std::string, std::vector<const JointDescription*>> children;
  std::set<std::string> has_parent;
  for (const auto& j : desc.joints) {
    children[j.parent].push_back(&j);
    has_parent.insert(j.child);
  }
  std::map<std::string, const PitchScheduleMotionImpl*> motion_of;

  std::map<std::string, sb::MobilizedBodyIndex> link_body;
  sb::MobilizedBody& ground = m.matter.updGround();
  std::vector<std::pair<std::string, sb::MobilizedBody*>> stack;
  // The root: Ground if it is "world", else welded to Ground at the origin.
  const LinkDescription* root = desc.findLink(desc.root_link);
  if (!root) throw ModelError(file, "URDF", "has no root link");
  sb::MobilizedBody* root_body = &ground;
  if (desc.root_link != "world") {
    sb::MobilizedBody::Weld weld(ground, sb::Transform(), sb::Body::Rigid(toMassProperties(*root)),
                                 sb::Transform());
    root_body = &m.matter.updMobilizedBody(weld.getMobilizedBodyIndex());
  }
  link_body[desc.root_link] = root_body->getMobilizedBodyIndex();

  // Depth-first in file order, so q order follows the file.
  std::vector<const JointDescription*> order;
  std::function<void(const std::string&)> visit = [&](const std::string& link) {
    for (const JointDescription* j : children[link]) {
      // A description built in code skips the parser's tree checks: a joint met twice is a cycle.
      if (order.size() >= desc.joints.size())
        throw ModelError(file, "joint " + quote(j->name), "closes a cycle in the link tree");
      order.push_back(j);
      visit(j->child);
    }
  };
  visit(desc.root_link);

  for (const JointDescription* j : order) {
    sb::MobilizedBody& parent = m.matter.updMobilizedBody(link_body.at(j->parent));
    const LinkDescription* child = desc.findLink(j->child);
    const sb::Body::Rigid body(toMassProperties(*child));
    const sb::Transform X_PJ = toTransform(j->origin);
    sb::MobilizedBodyIndex ix;
    switch (j->type) {
      case JointType::Fixed: {
        sb::MobilizedBody::Weld mb(parent, X_PJ, body, sb::Transform());
        ix = mb.getMobilizedBodyIndex();
        break;
      }
      case JointType::Revolute:
      case JointType::Continuous: {
        const sb::Rotation R = alignAxis(j->axis, sb::ZAxis);
        sb::MobilizedBody::Pin mb(parent, X_PJ * sb::Transform(R), body, sb::Transform(R));
        ix = mb.getMobilizedBodyIndex();
        auto it = pitch_of.find(j->name);
        if (it != pitch_of.end()) {
          auto* impl = new PitchScheduleMotionImpl(m.matter, alpha_m, +1);
          sb::Motion::Custom motion(mb, impl);
          motion_of[j->name] = impl;
        }
        break;
      }
      case JointType::Prismatic: {
        const sb::Rotation R = alignAxis(j->axis, sb::XAxis);
        sb::MobilizedBody::Slider mb(parent, X_PJ * sb::Transform(R), body, sb::Transform(R));
        ix = mb.getMobilizedBodyIndex();
        break;
      }
      case JointType::Planar: {
        const sb::Rotation R = alignAxis(j->axis, sb::ZAxis);
        sb::MobilizedBody::Planar mb(parent, X_PJ * sb::Transform(R), body, sb::Transform(R));
        ix = mb.getMobilizedBodyIndex();
        break;
      }
      case JointType::Floating: {
        sb::MobilizedBody::Bushing mb(parent, X_PJ, body, sb::Transform());
        ix = mb.getMobilizedBodyIndex();
        break;
      }
    }
    link_body[j->child] = ix;
    m.joint_mobilizer[j->name] = ix;
    for (const auto& f : options.fixed_joints)
      if (f == j->name && j->type != JointType::Fixed)
        m.matter.updMobilizedBody(ix).lockByDefault(sb::Motion::Position);
  }

  // Masses, and the massless-leaf check (Simbody gives NaN accelerations silently).
  for (const auto& l : desc.links) {
    if (l.inertial) m.total_mass += l.inertial->mass;
    const bool leaf = children[l.name].empty();
    const bool massless = !l.inertial || l.inertial->mass == 0;
    if (leaf && massless && l.name != desc.root_link) {
      const JointDescription* j = desc.findJointByChild(l.name);
      if (j && j->type != JointType::Fixed)
        throw ModelError(file, "link " + quote(l.name),
                         "is a massless leaf body moved by joint " + quote(j->name) +
                             ": give it an <inertial> with positive mass, or make the joint fixed");
    }
  }

  sb::Force::Gravity(m.forces, m.matter, -sb::ZAxis, desc.environment.gravity);

  // Input torque on the actuated joints.
  InputSettings input;
  if (desc.stroke) {
    input.omega = desc.stroke->getOmega();
    input.amplitude = options.amplitude ? *options.amplitude : desc.stroke->amplitude.value_or(0.0);
    input.bias = desc.stroke->bias;
    input.harmonics_cos = desc.stroke->harmonics_cos;
    input.harmonics_sin = desc.stroke->harmonics_sin;
    for (const auto& a : desc.stroke->actuated) {
      m.actuated.push_back(m.joint_mobilizer.at(a));
      m.actuated_names.push_back(a);
    }
  }
  auto* input_impl = new InputTorqueImpl(m.forces, m.actuated, input);
  sb::Force::Custom(m.forces, input_impl);
  m.input = input_impl;

  // Wings: planform, quadrature, aerodynamic geometry.
  std::vector<AeroWing> aero_wings;
  for (const auto& w : desc.wings) {
    const std::string label = "<flapbody:wing name='" + w.name + "'>";
    WingInfo info;
    info.name = w.name;
    info.description = &w;
    try {
      info.planform = std::make_shared<BetaPlanform>(w.length, w.area, w.r1_hat, w.r2_hat);
    } catch (const std::invalid_argument& e) {
      throw ModelError(file, label, e.what());
    }
    info.wing_body = link_body.at(w.link);
    info.flap_mobilizer = m.joint_mobilizer.at(w.flap_joint);
    if (!w.pitch_joint.empty()) info.pitch_mobilizer = m.joint_mobilizer.at(w.pitch_joint);
    auto mit = motion_of.find(w.pitch_joint);
    if (mit != motion_of.end()) info.pitch_motion = mit->second;
    info.lift_slope = w.lift_slope_given
                          ? w.lift_slope
                          : calcLiftingLineLiftSlope(info.planform->getAspectRatio());
    const LinkDescription* wl = desc.findLink(w.link);
    info.mass = wl->inertial ? wl->inertial->mass : 0.0;

    AeroWing aw;
    aw.name = w.name;
    aw.wing_body = info.wing_body;
    aw.flap_body = info.flap_mobilizer;
    aw.flap_mobilizer = info.flap_mobilizer;
    const JointDescription* fj = desc.findJoint(w.flap_joint);
    if (fj->type == JointType::Prismatic)
      throw ModelError(file, label + " attribute flap_joint", "a flap joint must rotate");
    // Pin: the flap axis is the Z axis of the M frame, fixed in the flap body.
    const sb::Transform X_BM(alignAxis(fj->axis, sb::ZAxis));
    aw.flap_axis_in_flap_body = sb::UnitVec3(X_BM.R().z());
    aw.hinge_in_flap_body = X_BM.p();
    aw.lift_slope = info.lift_slope;
    const SpanQuadrature quad = makeSpanQuadrature(*info.planform, w.quadrature_nodes);
    for (size_t i = 0; i < quad.r.size(); ++i) {
      const double c = quad.chord[i];
      aw.r.push_back(quad.r[i]);
      aw.coefficient.push_back(0.5 * info.lift_slope * c * quad.weight[i]);
      aw.velocity_x.push_back((w.pitch_axis - w.velocity_point) * c);
      aw.force_x.push_back((w.pitch_axis - w.force_point) * c);
    }
    aero_wings.push_back(aw);
    m.wings.push_back(info);
  }
  if (options.with_aerodynamics && !aero_wings.empty()) {
    const auto& wind = desc.environment.wind;
    auto* aero_impl = new QuasiSteadyAeroImpl(m.matter, aero_wings, desc.environment.air_density,
                                              sb::Vec3(wind[0], wind[1], wind[2]));
    sb::Force::Custom(m.forces, aero_impl);
    m.aero = aero_impl;
  }

  // Stroke-reversal events. Time scale near T/10 so that event localization
  // (accuracy x time scale x window) is far below the flip's effect
  // (docs/theory/SIMBODY_ON_DEBIAN.md item 13).
  if (desc.stroke) m.system.setDefaultTimeScale(0.1 / desc.stroke->frequency);
  for (const auto& info : m.wings) {
    if (!info.pitch_motion) continue;
    for (int sign : {+1, -1}) {
      const double period = 1.0 / desc.stroke->frequency;
      auto* h = new StrokeReversalHandler(m.system, info.flap_mobilizer, *info.pitch_motion, sign,
                                          0.01, 0.02 * period);
      m.system.addEventHandler(h);
      m.handlers.push_back(h);
    }
  }

  m.default_state = m.system.realizeTopology();
  m.system.realizeModel(m.default_state);
  m.system.realize(m.default_state, sb::Stage::Instance);
  m.system.prescribe(m.default_state);

  // Names of every q and u, then the free ones in Simbody's order.
  std::map<int, std::string> q_name, u_name;
  for (const JointDescription* j : order) {
    const sb::MobilizedBody& mb = m.matter.getMobilizedBody(m.joint_mobilizer.at(j->name));
    const int q0 = mb.getFirstQIndex(m.default_state), u0 = mb.getFirstUIndex(m.default_state);
    std::vector<std::string> sub;
    switch (j->type) {
      case JointType::Fixed:
        break;
      case JointType::Planar:
        sub = {".rot", ".x", ".y"};
        break;
      case JointType::Floating:
        sub = {".rx", ".ry", ".rz", ".x", ".y", ".z"};
        break;
      default:
        sub = {""};
    }
    for (size_t k = 0; k < sub.size(); ++k) {
      q_name[q0 + static_cast<int>(k)] = j->name + sub[k];
      u_name[u0 + static_cast<int>(k)] = j->name + sub[k] + "_dot";
      m.all_q_names.emplace_back(j->name + sub[k], q0 + static_cast<int>(k));
    }
  }
  for (sb::QIndex q : m.matter.getFreeQIndex(m.default_state)) {
    m.free_q.push_back(q);
    m.state_names.push_back(q_name.at(q));
  }
  for (sb::UIndex u : m.matter.getFreeUIndex(m.default_state)) {
    m.free_u.push_back(u);
    m.state_names.push_back(u_name.at(u));
  }
  for (auto& w : m.wings)
    w.flap_u = m.matter.getMobilizedBody(w.flap_mobilizer).getFirstUIndex(m.default_state);

  // Validation at rest: finite accelerations, and name the joint whose are not.
  sb::State s = m.default_state;
  m.system.realize(s, sb::Stage::Acceleration);
  const sb::Vector& udot = s.getUDot();
  for (int i = 0; i < udot.size(); ++i) {
    if (std::isfinite(udot[i])) continue;
    std::string who = "u index " + std::to_string(i);
    for (const JointDescription* j : order) {
      const sb::MobilizedBody& mb = m.matter.getMobilizedBody(m.joint_mobilizer.at(j->name));
      const int u0 = mb.getFirstUIndex(s);
      if (i >= u0 && i < u0 + mb.getNumU(s)) who = "joint " + quote(j->name);
    }
    throw ModelError(file, who,
                     "acceleration is not finite at rest: its outboard subtree has no mass, or "
                     "no inertia about the joint axis");
  }
  return model;
}

const ModelDescription& FlapModel::getDescription() const { return impl_->description; }
const BuildOptions& FlapModel::getOptions() const { return impl_->options; }
const sb::MultibodySystem& FlapModel::getSystem() const { return impl_->system; }
const sb::SimbodyMatterSubsystem& FlapModel::getMatter() const { return impl_->matter; }
const sb::State& FlapModel::getDefaultState() const { return impl_->default_state; }
int FlapModel::getNumFreeQ() const { return static_cast<int>(impl_->free_q.size()); }
int FlapModel::getNumFreeU() const { return static_cast<int>(impl_->free_u.size()); }
const std::vector<std::string>& FlapModel::getStateNames() const { return impl_->state_names; }
const std::vector<int>& FlapModel::getFreeQIndices() const { return impl_->free_q; }
const std::vector<int>& FlapModel::getFreeUIndices() const { return impl_->free_u; }
const std::vector<std::pair<std::string, int>>& FlapModel::getAllQNames() const {
  return impl_->all_q_names;
}

int FlapModel::findStateIndex(const std::string& name) const {
  const auto& n = impl_->state_names;
  for (size_t i = 0; i < n.size(); ++i)
    if (n[i] == name) return static_cast<int>(i);
  std::string all;
  for (const auto& s : n) all += (all.empty() ? "" : ", ") + s;
  throw std::invalid_argument("unknown coordinate '" + name + "' (the state is: " + all + ")");
}

sb::Vector FlapModel::getStateVector(const sb::State& s) const {
  const int nq = getNumFreeQ(), nu = getNumFreeU();
  sb::Vector x(nq + nu);
  for (int i = 0; i < nq; ++i) x[i] = s.getQ()[impl_->free_q[i]];
  for (int i = 0; i < nu; ++i) x[nq + i] = s.getU()[impl_->free_u[i]];
  return x;
}

void FlapModel::setStateVector(sb::State& s, const sb::Vector& x) const {
  const int nq = getNumFreeQ(), nu = getNumFreeU();
  if (x.size() != nq + nu) throw std::invalid_argument("state vector has the wrong size");
  for (int i = 0; i < nq; ++i) s.updQ()[impl_->free_q[i]] = x[i];
  for (int i = 0; i < nu; ++i) s.updU()[impl_->free_u[i]] = x[nq + i];
}

sb::MobilizedBodyIndex FlapModel::findMobilizer(const std::string& joint) const {
  auto it = impl_->joint_mobilizer.find(joint);
  if (it == impl_->joint_mobilizer.end())
    throw std::invalid_argument("unknown joint '" + joint + "'");
  return it->second;
}

int FlapModel::getNumWings() const { return static_cast<int>(impl_->wings.size()); }
const WingInfo& FlapModel::getWing(int i) const { return impl_->wings.at(i); }

int FlapModel::getStrokeSign(const sb::State& s, int wing) const {
  const WingInfo& w = getWing(wing);
  if (w.pitch_motion) return w.pitch_motion->getSign(s);
  const double u = s.getU()[w.flap_u];
  return u >= 0 ? 1 : -1;
}

void FlapModel::setStrokeSign(sb::State& s, int wing, int sign) const {
  const WingInfo& w = getWing(wing);
  if (w.pitch_motion) flapbody::setStrokeSign(impl_->system, *w.pitch_motion, s, sign);
}

void FlapModel::setStrokeSigns(sb::State& s, const std::vector<int>& sign_per_wing) const {
  if (static_cast<int>(sign_per_wing.size()) != getNumWings())
    throw std::invalid_argument("setStrokeSigns: " + std::to_string(sign_per_wing.size()) +
                                " signs for " + std::to_string(getNumWings()) + " wings");
  bool changed = false;
  for (int w = 0; w < getNumWings(); ++w) {
    const PitchScheduleMotionImpl* motion = getWing(w).pitch_motion;
    const int sign = sign_per_wing[w];
    if (!motion || sign == 0 || motion->getSign(s) == (sign > 0 ? 1 : -1)) continue;
    motion->setSign(s, sign);
    changed = true;
  }
  if (changed) {
    impl_->system.realize(s, sb::Stage::Time);
    impl_->system.prescribe(s);
  }
}

double FlapModel::getWingPitch(const sb::State& s, int wing) const {
  const WingInfo& w = getWing(wing);
  if (!w.pitch_mobilizer.isValid()) return 0;
  return impl_->matter.getMobilizedBody(w.pitch_mobilizer).getOneQ(s, 0);
}

const std::vector<const StrokeReversalHandler*>& FlapModel::getReversalHandlers() const {
  return impl_->handlers;
}
const std::vector<sb::MobilizedBodyIndex>& FlapModel::getActuated() const {
  return impl_->actuated;
}
const std::vector<std::string>& FlapModel::getActuatedNames() const {
  return impl_->actuated_names;
}
const InputSettings& FlapModel::getInput(const sb::State& s) const {
  return impl_->input->getSettings(s);
}
InputSettings& FlapModel::updInput(sb::State& s) const { return impl_->input->updSettings(s); }
bool FlapModel::hasAerodynamics() const { return impl_->aero != nullptr; }

WingLoads FlapModel::calcWingLoads(const sb::State& s, int wing) const {
  if (!impl_->aero) return WingLoads{};
  return impl_->aero->calcWingLoads(s, wing);
}
void FlapModel::setAeroSpeedModel(sb::State& s, AeroSpeedModel model,
                                  const std::vector<int>& sigma_per_wing) const {
  if (model == AeroSpeedModel::Branch) {
    if (static_cast<int>(sigma_per_wing.size()) != getNumWings())
      throw std::invalid_argument("branch speed model: " + std::to_string(sigma_per_wing.size()) +
                                  " signs for " + std::to_string(getNumWings()) + " wings");
    for (int sigma : sigma_per_wing)
      if (sigma < -1 || sigma > 1)
        throw std::invalid_argument("branch speed model: sign " + std::to_string(sigma) +
                                    " is not +1, -1 or 0");
  }
  if (!impl_->aero) return;
  AeroSpeedSettings& settings = impl_->aero->updSpeedSettings(s);
  settings.model = model;
  settings.sigma = sigma_per_wing;
}

const AeroSpeedSettings& FlapModel::getAeroSpeedModel(const sb::State& s) const {
  static const AeroSpeedSettings kPhysical;
  return impl_->aero ? impl_->aero->getSpeedSettings(s) : kPhysical;
}

double FlapModel::getAirDensity() const { return impl_->description.environment.air_density; }
double FlapModel::getGravity() const { return impl_->description.environment.gravity; }
double FlapModel::getTotalMass() const { return impl_->total_mass; }

const ModelStructure& FlapModel::getStructure() const {
  std::call_once(impl_->structure_once, [this] {
    impl_->structure = std::make_unique<const ModelStructure>(calcModelStructure(*this));
  });
  return *impl_->structure;
}

}  // namespace flapbody
