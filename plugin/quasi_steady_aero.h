#pragma once
// Quasi-steady blade-element aerodynamics in normal-force form (docs/theory/MODEL.md §5),
// as a Simbody Force::Custom.
//
// For each wing and each span strip r_i (fixed tanh-sinh nodes, SpanQuadrature):
//   v    = velocity relative to the air of the chord point at fraction a (0.75) behind the LE
//   v_p  = v minus its spanwise component, v_n = v_p . z_W
//   dF   = -1/2 rho C_La c(r_i) |v_p| v_n z_W w_i      applied at chord fraction p (0.25)
// which is C_N = C_La sin(alpha), i.e. C_L = C_La sin cos, C_D = C_La sin^2 (Taha et al.).
// In the wing frame the strip point is (x_a c, r, 0), so v_p = (v_x, 0, v_z) in W and a
// strip costs a handful of flops: the element is evaluated in W and applied once per wing as
// a spatial force about the wing-frame origin.
//
// Closed forms it meets (hover, horizontal stroke plane, both wings at eta = alpha_m):
//   lift  = 1/2 rho C_La sin(alpha_m) cos(alpha_m) I_21 phi-dot^2,
//   flap drag torque per wing = 1/4 rho C_La sin^2(alpha_m) I_31 phi-dot^2,
//   dF_z/dw = -1/2 rho C_La cos^2(alpha_m) I_11 |phi-dot|.
// No added mass, no wake, no wing flexibility.
//
// Strip speed model (a discrete state variable, Stage::Dynamics; default Physical):
//   Physical: |v_p|, the model as simulated;
//   Branch:   sigma (v_p . e_s) per wing, sigma = +1/-1, e_s = unit(flap axis x y_W) the
//             strip's unit flapping direction (normal to the span, in the stroke plane, along
//             the motion of phi-dot > 0). The loads are then exactly quadratic in the velocities
//             (used to build the branch fields of the averaging; docs/theory/MODEL.md §5.6). sigma
// = 0 keeps
//             |v_p| for that wing. Branch equals Physical wherever every strip of the wing has
//             sign(v_p . e_s) = sigma.
#include <Simbody.h>

#include <string>
#include <vector>

namespace flapbody {

enum class AeroSpeedModel { Physical, Branch };

/// The strip speed model (see the file comment).
struct AeroSpeedSettings {
  AeroSpeedModel model = AeroSpeedModel::Physical;
  std::vector<int> sigma;  ///< Branch: per wing +1, -1, or 0 (|v_p| for that wing)
};

/// Geometry of one wing as the force element needs it (built once by the model builder).
struct AeroWing {
  std::string name;
  SimTK::MobilizedBodyIndex wing_body;   ///< body whose frame is the wing frame W
  SimTK::MobilizedBodyIndex flap_body;   ///< body carried by the flap joint (for outputs)
  SimTK::UnitVec3 flap_axis_in_flap_body{0, 0, 1};  ///< flap axis (positive phi) in that body
  SimTK::Vec3 hinge_in_flap_body{0};     ///< a point on the flap axis in that body [m]
  SimTK::MobilizedBodyIndex flap_mobilizer;  ///< to read phi-dot (u of the flap joint)
  double lift_slope = 0;                 ///< C_La [1/rad]
  std::vector<double> r;                 ///< strip stations [m]
  std::vector<double> coefficient;       ///< 1/2 C_La c_i w_i [m^2] (rho applied at run time)
  std::vector<double> velocity_x;        ///< x_W of the velocity point, (x0 - a) c_i [m]
  std::vector<double> force_x;           ///< x_W of the force point, (x0 - p) c_i [m]
};

/// Per-wing aerodynamic output at one state (Stage::Velocity needed).
struct WingLoads {
  SimTK::Vec3 force_in_ground{0};         ///< resultant aerodynamic force [N]
  SimTK::Vec3 moment_about_wing_origin{0};///< about the W origin, ground axes [N m]
  double lift = 0;       ///< ground-z component of the force [N]
  double drag = 0;       ///< component opposing the flapping motion: -F . e_f sign(phi-dot),
                         ///< e_f = unit(flap axis x y_W) [N]
  double normal = 0;     ///< signed force along z_W [N]
  double center_of_pressure = 0;  ///< span station of the resultant, sum r|dF| / sum |dF| [m]
  double flap_moment = 0;///< moment about the flap axis (positive phi sense) [N m]
};

class QuasiSteadyAeroImpl : public SimTK::Force::Custom::Implementation {
public:
  QuasiSteadyAeroImpl(const SimTK::SimbodyMatterSubsystem& matter, std::vector<AeroWing> wings,
                      double air_density, SimTK::Vec3 wind_in_ground);

  int getNumWings() const { return static_cast<int>(wings_.size()); }
  const AeroWing& getWing(int i) const { return wings_.at(i); }
  double getAirDensity() const { return rho_; }

  /// Loads of wing i at the state's velocity (cost: one pass over the strips).
  WingLoads calcWingLoads(const SimTK::State& s, int i) const;

  const AeroSpeedSettings& getSpeedSettings(const SimTK::State& s) const;
  AeroSpeedSettings& updSpeedSettings(SimTK::State& s) const;  ///< invalidates Stage::Dynamics

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces,
                 SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }
  void realizeTopology(SimTK::State& s) const override;

private:
  /// Strip sums in the wing frame: Fz_W, the W-frame moment (Mx, My) about the origin,
  /// and (optionally) sum r|dF| and sum |dF|. sigma: 0 for |v_p|, +1/-1 for sigma (v_p . e_s).
  void calcWingFrameLoads(const SimTK::State& s, const AeroWing& w, int sigma, double& fz,
                          double& mx, double& my, double* r_abs = nullptr,
                          double* abs_sum = nullptr) const;
  /// sigma of wing i under the state's speed model (0: Physical).
  int getSpeedSign(const AeroSpeedSettings& settings, int i) const;

  const SimTK::SimbodyMatterSubsystem& matter_;
  std::vector<AeroWing> wings_;
  double rho_;
  SimTK::Vec3 wind_;
  mutable SimTK::DiscreteVariableIndex speed_ix_;  // set once, at topology
};

}  // namespace flapbody
