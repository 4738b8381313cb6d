#pragma once
// The structure of a built model, found once and read by every layer (the averaging and
// periodic adapters, every command and the report) instead of guessing it from counts, names
// or the order of the state.
//
//   const FlapModel model = FlapModel::build(readModelFile("urdf/hawkmoth.urdf"));
//   const ModelStructure st = calcModelStructure(model);
//   st.coordinates[0].role;       // CoordinateRole::VerticalTranslation (the heave joint)
//   st.cyclic;                    // {0}: nothing depends on the height
//   st.mirror.verified;           // true: the wings are mirror images, checked on Z and Y
//   st.mirror.image[2];           // 3: flap_left <-> flap_right
//
// What is found, and how:
//  - Coordinates. x = [free q; free u] (FlapModel::getStateNames order). Each entry knows its
//    joint, its mobility within the joint, whether it is a rotation (rad, rad/s) or a
//    translation (m, m/s), and its axis in the ground frame at q = 0. The axis is measured, not
//    read from the joint type: the body velocity of the mobility's body for a unit rate of that
//    mobility alone (angular velocity for a rotation, linear velocity for a translation).
//  - Roles, from the axis: a translation along gravity is the vertical translation (it bears
//    the weight), along x surge, along y sway; a rotation about y pitch, about x roll, about z
//    yaw; a wing's flap joint is a flap, a free wing pitch joint a wing pitch. Axes off the
//    ground axes by more than kAxisTolerance keep the role Other.
//  - Cyclic positions: q_i on which the field does not depend, f(x + d e_i) = f(x) to rounding
//    for the drift and the control field at deterministic test states on every branch set.
//  - Mirror symmetry about the ground x-z plane (the body's plane of symmetry at q = 0, see
//    docs/MODEL_FILE.md for the convention). A candidate signed permutation M is built from the
//    geometry (plugin/mirror_candidate.h): a translation along a maps to the coordinate along
//    M a, a rotation about the axis line (p, a) to the one about (M p, -M a) (angular velocity
//    is a pseudovector), moving the mirror image of what it moves; rates follow positions. The
//    candidate is accepted only if the field commutes with it, f(M x, M sigma) = M f(x, sigma), for
//    the drift and the control field at the test states to kStructureTolerance of the scaled field.
//    A model whose candidate fails (an asymmetric wing, a hinge off the plane) gets verified =
//    false with the measured mismatch in the note; nothing downstream then forms symmetric blocks.
//  - Switches: one per wing whose stroke reversal switches the field (getReversalWings), with
//    the indices in x of its flap angle and flap rate.
//  - Scales: a length L (the longest wing's span, else 1 m) and a rate Omega (the hover
//    flap-rate amplitude sqrt(2 g / k_L), else sqrt(g / L), else 1 rad/s); a coordinate's scale
//    is 1 rad or L, times Omega for a rate: the sizes on which the fields change by O(1).
// Cost: about 10 field evaluations per coordinate (a few ms for the hawkmoth).
#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

#include "plugin/flap_model.h"

