// Benchmarks of the first-order averaging (averaging/adapter/averaged_hover.h): the analysis of
// `flapbody stability MODEL` as calcAveragedStability does it (trim of U and the velocities,
// A = D Lambda_1 with its error, the term Jacobians, eigen-analysis), once with the one-sided
// series method and once with the exact pullback, for the shipped hawkmoth (8 states) and the
// free-flying hawkmoth of urdf/examples (16 states: the cost should grow with the dimension).
// The counter "evaluations" is the number of SwitchedMechanicalSystem::evaluate calls (one
// Simbody realize(Acceleration) each, about 10 us) per analysis.
#include <benchmark/benchmark.h>

#include "averaging/adapter/averaged_hover.h"
#include "plugin/flap_model.h"
#include "plugin/model_description.h"

namespace {

const std::string kModel = std::string(FLAPBODY_SOURCE_DIR) + "/urdf/hawkmoth.urdf";
const std::string kFreeFlyer =
    std::string(FLAPBODY_SOURCE_DIR) + "/urdf/examples/hawkmoth_free.urdf";

void analyze(benchmark::State& st, flapbody::averaging::AveragingMethod method,
             const std::string& path = kModel) {
  const flapbody::FlapModel model = flapbody::FlapModel::build(flapbody::readModelFile(path));
  flapbody::averaging::AveragingSettings s;
  s.method = method;
  long evaluations = 0;
  for (auto _ : st) {
    const flapbody::averaging::AveragedStability a =
        flapbody::averaging::calcAveragedStability(model, s);
    evaluations = a.system_evaluations;
    benchmark::DoNotOptimize(a.stability.jacobian.value(0, 0));
  }
  st.counters["evaluations"] = static_cast<double>(evaluations);
}

void BM_HawkmothFirstOrder_SeriesOneSided(benchmark::State& st) {
  analyze(st, flapbody::averaging::AveragingMethod::Series);
}
void BM_HawkmothFirstOrder_Exact(benchmark::State& st) {
  analyze(st, flapbody::averaging::AveragingMethod::Exact);
}

void BM_FreeFlyerFirstOrder_SeriesOneSided(benchmark::State& st) {
  analyze(st, flapbody::averaging::AveragingMethod::Series, kFreeFlyer);
}

void BM_FreeFlyerFirstOrder_Exact(benchmark::State& st) {
  analyze(st, flapbody::averaging::AveragingMethod::Exact, kFreeFlyer);
}

}  // namespace

BENCHMARK(BM_HawkmothFirstOrder_SeriesOneSided)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();
BENCHMARK(BM_HawkmothFirstOrder_Exact)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_FreeFlyerFirstOrder_SeriesOneSided)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();
BENCHMARK(BM_FreeFlyerFirstOrder_Exact)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

BENCHMARK_MAIN();
