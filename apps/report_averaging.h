#pragma once
// Report section "averaging at the operating point": the first-order averaged trim and
// stability of the model by every method flapbody has (docs/theory/AVERAGING.md §5.1-§5.3):
//   exact            the pullback quadrature (the model as simulated; `flapbody stability`)
//   series_one_sided the paper's eq. 18 on the branch fields
//   series_smoothed  eq. 18 on the paper's atan smoothing at its default n, evaluated at the
//                    exact trim's U (the smoothed series does not trim: AVERAGING_HAWKMOTH.md)
// each as `flapbody stability --method M [--smoothing S] --json` prints it (the same keys and
// the same numbers: the report calls the same library function with the same settings and the same
// writer, apps/averaging_options.h stabilityJson; the report's tests compare them).
//
//   OperatingPointAnalysis a = calcOperatingPointAnalysis(model, at);
//   a.methods[0].name == "exact"; a.methods[0].result.stability.jacobian.value  (8 x 8)
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "averaging/adapter/averaged_hover.h"
#include "plugin/flap_model.h"

namespace flapbody::app::report {

struct MethodAnalysis {
  std::string name;   ///< "exact", "series_one_sided", "series_smoothed"
  std::string label;  ///< for tables: "exact pullback", ...
  averaging::AveragingSettings settings;
  averaging::AveragedStability result;
  double seconds = 0;  ///< wall time of the analysis
};

struct OperatingPointAnalysis {
  std::vector<MethodAnalysis> methods;  ///< exact, series one-sided, series smoothed
  const MethodAnalysis& get(const std::string& name) const;
};

/// The three first-order analyses at the operating point `at` (NAME=VALUE, as --at).
/// `progress(k, n)` is called after each method.
OperatingPointAnalysis calcOperatingPointAnalysis(
    const FlapModel& model, const std::vector<std::string>& at,
    const std::function<void(int, int)>& progress = {});

}  // namespace flapbody::app::report
