#pragma once
// Options shared by `flapbody orbit`, `flapbody floquet` and `flapbody convergence`, the
// orbit solve behind them and their JSON writers.
//   MODEL [--U VALUE] [--at NAME=VALUE ...] [--accuracy A] [--steps N] [--threads K] [--json]
// --U: U per wing [N m], fixed (no trim); without it a model with a cyclic coordinate is
//   trimmed, starting from the first-order averaged trim (series method), and a model without
//   one uses its own amplitude.
// --at: guesses of the state at t = 0 (SI units; a cyclic coordinate's value places the orbit).
// --accuracy: scaled periodicity residual tolerance (default 1e-10).
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "apps/cli_fwd.h"
#include "apps/floquet_symmetric.h"
#include "periodic/adapter/flap_period_map.h"
#include "periodic/adapter/hover_floquet.h"
#include "periodic/adapter/hover_orbit.h"
#include "plugin/flap_model.h"
#include "plugin/model_structure.h"

namespace flapbody::app {

struct PeriodicCliOptions {
  std::string model;
  std::string U;
  std::vector<std::string> at;
  double accuracy = 1e-10;
  int steps = 200;
  int threads = 2;
  bool json = false;
};

/// Adds MODEL, --U, --at, --accuracy, --steps, --threads, --json.
void addPeriodicOptions(CLI::App* sub, PeriodicCliOptions& o);

struct OrbitRun {
  std::unique_ptr<periodic::FlapPeriodMap> map;
  periodic::HoverOrbit orbit;
  std::string U_guess_source;  ///< "given", "averaged trim (series)", "eq. 19", "model"
};

/// Refuses, in the command line's words, an initial U of the hover trim that is not positive
/// (a non-positive ho.U_guess where the orbit would trim U).
void checkInitialU(const FlapModel& model, const periodic::HoverOrbitOptions& ho);

/// Validates the options (std::invalid_argument naming the option and value) and solves the
/// orbit of `model`. ShootingError propagates with the last residual. U_given: the fixed U per
/// actuated joint instead of --U (a number computed by the caller, not text).
OrbitRun solveOrbit(const FlapModel& model, const PeriodicCliOptions& o,
                    const std::function<void(const std::string&)>& progress,
                    std::optional<double> U_given = std::nullopt);

/// The Floquet analysis with the step study N/2, N, 2N (N = --steps).
periodic::HoverFloquet analyzeFloquet(OrbitRun& run, const PeriodicCliOptions& o,
                                      const std::function<void(const std::string&)>& progress);

nlohmann::json orbitJson(const periodic::HoverOrbit& orbit);
nlohmann::json floquetJson(const periodic::HoverFloquet& f, const periodic::HoverOrbit& orbit,
                           const ModelStructure& structure);
/// The same, with A_floquet's symmetric blocks already computed (calcFloquetSymmetric).
nlohmann::json floquetJson(const periodic::HoverFloquet& f, const FloquetSymmetric& symmetric);

}  // namespace flapbody::app
