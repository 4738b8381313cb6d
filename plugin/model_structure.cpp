#include "plugin/model_structure.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "plugin/hover_figures.h"
#include "plugin/mirror_candidate.h"
#include "plugin/state_derivative.h"

namespace flapbody {

namespace sb = SimTK;  // never `using namespace SimTK` where Eigen is visible

namespace {

// Differences of the scaled field below this fraction of its size are rounding: the field is
// O(1) in scaled units and a realize() is accurate to ~1e-15 relative; structural differences
// (a pendulum's gravity torque, an asymmetric wing, a hinge 1 mm off the plane) are 1e-4 or more.
constexpr double kStructureTolerance = 1e-9;
// An axis within this angle (rad) of a ground axis has that axis's role; the geometric matching
// of mirror images (plugin/mirror_candidate.h) uses it too, relative to L for points.
constexpr double kAxisTolerance = 1e-9;

using Vec3 = std::array<double, 3>;

Vec3 toArray(const sb::Vec3& v) { return {v[0], v[1], v[2]}; }

/// The joint and mobility of every system u index of a mobilizer that has one.
std::map<int, std::pair<std::string, int>> mapMobilities(const FlapModel& model, bool rates) {
  std::map<int, std::pair<std::string, int>> owner;
  const sb::State& s = model.getDefaultState();
  for (const JointDescription& j : model.getDescription().joints) {
    if (j.type == JointType::Fixed) continue;
    const sb::MobilizedBody& mb = model.getMatter().getMobilizedBody(model.findMobilizer(j.name));
    const int first = rates ? int(mb.getFirstUIndex(s)) : int(mb.getFirstQIndex(s));
    const int count = rates ? mb.getNumU(s) : mb.getNumQ(s);
    for (int k = 0; k < count; ++k) owner[first + k] = {j.name, k};
  }
  return owner;
}

/// Mass and mass centre of the mobilized body `root` and its outboard bodies, at s.
void measureMovedMass(const FlapModel& model, const sb::State& s, sb::MobilizedBodyIndex root,
                      StructureCoordinate& c) {
  const sb::SimbodyMatterSubsystem& matter = model.getMatter();
  double mass = 0;
  sb::Vec3 moment(0);
  for (sb::MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
    sb::MobilizedBodyIndex up = b;
    while (up != root && up != sb::GroundIndex)
      up = matter.getMobilizedBody(up).getParentMobilizedBody().getMobilizedBodyIndex();
    if (up != root) continue;
    const sb::MobilizedBody& mb = matter.getMobilizedBody(b);
    mass += mb.getBodyMass(s);
    moment += mb.getBodyMass(s) * mb.findMassCenterLocationInGround(s);
  }
  c.moved_mass = mass;
  if (mass > 0) c.moved_mass_center = toArray(moment / mass);
}

/// Axis (and a point of a rotation's axis line) of free u number k, in ground at q = 0: the
/// velocity of the mobilizer's body for a unit rate of that mobility alone.
void measureAxis(const FlapModel& model, int k, StructureCoordinate& c) {
  sb::State s = model.getDefaultState();
  s.updU() = 0;
  s.updU()[model.getFreeUIndices()[k]] = 1;
  model.getSystem().realize(s, sb::Stage::Velocity);
  const sb::MobilizedBody& mb = model.getMatter().getMobilizedBody(model.findMobilizer(c.joint));
  const sb::SpatialVec V = mb.getBodyVelocity(s);
  const sb::Vec3 w = V[0], v = V[1];
  c.angle = w.norm() > kAxisTolerance * v.norm();
  const sb::Vec3 a = c.angle ? w / w.norm() : v / std::max(v.norm(), 1e-300);
  c.axis = toArray(a);
  if (c.angle)
    c.point = toArray(mb.getBodyOriginLocation(s) + sb::cross(w, v) / (w.norm() * w.norm()));
  measureMovedMass(model, s, mb.getMobilizedBodyIndex(), c);
}

CoordinateRole roleOfAxis(bool angle, const Vec3& a) {
  const double cos_tol = 1 - kAxisTolerance;
  if (!angle) {
    if (std::abs(a[2]) >= cos_tol) return CoordinateRole::VerticalTranslation;
    if (std::abs(a[0]) >= cos_tol) return CoordinateRole::Surge;
    if (std::abs(a[1]) >= cos_tol) return CoordinateRole::Sway;
    return CoordinateRole::Other;
  }
  if (std::abs(a[1]) >= cos_tol) return CoordinateRole::Pitch;
  if (std::abs(a[0]) >= cos_tol) return CoordinateRole::Roll;
  if (std::abs(a[2]) >= cos_tol) return CoordinateRole::Yaw;
  return CoordinateRole::Other;
}

/// Roles of a wing's own joints override the axis roles: a flap about z is a flap, not yaw.
void assignWingRoles(const FlapModel& model, StructureCoordinate& c) {
  for (int w = 0; w < model.getNumWings(); ++w) {
    const WingDescription& d = *model.getWing(w).description;
    if (c.joint == d.flap_joint) c.role = CoordinateRole::Flap;
    if (c.joint == d.pitch_joint) c.role = CoordinateRole::WingPitch;
    if (c.joint == d.flap_joint || c.joint == d.pitch_joint) c.wing = w;
  }
}

void findScales(const FlapModel& model, const StructureOptions& options, ModelStructure& st) {
  double longest_wing = 0;
  for (int w = 0; w < model.getNumWings(); ++w)
    longest_wing = std::max(longest_wing, model.getWing(w).description->length);
  st.length_scale =
      options.length_scale > 0 ? options.length_scale : (longest_wing > 0 ? longest_wing : 1.0);
  st.rate_scale = 1;
  if (options.rate_scale > 0) {
    st.rate_scale = options.rate_scale;
  } else {
    const HoverFigures h = calcHoverFigures(model);
    const double g = model.getGravity();
    if (h.available && std::isfinite(h.flap_rate_amplitude) && h.flap_rate_amplitude > 0)
      st.rate_scale = h.flap_rate_amplitude;
    else if (g > 0)
      st.rate_scale = std::sqrt(g / st.length_scale);
  }
  for (StructureCoordinate& c : st.coordinates)
    c.scale = (c.angle ? 1.0 : st.length_scale) * (c.rate ? st.rate_scale : 1.0);
}

/// Coordinates of x with joints, axes, roles and scales.
void findCoordinates(const FlapModel& model, const StructureOptions& options, ModelStructure& st) {
  st.nq = model.getNumFreeQ();
  st.nu = model.getNumFreeU();
  const auto q_owner = mapMobilities(model, false), u_owner = mapMobilities(model, true);
  std::map<std::pair<std::string, int>, int> u_of;  // (joint, mobility) -> free u number
  for (int k = 0; k < st.nu; ++k) u_of[u_owner.at(model.getFreeUIndices()[k])] = k;
  std::vector<StructureCoordinate> rates(st.nu);
  for (int k = 0; k < st.nu; ++k) {
    StructureCoordinate& c = rates[k];
    std::tie(c.joint, c.mobility) = u_owner.at(model.getFreeUIndices()[k]);
    c.rate = true;
    c.name = model.getStateNames()[st.nq + k];
    measureAxis(model, k, c);
    c.role = roleOfAxis(c.angle, c.axis);
    assignWingRoles(model, c);
  }
  for (int k = 0; k < st.nq; ++k) {
    const auto key = q_owner.at(model.getFreeQIndices()[k]);
    const auto it = u_of.find(key);
    StructureCoordinate c = it != u_of.end() ? rates[it->second] : StructureCoordinate{};
    std::tie(c.joint, c.mobility) = key;
    c.rate = false;
    c.name = model.getStateNames()[k];
    st.coordinates.push_back(c);
  }
  st.coordinates.insert(st.coordinates.end(), rates.begin(), rates.end());
  findScales(model, options, st);
}

/// The drift and the control field of the model on one State it owns (constant input override
/// tau, the physical strip speed), at deterministic test states and branch sets.
class FieldProbe {
 public:
  FieldProbe(const FlapModel& model, const ModelStructure& st)
      : model_(model), state_(model.getDefaultState()), wings_(getReversalWings(model)) {
    model_.updInput(state_).override_active = true;
    const int n = st.size();
    for (int k = 0; k < 3; ++k) {
      Eigen::VectorXd x(n);
      for (int i = 0; i < n; ++i)
        x[i] = st.coordinates[i].scale * (0.05 + 0.1 * std::sin(1.7 * (i + 1) + 2.3 * k));
      states_.push_back(x);
    }
    scale_ = st.getScales() * st.rate_scale;
    const int ns = static_cast<int>(wings_.size());
    branch_sets_ = {std::vector<int>(ns, 1)};
    if (ns > 0) branch_sets_.push_back(std::vector<int>(ns, -1));
    for (int shift = 0; ns > 1 && shift < 2; ++shift) {
      std::vector<int> alternating(ns);
      for (int j = 0; j < ns; ++j) alternating[j] = (j + shift) % 2 ? -1 : 1;
      branch_sets_.push_back(alternating);
    }
  }

