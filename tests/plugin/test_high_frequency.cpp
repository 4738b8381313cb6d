// Stroke reversals that land on a report time. From about 300 kHz the event localization window is
// wider than the sample spacing, so reversals fall exactly on sample times, and the state the
// TimeStepper returns there is realized only through Position. Reading the wings' loads from it
// threw Simbody's "State Cache entry was out of date at Stage Position" until simulate()
// realized such a state first (measured: it threw from 300 kHz on, in the harmonic start's
// settling runs). The model is the hawkmoth at 1 MHz with the eq.-19 torque of
// that frequency, so it flaps with the same amplitude; the check is the closed form of eq. 19:
// the mean lift carries the weight to within the tolerance of the quasi-steady trim law.
#include <gtest/gtest.h>

#include <cmath>

#include "plugin/flap_model.h"
#include "plugin/hover_figures.h"
#include "plugin/model_description.h"
#include "plugin/simulation.h"

namespace {

using namespace flapbody;

constexpr double kFrequency = 1e6;  // [Hz], far above the 1e4 Hz a model file may state
// Eq. 19 balances the weight at first order; the simulated mean lift is 0.980 of the weight at
// every frequency from 26.3 Hz to 10 MHz (the lift depends on the flap rate, which eq. 19 keeps).
constexpr double kLiftOverWeightTolerance = 0.05;

TEST(HighFrequency, ReversalsOnReportTimesAreSampledFromARealizedState) {
  ModelDescription d = readModelFile(std::string(FLAPBODY_SOURCE_DIR) + "/urdf/hawkmoth.urdf");
  d.stroke->frequency = kFrequency;
  const HoverFigures h = calcHoverFigures(FlapModel::build(d));
  BuildOptions bo;
  bo.amplitude = h.U_trim_eq19;
  const FlapModel model = FlapModel::build(d, bo);
  const SimTK::State s0 = makeInitialState(model, InitialCondition::Harmonic);
  SimulationOptions so;
  so.cycles = 3;
  SimulationResult r;
  ASSERT_NO_THROW(r = simulate(model, s0, so));
  EXPECT_GE(r.reversals, 10);  // four per cycle for the two wings, over three cycles
  ASSERT_FALSE(r.cycles.empty());
  const CycleSummary& last = r.cycles.back();
  EXPECT_NEAR(last.mean_vertical_force / last.weight, 1.0, kLiftOverWeightTolerance);
}

}  // namespace