namespace flapbody {

enum class CoordinateRole {
  VerticalTranslation,  ///< along gravity: bears the weight
  Surge,                ///< translation along ground x (forward)
  Sway,                 ///< translation along ground y (left)
  Pitch,                ///< rotation about ground y (nose up is about -y)
  Roll,                 ///< rotation about ground x
  Yaw,                  ///< rotation about ground z
  Flap,                 ///< a wing's flap joint
  WingPitch,            ///< a free wing pitch joint
  Other                 ///< an axis off the ground axes
};

/// A readable name of the role ("vertical translation", "pitch", ...).
const char* toString(CoordinateRole role);

struct StructureCoordinate {
  std::string name;   ///< as in FlapModel::getStateNames()
  std::string joint;  ///< the joint it belongs to
  int mobility = 0;   ///< index within the joint (0 for a 1-DOF joint)
  bool rate = false;  ///< an entry of u (else of q)
  bool angle = true;  ///< rotation (rad, rad/s); else translation (m, m/s)
  CoordinateRole role = CoordinateRole::Other;
  std::array<double, 3> axis{};   ///< unit axis in ground at q = 0
  std::array<double, 3> point{};  ///< a point of a rotation's axis line in ground at q = 0
  /// Mass and mass centre (ground, q = 0) of what the mobility moves: its body and everything
  /// outboard. Tells apart mobilities on one axis line (two flap hinges at the same point).
  double moved_mass = 0;
  std::array<double, 3> moved_mass_center{};
  int wing = -1;                ///< the wing whose flap or pitch joint it is, else -1
  double scale = 1;             ///< 1 rad or L, times Omega for a rate
  const char* getUnit() const;  ///< "rad", "m", "rad/s" or "m/s"
};

struct SwitchStructure {
  int wing = -1;    ///< FlapModel wing index
  int flap_q = -1;  ///< index in x of the flap angle
  int flap_u = -1;  ///< index in x of the flap rate (the switching function)
};

struct ActuatedStructure {
  std::string joint;
  int u = -1;         ///< index in x of its rate, -1 if the joint is locked
  bool angle = true;  ///< rotation: the input is a torque (N m); else a force (N)
  const char* getInputUnit() const { return angle ? "N m" : "N"; }
};

/// The mirror M as a signed permutation: (M x)_i = sign[i] x[image[i]], and on the branches
/// (M sigma)_k = switch_sign[k] sigma[switch_image[k]].
struct MirrorStructure {
  bool candidate = false;  ///< the geometry gave a candidate M
  bool verified = false;   ///< the field commutes with M (drift and control field)
  std::vector<int> image, sign;
  std::vector<int> switch_image, switch_sign;
  double mismatch = 0;   ///< worst relative scaled |f(M x, M sigma) - M f(x, sigma)|
  double tolerance = 0;  ///< kStructureTolerance
  std::string note;      ///< what was checked, or why there is no mirror
  /// M is the identity: every coordinate lies in the plane, nothing is mirrored.
  bool isIdentity() const;
  /// M x (x: nq + nu entries).
  Eigen::VectorXd apply(const Eigen::VectorXd& x) const;
  std::vector<int> applyToBranches(const std::vector<int>& sigma) const;
};

struct ModelStructure {
  int nq = 0, nu = 0;
  std::vector<StructureCoordinate> coordinates;  ///< nq + nu, the order of x
  std::vector<int> cyclic;                       ///< indices in x of cyclic positions
  std::vector<int> weight_bearing;               ///< indices in x of positions along gravity
  std::vector<SwitchStructure> switches;
  std::vector<ActuatedStructure> actuated;
  MirrorStructure mirror;
  double length_scale = 1;  ///< L [m]
  double rate_scale = 1;    ///< Omega [rad/s]
  double detection_tolerance = 0;

  int size() const { return nq + nu; }
  Eigen::VectorXd getScales() const;  ///< the coordinates' scales (nq + nu)
  /// The scales for another length L and rate Omega: 1 or L, times Omega for a rate.
  Eigen::VectorXd calcScales(double length, double rate) const;
  /// Indices in x of the positions (rate = false) or rates with this role, in x order.
  std::vector<int> findRole(CoordinateRole role, bool rate = false) const;
  /// The index in x of the rate of position i (i < nq), or of the position of rate i, or -1.
  int findPartner(int i) const;
  /// "N m" when every actuated joint rotates, "N" when every one translates, else "N or N m".
  std::string getInputUnit() const;
};

struct StructureOptions {
  double length_scale = 0;  ///< L [m]; <= 0: the default (file comment)
  double rate_scale = 0;    ///< Omega [rad/s]; <= 0: the default
};

/// Finds the structure (file comment). Throws nothing for a valid built model.
ModelStructure calcModelStructure(const FlapModel& model, const StructureOptions& options = {});

}  // namespace flapbody
