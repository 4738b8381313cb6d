#pragma once
// The model description: a URDF file plus the flapbody extension (docs/MODEL_FILE.md),
// read into plain data with units checked, before anything is built in Simbody.
//
//   ModelDescription d = readModelFile("urdf/hawkmoth.urdf");
//   d.joints   -> the URDF joints in file order (type, frames, axis, limits)
//   d.links    -> the URDF links with their inertials (validated: mass >= 0, the inertia
//                 tensor positive semi-definite and satisfying the triangle inequality,
//                 judged relative to its own scale so insect-sized inertias are handled and a
//                 thin plate, which sits exactly on the triangle boundary, is accepted)
//   d.wings, d.stroke, d.environment -> the extension (docs/MODEL_FILE.md)
//
// The URDF itself is parsed by urdfdom; the extension, the file order of elements and
// the line numbers in messages come from tinyxml2 (urdfdom ignores namespaced elements).
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace flapbody {

enum class JointType { Fixed, Revolute, Continuous, Prismatic, Planar, Floating };
const char* toString(JointType type);

/// A rigid transform as URDF writes it: translation [m] and unit quaternion (w, x, y, z).
struct PoseDescription {
  std::array<double, 3> xyz{0, 0, 0};
  std::array<double, 4> quaternion_wxyz{1, 0, 0, 0};
};

struct InertialDescription {
  double mass = 0;                                  ///< [kg]
  PoseDescription origin;                           ///< centre of mass frame in the link frame
  std::array<double, 6> inertia{0, 0, 0, 0, 0, 0};  ///< ixx, iyy, izz, ixy, ixz, iyz [kg m^2]
                                                    ///< about the COM, in the inertial frame
};

struct LinkDescription {
  std::string name;
  std::optional<InertialDescription> inertial;  ///< absent: a massless link
};

struct JointDescription {
  std::string name;
  JointType type = JointType::Fixed;
  std::string parent, child;
  PoseDescription origin;               ///< joint frame (= child frame at q = 0) in parent
  std::array<double, 3> axis{1, 0, 0};  ///< unit axis in the joint frame (normalized on read)
  double lower = 0, upper = 0;          ///< limits of revolute/prismatic joints
  int line = 0;                         ///< line in the file, for messages
};

struct EnvironmentDescription {
  double gravity = 9.81;                ///< [m/s^2], along -z of the world frame
  double air_density = 1.225;           ///< [kg/m^3]
  std::array<double, 3> wind{0, 0, 0};  ///< [m/s], world frame
};

/// The periodic input on the actuated joints:
/// tau(t) = bias + U cos(omega t) + sum_k (a_k cos k omega t + b_k sin k omega t).
struct StrokeDescription {
  double frequency = 0;                 ///< f [Hz]
  double alpha_m = 0.5235987755982988;  ///< mean angle of attack [rad] (30 deg)
  std::vector<std::string> actuated;    ///< 1-DOF joints receiving tau
  std::optional<double> amplitude;      ///< default U per joint [N m]
  double bias = 0;                      ///< tau_0 [N m]
  std::vector<double> harmonics_cos;    ///< a_1, a_2, ... [N m]
  std::vector<double> harmonics_sin;    ///< b_1, b_2, ... [N m]
  double getOmega() const;              ///< 2 pi f [rad/s]
};

enum class PitchSchedule { Reversal, Free };

struct WingDescription {
  std::string name;
  std::string link, flap_joint, pitch_joint;
  PitchSchedule schedule = PitchSchedule::Reversal;
  double length = 0;  ///< R [m]
  double area = 0;    ///< S of this wing [m^2]
  double r1_hat = 0, r2_hat = 0;
  double pitch_axis = 0.25;      ///< x0, chord fraction behind the leading edge
  double velocity_point = 0.75;  ///< chord fraction of the point whose velocity counts
  double force_point = 0.25;     ///< chord fraction where the strip force acts
  double lift_slope = 0;         ///< C_La [1/rad] (lifting line if not given)
  bool lift_slope_given = false;
  int quadrature_nodes = 40;
};

/// The largest stroke frequency a model may have [Hz]: a 0.1 ms wingbeat, ten times the fastest
/// insect's; beyond it no flyer flaps and the fixed steps per period of the analyses shrink to
/// where the time itself loses digits against the step.
inline constexpr double kMaxStrokeFrequency = 1e4;

/// The XML namespace of the <flapbody:...> elements; a file must bind the prefix flapbody to it.
inline constexpr const char* kExtensionNamespace = "https://flapbody.github.io/urdf-extension/1";

struct ModelDescription {
  std::string file;                      ///< where it was read from (for messages)
  std::string name;                      ///< <robot name>
  std::string root_link;                 ///< the tree's root ("world" means Ground)
  std::vector<LinkDescription> links;    ///< file order
  std::vector<JointDescription> joints;  ///< file order
  EnvironmentDescription environment;
  std::optional<StrokeDescription> stroke;
  std::vector<WingDescription> wings;

  const LinkDescription* findLink(const std::string& name) const;
  const JointDescription* findJoint(const std::string& name) const;
  const JointDescription* findJointByChild(const std::string& link) const;
};

/// Reads and validates a model file. Throws ModelError naming the file, the element and
/// the value for: malformed XML, a URDF urdfdom rejects, a joint naming a missing link,
/// a link with two parent joints or a loop of links, a name urdfdom reads differently (a
/// carriage return in it), an <inertial> urdfdom cannot read (which it would only log),
/// a zero axis, a negative or non-finite mass, a non-physical inertia, a missing or
/// invalid extension attribute (for example r2_hat <= r1_hat), an attribute the element does
/// not have (a misspelt name), the prefix flapbody bound to another namespace, an actuated or wing joint
/// that does not exist or is not 1-DOF.
ModelDescription readModelFile(const std::string& path);

/// Same, from a string (file is used in messages only).
ModelDescription parseModelString(const std::string& xml, const std::string& file);

/// Scale-relative inertia check (docs/theory/MODEL.md §4.5): eigenvalues of the symmetric tensor
/// must be >= -tol * trace and satisfy the triangle inequality to tol * trace; returns an empty
/// string when physical, else the reason with the eigenvalues.
std::string checkInertiaPhysical(const std::array<double, 6>& inertia_xx_yy_zz_xy_xz_yz);

}  // namespace flapbody
