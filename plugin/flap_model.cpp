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

/// The link tree of a description: the joints below each link in file order, and every joint in
/// depth-first order from the root, so that the q order follows the file.
struct LinkTree {
  std::map<std::string, std::vector<const JointDescription*>> children;
  std::vector<const JointDescription*> order;

  bool isLeaf(const std::string& link) const {
    auto it = children.find(link);
    return it == children.end() || it->second.empty();
  }
};

void checkFixedJointsExist(const ModelDescription& desc, const BuildOptions& options) {
  for (const auto& f : options.fixed_joints)
    if (!desc.findJoint(f))
      throw ModelError(desc.file, "fixed joint " + quote(f), "no joint of that name in the model");
}

LinkTree walkLinkTree(const ModelDescription& desc) {
  LinkTree tree;
  for (const auto& j : desc.joints) tree.children[j.parent].push_back(&j);
  if (!desc.findLink(desc.root_link)) throw ModelError(desc.file, "URDF", "has no root link");
  std::function<void(const std::string&)> visit = [&](const std::string& link) {
    auto it = tree.children.find(link);
    if (it == tree.children.end()) return;
    for (const JointDescription* j : it->second) {
      // A description built in code skips the parser's tree checks: a joint met twice is a cycle.
      if (tree.order.size() >= desc.joints.size())
        throw ModelError(desc.file, "joint " + quote(j->name), "closes a cycle in the link tree");
      tree.order.push_back(j);
      visit(j->child);
    }
  };
  visit(desc.root_link);
  return tree;
}

/// The Simbody bodies of the links and joints, and the pitch-schedule motions of the pitch
/// joints with schedule="reversal".
struct Mobilizers {
  std::map<std::string, sb::MobilizedBodyIndex> link_body;
  std::map<std::string, sb::MobilizedBodyIndex> joint_mobilizer;
  std::map<std::string, const PitchScheduleMotionImpl*> motion_of;
};

/// The root is Ground if it is "world", else a body welded to Ground at the origin.
sb::MobilizedBodyIndex addRootBody(sb::SimbodyMatterSubsystem& matter,
                                   const ModelDescription& desc) {
  sb::MobilizedBody& ground = matter.updGround();
  if (desc.root_link == "world") return ground.getMobilizedBodyIndex();
  const sb::Body::Rigid body(toMassProperties(*desc.findLink(desc.root_link)));
  sb::MobilizedBody::Weld weld(ground, sb::Transform(), body, sb::Transform());
  return weld.getMobilizedBodyIndex();
}

/// One joint as a Simbody mobilizer. Pin and planar joints turn about the Z axis of their M frame,
/// sliders move along its X axis, so the URDF axis becomes that axis of M (and of F).
sb::MobilizedBodyIndex addJointMobilizer(sb::MobilizedBody& parent, const JointDescription& j,
                                         const sb::Body::Rigid& body) {
  const sb::Transform X_PJ = toTransform(j.origin);
  switch (j.type) {
    case JointType::Fixed:
      return sb::MobilizedBody::Weld(parent, X_PJ, body, sb::Transform()).getMobilizedBodyIndex();
    case JointType::Revolute:
    case JointType::Continuous: {
      const sb::Rotation R = alignAxis(j.axis, sb::ZAxis);
      return sb::MobilizedBody::Pin(parent, X_PJ * sb::Transform(R), body, sb::Transform(R))
          .getMobilizedBodyIndex();
    }
    case JointType::Prismatic: {
      const sb::Rotation R = alignAxis(j.axis, sb::XAxis);
      return sb::MobilizedBody::Slider(parent, X_PJ * sb::Transform(R), body, sb::Transform(R))
          .getMobilizedBodyIndex();
    }
    case JointType::Planar: {
      const sb::Rotation R = alignAxis(j.axis, sb::ZAxis);
      return sb::MobilizedBody::Planar(parent, X_PJ * sb::Transform(R), body, sb::Transform(R))
          .getMobilizedBodyIndex();
    }
    case JointType::Floating:
      return sb::MobilizedBody::Bushing(parent, X_PJ, body, sb::Transform())
          .getMobilizedBodyIndex();
  }
  return sb::MobilizedBodyIndex();
}

