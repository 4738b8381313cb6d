#pragma once
// What a 3-D view draws of a built model, and where it is at one instant: shapes fixed in the
// links' frames (ViewGeometry, found once) and the links' poses, wing tips and lift vectors of
// one State (ViewFrame). Nothing here knows a model's names or number of wings.
//
//   const FlapModel model = FlapModel::build(readModelFile("urdf/hawkmoth.urdf"));
//   const ViewGeometry g = calcViewGeometry(model);
//   g.links            // every link but "world", in file order (the poses of a frame follow it)
//   g.wings[0].leading // (x_W, y_W) of the leading edge: x_W = x0 c(r) at y_W = r
//   g.shapes[0]        // the body: ellipsoid with semi-axes (24.6, 4.9, 4.9) mm along its
//                      // principal axes, from m = 1.648 g and I = (1.6e-8, 2.08e-7, 2.08e-7)
//   ViewFrame f = calcViewFrame(model, g, state);   // state realized to Velocity
//
// Wings: the Beta chord of the model file in the wing frame W (docs/MODEL_FILE.md), leading
// edge at x_W = x0 c(r), trailing edge at x_W = -(1 - x0) c(r), sampled at span stations
// clustered at both ends (the chord's root and tip behaviour is a power of r_hat and 1 - r_hat);
// a chord that is infinite at the root (lambda < 1) is drawn at its value at the first station.
// Bodies: a link's URDF visuals (box, cylinder, sphere, STL mesh) when it has any, else, for a
// link with mass that is not a wing, the solid ellipsoid of the same mass and inertia: with
// principal moments I_a, I_b, I_c about the mass centre, the semi-axis along a is
//   a^2 = 5 (I_b + I_c - I_a) / (2 m)   (I_a = m (b^2 + c^2) / 5 for a solid ellipsoid).
// A mesh file is found relative to the model file's folder (or as file://PATH); one that cannot
// be read (package:// URIs, other formats than STL, a broken file) is left out with a note in
// `notes`, and a link left without visuals gets its ellipsoid.
// Lines: the axis of every 1-DOF joint through the child frame's origin (fixed in the child
// link: a pin's axis is fixed in both links), and for each wing the stroke plane, the disc of
// radius R about the flap axis at the flap hinge, fixed in the flap joint's parent link.
#include <Simbody.h>

#include <array>
#include <complex>
#include <string>
#include <vector>

#include "plugin/flap_model.h"
#include "plugin/simulation.h"

namespace flapbody {

/// A rigid placement in a link frame: translation [m] and unit quaternion (w, x, y, z).
struct ViewPose {
  std::array<double, 3> xyz{0, 0, 0};
  std::array<double, 4> quaternion_wxyz{1, 0, 0, 0};
};

enum class ViewShapeKind { Ellipsoid, Box, Cylinder, Sphere, Mesh };
const char* toString(ViewShapeKind kind);

struct ViewShape {
  int link = -1;  ///< index in ViewGeometry::links
  ViewShapeKind kind = ViewShapeKind::Ellipsoid;
  /// Ellipsoid: semi-axes; box: edge lengths; cylinder: (radius, radius, length) along z;
  /// sphere: (radius, radius, radius); mesh: its scale [m].
  std::array<double, 3> size{0, 0, 0};
  std::vector<float> triangles;  ///< mesh: 9 per triangle, in the shape frame, scaled [m]
  ViewPose origin;               ///< the shape's frame in the link frame
  std::string source;            ///< "inertia" or "visual"
};

struct ViewWing {
  std::string name;
  int link = -1;  ///< the wing link (frame W)
  /// (x_W, y_W) of the edges at the same span stations, root to tip [m].
  std::vector<std::array<double, 2>> leading, trailing;
  std::array<double, 3> tip{0, 0, 0};  ///< on the pitch axis at r = R, in W [m]
  double length = 0;                   ///< R [m]
};

struct ViewAxis {
  std::string joint;
  int link = -1;                         ///< the child link, whose frame holds the axis
  std::array<double, 3> point{0, 0, 0};  ///< in the link frame [m]
  std::array<double, 3> direction{1, 0, 0};
  bool translation = false;  ///< a prismatic joint's direction of motion
};

struct ViewStrokePlane {
  std::string wing;
  int link = -1;                                           ///< the flap joint's parent link
  std::array<double, 3> center{0, 0, 0}, normal{0, 0, 1};  ///< in the link frame
  double radius = 0;                                       ///< R [m]
};

struct ViewGeometry {
  std::string model;
  std::vector<std::string> links;                 ///< every link but "world"
  std::vector<SimTK::MobilizedBodyIndex> bodies;  ///< the body of each link
  std::vector<ViewShape> shapes;
  std::vector<ViewWing> wings;  ///< FlapModel wing order
  std::vector<ViewAxis> axes;
  std::vector<ViewStrokePlane> stroke_planes;
  double length_scale = 1;  ///< the longest wing's span, else twice the largest half size [m]
  std::vector<std::string> notes;
};

/// One instant: poses of the links in ground, wing tips, aerodynamic force per wing.
struct ViewFrame {
  double time = 0;
  std::vector<ViewPose> poses;                  ///< per ViewGeometry::links, in ground
  std::vector<std::array<double, 3>> tips;      ///< per wing, in ground [m]
  std::vector<std::array<double, 3>> force_at;  ///< per wing: centre of pressure [m]
  std::vector<std::array<double, 3>> force;     ///< per wing: aerodynamic force, ground [N]
  std::vector<int> branches;                    ///< per wing: +1 downstroke, -1 upstroke
};

/// A played motion: frames in time order with the stroke reversals among them.
struct ViewMotion {
  std::string name;         ///< "orbit", "leading mode", "simulation"
  std::string description;  ///< one sentence for the viewer
  double period = 0;        ///< T [s]
  std::vector<ViewFrame> frames;
  std::vector<double> reversal_times;  ///< all wings, in time order [s]
  std::vector<int> reversal_wings;     ///< the wing of each reversal
  /// The leading multiplier (a run along a Floquet mode; 0 otherwise) and its start displacement.
  std::complex<double> multiplier{0, 0};
  std::vector<std::pair<std::string, double>> displacement;
};

/// The geometry of `model` (file comment). `span_stations` >= 3 points per edge.
ViewGeometry calcViewGeometry(const FlapModel& model, int span_stations = 41);

/// The frame of a State realized to Velocity (the loads need the wings' velocities). The force
/// is placed at the centre of pressure on the wing's pitch axis (y_W = its span station); its
/// ground-z component is the wing's lift. Without aerodynamics the forces are zero.
ViewFrame calcViewFrame(const FlapModel& model, const ViewGeometry& geometry,
                        const SimTK::State& state);

/// The frames of a simulation (plugin/simulation.h samples): each sample's x, time and wing
/// branches (read off its eta: alpha_m on the downstroke) made into a State.
ViewMotion framesOfSimulation(const FlapModel& model, const ViewGeometry& geometry,
                              const SimulationResult& result);

}  // namespace flapbody
