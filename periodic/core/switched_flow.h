#pragma once
// Fixed-step integration of a switched ODE with located switching events: the flow map whose
// finite differences are the monodromy matrix (docs/theory/AVERAGING.md §9.1:
// finite differences through an adaptive, event-locating integrator are noise unless every
// perturbed run takes the same step sequence).
//
// The system. x-dot = f(t, x, sigma), x of dimension n, sigma a vector of m branch signs
// (+1/-1), one per switch k. Switch k's branch is the sign of its switching function g_k(t, x):
// sigma_k flips whenever g_k crosses 0. For flapping wings g_k is the flap rate phi-dot of wing
// k and sigma_k the stroke direction (the sign in the quasi-steady drag, paper eq. 3, and the
// stroke-reversal pitch flip): the wing's branch changes at each stroke reversal.
//
// The scheme. Classic 4th-order Runge-Kutta (RK4) on the uniform grid t_i = t0 + i h,
// h = (t1 - t0) / steps. Why RK4: the period map of a flapping model costs one model evaluation
// per stage and the Jacobian needs 2n to 4n period maps, so stages are the cost; RK4 is the
// cheapest explicit scheme whose error at T/200 (docs/theory/AVERAGING.md §9.1) is far below the
// finite-difference truncation; it has no embedded error estimate, which is not needed: the
// accuracy is measured by a step study (monodromy.h), where its order 4 shows as a slope 4
// (tests/periodic).
//
// Events. After each (partial) step from (t_a, x_a) to t_b on branches sigma, every switch k
// with sigma_k g_k(t_b, x_b) < 0 has crossed. For each such k the crossing time of the DISCRETE
// scheme is found: s_k in (0, t_b - t_a] with G_k(s) = sigma_k g_k(t_a + s, RK4(x_a, s)) = 0,
// where RK4(x_a, s) is one RK4 step of length s from x_a (the scheme's own continuous
// extension, of order 4 at every s). Root finding: Illinois (modified regula falsi) on the
// bracket [0, b] with G(0) >= 0 > G(b), down to a bracket width of event_time_tolerance * h (near
// machine precision by default); the event is put at the bracket's right end, where G < 0
// already, so the state after the event lies strictly on the new branch's side (no spurious
// re-detection). The earliest crossing among the switches wins; there the step is cut, sigma_k
// flips, and integration continues from the event with the rest of the step, on the new
// branches, until t_b. Several events in one step are handled in order, at most
// max_events_per_step (more means chatter: a sliding motion that the branch model cannot
// represent, and the integrator throws).
// Consequences: (1) every run, perturbed or not, uses the same grid t_i; only the step that
// contains an event is split, at a crossing time that is a smooth function of x0 (to the root
// tolerance), so x(t1) is a smooth function of x0 on each side of the event set and its finite
// differences carry the saltation matrix S = I + (f+ - f-) grad g^T / (grad g . f-) (tested
// against the closed form). (2) The global error stays O(h^4) through events (the step that
// contains the event is integrated by two RK4 steps of lengths s and h - s).
// Missed events: a switching function that changes sign twice within one step (a grazing
// crossing) is not seen; the step must resolve the switching function.
//
// Failures throw SwitchedFlowError naming the time and the switch: a non-finite state or
// switching function, more than max_events_per_step events in one step, a root finder that
// does not bracket.
//
// Worked example (tests/periodic/test_switched_flow.cpp): the relay oscillator
//   x'' = -sigma,  g = x (sigma = sign(x)),  state [x, x'] of dimension 2, from x = 0, x' = 1:
//   x = t - t^2/2 until the event at t = 2, then the mirror image, back at 0 at t = 4.
//   SwitchedOde ode;  ode.dimension = 2;  ode.switches = 1;
//   ode.derivative = [](double, const Eigen::VectorXd& x, const std::vector<int>& s,
//                       Eigen::VectorXd& xd) { xd << x(1), -s[0]; };
//   ode.switching_function = [](int, double, const Eigen::VectorXd& x) { return x(0); };
//   FixedStepOptions o;  o.steps = 37;
//   const std::vector<int> sigma0 = initialBranches(ode, 0.0, x0);   // {+1}: x grows
//   FlowResult r = integrateFixedStep(ode, 0.0, 5.3, x0, sigma0, o);
//   r.x, r.sigma, r.events[i].time (2 and 4, to 1e-11), r.events[i].switch_index,
//   r.evaluations
// For a wing, g_k = phi-dot_k: the Coulomb-friction oscillator of the same test file is the
// stroke reversal in miniature (events where the velocity changes sign).
#include <Eigen/Dense>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace flapbody::periodic {

/// x-dot = f(t, x, sigma) with switching functions g_k(t, x), k = 0..switches-1.
struct SwitchedOde {
  int dimension = 0;  ///< n, the dimension of x
  int switches = 0;   ///< m, the number of switches (entries of sigma)
  /// xdot = f(t, x, sigma) on branches sigma (m entries, each +1 or -1). xdot is pre-sized to
  /// n by the caller; x has dimension n.
  std::function<void(double t, const Eigen::VectorXd& x, const std::vector<int>& sigma,
                     Eigen::VectorXd& xdot)>
      derivative;
  /// g_k(t, x): switch k's branch is sign(g_k); sigma_k flips when g_k crosses 0. Must be
  /// continuous in (t, x) (it does not depend on sigma).
  std::function<double(int k, double t, const Eigen::VectorXd& x)> switching_function;
};