  Eigen::VectorXd evaluate(const Eigen::VectorXd& x, const std::vector<int>& sigma, double tau) {
    model_.updInput(state_).override_value = tau;
    setFreeState(model_, state_, x);
    setSwitchBranches(model_, state_, wings_, sigma);
    return calcFreeStateDerivative(model_, state_);
  }

  /// |a - b| over the field's size, in scaled units.
  double relativeDifference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    const double size = std::max(1.0, a.cwiseQuotient(scale_).lpNorm<Eigen::Infinity>());
    return (a - b).cwiseQuotient(scale_).lpNorm<Eigen::Infinity>() / size;
  }

  const std::vector<Eigen::VectorXd>& getStates() const { return states_; }
  const std::vector<std::vector<int>>& getBranchSets() const { return branch_sets_; }

 private:
  FlapModel model_;
  sb::State state_;
  std::vector<int> wings_;
  std::vector<Eigen::VectorXd> states_;
  std::vector<std::vector<int>> branch_sets_;
  Eigen::VectorXd scale_;
};

void findCyclic(FieldProbe& probe, ModelStructure& st) {
  const auto& states = probe.getStates();
  const auto& branches = probe.getBranchSets();
  for (int i = 0; i < st.nq; ++i) {
    double worst = 0;
    for (size_t k = 0; k < states.size(); ++k) {
      const std::vector<int>& sigma = branches[k % branches.size()];
      Eigen::VectorXd shifted = states[k];
      shifted[i] += 0.37 * st.coordinates[i].scale;
      for (double tau : {0.0, 1.0})
        worst = std::max(worst, probe.relativeDifference(probe.evaluate(states[k], sigma, tau),
                                                         probe.evaluate(shifted, sigma, tau)));
    }
    if (worst <= kStructureTolerance) st.cyclic.push_back(i);
  }
}

/// Accepts the candidate mirror only if the field commutes with it on every test state and
/// branch set, for the drift (tau = 0) and with the control field (tau = 1).
void verifyMirror(FieldProbe& probe, MirrorStructure& mirror) {
  double worst = 0;
  for (const Eigen::VectorXd& x : probe.getStates())
    for (const std::vector<int>& sigma : probe.getBranchSets())
      for (double tau : {0.0, 1.0}) {
        const Eigen::VectorXd image_of_f = mirror.apply(probe.evaluate(x, sigma, tau));
        const Eigen::VectorXd f_at_image =
            probe.evaluate(mirror.apply(x), mirror.applyToBranches(sigma), tau);
        worst = std::max(worst, probe.relativeDifference(image_of_f, f_at_image));
      }
  mirror.mismatch = worst;
  mirror.tolerance = kStructureTolerance;
  mirror.verified = worst <= kStructureTolerance;
  std::ostringstream note;
  note.precision(3);
  if (mirror.verified)
    note << "mirror symmetric about the x-z plane: " << mirror.note
         << "; the field commutes with the mirror to " << worst << " (tolerance "
         << kStructureTolerance << ")";
  else
    note << "not mirror symmetric: the geometric mirror (" << mirror.note
         << ") does not commute with the field (relative mismatch " << worst << ", tolerance "
         << kStructureTolerance << "): an asymmetric wing, mass or hinge";
  mirror.note = note.str();
}

void findActuated(const FlapModel& model, ModelStructure& st) {
  for (const std::string& joint : model.getActuatedNames()) {
    ActuatedStructure a;
    a.joint = joint;
    for (int i = st.nq; i < st.size(); ++i)
      if (st.coordinates[i].joint == joint) a.u = i;
    const JointDescription* j = model.getDescription().findJoint(joint);
    a.angle = a.u >= 0 ? st.coordinates[a.u].angle : !(j && j->type == JointType::Prismatic);
    st.actuated.push_back(a);
  }
}

void findSwitches(const FlapModel& model, ModelStructure& st) {
  for (int w : getReversalWings(model)) {
    SwitchStructure sw;
    sw.wing = w;
    for (int i = 0; i < st.size(); ++i)
      if (st.coordinates[i].joint == model.getWing(w).description->flap_joint)
        (st.coordinates[i].rate ? sw.flap_u : sw.flap_q) = i;
    st.switches.push_back(sw);
  }
}

}  // namespace