Mobilizers addMobilizers(sb::SimbodyMatterSubsystem& matter, const ModelDescription& desc,
                         const LinkTree& tree) {
  // The schedule per pitch joint: those joints are prescribed (eta = alpha_m, pi - alpha_m).
  std::set<std::string> scheduled;
  for (const auto& w : desc.wings)
    if (w.schedule == PitchSchedule::Reversal) scheduled.insert(w.pitch_joint);
  const double alpha_m = desc.stroke ? desc.stroke->alpha_m : 0.0;

  Mobilizers mob;
  mob.link_body[desc.root_link] = addRootBody(matter, desc);
  for (const JointDescription* j : tree.order) {
    sb::MobilizedBody& parent = matter.updMobilizedBody(mob.link_body.at(j->parent));
    const sb::Body::Rigid body(toMassProperties(*desc.findLink(j->child)));
    const sb::MobilizedBodyIndex ix = addJointMobilizer(parent, *j, body);
    const bool pin = j->type == JointType::Revolute || j->type == JointType::Continuous;
    if (pin && scheduled.count(j->name)) {
      auto* impl = new PitchScheduleMotionImpl(matter, alpha_m, +1);
      sb::Motion::Custom motion(matter.updMobilizedBody(ix), impl);
      mob.motion_of[j->name] = impl;
    }
    mob.link_body[j->child] = ix;
    mob.joint_mobilizer[j->name] = ix;
  }
  return mob;
}

/// --fix holds a joint at q = 0 by a default lock, so the state keeps its coordinates and the
/// free q and u are the rest.
void lockFixedJoints(sb::SimbodyMatterSubsystem& matter, const LinkTree& tree,
                     const Mobilizers& mob, const BuildOptions& options) {
  for (const JointDescription* j : tree.order)
    for (const auto& f : options.fixed_joints)
      if (f == j->name && j->type != JointType::Fixed)
        matter.updMobilizedBody(mob.joint_mobilizer.at(j->name))
            .lockByDefault(sb::Motion::Position);
}

/// A massless leaf body moved by a joint makes Simbody return NaN accelerations silently, so it
/// is refused here with the link's name.
void checkMasslessLeaves(const ModelDescription& desc, const LinkTree& tree) {
  for (const auto& l : desc.links) {
    const bool massless = !l.inertial || l.inertial->mass == 0;
    if (!tree.isLeaf(l.name) || !massless || l.name == desc.root_link) continue;
    const JointDescription* j = desc.findJointByChild(l.name);
    if (j && j->type != JointType::Fixed)
      throw ModelError(desc.file, "link " + quote(l.name),
                       "is a massless leaf body moved by joint " + quote(j->name) +
                           ": give it an <inertial> with positive mass, or make the joint fixed");
  }
}

double sumLinkMasses(const ModelDescription& desc) {
  double total = 0;
  for (const auto& l : desc.links)
    if (l.inertial) total += l.inertial->mass;
  return total;
}

/// The stroke input u(t) (eq. 19's U cos(omega t) and its harmonics) on the actuated joints;
/// BuildOptions::amplitude overrides the file's amplitude.
InputSettings makeInputSettings(const ModelDescription& desc, const BuildOptions& options) {
  InputSettings input;
  if (!desc.stroke) return input;
  input.omega = desc.stroke->getOmega();
  input.amplitude = options.amplitude ? *options.amplitude : desc.stroke->amplitude.value_or(0.0);
  input.bias = desc.stroke->bias;
  input.harmonics_cos = desc.stroke->harmonics_cos;
  input.harmonics_sin = desc.stroke->harmonics_sin;
  return input;
}

/// A wing's planform, bodies, pitch motion and lift slope (lifting-line unless the file gives
/// one).
WingInfo makeWingInfo(const ModelDescription& desc, const WingDescription& w,
                      const Mobilizers& mob) {
  WingInfo info;
  info.name = w.name;
  info.description = &w;
  try {
    info.planform = std::make_shared<BetaPlanform>(w.length, w.area, w.r1_hat, w.r2_hat);
  } catch (const std::invalid_argument& e) {
    throw ModelError(desc.file, "<flapbody:wing name='" + w.name + "'>", e.what());
  }
  info.wing_body = mob.link_body.at(w.link);
  info.flap_mobilizer = mob.joint_mobilizer.at(w.flap_joint);
  if (!w.pitch_joint.empty()) info.pitch_mobilizer = mob.joint_mobilizer.at(w.pitch_joint);
  auto mit = mob.motion_of.find(w.pitch_joint);
  if (mit != mob.motion_of.end()) info.pitch_motion = mit->second;
  info.lift_slope =
      w.lift_slope_given ? w.lift_slope : calcLiftingLineLiftSlope(info.planform->getAspectRatio());
  const LinkDescription* wl = desc.findLink(w.link);
  info.mass = wl->inertial ? wl->inertial->mass : 0.0;
  return info;
}

