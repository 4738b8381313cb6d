#include "plugin/view_geometry.h"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "plugin/stl_mesh.h"

namespace flapbody {

namespace sb = SimTK;

const char* toString(ViewShapeKind kind) {
  switch (kind) {
    case ViewShapeKind::Ellipsoid:
      return "ellipsoid";
    case ViewShapeKind::Box:
      return "box";
    case ViewShapeKind::Cylinder:
      return "cylinder";
    case ViewShapeKind::Sphere:
      return "sphere";
    case ViewShapeKind::Mesh:
      return "mesh";
  }
  return "?";
}

namespace {

ViewPose toViewPose(const sb::Transform& X) {
  ViewPose p;
  const sb::Quaternion q = X.R().convertRotationToQuaternion();
  for (int i = 0; i < 3; ++i) p.xyz[i] = X.p()[i];
  for (int i = 0; i < 4; ++i) p.quaternion_wxyz[i] = q[i];
  return p;
}

sb::Rotation toRotation(const std::array<double, 4>& q) {
  return sb::Rotation(sb::Quaternion(q[0], q[1], q[2], q[3]));
}

// Stations r_hat = (1 - cos(pi k / (n - 1))) / 2: dense at the root and the tip, where the Beta
// chord changes fastest. The ends themselves are moved in by a hair so that c(r) is finite.
std::vector<double> spanStations(int n) {
  std::vector<double> r(n);
  for (int k = 0; k < n; ++k) r[k] = 0.5 * (1 - std::cos(M_PI * k / (n - 1)));
  return r;
}

ViewWing makeWing(const FlapModel& model, int w, int link, int stations) {
  const WingInfo& info = model.getWing(w);
  const BetaPlanform& p = *info.planform;
  const double x0 = info.description->pitch_axis, R = p.getLength();
  ViewWing v;
  v.name = info.name;
  v.link = link;
  v.length = R;
  v.tip = {0, R, 0};
  const std::vector<double> r_hat = spanStations(stations);
  // Chord at the first interior station stands in for an infinite root chord (lambda < 1).
  const double root_chord = p.calcChordFromFractions(r_hat[1], 1 - r_hat[1]);
  for (size_t k = 0; k < r_hat.size(); ++k) {
    double c = p.calcChordFromFractions(r_hat[k], 1 - r_hat[k]);
    if (k == 0 && !(std::isfinite(c) && c <= 2 * root_chord)) c = root_chord;
    v.leading.push_back({x0 * c, r_hat[k] * R});
    v.trailing.push_back({-(1 - x0) * c, r_hat[k] * R});
  }
  return v;
}

// The solid ellipsoid of the link's mass and inertia (file comment), or nothing for a link
// without mass.
bool makeInertiaEllipsoid(const LinkDescription& l, int link, ViewShape& shape) {
  if (!l.inertial || !(l.inertial->mass > 0)) return false;
  const InertialDescription& in = *l.inertial;
  const auto& I = in.inertia;  // ixx iyy izz ixy ixz iyz (URDF: the tensor's entries)
  Eigen::Matrix3d M;
  M << I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2];
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M);
  Eigen::Matrix3d V = eig.eigenvectors();
  if (V.determinant() < 0) V.col(2) = -V.col(2);
  const Eigen::Vector3d m = eig.eigenvalues();
  shape.link = link;
  shape.kind = ViewShapeKind::Ellipsoid;
  shape.source = "inertia";
  for (int a = 0; a < 3; ++a) {
    const double s2 = 5 * (m[(a + 1) % 3] + m[(a + 2) % 3] - m[a]) / (2 * in.mass);
    shape.size[a] = std::sqrt(std::max(s2, 0.0));
  }
  sb::Mat33 R_in;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R_in(i, j) = V(i, j);
  const sb::Rotation R_LP = toRotation(in.origin.quaternion_wxyz) *
                            sb::Rotation(R_in, true);  // principal axes in the link frame
  const sb::Vec3 p(in.origin.xyz[0], in.origin.xyz[1], in.origin.xyz[2]);
  shape.origin = toViewPose(sb::Transform(R_LP, p));
  return true;
}

ViewPose toViewPose(const urdf::Pose& p) {
  ViewPose v;
  v.xyz = {p.position.x, p.position.y, p.position.z};
  double w, x, y, z;
  p.rotation.getQuaternion(x, y, z, w);
  v.quaternion_wxyz = {w, x, y, z};
  return v;
}

