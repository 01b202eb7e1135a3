#ifndef RLFJ_RUNTIME_SIMULATOR_H_
#define RLFJ_RUNTIME_SIMULATOR_H_

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/controller.h"
#include "runtime/plant.h"
#include "runtime/trajectory.h"

namespace rlfj {

enum class SimulationMode {
  // Plant and controller states integrated together by CVODE; the controller
  // sees the exact q, q_m at every instant.
  kContinuous,
  // The controller runs at the sample rate on quantised, noisy samples; u is
  // held between samples.
  kSampledData,
};

// How the controller state x_c is advanced over one sample period T in
// sampled-data mode (u_k and x_c,k+1 are computed from the sample y_k).
enum class ControllerDiscretisation {
  // x_c,k+1 = x_c,k + T f(t_k, y_k, x_c,k): what a C controller at 2.5 kHz
  // does, and consistent with the held torque: a filter driven by u (such as
  // the PSFB's v0 filter, eq. 43) integrates exactly the u_k that is applied.
  kForwardEuler,
  // x_c over [t_k, t_k + T] integrated by CVODE (with the plant, to the same
  // tolerances) for ẋ_c = f(t, y_k, x_c): the measurements are held as they
  // are in the computer, t (hence q_d and its derivatives) runs on. This is
  // the step-invariant ("ZOH-equivalent") discretisation with respect to the
  // measured inputs and removes the discretisation error of the controller
  // itself. Caveat: inside the period the controller's own filters see its
  // continuous output h(t, y_k, x_c(t)), not the held u_k (the Controller
  // interface has no input for the applied torque), and they never see
  // saturation.
  kExact,
};

// The integrator of one sample period of sampled-data mode: the plant with u
// held (and, for kExact, the controller state with the samples held), to the
// run's rtol/atol; the CVODE methods are restarted (CVodeReInit) at every
// sample.
enum class InterSampleMethod {
  // CV_ADAMS with SUNNonlinSol_FixedPoint: no Jacobian, no linear solve. The
  // default, because every CVodeReInit restarts CVODE at order 1 with a step
  // fitted to the tolerance, so a period costs what climbing back up the
  // orders costs; between samples the field is not stiff at the scale of the
  // period (imi2: spring modes near 10 rad/s against T = 0.4 ms), Adams climbs
  // in fewer steps than BDF (6.6 instead of 12.6 per period on imi2 at rtol
  // 1e-10) and a fixed-point iteration costs right-hand sides only, where
  // Newton needs a complex-step Jacobian and an LU every period (2.4-2.9x
  // less time on imi2). The result is also closer to a tight-tolerance
  // reference (README "Simulation": 1.6e-7 against BDF's 4.9e-7 over 2 s).
  kAdamsFixedPoint,
  // CV_BDF, Newton, dense complex-step Jacobian, as in continuous mode: for an
  // inter-sample field that is stiff at the scale of the period (time
  // constants far below 1/f_s, such as a fast controller filter integrated
  // under kExact), where the fixed-point iteration stops converging and Adams
  // needs steps below the fastest time constant. (imi2, rigid_pd with a 10 us
  // filter, exact step: BDF 37 steps per period, Adams 66 with 9.5
  // convergence failures, and 1.3x the time.)
  kBdfNewton,
  // ARKODE ERKStep (explicit Runge-Kutta, Dormand-Prince 5(4) pair) with its
  // step size and error history carried across samples: at each sample the
  // method is reset to the new u with the step it had (ExplicitRungeKutta),
  // so no period pays a restart; where the field is not stiff at the
  // period's scale the error control allows steps longer than T and each
  // period is one step ending on the next sample. Needs no Jacobian. A field
  // stiff within a period makes the step stability-limited (many short
  // steps): use kBdfNewton there.
  kExplicitRungeKutta,
  // kExplicitRungeKutta where the inter-sample field is not stiff at the
  // period's scale, kBdfNewton where it is: at t0, with the first sample's u
  // (and y) held, the spectral radius ρ of the field's Jacobian (complex
  // step, eigenvalues by Eigen) against the sample period T: ρ T <= 1 picks
  // the explicit method (well inside the Dormand-Prince pair's stability
  // region, |z| up to about 3, so one step per period is accuracy-limited,
  // not stability-limited). SimulationResult says which was used and ρ T.
  kAuto,
};

// Measurement model of sampled-data mode: q̃ = Δ round(q/Δ) + n, Δ = 2π/counts,
// n ~ N(0, σ²) per sample and joint. Quantisation first (the encoder counts),
// noise after (electrical noise on the digital value is not physical for an
// encoder; the noise models everything else). Δ round(·) places the encoder
// zero in the middle of a count so the error is in [−Δ/2, Δ/2].
struct MeasurementModel {
  double link_counts_per_rev = 20000;  // BEI 5000-line encoder ×4; 0 = exact
  double motor_counts_per_rev = 0;     // resolver; the paper does not give it; 0 = exact
  double link_noise_std = 0;           // rad
  double motor_noise_std = 0;          // rad
  std::uint64_t noise_seed = 1;        // std::mt19937_64 seed; runs are deterministic
};

// The divergence guard (scenario key stop_when): a run stops, as failed,
// with the reason and every row up to then logged, as soon as one of these is
// exceeded. Continuous mode checks |u| and |e| at every CVODE step (as root
// functions, so the stop is at the crossing, not at the next log row);
// sampled-data mode at every sample; the wall time is checked at every
// 64th vector-field evaluation. The defaults are far above what a run that tracks
// needs (README: the shipped runs peak below 1e6 N m) and stop a blow-up
// before CVODE spends minutes in it.
struct StopWhen {
  double max_abs_u = 1e6;          // any joint's torque (N m; N for a prismatic joint), u_cmd in sampled mode
  double max_abs_error = 10;       // any joint's tracking error q_d − q (rad or m)
  double max_wall_seconds = 3600;  // wall time of the simulation
};

struct SimulationOptions {
  SimulationMode mode = SimulationMode::kContinuous;
  double t0 = 0;
  double t_final = 10;
  // Log rows every output_interval (continuous: CVODE's interpolant at those
  // times; sampled: every round(output_interval · f_s)-th sample, at least
  // every sample), and at t_final. The CVODE step is never capped by it.
  double output_interval = 0.01;
  // Continuous mode: end a CVODE step on every output time (CVodeSetStopTime)
  // so that each logged row, u and the controller outputs included, is
  // evaluated at a step's corrected state instead of CVODE's interpolant.
  // The interpolant is as accurate as the tolerance asks in every state, but
  // between the steps of a stiff loop it leaves the slow manifold by about
  // that much, and a torque that amplifies those fast components (the PSFB's
  // u under high gains) inherits percent-level errors where the states are
  // fine (docs/accuracy.md). Costs extra steps when CVODE's steps are longer
  // than the output interval.
  bool output_at_steps = false;
  double rtol = 1e-10;
  // One value for every state, or one per closed-loop state (plant states
  // first: q, q̇, q_m, q̇_m, then the controller's in its order).
  std::vector<double> atol = {1e-10};
  // CVODE's limit on internal steps per output interval (continuous) or per
  // sample period (sampled).
  long max_steps = 200000;
  // CVODE BDF's stability-limit detection (CVodeSetStabLimDet; continuous
  // mode and inter_sample_method bdf): BDF of order 3-5 is not stable near
  // the imaginary axis, and on a loop whose fast modes are lightly damped
  // the error control alone keeps the order high and the steps tiny; the
  // detection lowers the order instead. Off by default: it changes results
  // at the level of the integration error, and where it helps depends on the
  // run (docs/simulation.md, "Stiff continuous runs").
  bool stability_limit_detection = false;