ModelStructure calcModelStructure(const FlapModel& model, const StructureOptions& options) {
  ModelStructure st;
  st.detection_tolerance = kStructureTolerance;
  findCoordinates(model, options, st);
  findSwitches(model, st);
  findActuated(model, st);
  for (int i = 0; i < st.nq; ++i)
    if (!st.coordinates[i].angle && model.getGravity() > 0 &&
        std::abs(st.coordinates[i].axis[2]) > kAxisTolerance)
      st.weight_bearing.push_back(i);
  FieldProbe probe(model, st);
  findCyclic(probe, st);
  st.mirror = findMirrorCandidate(st, kAxisTolerance);
  if (st.mirror.candidate) verifyMirror(probe, st.mirror);
  return st;
}

}  // namespace flapbody

namespace flapbody {

const char* toString(CoordinateRole role) {
  switch (role) {
    case CoordinateRole::VerticalTranslation:
      return "vertical translation";
    case CoordinateRole::Surge:
      return "surge";
    case CoordinateRole::Sway:
      return "sway";
    case CoordinateRole::Pitch:
      return "pitch";
    case CoordinateRole::Roll:
      return "roll";
    case CoordinateRole::Yaw:
      return "yaw";
    case CoordinateRole::Flap:
      return "flap";
    case CoordinateRole::WingPitch:
      return "wing pitch";
    case CoordinateRole::Other:
      break;
  }
  return "other";
}

const char* StructureCoordinate::getUnit() const {
  if (rate) return angle ? "rad/s" : "m/s";
  return angle ? "rad" : "m";
}

Eigen::VectorXd ModelStructure::getScales() const {
  Eigen::VectorXd s(size());
  for (int i = 0; i < size(); ++i) s[i] = coordinates[i].scale;
  return s;
}

Eigen::VectorXd ModelStructure::calcScales(double length, double rate) const {
  Eigen::VectorXd s(size());
  for (int i = 0; i < size(); ++i)
    s[i] = (coordinates[i].angle ? 1.0 : length) * (coordinates[i].rate ? rate : 1.0);
  return s;
}

std::vector<int> ModelStructure::findRole(CoordinateRole role, bool rate) const {
  std::vector<int> found;
  for (int i = 0; i < size(); ++i)
    if (coordinates[i].role == role && coordinates[i].rate == rate) found.push_back(i);
  return found;
}

int ModelStructure::findPartner(int i) const {
  if (i < 0 || i >= size()) return -1;
  const StructureCoordinate& c = coordinates[i];
  for (int j = 0; j < size(); ++j)
    if (coordinates[j].rate != c.rate && coordinates[j].joint == c.joint &&
        coordinates[j].mobility == c.mobility)
      return j;
  return -1;
}

std::string ModelStructure::getInputUnit() const {
  bool rotates = false, translates = false;
  for (const ActuatedStructure& a : actuated) (a.angle ? rotates : translates) = true;
  return rotates && translates ? "N or N m" : translates ? "N" : "N m";
}

}  // namespace flapbody
