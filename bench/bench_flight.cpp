// Benchmarks of the Simbody side: one realize(Acceleration) of
// the hawkmoth with and without the aerodynamic force element, and one simulated second of
// hawkmoth flight (26.3 wingbeats, 52.6 reversals per wing) at accuracy 1e-6, events included.
#include <benchmark/benchmark.h>

#include "plugin/flap_model.h"
#include "plugin/hover_figures.h"
#include "plugin/model_description.h"
#include "plugin/simulation.h"

namespace {

const std::string kModel = std::string(FLAPBODY_SOURCE_DIR) + "/urdf/hawkmoth.urdf";

flapbody::FlapModel buildHawkmoth(bool aero, const std::vector<std::string>& fix = {}) {
  flapbody::BuildOptions o;
  o.with_aerodynamics = aero;
  o.fixed_joints = fix;
  const flapbody::FlapModel probe = flapbody::FlapModel::build(flapbody::readModelFile(kModel), o);
  o.amplitude = flapbody::calcHoverFigures(probe).U_trim_eq19;
  return flapbody::FlapModel::build(flapbody::readModelFile(kModel), o);
}

void realizeAcceleration(benchmark::State& st, bool aero) {
  const flapbody::FlapModel model = buildHawkmoth(aero);
  SimTK::State s = model.getDefaultState();
  const int iq = model.findStateIndex("flap_left");
  const int iu = model.findStateIndex("flap_left_dot");
  SimTK::Vector x = model.getStateVector(s);
  x[model.findStateIndex("flap_right_dot")] = 150;
  double phase = 0;
  for (auto _ : st) {
    phase += 1e-3;
    x[iq] = 0.3 + phase * 1e-6;  // a q change invalidates Stage::Position
    x[iu] = 150 + phase * 1e-6;
    model.setStateVector(s, x);
    model.getSystem().realize(s, SimTK::Stage::Acceleration);
    benchmark::DoNotOptimize(s.getUDot()[0]);
  }
}
void BM_RealizeAcceleration_WithAero(benchmark::State& st) { realizeAcceleration(st, true); }
void BM_RealizeAcceleration_WithoutAero(benchmark::State& st) { realizeAcceleration(st, false); }

// A stroke flip is a Time-stage change (discrete sign variable + prescribe()), not the
// Instance-stage change of lockAt() (docs/theory/SIMBODY_ON_DEBIAN.md item 8): compare with a
// realize after a plain q change above.
void BM_StrokeFlipAndRealize(benchmark::State& st) {
  const flapbody::FlapModel model = buildHawkmoth(true);
  SimTK::State s = model.getDefaultState();
  int sign = 1;
  for (auto _ : st) {
    sign = -sign;
    model.setStrokeSign(s, 0, sign);
    model.setStrokeSign(s, 1, sign);
    model.getSystem().realize(s, SimTK::Stage::Acceleration);
    benchmark::DoNotOptimize(s.getUDot()[0]);
  }
}

void simulateOneSecond(benchmark::State& st, const std::vector<std::string>& fix) {
  const flapbody::FlapModel model = buildHawkmoth(true, fix);
  const SimTK::State s0 = flapbody::makeInitialState(model, flapbody::InitialCondition::Harmonic);
  flapbody::SimulationOptions o;
  o.cycles = 26.3;
  o.accuracy = 1e-6;
  o.samples_per_cycle = 20;
  o.record_samples = false;
  int reversals = 0, steps = 0;
  for (auto _ : st) {
    const auto r = flapbody::simulate(model, s0, o);
    reversals = r.reversals;
    steps = r.steps_taken;
  }
  st.counters["reversals"] = reversals;
  st.counters["steps"] = steps;
}
void BM_OneSecondFlight_Free(benchmark::State& st) { simulateOneSecond(st, {}); }
void BM_OneSecondFlight_Tethered(benchmark::State& st) {
  simulateOneSecond(st, {"heave", "body_pitch"});
}

}  // namespace

BENCHMARK(BM_RealizeAcceleration_WithAero);
BENCHMARK(BM_RealizeAcceleration_WithoutAero);
BENCHMARK(BM_StrokeFlipAndRealize);
BENCHMARK(BM_OneSecondFlight_Free)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OneSecondFlight_Tethered)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