  // Sampled-data mode only.
  double sample_rate = 2500;  // Hz
  ControllerDiscretisation discretisation = ControllerDiscretisation::kForwardEuler;
  InterSampleMethod inter_sample_method = InterSampleMethod::kAdamsFixedPoint;
  MeasurementModel measurement;
  std::vector<double> torque_limit;  // |u_i| <= torque_limit[i]; empty: none

  StopWhen stop_when;
};

// The plant's initial state; empty vectors mean "as on the desired motion":
// q = q_d(t0), q̇ = q̇_d(t0), q_m = q_md(t0), q̇_m = q̇_md(t0) (see
// FlexibleJointFeedforward), so that a perfect controller has nothing to
// correct.
//
// held_equilibrium instead starts the plant at rest at q_d(t0), deflected
// by the static load, q_m = q + K_m⁻¹ G(q), and the controller from
// SettleControllerState at its first measurement (the vectors must then be
// empty).
struct InitialState {
  std::vector<double> q, qdot, q_m, q_mdot;
  bool held_equilibrium = false;
};

// Moves the controller state x to where ẋ = 0 and, given u_held (the torque
// K_m (q_m − q) that keeps the actuators at rest), u = u_held, with the
// measurements q, q_m and the desired jet held (t0): Gauss–Newton steps with
// the complex-step Jacobian, minimum-norm least squares (directions the
// residual does not depend on, e.g. the estimates when Γ = 0, stay where
// they are), stopped when a step no longer reduces the largest residual.
// Returns that residual (HUGE_VAL when the controller fails at x). The
// paper's initial state (InitialState) has the filters at 0, far from their
// steady state under a static load.
double SettleControllerState(const Controller& controller, double t0, const TrajectoryJet<double>& jet,
                             const double* q, const double* q_m, const double* u_held, double* x);

// CVODE's counters, summed over every CVodeReInit in sampled-data mode
// (CVodeReInit resets them).
struct IntegratorStats {
  long steps = 0;
  long rhs_evals = 0;            // real closed-loop vector field evaluations by CVODE
  long jac_evals = 0;            // Jacobian evaluations (each costs one complex evaluation per state;
                                 // none with InterSampleMethod::kAdamsFixedPoint)
  long complex_rhs_evals = 0;    // complex evaluations spent on Jacobians
  long err_test_fails = 0;
  long nonlin_iters = 0;
  long nonlin_conv_fails = 0;
  long lin_setups = 0;
  long guard_evals = 0;          // evaluations of the divergence guard's root functions (continuous mode)
  long reinits = 0;              // CVodeReInit (or ExplicitRungeKutta::Reset) calls, one per sample period
  double reinit_seconds = 0;     // wall time inside CVodeReInit (not measured for kExplicitRungeKutta)
  double integrate_seconds = 0;  // wall time inside CVode (not measured for kExplicitRungeKutta)
};

struct SimulationResult {
  bool ok = false;
  std::string message;  // why it stopped (empty when ok)
  // The stop_when key that stopped the run ("stop_when.max_abs_u", ...), or empty.
  std::string stopped_by;
  double t_reached = 0;  // last time at which the state is known good
  long samples = 0;      // controller samples (sampled-data mode)
  // Sampled-data mode: the inter-sample method used (kAuto resolved), and for
  // kAuto the stiffness it was chosen by: ρ T (see InterSampleMethod::kAuto).
  InterSampleMethod inter_sample_method = InterSampleMethod::kAdamsFixedPoint;
  double inter_sample_stiffness = 0;
  IntegratorStats stats;
  double wall_seconds = 0;
};

// Receives the log while the simulation runs.
class SimulationObserver {
 public:
  virtual ~SimulationObserver() = default;
  // Column names, once, before the first row.
  virtual void Begin(const std::vector<std::string>& columns) = 0;
  // One row, in the order of Begin's columns.
  virtual void Row(const std::vector<double>& values) = 0;
  // Called after each row with the simulated time.
  virtual void Progress(double /*t*/) {}
};

// Log columns, for n joints and the controller's state and output names:
//   t, q_d1.., q1.., q_m1.., e1.. (q_d − q), u1.. (applied), deflection1.. (q_m − q),
//   qdot1.., q_mdot1.., then in sampled-data mode q_meas1.., q_m_meas1.. (what the
//   controller saw), u_cmd1.. (before saturation), then the controller states,
//   then the controller outputs (Controller::Outputs, from the same
//   measurements and state as the row's u).
std::vector<std::string> LogColumns(int n, SimulationMode mode, const std::vector<std::string>& controller_states,
                                    const std::vector<std::string>& controller_outputs);

// Runs the closed loop of `plant` and `controller` tracking `trajectory` from
// options.t0 to options.t_final.
//
// Continuous mode: CVODE (CV_BDF, Newton iteration, dense LU by LAPACK, lapack_dense_solver.h)
// on the joint state (plant, controller); the Jacobian is formed by complex
// step through the whole closed-loop vector field (exact to rounding).
//
// Sampled-data mode: at each t_k = t0 + k/f_s the controller is evaluated on
// the quantised, noisy sample; u_k (saturated) is held; the plant (and, for
// kExact, the controller state with the sample held) is integrated with
// options.inter_sample_method to t_k+1: CVODE after CVodeReInit at t_k (u
// jumps there), or the explicit Runge-Kutta method reset at t_k.
//
// Stops at the first CVODE failure, controller status error, non-finite
// value or options.stop_when limit (then result.stopped_by names it, and the
// message reads "diverged: |u1| = ... > 1e+06 N m at t = ... s"), with
// result.ok = false and a message naming the time and cause;
// rows up to then have been given to the observer. Throws
// std::invalid_argument for inconsistent inputs (sizes, options).
SimulationResult Simulate(const Plant& plant, const Controller& controller, const Trajectory& trajectory,
                          const InitialState& initial, const SimulationOptions& options,
                          SimulationObserver* observer);

}  // namespace rlfj

#endif  // RLFJ_RUNTIME_SIMULATOR_H_
