#include "plugin/model_description.h"

#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "plugin/model_error.h"

namespace flapbody {

const char* toString(JointType type) {
  switch (type) {
    case JointType::Fixed:
      return "fixed";
    case JointType::Revolute:
      return "revolute";
    case JointType::Continuous:
      return "continuous";
    case JointType::Prismatic:
      return "prismatic";
    case JointType::Planar:
      return "planar";
    case JointType::Floating:
      return "floating";
  }
  return "unknown";
}

double StrokeDescription::getOmega() const { return 2.0 * M_PI * frequency; }

const LinkDescription* ModelDescription::findLink(const std::string& n) const {
  for (const auto& l : links)
    if (l.name == n) return &l;
  return nullptr;
}
const JointDescription* ModelDescription::findJoint(const std::string& n) const {
  for (const auto& j : joints)
    if (j.name == n) return &j;
  return nullptr;
}
const JointDescription* ModelDescription::findJointByChild(const std::string& link) const {
  for (const auto& j : joints)
    if (j.child == link) return &j;
  return nullptr;
}

std::string checkInertiaPhysical(const std::array<double, 6>& I) {
  // Tolerance relative to the tensor's own scale: insect inertias are 1e-7 kg m^2 and
  // below, so Simbody's absolute slop (~1.5e-8) would accept anything
  // (docs/theory/SIMBODY_ON_DEBIAN.md item 14).
  constexpr double kRelTol = 1e-9;
  for (double v : I)
    if (!std::isfinite(v)) return "inertia has a non-finite entry";
  Eigen::Matrix3d m;
  m << I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2];
  const double trace = I[0] + I[1] + I[2];
  const double scale = std::max(std::abs(trace), m.cwiseAbs().maxCoeff());
  if (scale == 0) return "";
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d e = es.eigenvalues();  // ascending
  std::ostringstream why;
  why.precision(6);
  if (e(0) < -kRelTol * scale) {
    why << "inertia tensor is not positive semi-definite (principal moments " << e(0) << ", "
        << e(1) << ", " << e(2) << " kg m^2)";
    return why.str();
  }
  if (e(0) + e(1) < e(2) - kRelTol * scale) {
    why << "principal moments " << e(0) << ", " << e(1) << ", " << e(2)
        << " kg m^2 violate the triangle inequality I1 + I2 >= I3";
    return why.str();
  }
  return "";
}

namespace {

PoseDescription toPose(const urdf::Pose& p) {
  PoseDescription d;
  d.xyz = {p.position.x, p.position.y, p.position.z};
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  d.quaternion_wxyz = {w, x, y, z};
  return d;
}

std::string quote(const std::string& s) { return "'" + s + "'"; }

/// Reads the flapbody extension elements with error messages naming element + attribute.
class ExtensionReader {
 public:
  ExtensionReader(const std::string& file, const tinyxml2::XMLElement* e, std::string label)
      : file_(file), e_(e), label_(std::move(label)) {}

  bool has(const char* attr) const { return e_->Attribute(attr) != nullptr; }

  [[noreturn]] void fail(const char* attr, const std::string& what) const {
    throw ModelError(file_,
                     label_ + (attr ? std::string(" attribute ") + attr : "") + " (line " +
                         std::to_string(e_->GetLineNum()) + ")",
                     what);
  }

  std::string getString(const char* attr, const char* fallback = nullptr) const {
    const char* v = e_->Attribute(attr);
    if (!v) {
      if (fallback) return fallback;
      fail(attr, "missing (required)");
    }
    return v;
  }

  double getDouble(const char* attr, std::optional<double> fallback = std::nullopt) const {
    const char* v = e_->Attribute(attr);
    if (!v) {
      if (fallback) return *fallback;
      fail(attr, "missing (required)");
    }
    return parseDouble(attr, v);
  }

  std::vector<double> getDoubles(const char* attr) const {
    std::vector<double> out;
    const char* v = e_->Attribute(attr);
    if (!v) return out;
    std::istringstream in(v);
    std::string tok;
    while (in >> tok) out.push_back(parseDouble(attr, tok));
    return out;
  }

  std::vector<std::string> getWords(const char* attr) const {
    std::vector<std::string> out;
    std::istringstream in(getString(attr));
    std::string tok;
    while (in >> tok) out.push_back(tok);
    return out;
  }

