#pragma once
// Nondimensional stability derivatives in the normalization customary for hovering insects
// (Sun & Xiong 2005, J. Exp. Biol. 208:447; Sun, Wang & Xiong 2007, J. Exp. Biol. 210:2714):
//   reference speed   U_ref = 2 Phi f r_2   (Phi the peak-to-peak stroke amplitude [rad], f the
//                                            wingbeat frequency, r_2 = r2_hat R the radius of
//                                            gyration of the wing area)
//   reference length  c = S / R, the mean chord of one wing
//   reference time    t_ref = c / U_ref
//   reference area    S_t = the area of all wings;  air density rho
//   force  F+ = F / (0.5 rho U_ref^2 S_t),  moment M+ = M / (0.5 rho U_ref^2 S_t c),
//   mass   m+ = m / (0.5 rho U_ref S_t t_ref),  inertia I_y+ = I_y / (0.5 rho U_ref^2 S_t c
//   t_ref^2), derivatives Z_w+ = Z_w / (0.5 rho U_ref S_t),   Z_q+ = Z_q / (0.5 rho U_ref S_t c),
//                M_w+ = M_w / (0.5 rho U_ref S_t c), M_q+ = M_q / (0.5 rho U_ref S_t c^2),
//                Z_theta+ = Z_theta / (0.5 rho U_ref^2 S_t), M_theta+ = M_theta / (0.5 rho U_ref^2
//                S_t c).
// Phi is taken as twice the largest flap excursion epsilon of the averaged trim (the flap sweeps
// -epsilon..+epsilon about its mean).
//
// The symmetric block of the averaged system matrix A (w = z-dot up, theta nose up, q =
// theta-dot) is made nondimensional by the state units X (z: c; w: U_ref; angles: 1; rates:
// 1/t_ref, each from the coordinate's kind) and the time unit t_ref:
//   A+ = t_ref X^-1 A X  (X diagonal),   lambda+ = lambda t_ref,
// a similarity transform times t_ref, so the eigenvalues of A+ are exactly t_ref times those of
// A. The dimensional derivatives are "mass times acceleration derivative" of the heave and pitch
// rows: Z_y = m_v A(w, y), M_y = I_y A(q, y), with m_v the vehicle mass and I_y the body-pitch
// diagonal of the mass matrix at the operating point (plugin/mass_matrix.h). In this multibody
// model the rows of A carry the inertial coupling with the flapping wings (M^-1): these are the
// effective derivatives of the averaged body motion with the wings' mean response folded in,
// not isolated aerodynamic derivatives of a rigid-body model.
//
//   const AveragedStability a = calcAveragedStability(model, settings);
//   const NondimensionalDerivatives n = calcNondimensionalDerivatives(model, a);
//   n.A_plus.value;   // n_s x n_s, the symmetric coordinates n.names
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "averaging/adapter/averaged_hover.h"
#include "averaging/core/estimate.h"
#include "plugin/flap_model.h"

namespace flapbody::averaging {

/// The reference quantities of the normalization (header comment), SI units.
struct NondimensionalReference {
  double R = 0;      ///< wing length of the first wing [m]
  double S = 0;      ///< area of the first wing [m^2]
  double S_t = 0;    ///< area of all wings [m^2]
  double c = 0;      ///< mean chord S / R [m]
  double r2 = 0;     ///< radius of gyration of the wing area r2_hat R [m]
  double f = 0;      ///< wingbeat frequency [Hz]
  double Phi = 0;    ///< peak-to-peak stroke amplitude, 2 max epsilon [rad]
  double U_ref = 0;  ///< 2 Phi f r_2 [m/s]
  double t_ref = 0;  ///< c / U_ref [s]
  double rho = 0;    ///< air density [kg/m^3]
  double q_dyn = 0;  ///< the force unit 0.5 rho U_ref^2 S_t [N]
  double m_v = 0;    ///< vehicle mass [kg]
  double I_y = 0;    ///< body-pitch diagonal of the mass matrix [kg m^2]
  double m_plus = 0, I_y_plus = 0;
};

/// Z_y or M_y with respect to one symmetric coordinate y.
struct StabilityDerivative {
  std::string symbol;           ///< "Z_w", "M_q", ... (theta-dot is q, phi-dot is phidot)
  std::string with_respect_to;  ///< the symmetric coordinate's name
  double dimensional = 0, dimensional_error = 0;
  double nondimensional = 0, nondimensional_error = 0;
};

struct NondimensionalDerivatives {
  NondimensionalReference reference;
  std::vector<std::string> names;                ///< the symmetric coordinates (n_s)
  std::vector<std::string> state_units;          ///< "c", "U_ref", "1" or "1/t_ref" per coordinate
  MatrixEstimate A_plus;                         ///< n_s x n_s, with its error scaled alike
  Eigen::VectorXcd eigenvalues_plus;             ///< the symmetric block's eigenvalues times t_ref
  std::vector<StabilityDerivative> derivatives;  ///< Z_y, M_y for every y, in that order
};

/// Needs the symmetric coordinates with one vertical translation (w) and one body pitch
/// (theta-dot) among them, wings and a stroke (std::invalid_argument otherwise, naming what was
/// found).
NondimensionalDerivatives calcNondimensionalDerivatives(const FlapModel& model,
                                                        const AveragedStability& a);

}  // namespace flapbody::averaging
