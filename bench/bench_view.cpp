// What the 3-D view adds to the report (target: the whole viewer at most 2 s; its folder and
// still are timed in report.json, timings_seconds.viewer_write). The orbit and its Floquet
// analysis are the report's own and stay outside the timing.
//   BM_ViewGeometry       planforms, ellipsoids, axes of the hawkmoth
//   BM_ViewOrbitAndMode   one sampled orbit period + ten periods along the leading mode, 40
//                         frames per wingbeat (what `flapbody view` and the report record)
#include <benchmark/benchmark.h>

#include "averaging/adapter/averaged_hover.h"
#include "periodic/adapter/hover_floquet.h"
#include "periodic/adapter/hover_orbit.h"
#include "periodic/adapter/orbit_motion.h"
#include "plugin/model_description.h"
#include "plugin/view_geometry.h"

namespace {

using namespace flapbody;
using namespace flapbody::periodic;

const FlapModel& hawkmoth() {
  static const FlapModel model =
      FlapModel::build(readModelFile(std::string(FLAPBODY_SOURCE_DIR) + "/urdf/hawkmoth.urdf"));
  return model;
}

struct Solved {
  FlapPeriodMap map{FlapVectorField(hawkmoth()), PeriodMapOptions{}};
  HoverOrbit orbit;
  HoverFloquet floquet;
};

Solved& solved() {
  static Solved* s = [] {
    auto* r = new Solved;
    averaging::AveragingSettings a;
    a.method = averaging::AveragingMethod::Series;
    HoverOrbitOptions o;
    o.U_guess = averaging::calcAveragedTrim(hawkmoth(), a).U;
    r->orbit = solveHoverOrbit(r->map, o);
    HoverFloquetOptions fo;
    fo.step_counts = {200};
    r->floquet = analyzeHoverFloquet(r->map, r->orbit, fo);
    return r;
  }();
  return *s;
}

void BM_ViewGeometry(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(calcViewGeometry(hawkmoth()).shapes.size());
}
BENCHMARK(BM_ViewGeometry)->Unit(benchmark::kMillisecond);

void BM_ViewOrbitAndMode(benchmark::State& state) {
  Solved& s = solved();
  const ViewGeometry g = calcViewGeometry(hawkmoth());
  for (auto _ : state) {
    const ViewMotion orbit = sampleOrbitMotion(s.map, s.orbit, g, 40);
    const ViewMotion mode = runAlongLeadingMode(s.map, s.orbit, s.floquet.analysis, g, 10, 0.3, 40);
    benchmark::DoNotOptimize(orbit.frames.size() + mode.frames.size());
  }
}
BENCHMARK(BM_ViewOrbitAndMode)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