struct FixedStepOptions {
  /// Number of uniform RK4 steps over [t0, t1] (h = (t1 - t0) / steps). For a period map,
  /// steps per period: T/200 (docs/theory/AVERAGING.md §9.1).
  int steps = 200;
  /// Bracket width at which the event root finder stops, relative to h. 1e-13 puts the event
  /// within ~1e-13 h of the discrete crossing: the finite-difference noise it causes is
  /// ~|f+ - f-| 1e-13 h / delta, far below the perturbation's effect for delta >= 1e-7.
  double event_time_tolerance = 1e-13;
  /// Root-finder iterations per event before it gives up (throws).
  int max_root_iterations = 100;
  /// Events allowed inside one step (all switches together); more is reported as chatter.
  int max_events_per_step = 8;
  /// Keep the state at t0, at every sample_every-th grid point and at t1 (FlowResult::samples).
  bool record_samples = false;
  int sample_every = 1;
  /// Also keep the state just after each event in the samples (flagged FlowSample::event).
  bool record_event_samples = false;
};

/// One located switching event.
struct SwitchEvent {
  double time = 0.0;     ///< crossing time of the discrete scheme
  int switch_index = 0;  ///< k
  int new_branch = 0;    ///< sigma_k after the event (+1 or -1)
};

/// A recorded state (FixedStepOptions::record_samples).
struct FlowSample {
  double time = 0.0;
  Eigen::VectorXd x;       ///< dimension n
  std::vector<int> sigma;  ///< branches in force after this time
  bool event = false;      ///< true for a state recorded just after an event
};

struct FlowResult {
  Eigen::VectorXd x;                ///< x(t1), dimension n
  std::vector<int> sigma;           ///< branches at t1 (m entries)
  std::vector<SwitchEvent> events;  ///< in time order
  long evaluations = 0;             ///< calls of SwitchedOde::derivative
  long switching_evaluations = 0;   ///< calls of SwitchedOde::switching_function
  std::vector<FlowSample> samples;  ///< when requested, in time order
};

/// Integration failure, with the time and (when one is involved) the switch index.
class SwitchedFlowError : public std::runtime_error {
 public:
  SwitchedFlowError(const std::string& message, double time, int switch_index)
      : std::runtime_error(message), time_(time), switch_index_(switch_index) {}
  double time() const { return time_; }
  /// -1 when no particular switch is involved (e.g. a non-finite state).
  int switchIndex() const { return switch_index_; }

 private:
  double time_;
  int switch_index_;
};

/// Integrates x-dot = f(t, x, sigma) from (t0, x0) to t1 (t1 > t0) with options.steps uniform
/// RK4 steps and located events (see the file comment). sigma0 (m entries of +1/-1) are the
/// branches in force at t0; they must agree with the signs of g_k(t0, x0) wherever g_k != 0
/// (initialBranches() chooses them, also on a surface). Throws std::invalid_argument on
/// inconsistent input (dimensions, steps < 1, t1 <= t0, sigma0 against g) and SwitchedFlowError
/// on integration failure.
FlowResult integrateFixedStep(const SwitchedOde& ode, double t0, double t1,
                              const Eigen::VectorXd& x0, std::vector<int> sigma0,
                              const FixedStepOptions& options);

struct InitialBranchOptions {
  /// |g_k(t, x)| <= surface_tolerance counts as ON switch k's surface.
  double surface_tolerance = 0.0;
  /// Length of the probe step (one RK4 step on each candidate branch), in the units of t.
  /// Must be small against the time the flow needs to come back to the surface, large against
  /// rounding: ~1e-6 of the period.
  double probe_time = 1e-6;
};

/// Branches sigma0 at a state (t, x) of dimension n. Off its surface (|g_k| > tolerance),
/// sigma_k = sign(g_k). On it (g_k = 0, e.g. a wing at rest at a stroke reversal), sigma_k is the
/// side the flow moves to: the branch s for which the flow ON branch s leaves the surface to
/// the side s, i.e. s g_k(t + tau, x(tau; s)) > 0 after one probe step tau = probe_time. This is
/// the sign of the time derivative g_k-dot = dg_k/dt + grad g_k . f(s) when it is non-zero, and
/// of the first non-zero higher derivative otherwise (a wing starting from rest with zero
/// torque moves the way its acceleration's rate points). When several switches are on their
/// surfaces, every combination of their branches is tried (2^count, count <= 12) and the unique
/// consistent one is returned. Throws SwitchedFlowError when none is consistent (the flow
/// pushes toward the surface from both sides: sliding, not representable by branches) or
/// more than one is (the flow leaves to both sides: the start is ambiguous).
std::vector<int> initialBranches(const SwitchedOde& ode, double t, const Eigen::VectorXd& x,
                                 const InitialBranchOptions& options = {});

/// The flow map x0 -> x(t1) as a VectorMap (dimension n -> n): branches by initialBranches at
/// each x0, integration by integrateFixedStep. A convenience for monodromy.h.
std::function<Eigen::VectorXd(const Eigen::VectorXd&)> flowMap(
    SwitchedOde ode, double t0, double t1, FixedStepOptions options,
    InitialBranchOptions branch_options = {});

}  // namespace flapbody::periodic