  double parseDouble(const char* attr, const std::string& text) const {
    try {
      size_t used = 0;
      const double d = std::stod(text, &used);
      if (used != text.size() || !std::isfinite(d)) throw std::invalid_argument("");
      return d;
    } catch (const std::exception&) {
      fail(attr, "value " + quote(text) + " is not a finite number");
    }
  }

  double getPositive(const char* attr, std::optional<double> fallback = std::nullopt) const {
    const double d = getDouble(attr, fallback);
    if (!(d > 0)) fail(attr, "value " + formatNumber(d) + " must be > 0");
    return d;
  }

  double getFraction(const char* attr, double fallback) const {
    const double d = getDouble(attr, fallback);
    if (!(d >= 0 && d <= 1)) fail(attr, "value " + formatNumber(d) + " must lie in [0, 1]");
    return d;
  }

 private:
  std::string file_;
  const tinyxml2::XMLElement* e_;
  std::string label_;
};

// Attributes a reader does not know are refused rather than ignored: a misspelt name
// ("pitchaxis") would otherwise leave its default in place without a word.
void requireKnownAttributes(const ExtensionReader& r, const tinyxml2::XMLElement* e,
                            const std::vector<const char*>& known) {
  for (const auto* a = e->FirstAttribute(); a; a = a->Next()) {
    const std::string name = a->Name();
    bool found = false;
    std::string list;
    for (const char* k : known) {
      found = found || name == k;
      list += (list.empty() ? "" : ", ") + std::string(k);
    }
    if (!found) r.fail(a->Name(), "is not an attribute of this element (known: " + list + ")");
  }
}

void readEnvironment(const tinyxml2::XMLElement* e, ModelDescription& d) {
  ExtensionReader r(d.file, e, "<flapbody:environment>");
  requireKnownAttributes(r, e, {"gravity", "air_density", "wind"});
  d.environment.gravity = r.getDouble("gravity", 9.81);
  if (d.environment.gravity < 0)
    r.fail("gravity", "value " + formatNumber(d.environment.gravity) +
                          " must be >= 0 (it acts along -z)");
  d.environment.air_density = r.getDouble("air_density", 1.225);
  if (d.environment.air_density < 0)
    r.fail("air_density", "value " + formatNumber(d.environment.air_density) + " must be >= 0");
  if (r.has("wind")) {
    auto w = r.getDoubles("wind");
    if (w.size() != 3) r.fail("wind", "needs three components (m/s, world frame)");
    d.environment.wind = {w[0], w[1], w[2]};
  }
}

void readStroke(const tinyxml2::XMLElement* e, ModelDescription& d) {
  ExtensionReader r(d.file, e, "<flapbody:stroke>");
  requireKnownAttributes(r, e,
                         {"frequency", "alpha_m_deg", "actuated", "amplitude", "bias",
                          "harmonics_cos", "harmonics_sin"});
  StrokeDescription s;
  s.frequency = r.getPositive("frequency");
  if (s.frequency > kMaxStrokeFrequency)
    r.fail("frequency", "value " + formatNumber(s.frequency) + " Hz is above " +
                            formatNumber(kMaxStrokeFrequency) + " Hz (no flapping flyer beats so fast)");
  const double alpha_deg = r.getDouble("alpha_m_deg", 30.0);
  if (!(alpha_deg >= 0 && alpha_deg <= 90))
    r.fail("alpha_m_deg", "value " + formatNumber(alpha_deg) + " must lie in [0, 90]");
  s.alpha_m = alpha_deg * M_PI / 180.0;
  s.actuated = r.getWords("actuated");
  if (s.actuated.empty()) r.fail("actuated", "lists no joint");
  if (r.has("amplitude")) s.amplitude = r.getDouble("amplitude");
  s.bias = r.getDouble("bias", 0.0);
  s.harmonics_cos = r.getDoubles("harmonics_cos");
  s.harmonics_sin = r.getDoubles("harmonics_sin");
  d.stroke = s;
}

// The planform: length, area and the Beta chord distribution's moments (docs/MODEL_FILE.md).
void readPlanform(const ExtensionReader& r, WingDescription& w) {
  w.length = r.getPositive("length");
  w.area = r.getPositive("area");
  w.r1_hat = r.getDouble("r1_hat");
  w.r2_hat = r.getDouble("r2_hat");
  if (!(w.r1_hat > 0 && w.r1_hat < 1))
    r.fail("r1_hat", "value " + formatNumber(w.r1_hat) + " must lie in (0, 1)");
  if (!(w.r2_hat > w.r1_hat && w.r2_hat < 1))
    r.fail("r2_hat", "value " + formatNumber(w.r2_hat) + " must satisfy r1_hat (" +
                         formatNumber(w.r1_hat) + ") < r2_hat < 1");
  const double bracket =
      w.r1_hat * (1 - w.r1_hat) / (w.r2_hat * w.r2_hat - w.r1_hat * w.r1_hat) - 1;
  if (!(bracket > 0))
    r.fail("r2_hat", "value " + formatNumber(w.r2_hat) +
                         " too large for r1_hat: the Beta chord parameters are not positive");
}

void readWing(const tinyxml2::XMLElement* e, ModelDescription& d) {
  const char* nm = e->Attribute("name");
  const char* ln = e->Attribute("link");
  const std::string label =
      std::string("<flapbody:wing name='") + (nm ? nm : (ln ? ln : "?")) + "'>";
  ExtensionReader r(d.file, e, label);
  requireKnownAttributes(r, e,
                         {"name", "link", "flap_joint", "schedule", "pitch_joint", "length",
                          "area", "r1_hat", "r2_hat", "pitch_axis", "velocity_point",
                          "force_point", "C_La", "quadrature_nodes"});
  WingDescription w;
  w.link = r.getString("link");
  w.name = r.getString("name", w.link.c_str());
  for (const WingDescription& other : d.wings)
    if (other.name == w.name) r.fail("name", "value " + quote(w.name) + " names two wings");
  w.flap_joint = r.getString("flap_joint");
  const std::string sched = r.getString("schedule", "reversal");
  if (sched == "reversal")
    w.schedule = PitchSchedule::Reversal;
  else if (sched == "free")
    w.schedule = PitchSchedule::Free;
  else
    r.fail("schedule", "value " + quote(sched) + " is not one of 'reversal', 'free'");
  w.pitch_joint = r.getString("pitch_joint", "");
  if (w.schedule == PitchSchedule::Reversal && w.pitch_joint.empty())
    r.fail("pitch_joint", "missing (required by schedule='reversal')");
  readPlanform(r, w);
  w.pitch_axis = r.getFraction("pitch_axis", 0.25);
  w.velocity_point = r.getFraction("velocity_point", 0.75);
  w.force_point = r.getFraction("force_point", 0.25);
  if (r.has("C_La")) {
    w.lift_slope = r.getPositive("C_La");
    w.lift_slope_given = true;
  }
  const double nodes = r.getDouble("quadrature_nodes", 40.0);
  if (!(nodes >= 3 && nodes <= 1000 && nodes == std::floor(nodes)))
    r.fail("quadrature_nodes", "value " + formatNumber(nodes) + " must be an integer in [3, 1000]");
  w.quadrature_nodes = static_cast<int>(nodes);
  d.wings.push_back(w);
}

// The extension's elements are found by their prefix, so the prefix must be bound to
// flapbody's namespace: under another URI they belong to someone else's vocabulary, and under
// another prefix flapbody's own elements would be skipped without a word.
void checkExtensionNamespace(const tinyxml2::XMLElement* robot, const ModelDescription& d) {
  for (const auto* a = robot->FirstAttribute(); a; a = a->Next()) {
    const std::string name = a->Name(), value = a->Value();
    if (name == "xmlns:flapbody" && value != kExtensionNamespace)
      throw ModelError(d.file, "<robot> attribute xmlns:flapbody",
                       "binds the prefix to namespace " + quote(value) +
                           ", not flapbody's extension namespace " + quote(kExtensionNamespace));
    if (name.rfind("xmlns:", 0) == 0 && name != "xmlns:flapbody" && value == kExtensionNamespace)
      throw ModelError(d.file, "<robot> attribute " + name,
                       "binds flapbody's extension namespace to prefix " + quote(name.substr(6)) +
                           ": flapbody reads its elements under the prefix 'flapbody:'");
  }
}

void readExtension(const tinyxml2::XMLElement* robot, ModelDescription& d) {
  checkExtensionNamespace(robot, d);
  int n_env = 0, n_stroke = 0;
  for (const auto* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    if (tag.rfind("flapbody:", 0) != 0) continue;
    const bool once = tag == "flapbody:environment" || tag == "flapbody:stroke";
    if (once && ++(tag == "flapbody:environment" ? n_env : n_stroke) > 1)
      throw ModelError(d.file, "<" + tag + ">", "appears more than once");
    if (tag == "flapbody:environment") {
      readEnvironment(e, d);
    } else if (tag == "flapbody:stroke") {
      readStroke(e, d);
    } else if (tag == "flapbody:wing") {
      readWing(e, d);
    } else {
      throw ModelError(d.file, "<" + tag + "> (line " + std::to_string(e->GetLineNum()) + ")",
                       "unknown flapbody extension element (known: flapbody:environment, "
                       "flapbody:stroke, flapbody:wing)");
    }
  }
}

bool isOneDof(JointType t) {
  return t == JointType::Revolute || t == JointType::Continuous || t == JointType::Prismatic;
}

/// The joints on the path from `link` up to the root (the parser has refused cycles).
std::set<std::string> findJointsAbove(const ModelDescription& d, const std::string& link) {
  std::set<std::string> above;
  for (const JointDescription* j = d.findJointByChild(link); j; j = d.findJointByChild(j->parent))
    if (!above.insert(j->name).second) break;
  return above;
}

/// A wing's flap and pitch joints must carry its link (be its ancestors, the flap inboard of
/// the pitch), and no two wings may share one: otherwise the flap angle would not move the wing.
void checkWingJoints(const ModelDescription& d, const WingDescription& w, const std::string& label,
                     std::map<std::string, std::string>& owner) {
  const std::set<std::string> above = findJointsAbove(d, w.link);
  const std::pair<const std::string*, const char*> joints[] = {{&w.flap_joint, "flap_joint"},
                                                               {&w.pitch_joint, "pitch_joint"}};
  for (const auto& [joint, attr] : joints) {
    if (joint->empty()) continue;
    if (!above.count(*joint))
      throw ModelError(d.file, label + " attribute " + attr,
                       "joint " + quote(*joint) + " does not carry the wing's link " +
                           quote(w.link) + " (it is not on the path from the link to the root)");
    const auto [it, fresh] =
        owner.emplace(*joint, std::string("the ") + attr + " of wing " + quote(w.name));
    if (!fresh)
      throw ModelError(d.file, label + " attribute " + attr,
                       "joint " + quote(*joint) + " is already " + it->second +
                           ": each wing needs its own joints");
  }
  if (!w.pitch_joint.empty() &&
      findJointsAbove(d, d.findJoint(w.flap_joint)->child).count(w.pitch_joint))
    throw ModelError(d.file, label + " attribute pitch_joint",
                     "joint " + quote(w.pitch_joint) + " lies inboard of the flap joint " +
                         quote(w.flap_joint) + ": the pitch joint must be outboard of the flap");
}

void checkExtensionAgainstTree(ModelDescription& d) {
  std::set<std::string> names;
  std::map<std::string, std::string> joint_owner;
  for (const auto& w : d.wings) {
    const std::string label = "<flapbody:wing name='" + w.name + "'>";
    if (!names.insert(w.name).second) throw ModelError(d.file, label, "duplicate wing name");
    if (!d.findLink(w.link))
      throw ModelError(d.file, label + " attribute link", "no link named " + quote(w.link));
    auto check1 = [&](const std::string& jn, const char* attr) {
      const JointDescription* j = d.findJoint(jn);
      if (!j) throw ModelError(d.file, label + " attribute " + attr, "no joint named " + quote(jn));
      if (!isOneDof(j->type))
        throw ModelError(d.file, label + " attribute " + attr,
                         "joint " + quote(jn) + " is " + toString(j->type) +
                             ", not a 1-DOF (revolute, continuous, prismatic) joint");
    };
    check1(w.flap_joint, "flap_joint");
    if (!w.pitch_joint.empty()) check1(w.pitch_joint, "pitch_joint");
    checkWingJoints(d, w, label, joint_owner);
    if (w.schedule == PitchSchedule::Reversal) {
      const JointDescription* pj = d.findJoint(w.pitch_joint);
      if (pj->type == JointType::Prismatic)
        throw ModelError(d.file, label + " attribute pitch_joint",
                         "joint " + quote(w.pitch_joint) + " is prismatic; wing pitch must rotate");
    }
  }
  if (d.stroke) {
    for (const auto& a : d.stroke->actuated) {
      const JointDescription* j = d.findJoint(a);
      if (!j)
        throw ModelError(d.file, "<flapbody:stroke> attribute actuated",
                         "no joint named " + quote(a));
      if (!isOneDof(j->type))
        throw ModelError(d.file, "<flapbody:stroke> attribute actuated",
                         "joint " + quote(a) + " is " + toString(j->type) + ", not 1-DOF");
    }
  }
  if (!d.wings.empty() && !d.stroke)
    throw ModelError(d.file, "<flapbody:stroke>",
                     "missing: a model with wings needs the stroke (frequency, alpha_m_deg)");
}

// urdfdom logs an <inertial> it cannot read (a mass or inertia that is not a number, nan and
// inf included, or a malformed origin) but keeps the link with zero mass and inertia, so the
// link would silently be massless. The numbers are read here as well and must agree.
void checkInertialAsRead(const std::string& file, const tinyxml2::XMLElement& link_xml,
                         const urdf::Inertial& in) {
  const std::string where = "link " + quote(link_xml.Attribute("name")) + " <inertial>";
  const tinyxml2::XMLElement* inertial = link_xml.FirstChildElement("inertial");
  const tinyxml2::XMLElement* mass = inertial->FirstChildElement("mass");
  const tinyxml2::XMLElement* inertia = inertial->FirstChildElement("inertia");
  if (!mass || !inertia) throw ModelError(file, where, "needs a <mass> and an <inertia>");
  const double m = ExtensionReader(file, mass, where + " <mass>").getDouble("value");
  const ExtensionReader r(file, inertia, where + " <inertia>");
  const std::array<double, 6> mine = {r.getDouble("ixx"), r.getDouble("iyy"), r.getDouble("izz"),
                                      r.getDouble("ixy"), r.getDouble("ixz"), r.getDouble("iyz")};
  const std::array<double, 6> urdfdom = {in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz};
  if (m != in.mass || mine != urdfdom)
    throw ModelError(file, where,
                     "urdfdom could not read it (its reason is printed above) and would make the "
                     "link massless");
}

// The names come from tinyxml2 and are looked up in urdfdom's model, whose TinyXML 1 keeps a
// carriage return in an attribute that tinyxml2 turns into a line feed: such a name is not
// found there.
constexpr const char* kNameReadDifferently =
    "name not found in urdfdom's model (urdfdom reads it differently: a carriage return or "
    "another control character in the name?)";

/// The link names, each once (throws naming the element otherwise).
std::set<std::string> readLinkNames(const std::string& file, const tinyxml2::XMLElement* robot) {
  std::set<std::string> link_names;
  for (const auto* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const char* n = l->Attribute("name");
    if (!n)
      throw ModelError(file, "<link> (line " + std::to_string(l->GetLineNum()) + ")",
                       "has no name");
    if (!link_names.insert(n).second) throw ModelError(file, "link " + quote(n), "defined twice");
  }
  return link_names;
}

/// A tree needs one parent joint per link and no way back to a link from its descendants:
/// follows each link's parents up to the root, refusing a revisit (the cycle, named).
void checkNoCycle(const std::string& file, const std::map<std::string, std::string>& parent_of,
                  const std::map<std::string, std::string>& joint_to) {
  for (const auto& [start, unused] : parent_of) {
    std::vector<std::string> path{start};
    std::set<std::string> seen{start};
    for (auto it = parent_of.find(start); it != parent_of.end(); it = parent_of.find(it->second)) {
      if (!seen.insert(it->second).second) {
        std::string chain = quote(it->second);
        for (auto p = path.rbegin(); p != path.rend(); ++p) chain += " <- " + quote(*p);
        throw ModelError(file, "joint " + quote(joint_to.at(start)),
                         "closes a cycle in the link tree (" + chain + "): a URDF must be a tree");
      }
      path.push_back(it->second);
    }
  }
}

/// Joints in file order, after checking names, types, links, limits, one parent per link and
/// the absence of cycles.
std::vector<std::string> checkLinksAndJoints(const std::string& file,
                                             const tinyxml2::XMLElement* robot) {
  const std::set<std::string> link_names = readLinkNames(file, robot);
  std::vector<std::string> joint_order;
  std::set<std::string> joint_names;
  std::map<std::string, std::string> parent_of, joint_to;  // child link -> parent link, joint
  for (const auto* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* n = j->Attribute("name");
    const std::string where =
        "joint " + quote(n ? n : "?") + " (line " + std::to_string(j->GetLineNum()) + ")";
    if (!n) throw ModelError(file, where, "has no name");
    if (!joint_names.insert(n).second) throw ModelError(file, where, "defined twice");
    const char* type = j->Attribute("type");
    if (!type) throw ModelError(file, where, "has no type");
    std::string ends[2];
    for (int k = 0; k < 2; ++k) {
      const char* tag = k == 0 ? "parent" : "child";
      const auto* e = j->FirstChildElement(tag);
      const char* ln = e ? e->Attribute("link") : nullptr;
      if (!ln) throw ModelError(file, where, std::string("has no <") + tag + " link=...>");
      if (!link_names.count(ln))
        throw ModelError(file, where, std::string(tag) + " link " + quote(ln) + " does not exist");
      ends[k] = ln;
    }
    if (ends[0] == ends[1])
      throw ModelError(file, where, "joins link " + quote(ends[0]) + " to itself");
    if (parent_of.count(ends[1]))
      throw ModelError(file, where,
                       "child link " + quote(ends[1]) + " already has the parent joint " +
                           quote(joint_to[ends[1]]) + ": a link has one parent in a tree");
    parent_of[ends[1]] = ends[0];
    joint_to[ends[1]] = n;
    const std::string t = type;
    if ((t == "revolute" || t == "prismatic") && !j->FirstChildElement("limit"))
      throw ModelError(file, where,
                       "a " + t + " joint needs <limit> (use 'continuous' for unlimited rotation)");
    joint_order.push_back(n);
  }
  checkNoCycle(file, parent_of, joint_to);
  return joint_order;
}

/// The inertial as urdfdom read it, checked: a mass that is finite and not negative, zero
/// inertia with zero mass, and an inertia a rigid body can have.
InertialDescription readInertial(const std::string& file, const std::string& link,
                                 const tinyxml2::XMLElement& element, const urdf::Inertial& in) {
  checkInertialAsRead(file, element, in);
  InertialDescription id;
  id.mass = in.mass;
  id.origin = toPose(in.origin);
  id.inertia = {in.ixx, in.iyy, in.izz, in.ixy, in.ixz, in.iyz};
  const std::string where = "link " + quote(link) + " <inertial>";
  if (!std::isfinite(id.mass) || id.mass < 0)
    throw ModelError(file, where,
                     "mass " + formatNumber(id.mass) + " kg is negative or not finite");
  if (id.mass == 0) {
    for (double v : id.inertia)
      if (v != 0)
        throw ModelError(
            file, where,
            "mass 0 kg with a non-zero inertia (ixx..izz = " + formatNumber(id.inertia[0]) + " " +
                formatNumber(id.inertia[1]) + " " + formatNumber(id.inertia[2]) +
                "): a massless link must have zero inertia");
  }
  const std::string why = checkInertiaPhysical(id.inertia);
  if (!why.empty()) throw ModelError(file, where, why);
  return id;
}

JointType toJointType(int urdf_type, const std::string& file, const std::string& joint) {
  switch (urdf_type) {
    case urdf::Joint::FIXED:
      return JointType::Fixed;
    case urdf::Joint::REVOLUTE:
      return JointType::Revolute;
    case urdf::Joint::CONTINUOUS:
      return JointType::Continuous;
    case urdf::Joint::PRISMATIC:
      return JointType::Prismatic;
    case urdf::Joint::PLANAR:
      return JointType::Planar;
    case urdf::Joint::FLOATING:
      return JointType::Floating;
    default:
      throw ModelError(file, "joint " + quote(joint), "unsupported joint type");
  }
}

/// One joint as urdfdom read it, its axis normalized (urdfdom does not normalize the axis and
/// accepts zero: docs/theory/SIMBODY_ON_DEBIAN.md item 5), with its line in the file.
JointDescription readJoint(const std::string& file, const tinyxml2::XMLElement* robot,
                           const std::string& n, const urdf::Joint& j) {
  JointDescription jd;
  jd.name = n;
  jd.parent = j.parent_link_name;
  jd.child = j.child_link_name;
  jd.origin = toPose(j.parent_to_joint_origin_transform);
  jd.type = toJointType(j.type, file, n);
  const double ax = j.axis.x, ay = j.axis.y, az = j.axis.z;
  const double norm = std::sqrt(ax * ax + ay * ay + az * az);
  const bool needs_axis = jd.type != JointType::Fixed && jd.type != JointType::Floating;
  if (needs_axis) {
    if (!(norm > 1e-12) || !std::isfinite(norm))
      throw ModelError(file, "joint " + quote(n) + " <axis>",
                       "axis (" + formatNumber(ax) + " " + formatNumber(ay) + " " +
                           formatNumber(az) + ") has zero length");
    jd.axis = {ax / norm, ay / norm, az / norm};
  }
  if (j.limits) {
    jd.lower = j.limits->lower;
    jd.upper = j.limits->upper;
  }
  for (const auto* je = robot->FirstChildElement("joint"); je; je = je->NextSiblingElement("joint"))
    if (n == je->Attribute("name")) jd.line = je->GetLineNum();
  return jd;
}

}  // namespace

