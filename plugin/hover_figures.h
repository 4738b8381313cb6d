#pragma once
// The hover figures of a model in the paper's lumped quantities (Part II, Section IV.A and
// Appendix A): chord moments I_kl of both wings, the lift slope C_La, the flapping inertia
// I_F, the vehicle mass m_v, k_L and the first-order-averaging trim law (eq. 19)
//   U_trim = sqrt(2 g I_F^2 omega^2 / k_L),  k_L = rho C_La I_21 sin(alpha_m) cos(alpha_m) / (2
//   m_v)
// (U_trim is the total over both wings; per actuated joint it is divided by their number),
// and the flapping-rate amplitude it produces, sqrt(2 g / k_L). Wings of different sizes on
// one input U per joint (fore and hind wings) flap at different amplitudes U / (I_F,w omega):
// the trim law is then the one that sums each wing's lift at its own amplitude,
//   U = omega sqrt(2 g / sum_w (k_L,w / I_F,w^2)),  k_L,w = rho C_La,w I_21,w sin cos / (2 m_v),
// which for n equal wings is the paper's U_trim / n, and in which a wing without area counts
// for nothing.
//
// I_F is taken from the built model itself: the diagonal of the mass matrix at the flap
// mobility (the inertia of everything outboard of the flap joint about its axis) at phi = 0
// and eta = alpha_m, summed over the wings. The lumped plate figures of docs/theory/MODEL.md §4.4
// (I_x = m' I_21, I_y = m' (x0^3 + (1-x0)^3)/3 I_03, I_F = I_x sin^2 + I_z cos^2) are
// reported beside it; for a generated model the two agree to rounding.
#include <functional>
#include <string>
#include <vector>

#include "plugin/flap_model.h"

namespace flapbody {

/// One wing's share of the hover figures: wings of different planforms on one input U per
/// actuated joint carry different lift slopes and flap at different amplitudes.
struct WingHoverFigures {
  std::string name;
  bool actuated = false;      ///< its flap joint carries the input U
  double aspect_ratio = 0;    ///< AR = R^2 / S [-]
  double lift_slope = 0;      ///< C_La [1/rad]
  double I_21 = 0;            ///< this wing's second chord moment [m^4]
  double I_F = 0;             ///< inertia outboard of its flap joint about the flap axis [kg m^2]
  double flap_amplitude = 0;  ///< at the eq.-19 U: U / (I_F,w omega^2) [rad]; 0 if not actuated
};

struct HoverFigures {
  bool available = false;  ///< false: the model has no wings or no stroke
  int num_wings = 0;
  double I_11 = 0, I_21 = 0, I_31 = 0;      ///< both wings [m^3], [m^4], [m^5]
  double I_12 = 0, I_22 = 0, I_13 = 0;      ///< both wings
  double lift_slope = 0;                    ///< C_La of the first wing [1/rad]
  double aspect_ratio = 0;                  ///< of the first wing
  double I_F = 0;                           ///< flapping inertia from the model, all wings [kg m^2]
  double I_x = 0, I_y = 0, I_F_lumped = 0;  ///< the paper's lumped plate quantities, all wings
  double m_v = 0;                           ///< vehicle mass [kg]
  double alpha_m = 0;                       ///< [rad]
  double omega = 0;                         ///< [rad/s]
  double gravity = 0, air_density = 0;
  double k_L = 0;                  ///< [1/rad^2]
  double flap_rate_amplitude = 0;  ///< sqrt(2 g / k_L) [rad/s]
  double flap_amplitude = 0;       ///< flap_rate_amplitude / omega [rad]
  double U_trim_eq19_total = 0;    ///< [N m], all actuated joints together (paper's U)
  double U_trim_eq19 = 0;          ///< per actuated joint [N m]
  int num_actuated = 0;
  std::vector<WingHoverFigures> wings;  ///< in the model's wing order
  /// true when every wing has the first wing's C_La and AR (lift_slope and aspect_ratio above
  /// then describe them all)
  bool wings_share_planform = true;
};

/// Computes the figures (cost: one mass matrix).
HoverFigures calcHoverFigures(const FlapModel& model);

/// The flap semi-amplitude [rad] that an input amplitude U per actuated joint [N m] drives in
/// the wings' harmonic response, U_total / (I_F omega^2): the relation behind eq. 19 (inertia
/// dominates the flap at the wingbeat frequency). 0 when the figures are not available.
double calcFlapAmplitude(const HoverFigures& h, double U);

/// Above this flap semi-amplitude [rad] the stroke sweeps more than a full turn: no wing does
/// that, and the harmonic start and the trim would chase it for minutes.
inline constexpr double kMaxFlapSemiAmplitude = 3.14159265358979323846;
/// Above this one [rad] the two strokes overlap (over 90 deg each side): physically doubtful.
inline constexpr double kDoubtfulFlapSemiAmplitude = 3.14159265358979323846 / 2;

/// Why such an amplitude is refused, in the words every refusal uses.
inline constexpr const char* kFullTurnReason =
    "above 180 deg the stroke sweeps more than a full turn";

/// The refusal of a flap semi-amplitude [rad] above kMaxFlapSemiAmplitude, for every layer that
/// meets one (the eq.-19 amplitude of a trim, the U of an orbit, a simulation's --U): throws
/// std::invalid_argument with describe(the semi-amplitude in degrees), the caller's words for
/// where the amplitude came from (they include kFullTurnReason).
void refuseBeyondFullTurn(double semi_amplitude,
                          const std::function<std::string(double degrees)>& describe);

}  // namespace flapbody
