#include "plugin/hover_figures.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "plugin/mass_matrix.h"

namespace flapbody {

HoverFigures calcHoverFigures(const FlapModel& model) {
  HoverFigures h;
  const auto& d = model.getDescription();
  h.num_wings = model.getNumWings();
  h.num_actuated = static_cast<int>(model.getActuated().size());
  if (!d.stroke || h.num_wings == 0) return h;
  h.available = true;
  h.alpha_m = d.stroke->alpha_m;
  h.omega = d.stroke->getOmega();
  h.gravity = model.getGravity();
  h.air_density = model.getAirDensity();
  h.m_v = model.getTotalMass();

  const SimTK::Matrix M = calcReferenceMassMatrix(model);

  const double sa = std::sin(h.alpha_m), ca = std::cos(h.alpha_m);
  double lift_sum = 0;  // sum_w C_La,w * I_21 of one wing
  // sum over the actuated wings of C_La,w I_21,w / I_F,w^2: each flaps at U / (I_F,w omega)
  double lift_per_inertia = 0;
  const auto& actuated = model.getActuatedNames();
  for (int w = 0; w < h.num_wings; ++w) {
    const WingInfo& wing = model.getWing(w);
    const BetaPlanform& p = *wing.planform;
    // BetaPlanform gives both-wing moments of its own planform; one wing is half.
    h.I_11 += 0.5 * p.calcChordMoment(1, 1);
    h.I_21 += 0.5 * p.calcChordMoment(2, 1);
    h.I_31 += 0.5 * p.calcChordMoment(3, 1);
    h.I_12 += 0.5 * p.calcChordMoment(1, 2);
    h.I_22 += 0.5 * p.calcChordMoment(2, 2);
    h.I_13 += 0.5 * p.calcChordMoment(1, 3);
    lift_sum += wing.lift_slope * 0.5 * p.calcChordMoment(2, 1);
    if (w == 0) {
      h.lift_slope = wing.lift_slope;
      h.aspect_ratio = p.getAspectRatio();
    }
    const double I_F_wing = M(wing.flap_u, wing.flap_u);
    h.I_F += I_F_wing;
    const bool flap_actuated =
        std::find(actuated.begin(), actuated.end(), wing.description->flap_joint) != actuated.end();
    h.wings.push_back({wing.name, flap_actuated, p.getAspectRatio(), wing.lift_slope,
                       0.5 * p.calcChordMoment(2, 1), I_F_wing, 0.0});
    if (wing.lift_slope != h.lift_slope || p.getAspectRatio() != h.aspect_ratio)
      h.wings_share_planform = false;
    if (flap_actuated && I_F_wing > 0)
      lift_per_inertia += wing.lift_slope * 0.5 * p.calcChordMoment(2, 1) / (I_F_wing * I_F_wing);
    const double m_areal = wing.mass / p.getArea();
    const double x0 = wing.description->pitch_axis;
    const double Ix = m_areal * 0.5 * p.calcChordMoment(2, 1);
    const double Iy =
        m_areal * (std::pow(x0, 3) + std::pow(1 - x0, 3)) / 3.0 * 0.5 * p.calcChordMoment(0, 3);
    h.I_x += Ix;
    h.I_y += Iy;
  }
  h.I_F_lumped = h.I_x * sa * sa + (h.I_x + h.I_y) * ca * ca;
  // lift_sum = sum over wings of C_La I_21(one wing) = C_La I_21 (both) for equal wings.
  // alpha_m = 0 or 90 deg: no lift. sin * cos of 90 deg is 6e-17 in floating point, which
  // must not pass for a lift (it would "trim" at U ~ 1e5 N m).
  const double sc = std::abs(sa * ca) < 1e-9 ? 0.0 : sa * ca;
  h.k_L = h.air_density * lift_sum * sc / (2 * h.m_v);
  if (h.k_L > 0) {
    h.flap_rate_amplitude = std::sqrt(2 * h.gravity / h.k_L);
    h.flap_amplitude = h.flap_rate_amplitude / h.omega;
    // One U on every actuated flap: the weight is the sum of each wing's lift at its own
    // amplitude, m_v g = sum_w (rho C_La,w I_21,w sc / 2) (U / (I_F,w omega))^2 / 2. For n equal
    // wings this is U = I_F omega sqrt(2 g / k_L) / n, the paper's law per joint.
    const double k_per_inertia = h.air_density * lift_per_inertia * sc / (2 * h.m_v);
    if (k_per_inertia > 0) {
      h.U_trim_eq19 = h.omega * std::sqrt(2 * h.gravity / k_per_inertia);
      h.U_trim_eq19_total = h.U_trim_eq19 * h.num_actuated;
    } else {  // no wing on an actuated flap: the lumped law
      h.U_trim_eq19_total = h.I_F * h.omega * h.flap_rate_amplitude;
      h.U_trim_eq19 = h.num_actuated > 0 ? h.U_trim_eq19_total / h.num_actuated : 0;
    }
  }
  for (auto& w : h.wings)
    if (w.actuated && w.I_F > 0) w.flap_amplitude = h.U_trim_eq19 / (w.I_F * h.omega * h.omega);
  return h;
}

double calcFlapAmplitude(const HoverFigures& h, double U) {
  if (!h.available || !(h.I_F > 0) || !(h.omega > 0)) return 0.0;
  return std::abs(U) * h.num_actuated / (h.I_F * h.omega * h.omega);
}

}  // namespace flapbody

namespace flapbody {

void refuseBeyondFullTurn(double semi_amplitude,
                          const std::function<std::string(double degrees)>& describe) {
  if (semi_amplitude > kMaxFlapSemiAmplitude)
    throw std::invalid_argument(describe(semi_amplitude * 180 / M_PI));
}

}  // namespace flapbody
