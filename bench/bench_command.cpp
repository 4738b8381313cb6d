// The commands run in-process, as the Python module runs them (apps/app_common.h,
// CommandCapture): the C++ side of a Python call, so that bench/python_call_overhead.py can
// state what the Python layer adds, and the whole-command figures of docs/PERFORMANCE.md (the
// periodic rows: orbit + monodromy, floquet with its default comparison, the frequency study).
// Each iteration parses the arguments, reads and builds the model, computes and writes the
// --json document into the capture: everything but Python and the process start.
#include <benchmark/benchmark.h>

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "apps/app_common.h"

namespace {

const std::string kHawkmoth = std::string(FLAPBODY_SOURCE_DIR) + "/urdf/hawkmoth.urdf";
const std::string kFreeFlyer =
    std::string(FLAPBODY_SOURCE_DIR) + "/urdf/examples/hawkmoth_free.urdf";

void runInProcess(benchmark::State& st, void (*add)(CLI::App&), std::vector<std::string> args) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  for (auto _ : st) {
    CLI::App app{"flapbody"};
    add(app);
    flapbody::app::CommandCapture capture;
    flapbody::app::ScopedCapture scope(capture);
    std::vector<std::string> a = reversed;
    app.parse(a);
    benchmark::DoNotOptimize(capture.json->size());
  }
}

void BM_StabilityCommand_Series(benchmark::State& st) {
  runInProcess(st, flapbody::app::registerStability,
               {"stability", kHawkmoth, "--method", "series", "--json"});
}

void BM_SimulateCommand_TenCycles(benchmark::State& st) {
  // 10 cycles at 1000 samples per cycle: the 10,000-sample result of the Python hand-over.
  runInProcess(st, flapbody::app::registerSimulate,
               {"simulate", kHawkmoth, "--cycles", "10", "--samples-per-cycle", "1000", "--json"});
}

void BM_StabilityCommand_Exact(benchmark::State& st) {
  runInProcess(st, flapbody::app::registerStability,
               {"stability", kHawkmoth, "--method", "exact", "--json"});
}

void BM_FloquetCommand_NoComparison(benchmark::State& st) {
  runInProcess(st, flapbody::app::registerFloquet,
               {"floquet", kHawkmoth, "--compare", "none", "--json"});
}

void BM_OrbitCommand(benchmark::State& st) {
  runInProcess(st, flapbody::app::registerOrbit, {"orbit", kHawkmoth, "--json"});
}

void BM_FloquetCommand_FreeFlyerNoComparison(benchmark::State& st) {
  runInProcess(st, flapbody::app::registerFloquet,
               {"floquet", kFreeFlyer, "--compare", "none", "--json"});
}

void BM_FloquetCommand_DefaultComparison(benchmark::State& st) {
  runInProcess(st, flapbody::app::registerFloquet, {"floquet", kHawkmoth, "--json"});
}

void BM_ConvergenceCommand_FrequencyStudy(benchmark::State& st) {
  runInProcess(
      st, flapbody::app::registerConvergence,
      {"convergence", kHawkmoth, "--omega-factors", "2,4,8,16,32", "--compare", "exact", "--json"});
}

}  // namespace

BENCHMARK(BM_StabilityCommand_Exact)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_FloquetCommand_NoComparison)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->Iterations(3);
BENCHMARK(BM_OrbitCommand)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->Iterations(3);
BENCHMARK(BM_FloquetCommand_FreeFlyerNoComparison)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->Iterations(3);
BENCHMARK(BM_FloquetCommand_DefaultComparison)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->Iterations(1);
BENCHMARK(BM_ConvergenceCommand_FrequencyStudy)
    ->Unit(benchmark::kSecond)
    ->MeasureProcessCPUTime()
    ->Iterations(1);
BENCHMARK(BM_StabilityCommand_Series)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_SimulateCommand_TenCycles)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

BENCHMARK_MAIN();
