#include "apps/periodic_options.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <iostream>

#include "apps/app_common.h"
#include "apps/averaging_options.h"
#include "apps/floquet_symmetric.h"
#include "apps/number_format.h"
#include "averaging/adapter/averaged_hover.h"
#include "averaging/adapter/mirror_coordinates.h"
#include "averaging/core/symmetric_coordinates.h"
#include "plugin/hover_figures.h"
#include "plugin/model_error.h"

namespace flapbody::app {

void addPeriodicOptions(CLI::App* sub, PeriodicCliOptions& o) {
  sub->add_option("MODEL", o.model, "model file (URDF + flapbody extension)")->required();
  sub->add_option("--U", o.U,
                  "fixed U per actuated joint [N m or N] (default: trimmed for zero net drift)");
  sub->add_option("--at", o.at, "guess of the state at t = 0: NAME=VALUE (SI units)");
  sub->add_option("--accuracy", o.accuracy, "periodicity tolerance, scaled (default 1e-10)");
  sub->add_option("--steps", o.steps, "RK4 steps per period (default 200)");
  sub->add_option("--threads", o.threads, "threads for the period runs (default 2)");
  sub->add_flag("--json", o.json, "print JSON");
}

void checkInitialU(const FlapModel& model, const periodic::HoverOrbitOptions& ho) {
  // The orbit refuses the same start in its own words (HoverOrbitOptions::U_guess).
  if (ho.U || !ho.U_guess || *ho.U_guess > 0 || model.getActuated().empty()) return;
  const double eq19 = calcHoverFigures(model).U_trim_eq19;
  if (!(eq19 > 0)) return;  // no lift: the orbit is not trimmed and needs no initial U
  if (periodic::detectOrbitStructure(periodic::FlapVectorField(model)).cyclic.empty()) return;
  throw std::invalid_argument("no positive initial U for the hover trim (eq. 19 gives " +
                              formatNumber(eq19, 3) + " N m): give --U or a guess");
}

OrbitRun solveOrbit(const FlapModel& model, const PeriodicCliOptions& o,
                    const std::function<void(const std::string&)>& progress,
                    std::optional<double> U_given) {
  if (!(o.accuracy > 0 && o.accuracy < 1))
    throw std::invalid_argument("--accuracy " + formatNumber(o.accuracy) + ": must lie in (0, 1)");
  if (o.steps < 8)
    throw std::invalid_argument("--steps " + std::to_string(o.steps) +
                                ": at least 8 steps per period");
  if (o.threads < 1 || o.threads > 64)
    throw std::invalid_argument("--threads " + std::to_string(o.threads) + ": must be 1..64");
  periodic::HoverOrbitOptions ho;
  ho.accuracy = o.accuracy;
  ho.progress = progress;
  for (const std::string& a : o.at) {
    std::pair<std::string, double> guess;
    try {
      guess = parseAssignment(a);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--at: ") + e.what());
    }
    // --at given twice for one coordinate: the last one counts.
    auto& initial = ho.initial;
    initial.erase(std::remove_if(initial.begin(), initial.end(),
                                 [&](const auto& g) { return g.first == guess.first; }),
                  initial.end());
    initial.push_back(guess);
  }
  OrbitRun run;
  if (U_given) {
    ho.U = *U_given;
    run.U_guess_source = "given";
  } else if (!o.U.empty()) {
    double U = 0;
    if (parseAmplitude(o.U, U)) U = calcHoverFigures(model).U_trim_eq19;
    if (!std::isfinite(U)) throw std::invalid_argument("--U " + o.U + ": not a finite number");
    ho.U = U;
    run.U_guess_source = "given";
  }
  periodic::PeriodMapOptions po;
  po.steps_per_period = o.steps;
  po.threads = o.threads;
  run.map = std::make_unique<periodic::FlapPeriodMap>(periodic::FlapVectorField(model), po);
  if (!ho.U) {
    const periodic::OrbitStructure st = periodic::detectOrbitStructure(run.map->getField());
    if (st.cyclic.empty()) {
      run.U_guess_source = "model";
    } else {
      try {
        if (progress) progress("orbit: first-order averaged trim (series) for the initial U");
        averaging::AveragingSettings s;
        s.method = averaging::AveragingMethod::Series;
        ho.U_guess = averaging::calcAveragedTrim(model, s).U;
        run.U_guess_source = "averaged trim (series)";
      } catch (const std::exception& e) {
        if (progress)
          progress(std::string("orbit: averaged trim failed (") + e.what() +
                   "); starting from eq. 19");
        run.U_guess_source = "eq. 19";
      }
    }
  }
  checkInitialU(model, ho);
  try {
    run.orbit = periodic::solveHoverOrbit(*run.map, ho);
  } catch (const CoordinateError& e) {
    throw std::invalid_argument(describeAtError(e, o.at));
  }
  return run;
}

periodic::HoverFloquet analyzeFloquet(OrbitRun& run, const PeriodicCliOptions& o,
                                      const std::function<void(const std::string&)>& progress) {
  periodic::HoverFloquetOptions fo;
  fo.step_counts = {o.steps / 2, o.steps, 2 * o.steps};
  fo.progress = progress;
  return periodic::analyzeHoverFloquet(*run.map, run.orbit, fo);
}

nlohmann::json orbitJson(const periodic::HoverOrbit& orbit) {
  nlohmann::json j;
  j["state"] = orbit.state_names;
  j["period"] = orbit.period;
  j["U"] = orbit.U;
  j["U_guess"] = orbit.U_guess;
  j["trimmed"] = orbit.trimmed;
  j["x0"] = toJson(orbit.x0);
  j["residual"] = toJson(orbit.residual);
  j["scaled_residual"] = orbit.scaled_residual;
  j["iterations"] = orbit.shooting.iterations;
  j["symmetric_subspace"] = orbit.solved_symmetric;
  j["symmetry_note"] = orbit.structure.symmetry_note;
  std::vector<std::string> cyclic;
  for (int c : orbit.structure.cyclic) cyclic.push_back(orbit.state_names[c]);
  j["cyclic"] = cyclic;
  j["mean_flap"] = orbit.mean_flap;
  j["flap_amplitude"] = orbit.flap_amplitude;
  j["reversal_times"] = orbit.reversal_times;
  j["evaluations"] = orbit.evaluations;
  return j;
}

namespace {

nlohmann::json pairs(const std::vector<std::complex<double>>& v) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& z : v) j.push_back({z.real(), z.imag()});
  return j;
}

