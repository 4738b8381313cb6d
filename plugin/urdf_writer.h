#pragma once
// URDF generator: Morphology -> flapbody model file (plain URDF plus the flapbody extension of
// docs/MODEL_FILE.md). The layout produced is documented in docs/MORPHOLOGY.md.
#include <string>

#include "plugin/morphology.h"
#include "plugin/planform.h"

namespace flapbody {

/// Figures derived from a morphology (docs/theory/MODEL.md §4), written as XML
/// comments into the URDF and reported in docs/MORPHOLOGY.md. "both" = both wings.
struct MorphologyFigures {
  double lambda, gamma, beta;   ///< Beta-chord parameters [-]
  double mean_chord_m;          ///< c_bar = S/R [m]
  double aspect_ratio;          ///< AR = R^2/S (one wing) [-]
  double I11, I21, I31;         ///< chord moments I_k1, both wings [m^3], [m^4], [m^5]
  double I02, I12, I03;         ///< I_02 [m^3], I_12 [m^4], I_03 [m^4], both wings
  double wing_mass_kg;          ///< m_w, one wing [kg]
  double areal_density;         ///< m' = m_w / S [kg/m^2]
  double r_cg_m;                ///< I_11/(2S) = R r1_hat [m]
  double I_x;                   ///< m' I_21, both wings, about the root chord lines [kg m^2]
  double I_y;                   ///< exact plate m' (x0^3+(1-x0)^3)/3 I_03, both wings [kg m^2]
  double I_y_lumped;            ///< paper's lumped form m' d_hat^2 I_03, d_hat = 1/2 - x0
  double I_z;                   ///< I_x + I_y [kg m^2]
  double I_F;                   ///< I_x sin^2(alpha_m) + I_z cos^2(alpha_m) [kg m^2]
  double C_La;                  ///< lift slope used (given or lifting line) [1/rad]
  bool C_La_given;              ///< true if the morphology sets aero.C_La
  double vehicle_mass_kg;       ///< m_v = m_b + 2 m_w [kg]
  double k_L;                   ///< rho C_La I_21 sin(alpha_m) cos(alpha_m) / (2 m_v) [1/rad^2]
  double hover_rate_amplitude;  ///< sqrt(2 g / k_L): phi-dot amplitude of weight support [rad/s]
  double hover_amplitude_deg;   ///< that rate amplitude / (2 pi f), in degrees
  PlateMassProperties plate;    ///< one wing, in its wing frame W
};

/// Throws std::runtime_error (validateMorphology) for an invalid morphology.
MorphologyFigures calcMorphologyFigures(const Morphology& morphology);

/// The complete URDF file text for `morphology` (deterministic: same input, same bytes).
/// Link and joint names are fixed: dofs "heave_pitch": world, heave, heave_link, body_pitch,
/// body; dofs "longitudinal": world, base (planar), base_link, body_attitude (fixed), body;
/// then flap_left, stroke_left, wing_pitch_left, wing_left and the _right counterparts. The
/// body angle chi is the origin rotation (0, -chi, 0) of body_pitch / body_attitude, the
/// stroke plane the origin rotation (0, chi + beta, 0) of the flap joints (docs/MORPHOLOGY.md
/// "Stroke plane and body angle"); both are "0 0 0" for chi = beta = 0. Every number is
/// written with "%.17g". Throws std::runtime_error for an invalid morphology.
std::string writeUrdf(const Morphology& morphology);

}  // namespace flapbody
