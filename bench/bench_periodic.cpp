// Hawkmoth hover orbit plus monodromy (target: at most 2 s on this machine, both cores).
// The work split: the period runs of each finite-difference Jacobian (2m for a shooting step,
// 4n + 1 = 33 for the monodromy) are independent; FlapPeriodMap::batch splits each list into two
// contiguous halves, each integrated on its own FlapModel (built once from the same
// description: Simbody systems are independent objects) in its own std::thread. The initial
// guess (settling the flap: a few plugin simulations) and the line-search trials run serially.
// The averaged trim (series, the orbit's initial U) is outside the timing: it is averaging's
// cost, measured in bench_averaging.
//   BM_HoverOrbitAndMonodromy/threads:1|2   orbit (shooting) + Phi at T/200 (Richardson)
//   BM_HoverOrbitFloquetWithStepStudy/2     orbit + Phi at T/100, T/200, T/400 + analysis
//   BM_PeriodMap                            one period at T/200 (the unit of work)
#include <benchmark/benchmark.h>

#include "averaging/adapter/averaged_hover.h"
#include "periodic/adapter/hover_floquet.h"
#include "periodic/adapter/hover_orbit.h"
#include "plugin/hover_figures.h"
#include "plugin/model_description.h"

namespace {

using namespace flapbody;
using namespace flapbody::periodic;

const FlapModel& hawkmoth() {
  static const FlapModel model =
      FlapModel::build(readModelFile(std::string(FLAPBODY_SOURCE_DIR) + "/urdf/hawkmoth.urdf"));
  return model;
}

double averagedTrimU() {
  static const double U = [] {
    averaging::AveragingSettings s;
    s.method = averaging::AveragingMethod::Series;
    return averaging::calcAveragedTrim(hawkmoth(), s).U;
  }();
  return U;
}

void BM_HoverOrbitAndMonodromy(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const double U0 = averagedTrimU();
  PeriodMapOptions po;
  po.threads = threads;
  FlapPeriodMap map(FlapVectorField(hawkmoth()), po);
  map.batch()({});  // build the per-thread models once (outside the timing: setup)
  for (auto _ : state) {
    HoverOrbitOptions o;
    o.U_guess = U0;
    const HoverOrbit orbit = solveHoverOrbit(map, o);
    HoverFloquetOptions fo;
    fo.step_counts = {200};
    const HoverFloquet f = analyzeHoverFloquet(map, orbit, fo);
    benchmark::DoNotOptimize(f.analysis.leading_modulus);
  }
}
BENCHMARK(BM_HoverOrbitAndMonodromy)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_HoverOrbitFloquetWithStepStudy(benchmark::State& state) {
  const double U0 = averagedTrimU();
  PeriodMapOptions po;
  po.threads = static_cast<int>(state.range(0));
  FlapPeriodMap map(FlapVectorField(hawkmoth()), po);
  map.batch()({});
  for (auto _ : state) {
    HoverOrbitOptions o;
    o.U_guess = U0;
    const HoverOrbit orbit = solveHoverOrbit(map, o);
    const HoverFloquet f = analyzeHoverFloquet(map, orbit, {});
    benchmark::DoNotOptimize(f.analysis.leading_modulus);
  }
}
BENCHMARK(BM_HoverOrbitFloquetWithStepStudy)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PeriodMap(benchmark::State& state) {
  FlapVectorField field(hawkmoth());
  field.setAmplitude(averagedTrimU());
  FlapPeriodMap map(field, {});
  Eigen::VectorXd x0(8);
  x0 << 0, 0.0759, -1.0512, -1.0512, -0.0087, -0.4354, 25.63, 25.63;  // near the orbit
  for (auto _ : state) benchmark::DoNotOptimize(map(x0));
}
BENCHMARK(BM_PeriodMap)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
