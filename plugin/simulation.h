#pragma once
// Time simulation of a built FlapModel: error-controlled Runge-Kutta-Merson integration
// with the stroke-reversal events, sampled at fixed times, and the cycle summary a
// researcher looks at first (flapping amplitude and mean, cycle-mean vertical
// aerodynamic force against the weight, net climb per cycle, stroke reversals).
//
// Initial conditions (docs/theory/MODEL.md §9.2): with
// tau = U cos(omega t) and no flap stiffness, a wing started at rest at phi = 0 flaps about
// +Phi forever. `Harmonic` starts every actuated joint on the forced response of its inertia,
//   phi(0) = -b_phi sum_k a_k / (k omega)^2,  phi-dot(0) = -b_phi sum_k b_k / (k omega),
// (a_1 includes U), b_phi = the joint's entry of M^-1 B; for the cosine input this is
// phi(0) = -U b_phi / omega^2, phi-dot(0) = 0. The flap drag lags the motion behind that
// undamped response, and with a horizontal stroke plane the flap angle has no stiffness, so
// the transient would shift the mean flap angle for good (by tens of degrees for the
// hawkmoth). `Harmonic` therefore settles the actuated joints on their periodic flap: it
// simulates one period, re-centres each actuated q on its cycle mean ((max + min)/2),
// keeps its rate, and repeats until a cycle's mean moves less than 1e-6 rad (at most
// `settle_cycles` times); the other coordinates keep their
// initial values. `Rest` starts from the default state.
#include <Simbody.h>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "plugin/flap_model.h"

namespace flapbody {

enum class InitialCondition { Harmonic, Rest };

struct SimulationOptions {
  double cycles = 10;               ///< duration in flapping periods T = 1/f
  double accuracy = 1e-6;           ///< integrator accuracy (relative, Simbody's norm)
  int samples_per_cycle = 200;      ///< output and cycle-average resolution
  double max_step_fraction = 0.05;  ///< maximum step as a fraction of T (one step cannot
                                    ///< jump over two reversals: docs/theory/SIMBODY_ON_DEBIAN.md
                                    ///< item 11)
  bool record_samples = true;       ///< false: keep only what the summary needs
  /// Called about once per simulated cycle with (t, t_end) for progress reports.
  std::function<void(double, double)> progress;
};

/// One output sample.
struct Sample {
  double time = 0;
  std::vector<double> x;         ///< free [q; u], FlapModel::getStateNames() order
  std::vector<double> eta;       ///< wing pitch per wing [rad]
  double tau = 0;                ///< input torque per actuated joint [N m]
  std::vector<WingLoads> loads;  ///< per wing
  double com_height = 0;         ///< z of the system mass centre [m]
};

/// Per-wing summary over one cycle.
struct WingCycleSummary {
  std::string name;
  double amplitude = 0;         ///< (max phi - min phi) / 2 [rad]
  double mean = 0;              ///< (max phi + min phi) / 2 [rad]
  double mean_lift = 0;         ///< cycle mean of the vertical aerodynamic force [N]
  double mean_flap_moment = 0;  ///< cycle mean of the aerodynamic moment about the flap axis
};

struct CycleSummary {
  int cycle = 0;  ///< 0-based index of the summarized cycle
  std::vector<WingCycleSummary> wings;
  double mean_vertical_force = 0;  ///< sum over wings [N]
  double weight = 0;               ///< m_v g [N]
  double climb = 0;                ///< change of the mass-centre height over the cycle [m]
};

struct SimulationResult {
  std::vector<std::string> state_names;
  std::vector<std::string> wing_names;
  std::vector<Sample> samples;         ///< empty unless record_samples
  std::vector<CycleSummary> cycles;    ///< every complete cycle
  std::vector<double> reversal_times;  ///< stroke reversals of all wings, sorted
  int reversals = 0;
  double period = 0;  ///< T [s]
  int steps_taken = 0, steps_attempted = 0;
  SimTK::State final_state;
};

/// A failure of the integrator, with the time it happened.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// M^-1 B at the given state: the free-u response to a unit torque on every actuated joint.
SimTK::Vector calcInputResponse(const FlapModel& model, const SimTK::State& s);

/// The initial state of a simulation (see the file comment), pitch branch set.
SimTK::State makeInitialState(const FlapModel& model, InitialCondition init,
                              int settle_cycles = 12);

/// Sets each wing's stroke branch from the sign of its phi-dot (on phi-dot = 0: the side
/// the input at the state's time pushes to) and re-prescribes the pitch.
void setBranchesFromState(const FlapModel& model, SimTK::State& s);

/// The settling iteration of `Harmonic` (see the file comment), applied to s in place.
void settleOnPeriodicFlap(const FlapModel& model, SimTK::State& s, int cycles);

/// Runs the simulation from `initial`. Throws SimulationError if the integrator fails.
SimulationResult simulate(const FlapModel& model, const SimTK::State& initial,
                          const SimulationOptions& options);

}  // namespace flapbody
