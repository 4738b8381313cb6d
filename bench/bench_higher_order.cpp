// Benchmarks of the second- and third-order averaging of the hawkmoth (averaging/adapter/
// higher_order_hover.h): the analysis of `flapbody stability urdf/hawkmoth.urdf --order 2|3
// --method series` as calcHigherOrderStability does it: first-order trim, jets of the four
// branch fields (fits), the second-order balance of U, Lambda_k and A_k = D Lambda_k from the
// jets with the coefficient variation, eigen-analysis per order, symmetric coordinates. The
// counter "evaluations" counts SwitchedMechanicalSystem::evaluate calls (one Simbody
// realize(Acceleration) each). Also the jets alone (fits excluded) and the smoothed
// construction at a given U (the smoothed series does not trim), and the exact pullback of the
// branch fields at orders 2 and 3.
#include <benchmark/benchmark.h>

#include "averaging/adapter/higher_order_hover.h"
#include "averaging/adapter/simbody_system.h"
#include "plugin/flap_model.h"
#include "plugin/model_description.h"

namespace {

namespace fa = flapbody::averaging;
const std::string kModel = std::string(FLAPBODY_SOURCE_DIR) + "/urdf/hawkmoth.urdf";

void analyze(benchmark::State& st, int order, fa::OperatingPointChoice op, bool smoothed,
             fa::AveragingMethod method = fa::AveragingMethod::Series) {
  const flapbody::FlapModel model = flapbody::FlapModel::build(flapbody::readModelFile(kModel));
  fa::HigherOrderSettings s;
  s.averaging.method = method;
  s.order = order;
  s.operating_point = op;
  if (smoothed) {
    s.averaging.smoothing = fa::calcDefaultSmoothing(fa::getScales(model).rate);
    s.averaging.U = 2.11627e-3;  // the exact-pullback trim (docs/AVERAGING_HAWKMOTH.md)
  }
  long evaluations = 0;
  for (auto _ : st) {
    const fa::HigherOrderStability h = fa::calcHigherOrderStability(model, s);
    evaluations = h.system_evaluations;
    benchmark::DoNotOptimize(h.stability.jacobian.value(0, 0));
  }
  st.counters["evaluations"] = static_cast<double>(evaluations);
}

void BM_HawkmothSecondOrder_SeriesOneSided(benchmark::State& st) {
  analyze(st, 2, fa::OperatingPointChoice::Paper, false);
}
void BM_HawkmothThirdOrder_SeriesOneSided(benchmark::State& st) {
  analyze(st, 3, fa::OperatingPointChoice::Paper, false);
}
void BM_HawkmothSecondOrder_SeriesOneSided_Symmetric(benchmark::State& st) {
  analyze(st, 2, fa::OperatingPointChoice::Symmetric, false);
}
void BM_HawkmothSecondOrder_SeriesSmoothed(benchmark::State& st) {
  analyze(st, 2, fa::OperatingPointChoice::Paper, true);
}

// The exact pullback of the branch fields on jets (exact_higher_order.h): its first-order trim
// is the physical-speed exact pullback of averaged_hover.h.
void BM_HawkmothSecondOrder_Exact(benchmark::State& st) {
  analyze(st, 2, fa::OperatingPointChoice::Paper, false, fa::AveragingMethod::Exact);
}
void BM_HawkmothThirdOrder_Exact(benchmark::State& st) {
  analyze(st, 3, fa::OperatingPointChoice::Paper, false, fa::AveragingMethod::Exact);
}

// The jets' algebra alone at the trim (branch fits done once outside the loop).
void BM_HawkmothJetAnalysisOnly(benchmark::State& st) {
  const flapbody::FlapModel model = flapbody::FlapModel::build(flapbody::readModelFile(kModel));
  const fa::SwitchedMechanicalSystem sys = fa::makeSwitchedSystem(model);
  fa::AveragingSettings s;
  s.method = fa::AveragingMethod::Series;
  const fa::AveragedTrim t = fa::calcAveragedTrim(model, s);
  fa::HigherOrderSeriesAveraging avg(sys, t.state, {});
  const fa::PeriodicInput input = fa::makeInput(model, t.U);
  avg.analyze(t.state, input, static_cast<int>(st.range(0)));  // fits
  for (auto _ : st) {
    const fa::HigherOrderAnalysis a = avg.analyze(t.state, input, static_cast<int>(st.range(0)));
    benchmark::DoNotOptimize(a.total_jacobian.value(0, 0));
  }
}

}  // namespace

BENCHMARK(BM_HawkmothSecondOrder_SeriesOneSided)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();
BENCHMARK(BM_HawkmothThirdOrder_SeriesOneSided)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();
BENCHMARK(BM_HawkmothSecondOrder_Exact)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_HawkmothThirdOrder_Exact)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_HawkmothSecondOrder_SeriesOneSided_Symmetric)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();
BENCHMARK(BM_HawkmothSecondOrder_SeriesSmoothed)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();
BENCHMARK(BM_HawkmothJetAnalysisOnly)
    ->Arg(2)
    ->Arg(3)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();

BENCHMARK_MAIN();
