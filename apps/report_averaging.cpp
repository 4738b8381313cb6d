#include "apps/report_averaging.h"

#include <chrono>
#include <stdexcept>

#include "apps/averaging_options.h"

namespace flapbody::app::report {

const MethodAnalysis& OperatingPointAnalysis::get(const std::string& name) const {
  for (const auto& m : methods)
    if (m.name == name) return m;
  throw std::logic_error("report: no analysis named " + name);
}

OperatingPointAnalysis calcOperatingPointAnalysis(const FlapModel& model,
                                                  const std::vector<std::string>& at,
                                                  const std::function<void(int, int)>& progress) {
  OperatingPointAnalysis r;
  MethodAnalysis exact;
  exact.name = "exact";
  exact.label = "first order, exact pullback";
  exact.settings.method = averaging::AveragingMethod::Exact;
  MethodAnalysis one_sided;
  one_sided.name = "series_one_sided";
  one_sided.label = "first order, series (one-sided)";
  one_sided.settings.method = averaging::AveragingMethod::Series;
  MethodAnalysis smoothed;
  smoothed.name = "series_smoothed";
  smoothed.label = "first order, series (smoothed, paper's n; at the exact trim U)";
  smoothed.settings.method = averaging::AveragingMethod::Series;
  smoothed.settings.construction = averaging::SeriesConstruction::Smoothed;
  r.methods = {exact, one_sided, smoothed};
  int k = 0;
  for (auto& m : r.methods) {
    m.settings.at = parseAssignments(at);
    // The smoothed series does not trim (docs/AVERAGING_HAWKMOTH.md: its Newton iteration
    // stalls, the smoothed double bracket is not the lift the model makes): it is evaluated at
    // the exact pullback's trim U, as `stability --method series --smoothing smoothed --U U`.
    if (m.name == "series_smoothed") m.settings.U = r.methods[0].result.trim.U;
    const auto t0 = std::chrono::steady_clock::now();
    m.result = averaging::calcAveragedStability(model, m.settings);
    m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (progress) progress(++k, static_cast<int>(r.methods.size()));
  }
  return r;
}

}  // namespace flapbody::app::report
