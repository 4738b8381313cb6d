// Stroke reversal (docs/theory/MODEL.md §7): eta = alpha_m while phi-dot > 0 and pi - alpha_m while
// phi-dot < 0, flipped exactly at the zero crossings of phi-dot, twice per cycle per wing,
// generalized speeds continuous through a flip.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/hawkmoth.h"
#include "plugin/simulation.h"

namespace flapbody {
namespace {

// Events are localized to accuracy x time scale (T/10) x window (0.01): ~4e-11 s at
// accuracy 1e-6; linear interpolation of phi-dot between samples 19 us apart locates the
// zero to ~dt^2 phi''' / phi'' ~ 1e-8 s. 1e-7 s bounds both with margin (T = 38 ms).
constexpr double kFlipTimeTol = 1e-7;
constexpr double kSamplesPerCycle = 2000;

TEST(StrokeReversal, FlipsAtZeroCrossingsTwicePerCycle) {
  const FlapModel m = test::buildHawkmothAtEq19();  // free body: heave and pitch move too
  const SimTK::State s0 = makeInitialState(m, InitialCondition::Harmonic);
  SimulationOptions o;
  o.cycles = 3;
  o.samples_per_cycle = kSamplesPerCycle;
  const SimulationResult r = simulate(m, s0, o);
  const double alpha = m.getDescription().stroke->alpha_m;
  EXPECT_EQ(r.reversals, 2 * 2 * 3) << "two wings, two reversals per cycle, three cycles";

  for (int w = 0; w < m.getNumWings(); ++w) {
    const int iu = m.findStateIndex(m.getWing(w).description->flap_joint + "_dot");
    int crossings = 0;
    for (size_t k = 0; k < r.samples.size(); ++k) {
      const Sample& a = r.samples[k];
      const double rate = a.x[iu];
      if (rate != 0) {
        EXPECT_NEAR(a.eta[w], rate > 0 ? alpha : M_PI - alpha, 1e-12)
            << "wing " << w << " t " << a.time << ": eta follows the sign of phi-dot";
      }
      if (k == 0) continue;
      const Sample& p = r.samples[k - 1];
      if ((p.x[iu] > 0) != (a.x[iu] > 0)) {
        ++crossings;
        const double t_zero = p.time + (a.time - p.time) * p.x[iu] / (p.x[iu] - a.x[iu]);
        // The handler-reported flip nearest to this crossing.
        double best = 1e9;
        for (auto* h : m.getReversalHandlers())
          for (double t : h->getFlipTimes()) best = std::min(best, std::abs(t - t_zero));
        EXPECT_LT(best, kFlipTimeTol) << "wing " << w << " crossing at " << t_zero;
      }
    }
    EXPECT_EQ(crossings, 2 * 3) << "wing " << w;
  }
}

TEST(StrokeReversal, FlipKeepsGeneralizedSpeeds) {
  const FlapModel m = test::buildHawkmothAtEq19();
  SimTK::State s = m.getDefaultState();
  SimTK::Vector x = m.getStateVector(s);
  for (int i = 0; i < x.size(); ++i) x[i] = 0.1 * (i + 1);
  m.setStateVector(s, x);
  m.setStrokeSign(s, 0, +1);
  const SimTK::Vector before = m.getStateVector(s);
  const double eta_before = m.getWingPitch(s, 0);
  m.setStrokeSign(s, 0, -1);
  const SimTK::Vector after = m.getStateVector(s);
  for (int i = 0; i < x.size(); ++i) EXPECT_EQ(before[i], after[i]) << m.getStateNames()[i];
  const double alpha = m.getDescription().stroke->alpha_m;
  EXPECT_DOUBLE_EQ(eta_before, alpha);
  EXPECT_DOUBLE_EQ(m.getWingPitch(s, 0), M_PI - alpha);
}

TEST(StrokeReversal, SpeedsContinuousInTrajectory) {
  // No jump in u across a flip: the largest sample-to-sample change of any u at a flip is
  // no larger than the largest elsewhere (a flip is not an impulse).
  const FlapModel m = test::buildHawkmothAtEq19();
  SimulationOptions o;
  o.cycles = 2;
  o.samples_per_cycle = kSamplesPerCycle;
  const SimulationResult r = simulate(m, makeInitialState(m, InitialCondition::Harmonic), o);
  const int nq = m.getNumFreeQ();
  double at_flip = 0, elsewhere = 0;
  for (size_t k = 1; k < r.samples.size(); ++k) {
    bool flip = false;
    for (size_t w = 0; w < r.samples[k].eta.size(); ++w)
      flip = flip || r.samples[k].eta[w] != r.samples[k - 1].eta[w];
    for (size_t i = nq; i < r.samples[k].x.size(); ++i) {
      const double du = std::abs(r.samples[k].x[i] - r.samples[k - 1].x[i]) /
                        (1e-9 + std::abs(r.samples[k].x[i]) + 1.0);
      (flip ? at_flip : elsewhere) = std::max(flip ? at_flip : elsewhere, du);
    }
  }
  EXPECT_GT(elsewhere, 0);
  EXPECT_LE(at_flip, 1.5 * elsewhere);
}

}  // namespace
}  // namespace flapbody