/// The strips of the quasi-steady blade element model: per span station the coefficient
/// 1/2 C_La c w and the chordwise offsets of the velocity point and the force point from the
/// pitch axis.
AeroWing makeAeroWing(const ModelDescription& desc, const WingDescription& w,
                      const WingInfo& info) {
  AeroWing aw;
  aw.name = w.name;
  aw.wing_body = info.wing_body;
  aw.flap_body = info.flap_mobilizer;
  aw.flap_mobilizer = info.flap_mobilizer;
  const JointDescription* fj = desc.findJoint(w.flap_joint);
  if (fj->type == JointType::Prismatic)
    throw ModelError(desc.file, "<flapbody:wing name='" + w.name + "'> attribute flap_joint",
                     "a flap joint must rotate");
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
  return aw;
}

/// Two stroke-reversal events per scheduled wing (phi-dot crossing zero each way). The time
/// scale near T/10 keeps event localization (accuracy x time scale x window) far below the
/// flip's effect (docs/theory/SIMBODY_ON_DEBIAN.md item 13).
std::vector<const StrokeReversalHandler*> addStrokeReversalEvents(
    sb::MultibodySystem& system, const ModelDescription& desc, const std::vector<WingInfo>& wings) {
  std::vector<const StrokeReversalHandler*> handlers;
  if (desc.stroke) system.setDefaultTimeScale(0.1 / desc.stroke->frequency);
  for (const auto& info : wings) {
    if (!info.pitch_motion) continue;
    for (int sign : {+1, -1}) {
      const double period = 1.0 / desc.stroke->frequency;
      auto* h = new StrokeReversalHandler(system, info.flap_mobilizer, *info.pitch_motion, sign,
                                          0.01, 0.02 * period);
      system.addEventHandler(h);
      handlers.push_back(h);
    }
  }
  return handlers;
}

/// The suffixes of a joint's coordinates after the joint name ("" for one coordinate).
std::vector<std::string> coordinateSuffixes(JointType type) {
  switch (type) {
    case JointType::Fixed:
      return {};
    case JointType::Planar:
      return {".rot", ".x", ".y"};
    case JointType::Floating:
      return {".rx", ".ry", ".rz", ".x", ".y", ".z"};
    default:
      return {""};
  }
}

/// The name of the joint that owns u index i, for a message.
std::string findOwnerOfU(const sb::SimbodyMatterSubsystem& matter, const sb::State& s,
                         const LinkTree& tree, const Mobilizers& mob, int i) {
  std::string who = "u index " + std::to_string(i);
  for (const JointDescription* j : tree.order) {
    const sb::MobilizedBody& mb = matter.getMobilizedBody(mob.joint_mobilizer.at(j->name));
    const int u0 = mb.getFirstUIndex(s);
    if (i >= u0 && i < u0 + mb.getNumU(s)) who = "joint " + quote(j->name);
  }
  return who;
}

/// Validation at rest: every acceleration finite; a body without mass or inertia about its joint
/// axis is named by its joint.
void checkFiniteAccelerations(const sb::MultibodySystem& system,
                              const sb::SimbodyMatterSubsystem& matter,
                              const sb::State& default_state, const std::string& file,
                              const LinkTree& tree, const Mobilizers& mob) {
  sb::State s = default_state;
  system.realize(s, sb::Stage::Acceleration);
  const sb::Vector& udot = s.getUDot();
  for (int i = 0; i < udot.size(); ++i) {
    if (std::isfinite(udot[i])) continue;
    throw ModelError(file, findOwnerOfU(matter, s, tree, mob, i),
                     "acceleration is not finite at rest: its outboard subtree has no mass, or "
                     "no inertia about the joint axis");
  }
}

/// The quasi-steady aerodynamic force on the wings, when asked for and there are wings.
const QuasiSteadyAeroImpl* addAerodynamics(sb::GeneralForceSubsystem& forces,
                                           const sb::SimbodyMatterSubsystem& matter,
                                           const EnvironmentDescription& environment,
                                           const std::vector<AeroWing>& aero_wings) {
  const auto& wind = environment.wind;
  auto* aero = new QuasiSteadyAeroImpl(matter, aero_wings, environment.air_density,
                                       sb::Vec3(wind[0], wind[1], wind[2]));
  sb::Force::Custom(forces, aero);
  return aero;
}

