#pragma once
// Evaluating the points of a sweep, in parallel (docs/SWEEP.md "Parallelism"):
//
//   SweepPlan plan{model, parameter, from, to, steps, settings, floquet};
//   std::string line = evaluateSweepPoint(plan, 17);       // one journal line, no '\n'
//   runSweepPoints(plan, pending, jobs, [](int i, const std::string& line) { ... });
//
// A point is independent of every other: it copies the unswept model, sets the parameter
// (sweep_parameters.h), builds its own FlapModel (its own Simbody System and State) and runs
// the first-order averaged trim and stability (averaging/adapter/averaged_hover.h), so its line
// is the same bytes whatever the number of jobs, the shard or the order points finish in.
// A point that fails (no lift at alpha_m = 0, a trim that does not converge, a generated model
// the generator rejects) is a line with "status": "error" and the message, not a failed sweep.
//
// Jobs are threads, one point at a time each (a shared counter hands out the next pending
// index); `on_line` is called on the calling thread only, in completion order, so the journal
// has one writer.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/sweep_parameters.h"

namespace flapbody::app {

struct SweepPlan {
  SweepModel model;
  std::shared_ptr<const SweepParameter> parameter;
  double from = 0, to = 0;
  int steps = 0;
  averaging::AveragingSettings settings;  ///< base settings (n overridden when swept)
  std::vector<std::string> at;            ///< --at as given: the identity keeps the user's text
  bool floquet = false;                   ///< also the hover orbit's Floquet exponents
  /// The "sweep" object of every line (makeSweepIdentity): what a resumed journal must match.
  nlohmann::json identity;
};

/// The "sweep" object: model file name and content hash, parameter and unit, from, to, steps,
/// method, smoothing and n (series), U and --at when given, floquet. Not the jobs or shard.
nlohmann::json makeSweepIdentity(const SweepPlan& plan);

/// The journal line of point `index` (complete JSON object, keys in a fixed order: index,
/// param, value, unit, status, [error], results..., sweep). Never throws for a point's failure.
std::string evaluateSweepPoint(const SweepPlan& plan, int index);

/// Evaluates `pending` (point indices) on `jobs` threads; on_line(index, line) on this thread
/// as each point finishes. If on_line throws, the workers stop after their current point and
/// the exception propagates. jobs >= 1.
void runSweepPoints(const SweepPlan& plan, const std::vector<int>& pending, int jobs,
                    const std::function<void(int, const std::string&)>& on_line);

}  // namespace flapbody::app