// A_floquet with its error, and its symmetric blocks where the mirror is verified.
void floquetJacobianJson(nlohmann::json& j, const FloquetSymmetric& s) {
  const periodic::RealLogarithm& log = s.jacobian.logarithm;
  if (!log.exists) {
    j["A_floquet"] = nullptr;
    j["A_floquet_note"] = "no real logarithm: " + log.reason;
    return;
  }
  j["A_floquet"] = toJson(log.A);
  j["A_floquet_error"] = toJson(s.jacobian.error);
  j["A_floquet_residual"] = log.residual;
  if (!s.has_symmetric) {
    j["symmetric_note"] = s.symmetric_note;
    return;
  }
  const auto& d = s.symmetric;
  j["symmetric_names"] =
      std::vector<std::string>(d.names.begin(), d.names.begin() + d.symmetric_count);
  j["A_floquet_symmetric"] = toJson(d.symmetric_block.value);
  j["A_floquet_symmetric_error"] = toJson(d.symmetric_block.error);
  j["A_floquet_antisymmetric"] = toJson(d.antisymmetric_block.value);
  j["symmetric_coupling_relative"] = d.coupling_relative;
}

}  // namespace

nlohmann::json floquetJson(const periodic::HoverFloquet& f, const periodic::HoverOrbit& orbit,
                           const ModelStructure& structure) {
  return floquetJson(f, calcFloquetSymmetric(f, orbit, structure));
}

nlohmann::json floquetJson(const periodic::HoverFloquet& f, const FloquetSymmetric& symmetric) {
  const auto& a = f.analysis;
  nlohmann::json j;
  // Model evaluations of the monodromy and its step study, beside the orbit's `evaluations`.
  j["floquet_evaluations"] = f.evaluations;
  std::vector<std::complex<double>> mu, ex;
  std::vector<double> err;
  std::vector<std::string> kinds;
  for (const auto& m : a.multipliers) {
    mu.push_back(m.mu);
    ex.push_back(m.exponent);
    err.push_back(m.error);
    kinds.push_back(linalg::toString(m.error_kind));
  }
  j["multipliers"] = pairs(mu);
  j["multiplier_errors"] = err;
  j["multiplier_error_kinds"] = kinds;
  j["exponents"] = pairs(ex);
  nlohmann::json neutral = nlohmann::json::array();
  for (const auto& n : a.neutral)
    neutral.push_back({{"name", n.name},
                       {"known", n.known},
                       {"mu", {n.mu.real(), n.mu.imag()}},
                       {"multiplier_error", n.multiplier_error},
                       {"direction_residual", n.direction_residual}});
  j["neutral"] = neutral;
  nlohmann::json rejected = nlohmann::json::array();
  for (const auto& r : f.rejected_neutral)
    rejected.push_back({{"name", r.name}, {"scaled_residual", r.scaled_residual}});
  j["rejected_neutral"] = rejected;
  j["trivial_multiplier_error"] = a.trivial_multiplier_error;
  j["verdict"] = periodic::toString(a.verdict);
  j["leading_modulus"] = a.leading_modulus;
  j["leading_error"] = a.leading_error;
  j["monodromy"] = toJson(f.monodromy.phi);
  j["monodromy_error"] = toJson(f.phi_error);
  j["steps_per_period"] = f.steps;
  nlohmann::json study = nlohmann::json::array();
  for (const auto& e : f.study.entries)
    study.push_back({{"steps", e.steps},
                     {"difference", e.difference},
                     {"observed_order", e.observed_order},
                     {"finite_difference_error", e.monodromy.error.maxCoeff()}});
  j["step_study"] = study;
  j["integration_error"] = f.integration_error;
  floquetJacobianJson(j, symmetric);
  return j;
}

}  // namespace flapbody::app