/// The default state realized to Instance, with the prescribed pitch applied, so that it can be
/// copied and integrated directly.
void realizeDefaultState(sb::MultibodySystem& system, sb::State& state) {
  state = system.realizeTopology();
  system.realizeModel(state);
  system.realize(state, sb::Stage::Instance);
  system.prescribe(state);
}

/// Names of every q ("joint", "joint.x" for a multi-coordinate joint) and u ("..._dot"), and the
/// free ones (not locked, not prescribed) in Simbody's order: the order of the state vector.
struct CoordinateNames {
  std::vector<std::pair<std::string, int>> all_q_names;
  std::vector<std::string> state_names;
  std::vector<int> free_q, free_u;
};

CoordinateNames nameCoordinates(const sb::SimbodyMatterSubsystem& matter, const sb::State& state,
                                const LinkTree& tree, const Mobilizers& mob) {
  CoordinateNames names;
  std::map<int, std::string> q_name, u_name;
  for (const JointDescription* j : tree.order) {
    const sb::MobilizedBody& mb = matter.getMobilizedBody(mob.joint_mobilizer.at(j->name));
    const int q0 = mb.getFirstQIndex(state), u0 = mb.getFirstUIndex(state);
    const std::vector<std::string> sub = coordinateSuffixes(j->type);
    for (size_t k = 0; k < sub.size(); ++k) {
      q_name[q0 + static_cast<int>(k)] = j->name + sub[k];
      u_name[u0 + static_cast<int>(k)] = j->name + sub[k] + "_dot";
      names.all_q_names.emplace_back(j->name + sub[k], q0 + static_cast<int>(k));
    }
  }
  for (sb::QIndex q : matter.getFreeQIndex(state)) {
    names.free_q.push_back(q);
    names.state_names.push_back(q_name.at(q));
  }
  for (sb::UIndex u : matter.getFreeUIndex(state)) {
    names.free_u.push_back(u);
    names.state_names.push_back(u_name.at(u));
  }
  return names;
}

}  // namespace

FlapModel FlapModel::build(const ModelDescription& d, const BuildOptions& options) {
  FlapModel model;
  model.impl_ = std::make_shared<Impl>();
  Impl& m = *model.impl_;
  m.description = d;
  m.options = options;
  // Every step reads the model's own copy: WingInfo and the tree keep pointers into it.
  const ModelDescription& desc = m.description;

  checkFixedJointsExist(desc, options);
  const LinkTree tree = walkLinkTree(desc);
  const Mobilizers mob = addMobilizers(m.matter, desc, tree);
  m.joint_mobilizer = mob.joint_mobilizer;
  lockFixedJoints(m.matter, tree, mob, options);
  checkMasslessLeaves(desc, tree);
  m.total_mass = sumLinkMasses(desc);

  sb::Force::Gravity(m.forces, m.matter, -sb::ZAxis, desc.environment.gravity);
  if (desc.stroke)
    for (const auto& a : desc.stroke->actuated) {
      m.actuated.push_back(mob.joint_mobilizer.at(a));
      m.actuated_names.push_back(a);
    }
  auto* input = new InputTorqueImpl(m.forces, m.actuated, makeInputSettings(desc, options));
  sb::Force::Custom(m.forces, input);
  m.input = input;

  std::vector<AeroWing> aero_wings;
  for (const auto& w : desc.wings) {
    m.wings.push_back(makeWingInfo(desc, w, mob));
    aero_wings.push_back(makeAeroWing(desc, w, m.wings.back()));
  }
  if (options.with_aerodynamics && !aero_wings.empty())
    m.aero = addAerodynamics(m.forces, m.matter, desc.environment, aero_wings);
  m.handlers = addStrokeReversalEvents(m.system, desc, m.wings);

  realizeDefaultState(m.system, m.default_state);
  CoordinateNames names = nameCoordinates(m.matter, m.default_state, tree, mob);
  m.all_q_names = std::move(names.all_q_names);
  m.state_names = std::move(names.state_names);
  m.free_q = std::move(names.free_q);
  m.free_u = std::move(names.free_u);
  for (auto& w : m.wings)
    w.flap_u = m.matter.getMobilizedBody(w.flap_mobilizer).getFirstUIndex(m.default_state);

  checkFiniteAccelerations(m.system, m.matter, m.default_state, desc.file, tree, mob);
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
