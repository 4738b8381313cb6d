// The averaging theorem on the hawkmoth, compared the way
// docs/theory/AVERAGING.md §4.3 says: first-order averaging freezes the positions at their means,
// so the full simulation starts on the symmetric flap about phi_bar = 0 (phi(0) = -U b_phi /
// omega^2, the `harmonic` start) with the averaged velocities, and the comparison is stroboscopic
// through cycle means: the mean heave rate over cycle n, (z(nT) - z((n-1)T)) / T, against
// the averaged heave rate over the same cycle. (Starting at phi(0) = 0 instead puts the
// wings' mean at +epsilon = +60 deg, an orbit first-order averaging does not describe.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "averaging/adapter/averaged_hover.h"
#include "plugin/model_description.h"
#include "plugin/simulation.h"

namespace flapbody::averaging {
namespace {

// Two cycles (76 ms). The start is not on the periodic orbit (the body pitch is at rest
// while the orbit's pitch oscillates within a cycle), which excites the pitch-flap mode that
// first-order averaging finds unstable (18 +- 35i 1/s): the full simulation's pitch reaches
// 0.19 rad by cycle 2 and 0.28 rad by cycle 3, oscillating with a period of a few cycles as
// that mode does, and the tilted lift then drives the heave away from the averaged
// equilibrium, which stays at zero pitch. Two cycles compare the heave before that.
constexpr int kCycles = 2;
constexpr double kHeavePerturbation = 0.05;  // m/s
// Tracking tolerance for the heave rate: O(epsilon) with epsilon = 1.05 rad is not small;
// the measured difference is a few percent of the perturbation (printed below).
constexpr double kHeaveTrackingTol = 0.2 * kHeavePerturbation;

TEST(AveragingTheoremHawkmoth, AveragedHeaveTracksSimulationStroboscopically) {
  const std::string path = std::string(FLAPBODY_SOURCE_DIR) + "/urdf/hawkmoth.urdf";
  const FlapModel model0 = FlapModel::build(readModelFile(path));
  AveragingSettings settings;  // exact pullback
  const AveragedTrim trim = calcAveragedTrim(model0, settings);
  BuildOptions bo;
  bo.amplitude = trim.U;
  const FlapModel model = FlapModel::build(readModelFile(path), bo);

  const SwitchedMechanicalSystem sys = makeSwitchedSystem(model);
  const FirstOrderAveraging avg(sys, makeInput(model, trim.U), trim.options);
  Eigen::VectorXd xbar = trim.state;
  const int iw = findCoordinate(sys, "heave_dot");
  xbar[iw] += kHeavePerturbation;

  SimTK::State s = makeInitialState(model, InitialCondition::Harmonic);
  SimTK::Vector x0 = model.getStateVector(s);
  for (int i = 0; i < xbar.size(); ++i)
    if (i != findCoordinate(sys, "flap_left") && i != findCoordinate(sys, "flap_right") &&
        i != findCoordinate(sys, "flap_left_dot") && i != findCoordinate(sys, "flap_right_dot"))
      x0[i] = xbar[i];
  model.setStateVector(s, x0);
  setBranchesFromState(model, s);
  SimulationOptions so;
  so.cycles = kCycles;
  so.samples_per_cycle = 50;
  const SimulationResult sim = simulate(model, s, so);

  const double T = 1.0 / model.getDescription().stroke->frequency;
  auto f = [&](const Eigen::VectorXd& y) {
    return Eigen::VectorXd(avg.calcAverage(y).average.value);
  };
  const int iz = findCoordinate(sys, "heave");
  for (int n = 1; n <= kCycles; ++n) {
    // One RK4 step of length T on the slow averaged field; its mean heave rate over the
    // step is the change of z_bar over T.
    const Eigen::VectorXd k1 = f(xbar), k2 = f(xbar + T / 2 * k1), k3 = f(xbar + T / 2 * k2),
                          k4 = f(xbar + T * k3);
    const Eigen::VectorXd next = xbar + T / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    const double w_bar = (next[iz] - xbar[iz]) / T;
    xbar = next;
    const Sample& full = sim.samples.at(n * so.samples_per_cycle);
    const Sample& before = sim.samples.at((n - 1) * so.samples_per_cycle);
    ASSERT_NEAR(full.time - s.getTime(), n * T, 1e-12);
    const double w_full = (full.x[iz] - before.x[iz]) / T;
    const int ith = findCoordinate(sys, "body_pitch");
    std::printf(
        "cycle %d: mean heave rate full %.6f, averaged %.6f m/s; pitch full %.4f averaged %.4f "
        "rad\n",
        n, w_full, w_bar, full.x[ith], xbar[ith]);
    EXPECT_NEAR(w_full, w_bar, kHeaveTrackingTol) << "cycle " << n;
  }
  // The perturbation decays in both (heave damping A_44 = -3.87 1/s).
  EXPECT_LT(xbar[iw], trim.state[iw] + kHeavePerturbation);
}

}  // namespace
}  // namespace flapbody::averaging