// A mesh's filename as a path: file:// stripped, relative names from the model file's folder;
// package:// (a ROS package path) cannot be resolved without ROS.
std::string meshPath(const std::string& model_file, const std::string& name) {
  std::string n = name;
  if (n.rfind("file://", 0) == 0) n = n.substr(7);
  if (n.find("://") != std::string::npos)
    throw std::runtime_error("'" + name + "': only plain paths and file:// are resolved");
  const std::filesystem::path p(n);
  if (p.extension() != ".stl" && p.extension() != ".STL")
    throw std::runtime_error("'" + name + "': only STL meshes are read");
  return p.is_absolute() ? n : (std::filesystem::path(model_file).parent_path() / p).string();
}

// URDF visuals per link name (box, cylinder, sphere, STL mesh); what is left out goes to notes.
std::map<std::string, std::vector<ViewShape>> readVisuals(const std::string& file,
                                                          std::vector<std::string>& notes) {
  std::map<std::string, std::vector<ViewShape>> out;
  std::ifstream in(file);
  if (!in) return out;
  std::stringstream text;
  text << in.rdbuf();
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(text.str());
  if (!urdf) return out;
  for (const auto& [name, link] : urdf->links_) {
    for (const auto& visual : link->visual_array) {
      if (!visual || !visual->geometry) continue;
      ViewShape s;
      s.source = "visual";
      s.origin = toViewPose(visual->origin);
      const urdf::Geometry& g = *visual->geometry;
      if (g.type == urdf::Geometry::BOX) {
        const auto& b = static_cast<const urdf::Box&>(g).dim;
        s.kind = ViewShapeKind::Box;
        s.size = {b.x, b.y, b.z};
      } else if (g.type == urdf::Geometry::CYLINDER) {
        const auto& c = static_cast<const urdf::Cylinder&>(g);
        s.kind = ViewShapeKind::Cylinder;
        s.size = {c.radius, c.radius, c.length};
      } else if (g.type == urdf::Geometry::SPHERE) {
        const double r = static_cast<const urdf::Sphere&>(g).radius;
        s.kind = ViewShapeKind::Sphere;
        s.size = {r, r, r};
      } else if (g.type == urdf::Geometry::MESH) {
        const auto& m = static_cast<const urdf::Mesh&>(g);
        try {
          s.kind = ViewShapeKind::Mesh;
          s.size = {m.scale.x, m.scale.y, m.scale.z};
          s.triangles = readStlTriangles(meshPath(file, m.filename));
          for (size_t i = 0; i < s.triangles.size(); ++i)
            s.triangles[i] = static_cast<float>(s.triangles[i] * s.size[i % 3]);
        } catch (const std::exception& e) {
          notes.push_back("link '" + name + "': mesh visual not drawn (" + e.what() + ")");
          continue;
        }
      } else {
        continue;
      }
      out[name].push_back(s);
    }
  }
  return out;
}

// Half the largest dimension of a shape, about its own origin [m].
double extent(const ViewShape& s) {
  double e = 0;
  for (float v : s.triangles) e = std::max(e, std::abs(static_cast<double>(v)));
  const double k = s.kind == ViewShapeKind::Box ? 0.5 : 1.0;
  const double size = s.kind == ViewShapeKind::Cylinder
                          ? std::max(s.size[0], 0.5 * s.size[2])
                          : k * std::max({s.size[0], s.size[1], s.size[2]});
  return s.kind == ViewShapeKind::Mesh ? e : std::max(e, size);
}

void addJointLines(const FlapModel& model, const std::map<std::string, int>& link_index,
                   ViewGeometry& g) {
  const ModelDescription& d = model.getDescription();
  for (const JointDescription& j : d.joints) {
    const bool one_dof = j.type == JointType::Revolute || j.type == JointType::Continuous ||
                         j.type == JointType::Prismatic;
    if (!one_dof || !link_index.count(j.child)) continue;
    g.axes.push_back(
        {j.name, link_index.at(j.child), {0, 0, 0}, j.axis, j.type == JointType::Prismatic});
  }
  for (int w = 0; w < model.getNumWings(); ++w) {
    const WingInfo& info = model.getWing(w);
    const JointDescription* flap = d.findJoint(info.description->flap_joint);
    if (!flap || !link_index.count(flap->parent)) continue;  // a flap hinge on the world
    const sb::Vec3 n = toRotation(flap->origin.quaternion_wxyz) *
                       sb::Vec3(flap->axis[0], flap->axis[1], flap->axis[2]);
    g.stroke_planes.push_back({info.name,
                               link_index.at(flap->parent),
                               flap->origin.xyz,
                               {n[0], n[1], n[2]},
                               info.planform->getLength()});
  }
}

}  // namespace