ModelDescription parseModelString(const std::string& xml, const std::string& file) {
  ModelDescription d;
  d.file = file;
  if (xml.find_first_not_of(" \t\r\n") == std::string::npos)
    throw ModelError(file, "file", "is empty: not a model file");
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    throw ModelError(file, "XML (line " + std::to_string(doc.ErrorLineNum()) + ")",
                     std::string("malformed: ") + doc.ErrorStr());
  }
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw ModelError(file, "<robot>", "missing root element");

  // Our own structural checks first, so that messages name the element (urdfdom logs
  // its reasons through console_bridge and only returns null, and walks a cyclic tree forever).
  const std::vector<std::string> joint_order = checkLinksAndJoints(file, robot);

  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model)
    throw ModelError(file, "URDF", "urdfdom rejected the model (its reason is printed above)");
  d.name = model->getName();
  d.root_link = model->getRoot() ? model->getRoot()->name : "";

  for (const auto* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const std::string n = l->Attribute("name");
    auto link = model->getLink(n);
    if (!link) throw ModelError(file, "link " + quote(n), kNameReadDifferently);
    LinkDescription ld;
    ld.name = n;
    if (link->inertial) ld.inertial = readInertial(file, n, *l, *link->inertial);
    d.links.push_back(ld);
  }
  for (const auto& n : joint_order) {
    auto j = model->getJoint(n);
    if (!j) throw ModelError(file, "joint " + quote(n), kNameReadDifferently);
    d.joints.push_back(readJoint(file, robot, n, *j));
  }
  readExtension(robot, d);
  checkExtensionAgainstTree(d);
  return d;
}

ModelDescription readModelFile(const std::string& path) {
  // A bound on what is read, so that a device (/dev/urandom) or a huge file fails quickly
  // instead of filling memory: the largest model files are a few hundred kB.
  constexpr std::streamsize kMaxModelBytes = 64 << 20;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ModelError(path, "file", "is a folder, not a model file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path, "file", "cannot be opened");
  std::string text;
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<size_t>(in.gcount()));
    if (static_cast<std::streamsize>(text.size()) > kMaxModelBytes)
      throw ModelError(path, "file",
                       "is larger than " + std::to_string(kMaxModelBytes >> 20) +
                           " MiB (or a device that never ends): not a model file");
  }
  if (text.find('\0') != std::string::npos)
    throw ModelError(path, "file", "contains a NUL byte: binary data, not a model file");
  return parseModelString(text, path);
}

}  // namespace flapbody
