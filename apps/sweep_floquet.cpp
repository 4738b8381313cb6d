#include "apps/sweep_floquet.h"

#include <exception>

#include "apps/periodic_options.h"
#include "periodic/adapter/hover_floquet.h"
#include "periodic/adapter/hover_orbit.h"

namespace flapbody::app {

namespace {

nlohmann::json pair(std::complex<double> z) { return {z.real(), z.imag()}; }

nlohmann::json vector(const Eigen::VectorXd& v) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) j.push_back(v[i]);
  return j;
}

}  // namespace

nlohmann::json calcSweepFloquet(const FlapModel& model, double U_guess) {
  nlohmann::json j;
  try {
    periodic::FlapPeriodMap map{periodic::FlapVectorField(model)};
    periodic::HoverOrbitOptions oo;
    oo.U_guess = U_guess;
    checkInitialU(model, oo);
    const periodic::HoverOrbit orbit = periodic::solveHoverOrbit(map, oo);
    const periodic::HoverFloquet f = periodic::analyzeHoverFloquet(map, orbit);
    const auto& a = f.analysis;
    j["status"] = "ok";
    j["U_orbit"] = orbit.U;
    j["orbit_x0"] = vector(orbit.x0);
    j["orbit_scaled_residual"] = orbit.scaled_residual;
    j["orbit_iterations"] = orbit.shooting.iterations;
    j["period"] = a.period;
    j["steps_per_period"] = f.steps;
    j["integration_error"] = f.integration_error;
    nlohmann::json mu = nlohmann::json::array(), ex = nlohmann::json::array(),
                   err = nlohmann::json::array(), neutral = nlohmann::json::array();
    for (const auto& m : a.multipliers) {
      mu.push_back(pair(m.mu));
      ex.push_back(pair(m.exponent));
      err.push_back(m.error);
      neutral.push_back(m.neutral);
    }
    j["multipliers"] = mu;
    j["exponents"] = ex;
    j["multiplier_errors"] = err;
    j["multiplier_neutral"] = neutral;
    j["trivial_multiplier_error"] = a.trivial_multiplier_error;
    j["verdict"] = periodic::toString(a.verdict);
    j["leading_modulus"] = a.leading_modulus;
    j["margin"] = a.margin;
    j["model_evaluations"] = orbit.evaluations + f.evaluations;
  } catch (const std::exception& e) {
    j = {{"status", "error"}, {"error", e.what()}};
  }
  return j;
}

}  // namespace flapbody::app
