// The JSON of the report's simulation sections (apps/report_simulation.h): report.json's
// simulation.hover and simulation.perturbed, and what the figures plot of them.
#include "apps/report_simulation.h"

namespace flapbody::app::report {

nlohmann::json hoverHistoryJson(const HoverHistory& h, const std::string& U_source) {
  nlohmann::json j;
  j["U"] = h.U;
  j["U_source"] = U_source;
  j["cycles"] = h.cycles;
  j["accuracy"] = h.accuracy;
  j["init"] = "harmonic";
  j["period"] = h.period;
  j["reversals"] = h.reversals;
  j["steps"] = h.steps;
  j["per_cycle"] = nlohmann::json::array();
  for (const auto& c : h.per_cycle) {
    nlohmann::json cj;
    cj["cycle"] = c.cycle;
    cj["mean_vertical_force"] = c.mean_vertical_force;
    cj["weight"] = c.weight;
    cj["lift_to_weight"] = c.lift_to_weight;
    cj["climb"] = c.climb;
    if (c.flap_amplitude_deg) cj["flap_amplitude_deg"] = *c.flap_amplitude_deg;
    if (c.flap_mean_deg) cj["flap_mean_deg"] = *c.flap_mean_deg;
    j["per_cycle"].push_back(cj);
  }
  if (h.final_body_pitch_deg) j["final_body_pitch_deg"] = *h.final_body_pitch_deg;
  if (h.final_heave_mm) j["final_heave_mm"] = *h.final_heave_mm;
  j["seconds"] = h.seconds;
  return j;
}

nlohmann::json hoverSeriesJson(const HoverHistory& h) {
  nlohmann::json s;
  s["time_s"] = h.time_s;
  if (h.phi_deg) s["phi_deg"] = *h.phi_deg;
  s["eta_deg"] = h.eta_deg;
  if (h.theta_deg) s["theta_deg"] = *h.theta_deg;
  if (h.z_mm) s["z_mm"] = *h.z_mm;
  s["lift_N"] = h.lift_N;
  s["flap_joint"] = h.flap_joint;
  s["weight_N"] = h.weight_N;
  s["period_s"] = h.period;
  return s;
}

nlohmann::json perturbedHoverJson(const PerturbedHover& p) {
  nlohmann::json j;
  j["perturbation"] = p.perturbation;
  j["cycles"] = p.cycles;
  j["rk4_steps_per_period"] = p.substeps;
  j["accuracy"] = p.accuracy;
  j["U"] = p.U;
  j["method"] = p.method;
  j["coordinates"] = nlohmann::json::array();
  for (const auto& c : p.coordinates)
    j["coordinates"].push_back({{"name", c.name},
                                {"unit", c.unit},
                                {"full_at_nT", c.full_at_nT},
                                {"averaged_at_nT", c.averaged_at_nT},
                                {"cycle_mean_rate_full", c.cycle_mean_rate_full},
                                {"cycle_mean_rate_averaged", c.cycle_mean_rate_averaged},
                                {"max_stroboscopic_difference", c.max_stroboscopic_difference}});
  j["seconds"] = p.seconds;
  return j;
}

nlohmann::json perturbedSeriesJson(const PerturbedHover& p) {
  nlohmann::json s;
  s["time_s"] = p.time_s;
  s["period_s"] = p.period;
  s["coordinates"] = nlohmann::json::array();
  for (const auto& c : p.coordinates)
    s["coordinates"].push_back({{"name", c.name},
                                {"unit", c.unit},
                                {"full_at_nT", c.full_at_nT},
                                {"averaged_at_nT", c.averaged_at_nT},
                                {"full", c.full}});
  return s;
}

}  // namespace flapbody::app::report
