#pragma once
// The options of `flapbody sweep` and the plan they give, for the command and for anything
// that evaluates the same sweep's points elsewhere (the Python module's Dask tasks):
//
//   SweepCli o;  CLI::App* sub = addSweepCommand(app, o);  app.parse(argc, argv);
//   SweepPlan plan = makeSweepPlan(o);               // checked: bad input throws, names option
//   std::string line = evaluateSweepPoint(plan, 3);  // the journal line of point 3
//
// Every check of the command (range, domain, settings on the unswept model) happens in
// makeSweepPlan, so a plan built from the same options is the same sweep with the same
// "sweep" identity, whichever process builds it.
#include <cmath>
#include <string>

#include "apps/averaging_options.h"
#include "apps/cli_fwd.h"
#include "apps/sweep_runner.h"

namespace flapbody::app {

struct SweepCli : AveragingCliOptions {
  std::string param, out, shard;
  double from = NAN, to = NAN;
  int steps = 0, jobs = 1;
  bool resume = false, floquet = false;
};

/// Adds the `sweep` subcommand with its options bound to `o` (no callback).
CLI::App* addSweepCommand(CLI::App& app, SweepCli& o);

/// Throws std::invalid_argument naming the option for --steps < 1, --jobs < 1, an empty
/// range, --resume without --out.
void checkSweepRange(const SweepCli& o);

/// Reads the model, finds the parameter, checks the range, domain and settings, and fills
/// the identity. Throws as the command does, before any point is computed.
SweepPlan makeSweepPlan(const SweepCli& o);

}  // namespace flapbody::app
