#include "apps/report_nondimensional.h"

#include <cmath>

#include "apps/averaging_options.h"

namespace flapbody::app::report {

namespace {

void referenceJson(nlohmann::json& j, const averaging::NondimensionalReference& r) {
  j["normalization"] = kNondimensionalNormalization;
  j["Phi_rad"] = r.Phi;
  j["Phi_deg"] = r.Phi * 180 / M_PI;
  j["Phi_source"] = kNondimensionalPhiSource;
  j["frequency"] = r.f;
  j["r_2"] = r.r2;
  j["R"] = r.R;
  j["c"] = r.c;
  j["S_t"] = r.S_t;
  j["rho"] = r.rho;
  j["U_ref"] = r.U_ref;
  j["t_ref"] = r.t_ref;
  j["m_v"] = r.m_v;
  j["I_y"] = r.I_y;
  j["m_plus"] = r.m_plus;
  j["I_y_plus"] = r.I_y_plus;
}

nlohmann::json derivativesJson(const std::vector<averaging::StabilityDerivative>& derivatives) {
  nlohmann::json der = nlohmann::json::array();
  for (const auto& d : derivatives)
    der.push_back({{"symbol", d.symbol},
                   {"with_respect_to", d.with_respect_to},
                   {"dimensional", d.dimensional},
                   {"dimensional_error", d.dimensional_error},
                   {"nondimensional", d.nondimensional},
                   {"nondimensional_error", d.nondimensional_error}});
  return der;
}

}  // namespace

nlohmann::json nondimensionalJson(const averaging::NondimensionalDerivatives& n) {
  nlohmann::json j;
  referenceJson(j, n.reference);
  j["state_units"] = n.state_units;
  j["symmetric_names"] = n.names;
  j["A_plus"] = toJson(n.A_plus.value);
  j["A_plus_error"] = toJson(n.A_plus.error);
  j["eigenvalues_plus"] = toJson(n.eigenvalues_plus);
  j["derivatives"] = derivativesJson(n.derivatives);
  j["derivatives_note"] = kNondimensionalDerivativesNote;
  return j;
}

}  // namespace flapbody::app::report