ViewGeometry calcViewGeometry(const FlapModel& model, int span_stations) {
  if (span_stations < 3)
    throw std::invalid_argument("span stations must be >= 3 (got " + std::to_string(span_stations) +
                                ")");
  const ModelDescription& d = model.getDescription();
  ViewGeometry g;
  g.model = d.name;
  std::map<std::string, int> link_index;
  for (const LinkDescription& l : d.links) {
    if (l.name == "world") continue;
    const JointDescription* j = d.findJointByChild(l.name);
    // The root (no parent joint) is welded to Ground at the origin: Ground's pose is its pose.
    link_index[l.name] = static_cast<int>(g.links.size());
    g.links.push_back(l.name);
    g.bodies.push_back(j ? model.findMobilizer(j->name) : sb::GroundIndex);
  }
  std::map<std::string, int> wing_of_link;
  for (int w = 0; w < model.getNumWings(); ++w) {
    const std::string& link = model.getWing(w).description->link;
    wing_of_link[link] = w;
    g.wings.push_back(makeWing(model, w, link_index.at(link), span_stations));
    g.length_scale = w == 0 ? g.wings[0].length : std::max(g.length_scale, g.wings[w].length);
  }
  const auto visuals = readVisuals(d.file, g.notes);
  double largest_semi_axis = 0;
  for (const LinkDescription& l : d.links) {
    if (!link_index.count(l.name)) continue;
    const int li = link_index.at(l.name);
    if (auto it = visuals.find(l.name); it != visuals.end()) {
      for (ViewShape s : it->second) {
        s.link = li;
        g.shapes.push_back(s);
      }
      continue;
    }
    ViewShape s;
    if (wing_of_link.count(l.name) || !makeInertiaEllipsoid(l, li, s)) continue;
    g.shapes.push_back(s);
  }
  for (const ViewShape& s : g.shapes) largest_semi_axis = std::max(largest_semi_axis, extent(s));
  if (g.wings.empty() && largest_semi_axis > 0) g.length_scale = 2 * largest_semi_axis;
  addJointLines(model, link_index, g);
  return g;
}

ViewFrame calcViewFrame(const FlapModel& model, const ViewGeometry& g, const sb::State& s) {
  const sb::SimbodyMatterSubsystem& matter = model.getMatter();
  ViewFrame f;
  f.time = s.getTime();
  for (sb::MobilizedBodyIndex b : g.bodies)
    f.poses.push_back(toViewPose(matter.getMobilizedBody(b).getBodyTransform(s)));
  for (int w = 0; w < static_cast<int>(g.wings.size()); ++w) {
    const ViewWing& wing = g.wings[w];
    const sb::Transform& X = matter.getMobilizedBody(g.bodies[wing.link]).getBodyTransform(s);
    const sb::Vec3 tip = X * sb::Vec3(wing.tip[0], wing.tip[1], wing.tip[2]);
    f.tips.push_back({tip[0], tip[1], tip[2]});
    WingLoads loads;
    if (model.hasAerodynamics()) loads = model.calcWingLoads(s, w);
    const sb::Vec3 cp = X * sb::Vec3(0, loads.center_of_pressure, 0);
    f.force_at.push_back({cp[0], cp[1], cp[2]});
    f.force.push_back(
        {loads.force_in_ground[0], loads.force_in_ground[1], loads.force_in_ground[2]});
    f.branches.push_back(model.getStrokeSign(s, w));
  }
  return f;
}

ViewMotion framesOfSimulation(const FlapModel& model, const ViewGeometry& g,
                              const SimulationResult& result) {
  ViewMotion m;
  m.name = "simulation";
  m.period = result.period;
  m.reversal_times = result.reversal_times;
  sb::State s = model.getDefaultState();
  std::vector<int> sign(model.getNumWings(), 0);
  for (const Sample& sample : result.samples) {
    s.updTime() = sample.time;
    model.setStateVector(s, sb::Vector(static_cast<int>(sample.x.size()), sample.x.data()));
    for (int w = 0; w < model.getNumWings(); ++w) {
      const PitchScheduleMotionImpl* p = model.getWing(w).pitch_motion;
      sign[w] =
          p && std::abs(sample.eta[w] - p->getEta(-1)) < std::abs(sample.eta[w] - p->getEta(1))
              ? -1
              : (p ? 1 : 0);
    }
    model.setStrokeSigns(s, sign);
    model.getSystem().realize(s, sb::Stage::Velocity);
    m.frames.push_back(calcViewFrame(model, g, s));
  }
  return m;
}

}  // namespace flapbody
