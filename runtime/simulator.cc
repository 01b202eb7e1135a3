#include "runtime/simulator.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <complex>
#include <fmt/core.h>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>

#include "core/complex_step.h"
#include "runtime/explicit_runge_kutta.h"
#include "runtime/feedforward.h"
#include "runtime/held_equilibrium.h"
#include "runtime/lapack_dense_solver.h"

namespace rlfj {
namespace {

using Complex = std::complex<double>;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }


// The closed-loop vector field that CVODE integrates. State X = (x_plant,
// x_c) when the controller state is integrated with the plant, X = x_plant
// otherwise. It is CVODE's user data.
class ClosedLoop {
 public:
  ClosedLoop(const Plant& plant, const Controller& controller, const Trajectory& trajectory,
             bool integrate_controller, bool held)
      : plant_(plant),
        controller_(controller),
        trajectory_(trajectory),
        n_(plant.dof()),
        nc_(controller.num_states()),
        integrate_controller_(integrate_controller),
        held_(held) {}

  int size() const { return 4 * n_ + (integrate_controller_ ? nc_ : 0); }

  // CVODE right-hand side: 0 on success, 1 (recoverable: CVODE retries with a
  // smaller step) on a controller status error or a non-finite value, with
  // the reason kept in error().
  int Rhs(double t, const double* X, double* X_dot) {
    if (stalled_ || !stopped_by.empty()) return -1;
    // The clock costs a third of the plant's right-hand side: read it on the
    // first call and every 64th.
    if (rhs_calls_++ % 64 == 0 && WallTimeExceeded(t)) return -1;
    if (UsesTrajectory()) trajectory_.Evaluate(t, &jet_);
    if (!Field(t, jet_, X, X_dot, &u_, &xc_dot_)) return 1;
    for (int i = 0; i < size(); ++i)
      if (!std::isfinite(X_dot[i])) {
        SetError(t, fmt::format("non-finite derivative of state {}", i));
        return 1;
      }
    return 0;
  }

  // Column j of ∂F/∂X is Im F(X + i h e_j)/h: exact to rounding, because F
  // is evaluated by the holomorphic extensions of the plant, trajectory and
  // controller (no differences are taken).
  int Jacobian(double t, const double* X, SUNMatrix J) {
    return JacobianColumns(t, X, [&](int j) { return SUNDenseMatrix_Column(J, j); }) ? 0 : 1;
  }
  // The same into a column-major N×N array.
  bool Jacobian(double t, const double* X, double* J) {
    const int N = size();
    return JacobianColumns(t, X, [&](int j) { return J + static_cast<ptrdiff_t>(j) * N; });
  }

  const std::string& error() const { return error_; }

  // The divergence guard: limits, and when the run started.
  void SetGuard(const StopWhen& w, Clock::time_point start) {
    guard_ = w;
    start_ = start;
  }
  // Whether stop_when.max_wall_seconds has passed; the first time, sets
  // stop_message and stopped_by. (Checked in the vector field, every 64th
  // evaluation, because one output interval of a blow-up can take minutes.)
  bool WallTimeExceeded(double t) {
    if (!stopped_by.empty()) return true;
    if (Seconds(Clock::now() - start_) <= guard_.max_wall_seconds) return false;
    stop_message = fmt::format("stopped: wall time > {:g} s at t = {:.9g} s", guard_.max_wall_seconds, t);
    stopped_by = "stop_when.max_wall_seconds";
    return true;
  }
  // CVODE root functions of the guard (continuous mode): g_i = max_abs_u −
  // |u_i|, g_n+i = max_abs_error − |e_i| (e = q_d − q), smooth near their
  // roots. A root where g decreases is a limit being crossed.
  int NumRoots() const { return 2 * n_; }
  void Roots(double t, const double* X, double* g) {
    trajectory_.Evaluate(t, &jet_);
    u_.resize(static_cast<size_t>(n_));
    xc_dot_.resize(static_cast<size_t>(nc_));
    const ControllerStatus s = controller_.Evaluate(t, jet_, X, X + 2 * n_, X + 4 * n_, u_.data(), xc_dot_.data());
    for (int i = 0; i < n_; ++i) {
      // A controller error or a non-finite value is reported elsewhere; it is no crossing.
      g[i] = s.ok && std::isfinite(u_[i]) ? guard_.max_abs_u - std::abs(u_[i]) : 1.0;
      const double e = jet_[0][i] - X[i];
      g[n_ + i] = std::isfinite(e) ? guard_.max_abs_error - std::abs(e) : 1.0;
    }
  }

  // Set when the guard stopped the run (see WallTimeExceeded).
  std::string stop_message, stopped_by;

  // CVODE warned that t + h = t: the step has underflowed. If the controller
  // reported a status error since the last output, CVODE is creeping up to
  // the time the controller fails at (every step across it is rejected, and
  // the step shrinks until it no longer moves t): make the next evaluation
  // unrecoverable so that the run stops there instead of taking max_steps
  // null steps. (Status errors are recoverable otherwise, because a Newton
  // iterate may leave the controller's domain although the solution does not.)
  void OnStepUnderflow() {
    if (status_error_) stalled_ = true;
  }
  // Called before each output interval (see OnStepUnderflow).
  void ClearStatusError() { status_error_ = false; }

  // Held inputs of sampled-data mode (set before each period).
  std::vector<double> u_held, q_held, q_m_held;
  long complex_evals = 0;

 private:
  // With u and the controller state both held (sampled data, forward Euler
  // step) the field is the plant's alone and never reads q_d: evaluating the
  // trajectory's jet (for the chirp: exp, sin, cos and powers up to the fourth
  // derivative) would cost more than the plant itself.
  bool UsesTrajectory() const { return !held_ || integrate_controller_; }

  template <typename ColumnFn>
  bool JacobianColumns(double t, const double* X, ColumnFn column) {
    if (UsesTrajectory()) {
      trajectory_.Evaluate(t, &jet_);
      for (int k = 0; k < 5; ++k) jet_c_[k].assign(jet_[k].begin(), jet_[k].end());
    }
    const int N = size();
    Xc_.assign(X, X + N);
    Xc_dot_.resize(static_cast<size_t>(N));
    for (int j = 0; j < N; ++j) {
      Xc_[j] = Complex(X[j], kComplexStep);
      const bool ok = Field(t, jet_c_, Xc_.data(), Xc_dot_.data(), &uc_, &xc_dot_c_);
      ++complex_evals;
      Xc_[j] = X[j];
      if (!ok) return false;
      double* col = column(j);
      for (int i = 0; i < N; ++i) col[i] = Xc_dot_[i].imag() / kComplexStep;
    }
    return true;
  }

  void SetError(double t, const std::string& why) { error_ = fmt::format("t = {:.9g} s: {}", t, why); }

  bool StatusOk(double t, const ControllerStatus& s) {
    if (!s.ok) {
      SetError(t, "controller '" + controller_.name() + "': " + s.message);
      status_error_ = true;
    }
    return s.ok;
  }

  template <typename S>
  bool Field(double t, const TrajectoryJet<S>& jet, const S* X, S* X_dot, std::vector<S>* u, std::vector<S>* xc_dot) {
    u->resize(static_cast<size_t>(n_));
    xc_dot->resize(static_cast<size_t>(nc_));
    const S* x_c = X + 4 * n_;
    if (!held_) {
      if (!StatusOk(t, controller_.Evaluate(t, jet, X, X + 2 * n_, x_c, u->data(), xc_dot->data()))) return false;
    } else {
      u->assign(u_held.begin(), u_held.end());
      if (integrate_controller_) {
        std::vector<S> q(q_held.begin(), q_held.end()), q_m(q_m_held.begin(), q_m_held.end()), u_int(u->size());
        if (!StatusOk(t, controller_.Evaluate(t, jet, q.data(), q_m.data(), x_c, u_int.data(), xc_dot->data())))
          return false;
      }
    }
    plant_.Derivative(X, u->data(), X_dot);
    if (integrate_controller_)
      for (int i = 0; i < nc_; ++i) X_dot[4 * n_ + i] = (*xc_dot)[i];
    return true;
  }

  const Plant& plant_;
  const Controller& controller_;
  const Trajectory& trajectory_;
  const int n_, nc_;
  const bool integrate_controller_, held_;
  std::string error_;
  bool status_error_ = false, stalled_ = false;
  long rhs_calls_ = 0;
  StopWhen guard_;
  Clock::time_point start_ = Clock::now();
  // Scratch, reused across calls.
  TrajectoryJet<double> jet_;
  TrajectoryJet<Complex> jet_c_;
  std::vector<double> u_, xc_dot_;
  std::vector<Complex> Xc_, Xc_dot_, uc_, xc_dot_c_;
};

int RhsFn(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
  return static_cast<ClosedLoop*>(data)->Rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
}

int JacFn(sunrealtype t, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector, N_Vector) {
  return static_cast<ClosedLoop*>(data)->Jacobian(t, N_VGetArrayPointer(y), J);
}

int RootFn(sunrealtype t, N_Vector y, sunrealtype* g, void* data) {
  static_cast<ClosedLoop*>(data)->Roots(t, N_VGetArrayPointer(y), g);
  return 0;
}

// What CVODE's error handler writes to: the last error message, and the loop
// to tell about step-size underflow.
struct ErrorSink {
  std::string message;
  ClosedLoop* loop;
};

void ErrHandler(int code, const char* module, const char* function, char* msg, void* data) {
  auto* sink = static_cast<ErrorSink*>(data);
  if (code == CV_WARNING) {
    // During integration CVODE warns about "t + h = t" (the step underflowed).
    sink->loop->OnStepUnderflow();
    return;
  }
  sink->message = fmt::format("{} {}: {}", module, function, msg);
}

// CVODE's name for a return flag; CVodeGetReturnFlagName returns a string
// the caller must free.
std::string FlagName(int flag) {
  char* name = CVodeGetReturnFlagName(flag);
  std::string s = name ? name : "unknown flag";
  free(name);
  return s;
}

// One CVODE integrator over a ClosedLoop, released on destruction: BDF,
// Newton, dense direct solver and complex-step Jacobian, or Adams with a
// fixed-point iteration (InterSampleMethod).
class Integrator {
 public:
  Integrator(ClosedLoop* loop, double t0, const std::vector<double>& X0, const SimulationOptions& o,
             InterSampleMethod method)
      : N_(loop->size()), loop_(loop), errors_{"", loop} {
    const bool newton = method == InterSampleMethod::kBdfNewton;
    try {
      Check(SUNContext_Create(nullptr, &ctx_), "SUNContext_Create");
      y_ = N_VNew_Serial(N_, ctx_);
      for (int i = 0; i < N_; ++i) NV_Ith_S(y_, i) = X0[i];
      mem_ = CVodeCreate(newton ? CV_BDF : CV_ADAMS, ctx_);
      if (!mem_) throw std::runtime_error("CVodeCreate failed");
      Check(CVodeSetErrHandlerFn(mem_, ErrHandler, &errors_), "CVodeSetErrHandlerFn");
      Check(CVodeInit(mem_, RhsFn, t0, y_), "CVodeInit");
      Check(CVodeSetUserData(mem_, loop), "CVodeSetUserData");
      if (o.atol.size() == 1) {
        Check(CVodeSStolerances(mem_, o.rtol, o.atol[0]), "CVodeSStolerances");
      } else {
        atol_ = N_VNew_Serial(N_, ctx_);
        for (int i = 0; i < N_; ++i) NV_Ith_S(atol_, i) = o.atol[i];
        Check(CVodeSVtolerances(mem_, o.rtol, atol_), "CVodeSVtolerances");
      }
      if (newton) {
        A_ = SUNDenseMatrix(N_, N_, ctx_);
        // LAPACK's LU rather than SUNLinSol_Dense: the same factorisation (partial
        // pivoting), a third less CPU per step on the stiff 48-state loops.
        LS_ = LapackDenseSolver(y_, ctx_);
        if (!LS_) throw std::runtime_error("LapackDenseSolver failed");
        Check(CVodeSetLinearSolver(mem_, LS_, A_), "CVodeSetLinearSolver");
        Check(CVodeSetJacFn(mem_, JacFn), "CVodeSetJacFn");
        if (o.stability_limit_detection) Check(CVodeSetStabLimDet(mem_, SUNTRUE), "CVodeSetStabLimDet");
      } else {
        // m = 0: plain fixed-point iteration; Anderson acceleration would add
        // vector work to every iteration, and these converge in one or two.
        NLS_ = SUNNonlinSol_FixedPoint(y_, 0, ctx_);
        if (!NLS_) throw std::runtime_error("SUNNonlinSol_FixedPoint failed");
        Check(CVodeSetNonlinearSolver(mem_, NLS_), "CVodeSetNonlinearSolver");
      }
      Check(CVodeSetMaxNumSteps(mem_, o.max_steps), "CVodeSetMaxNumSteps");
    } catch (...) {
      Release();
      throw;
    }
  }
  ~Integrator() { Release(); }
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  double* state() { return N_VGetArrayPointer(y_); }
  const std::string& cvode_message() const { return errors_.message; }

  // Advances to tout (CV_NORMAL: CVODE steps past tout where allowed and
  // interpolates). Returns CVODE's flag; t receives the time reached.
  int Advance(double tout, double* t, IntegratorStats* stats) {
    loop_->ClearStatusError();
    const auto start = Clock::now();
    const int flag = CVode(mem_, tout, y_, t, CV_NORMAL);
    stats->integrate_seconds += Seconds(Clock::now() - start);
    return flag;
  }

  // Restarts at (t, y) with the current contents of state(); CVODE's
  // counters restart from zero, so the caller adds them up first.
  void ReInit(double t, IntegratorStats* stats) {
    const auto start = Clock::now();
    Check(CVodeReInit(mem_, t, y_), "CVodeReInit");
    stats->reinit_seconds += Seconds(Clock::now() - start);
    ++stats->reinits;
  }

  void SetStopTime(double t) { Check(CVodeSetStopTime(mem_, t), "CVodeSetStopTime"); }

  // The divergence guard's root functions (ClosedLoop::Roots); Advance then
  // returns CV_ROOT_RETURN at a crossing, with state() there.
  void EnableGuardRoots() {
    Check(CVodeRootInit(mem_, loop_->NumRoots(), RootFn), "CVodeRootInit");
    std::vector<int> falling(static_cast<size_t>(loop_->NumRoots()), -1);
    Check(CVodeSetRootDirection(mem_, falling.data()), "CVodeSetRootDirection");
    guard_roots_ = true;
  }
  // The index of the root function found by the last CV_ROOT_RETURN.
  int RootFound() const {
    std::vector<int> found(static_cast<size_t>(loop_->NumRoots()));
    CVodeGetRootInfo(mem_, found.data());
    for (size_t i = 0; i < found.size(); ++i)
      if (found[i] != 0) return static_cast<int>(i);
    return 0;
  }

  // Adds CVODE's counters since the last (re)initialisation to stats.
  void AddCounters(IntegratorStats* s) const {
    long v = 0;
    CVodeGetNumSteps(mem_, &v), s->steps += v;
    CVodeGetNumRhsEvals(mem_, &v), s->rhs_evals += v;
    // The Jacobian counter belongs to the linear solver interface; without one
    // CVODE reports an error (and leaves v) instead of zero.
    if (LS_) CVodeGetNumJacEvals(mem_, &v), s->jac_evals += v;
    CVodeGetNumErrTestFails(mem_, &v), s->err_test_fails += v;
    CVodeGetNumNonlinSolvIters(mem_, &v), s->nonlin_iters += v;
    CVodeGetNumNonlinSolvConvFails(mem_, &v), s->nonlin_conv_fails += v;
    CVodeGetNumLinSolvSetups(mem_, &v), s->lin_setups += v;
    if (guard_roots_) CVodeGetNumGEvals(mem_, &v), s->guard_evals += v;
  }

 private:
  void Release() {
    if (mem_) CVodeFree(&mem_);
    if (NLS_) SUNNonlinSolFree(NLS_);
    if (LS_) SUNLinSolFree(LS_);
    if (A_) SUNMatDestroy(A_);
    if (atol_) N_VDestroy(atol_);
    if (y_) N_VDestroy(y_);
    if (ctx_) SUNContext_Free(&ctx_);
  }
  static void Check(int flag, const char* what) {
    if (flag < 0) throw std::runtime_error(fmt::format("{} failed: {}", what, FlagName(flag)));
  }

  int N_;
  ClosedLoop* loop_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr, atol_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver LS_ = nullptr;
  SUNNonlinearSolver NLS_ = nullptr;
  void* mem_ = nullptr;
  ErrorSink errors_;
  bool guard_roots_ = false;
};

std::string CvodeFailure(int flag, double t, const Integrator& integ, const ClosedLoop& loop) {
  std::string s = fmt::format("CVODE failed at t = {:.9g} s: {}", t, FlagName(flag));
  if (!integ.cvode_message().empty()) s += " (" + integ.cvode_message() + ")";
  if (!loop.error().empty()) s += "; last vector-field error: " + loop.error();
  return s;
}

// Encoder/resolver model of MeasurementModel.
class Sensor {
 public:
  explicit Sensor(const MeasurementModel& m) : m_(m), rng_(m.noise_seed) {}
  void Measure(int n, const double* q, const double* q_m, double* q_meas, double* q_m_meas) {
    for (int i = 0; i < n; ++i) {
      q_meas[i] = Sample(q[i], m_.link_counts_per_rev, m_.link_noise_std);
      q_m_meas[i] = Sample(q_m[i], m_.motor_counts_per_rev, m_.motor_noise_std);
    }
  }

 private:
  double Sample(double x, double counts, double sigma) {
    if (counts > 0) {
      const double quantum = 2.0 * std::numbers::pi / counts;
      x = quantum * std::round(x / quantum);
    }
    if (sigma > 0) x += sigma * normal_(rng_);
    return x;
  }
  MeasurementModel m_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
};

// The integrator of one sample period: CVODE restarted by CVodeReInit at
// every sample, or the explicit Runge-Kutta method reset with its step size
// kept (InterSampleMethod::kExplicitRungeKutta).
class InterSampleIntegrator {
 public:
  InterSampleIntegrator(ClosedLoop* loop, double t0, const std::vector<double>& X0, const SimulationOptions& o,
                        InterSampleMethod method)
      : loop_(loop) {
    if (method == InterSampleMethod::kExplicitRungeKutta)
      erk_.emplace(ErkRhs, loop, t0, X0, o.rtol, o.atol, o.max_steps);
    else
      cvode_.emplace(loop, t0, X0, o, method);
  }

  double* state() { return erk_ ? erk_->state() : cvode_->state(); }

  // u (and the held samples) jumped at t, the start of a period after the first.
  void Restart(double t, IntegratorStats* stats) {
    if (!erk_) return cvode_->ReInit(t, stats);
    erk_->Reset(t);
    ++stats->reinits;
  }

  // Integrates to t_next exactly; a negative return is a failure (Failure()).
  // (The ERK path is not timed: a period costs about as much as reading the
  // clock twice; reinit_seconds and integrate_seconds stay 0.)
  int Advance(double t_next, double* t, IntegratorStats* stats) {
    if (erk_) return erk_->Advance(t_next, t);
    cvode_->SetStopTime(t_next);
    const int flag = cvode_->Advance(t_next, t, stats);
    cvode_->AddCounters(stats);  // CVodeReInit restarts them
    return flag;
  }

  // The ERK counters are totals since construction: added once, at the end.
  void AddTotals(IntegratorStats* stats) const {
    if (!erk_) return;
    stats->steps += erk_->steps();
    stats->rhs_evals += erk_->rhs_evals();
    stats->err_test_fails += erk_->err_test_fails();
  }

  std::string Failure(int flag, double t) const {
    if (cvode_) return CvodeFailure(flag, t, *cvode_, *loop_);
    std::string s = fmt::format("explicit Runge-Kutta failed at t = {:.9g} s: {}", t, ExplicitRungeKutta::FlagName(flag));
    if (!loop_->error().empty()) s += "; last vector-field error: " + loop_->error();
    return s;
  }

 private:
  static int ErkRhs(double t, const double* x, double* x_dot, void* data) {
    return static_cast<ClosedLoop*>(data)->Rhs(t, x, x_dot);
  }
  ClosedLoop* loop_;
  std::optional<Integrator> cvode_;
  std::optional<ExplicitRungeKutta> erk_;
};

bool AllFinite(const double* v, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

// The spectral radius of the inter-sample field's Jacobian at (t, X) with
// the loop's held inputs; +inf if it cannot be had (a controller error or a
// non-finite entry: then the stiff method is the safe choice).
double SpectralRadius(ClosedLoop* loop, double t, const std::vector<double>& X) {
  const int N = loop->size();
  Eigen::MatrixXd J(N, N);
  if (!loop->Jacobian(t, X.data(), J.data()) || !J.allFinite()) return HUGE_VAL;
  const Eigen::EigenSolver<Eigen::MatrixXd> es(J, /*computeEigenvectors=*/false);
  if (es.info() != Eigen::Success) return HUGE_VAL;
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

// InterSampleMethod::kAuto's threshold on ρ T.
constexpr double kAutoMaxStiffness = 1.0;

// The stop_when limits at one row (u: applied or, sampled, commanded torque;
// e = q_d − q): on the first one exceeded, sets *message and *key.
bool Diverged(const StopWhen& w, int n, double t, const double* u, const char* u_name, const double* e,
              std::string* message, std::string* key) {
  for (int i = 0; i < n; ++i)
    if (std::abs(u[i]) > w.max_abs_u) {
      *message = fmt::format("diverged: |{}{}| = {:.4g} > {:g} N m at t = {:.9g} s", u_name, i + 1, std::abs(u[i]),
                             w.max_abs_u, t);
      *key = "stop_when.max_abs_u";
      return true;
    }
  for (int i = 0; i < n; ++i)
    if (std::abs(e[i]) > w.max_abs_error) {
      *message = fmt::format("diverged: |e{}| = {:.4g} > {:g} rad at t = {:.9g} s", i + 1, std::abs(e[i]),
                             w.max_abs_error, t);
      *key = "stop_when.max_abs_error";
      return true;
    }
  return false;
}

void Validate(const Plant& plant, const Controller& controller, const Trajectory& trajectory,
              const SimulationOptions& o, int N) {
  const int n = plant.dof();
  if (controller.dof() != n || trajectory.dof() != n)
    throw std::invalid_argument(fmt::format("simulate: plant has {} joints, controller {}, trajectory {}", n,
                                            controller.dof(), trajectory.dof()));
  if (!(o.t_final > o.t0)) throw std::invalid_argument("simulate: t_final must be after t0");
  if (!(o.output_interval > 0)) throw std::invalid_argument("simulate: output_interval must be positive");
  if (!(o.rtol > 0)) throw std::invalid_argument("simulate: rtol must be positive");
  if (o.atol.size() != 1 && static_cast<int>(o.atol.size()) != N)
    throw std::invalid_argument(fmt::format("simulate: atol needs 1 or {} entries, got {}", N, o.atol.size()));
  for (double a : o.atol)
    if (!(a > 0)) throw std::invalid_argument("simulate: atol must be positive");
  if (o.max_steps < 1) throw std::invalid_argument("simulate: max_steps must be positive");
  const StopWhen& w = o.stop_when;
  for (double v : {w.max_abs_u, w.max_abs_error, w.max_wall_seconds})
    if (!(v > 0) || !std::isfinite(v)) throw std::invalid_argument("simulate: stop_when limits must be positive and finite");
  if (o.mode == SimulationMode::kSampledData) {
    if (!(o.sample_rate > 0)) throw std::invalid_argument("simulate: sample_rate must be positive");
    if (!o.torque_limit.empty() && static_cast<int>(o.torque_limit.size()) != n)
      throw std::invalid_argument("simulate: torque_limit needs one entry per joint");
    for (double l : o.torque_limit)
      if (!(l > 0)) throw std::invalid_argument("simulate: torque_limit must be positive");
    const MeasurementModel& m = o.measurement;
    if (m.link_counts_per_rev < 0 || m.motor_counts_per_rev < 0 || m.link_noise_std < 0 || m.motor_noise_std < 0)
      throw std::invalid_argument("simulate: encoder counts and noise levels must be non-negative");
  }
}

// Plant state at t0, defaults from the desired motion.
std::vector<double> InitialPlantState(const Plant& plant, const TrajectoryJet<double>& jet0, const InitialState& init) {
  const size_t n = static_cast<size_t>(plant.dof());
  if (init.held_equilibrium) {
    if (!init.q.empty() || !init.qdot.empty() || !init.q_m.empty() || !init.q_mdot.empty())
      throw std::invalid_argument("simulate: a held-equilibrium start takes no initial q, qdot, q_m or q_mdot");
    if (jet0[0].size() != n) throw std::invalid_argument(fmt::format("simulate: initial q needs {} entries", n));
    const PlantParameters& p = plant.parameters();
    const std::vector<double> q_m = HeldMotorPosition(plant.robot(), p.theta, p.K_m, jet0[0].data());
    std::vector<double> x(4 * n, 0.0);
    std::copy(jet0[0].begin(), jet0[0].end(), x.begin());
    std::copy(q_m.begin(), q_m.end(), x.begin() + 2 * n);
    return x;
  }
  MotorFeedforward<double> ff;
  FlexibleJointFeedforward(plant.robot(), plant.parameters()).Evaluate(jet0, &ff);
  const std::vector<double>* defaults[4] = {&jet0[0], &jet0[1], &ff.q_md, &ff.qdot_md};
  const std::vector<double>* given[4] = {&init.q, &init.qdot, &init.q_m, &init.q_mdot};
  static const char* kNames[4] = {"q", "qdot", "q_m", "q_mdot"};
  std::vector<double> x;
  for (int b = 0; b < 4; ++b) {
    const std::vector<double>& v = given[b]->empty() ? *defaults[b] : *given[b];
    if (v.size() != n)
      throw std::invalid_argument(fmt::format("simulate: initial {} needs {} entries", kNames[b], n));
    x.insert(x.end(), v.begin(), v.end());
  }
  return x;
}

// The torque that keeps the actuators of a plant at rest in x: K_m (q_m − q).
std::vector<double> HeldTorque(const Plant& plant, const double* x) {
  const int n = plant.dof();
  std::vector<double> u(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) u[i] = plant.parameters().K_m[i] * (x[2 * n + i] - x[i]);
  return u;
}

// Assembles log rows.
class RowBuilder {
 public:
  RowBuilder(int n, bool sampled) : n_(n), sampled_(sampled) {}
  const std::vector<double>& Build(double t, const TrajectoryJet<double>& jet, const double* x_plant,
                                   const double* u, const double* q_meas, const double* q_m_meas, const double* u_cmd,
                                   const std::vector<double>& x_c, const std::vector<double>& outputs) {
    row_.clear();
    row_.push_back(t);
    const double *q = x_plant, *qdot = x_plant + n_, *q_m = x_plant + 2 * n_, *q_mdot = x_plant + 3 * n_;
    auto put = [&](auto f) {
      for (int i = 0; i < n_; ++i) row_.push_back(f(i));
    };
    put([&](int i) { return jet[0][i]; });
    put([&](int i) { return q[i]; });
    put([&](int i) { return q_m[i]; });
    put([&](int i) { return jet[0][i] - q[i]; });
    put([&](int i) { return u[i]; });
    put([&](int i) { return q_m[i] - q[i]; });
    put([&](int i) { return qdot[i]; });
    put([&](int i) { return q_mdot[i]; });
    if (sampled_) {
      put([&](int i) { return q_meas[i]; });
      put([&](int i) { return q_m_meas[i]; });
      put([&](int i) { return u_cmd[i]; });
    }
    row_.insert(row_.end(), x_c.begin(), x_c.end());
    row_.insert(row_.end(), outputs.begin(), outputs.end());
    return row_;
  }

 private:
  int n_;
  bool sampled_;
  std::vector<double> row_;
};

struct RunContext {
  const Plant& plant;
  const Controller& controller;
  const Trajectory& trajectory;
  const SimulationOptions& o;
  SimulationObserver* observer;
  std::vector<double> x_plant0;
  Clock::time_point start;
  bool held_equilibrium;
};

SimulationResult RunContinuous(const RunContext& c) {
  const int n = c.plant.dof(), nc = c.controller.num_states();
  SimulationResult r;
  ClosedLoop loop(c.plant, c.controller, c.trajectory, /*integrate_controller=*/true, /*held=*/false);
  loop.SetGuard(c.o.stop_when, c.start);
  std::vector<double> X0 = c.x_plant0;
  std::vector<double> x_c(static_cast<size_t>(nc));
  TrajectoryJet<double> jet = c.trajectory.At(c.o.t0);
  c.controller.InitialState(c.o.t0, jet, X0.data(), X0.data() + 2 * n, x_c.data());
  if (c.held_equilibrium) {
    const std::vector<double> u_held = HeldTorque(c.plant, X0.data());
    SettleControllerState(c.controller, c.o.t0, jet, X0.data(), X0.data() + 2 * n, u_held.data(), x_c.data());
  }
  X0.insert(X0.end(), x_c.begin(), x_c.end());

  Integrator integ(&loop, c.o.t0, X0, c.o, InterSampleMethod::kBdfNewton);
  integ.SetStopTime(c.o.t_final);
  integ.EnableGuardRoots();
  RowBuilder rows(n, false);
  std::vector<double> u(static_cast<size_t>(n)), xc_dot(static_cast<size_t>(nc)), e(static_cast<size_t>(n));
  std::vector<double> ctrl_out(c.controller.output_names().size());

  // Logs the state at t; false (with r.message) if it is not a valid state
  // or, with `guard`, exceeds a stop_when limit.
  auto log = [&](double t, const double* X, bool guard = true) {
    c.trajectory.Evaluate(t, &jet);
    x_c.assign(X + 4 * n, X + 4 * n + nc);
    ControllerStatus s = c.controller.Evaluate(t, jet, X, X + 2 * n, x_c.data(), u.data(), xc_dot.data());
    if (s.ok && c.observer) s = c.controller.Outputs(t, jet, X, X + 2 * n, x_c.data(), ctrl_out.data());
    if (!s.ok) {
      r.message = fmt::format("t = {:.9g} s: controller '{}': {}", t, c.controller.name(), s.message);
      return false;
    }
    if (!AllFinite(X, X0.size()) || !AllFinite(u.data(), u.size()) || !AllFinite(ctrl_out.data(), ctrl_out.size())) {
      r.message = fmt::format("t = {:.9g} s: non-finite state, torque or controller output", t);
      return false;
    }
    if (c.observer) {
      c.observer->Row(rows.Build(t, jet, X, u.data(), nullptr, nullptr, nullptr, x_c, ctrl_out));
      c.observer->Progress(t);
    }
    r.t_reached = t;
    for (int i = 0; i < n; ++i) e[i] = jet[0][i] - X[i];
    return !guard || !Diverged(c.o.stop_when, n, t, u.data(), "u", e.data(), &r.message, &r.stopped_by);
  };

  const long outputs = static_cast<long>(std::ceil((c.o.t_final - c.o.t0) / c.o.output_interval - 1e-9));
  bool ok = log(c.o.t0, integ.state());
  for (long k = 1; ok && k <= outputs; ++k) {
    const double tout = k == outputs ? c.o.t_final : c.o.t0 + static_cast<double>(k) * c.o.output_interval;
    if (c.o.output_at_steps) integ.SetStopTime(tout);
    double t = 0;
    const int flag = integ.Advance(tout, &t, &r.stats);
    if (flag < 0) {
      r.message = loop.stopped_by.empty() ? CvodeFailure(flag, t, integ, loop) : loop.stop_message;
      r.stopped_by = loop.stopped_by;
      ok = false;
      break;
    }
    if (flag == CV_ROOT_RETURN) {
      // A stop_when limit crossed between two output times: log the row there and stop.
      const int root = integ.RootFound();
      if (log(t, integ.state(), /*guard=*/false)) {
        const bool torque = root < n;
        const int i = torque ? root : root - n;
        r.message = torque ? fmt::format("diverged: |u{}| > {:g} N m at t = {:.9g} s", i + 1, c.o.stop_when.max_abs_u, t)
                           : fmt::format("diverged: |e{}| > {:g} rad at t = {:.9g} s", i + 1,
                                         c.o.stop_when.max_abs_error, t);
        r.stopped_by = torque ? "stop_when.max_abs_u" : "stop_when.max_abs_error";
      }
      ok = false;
      break;
    }
    ok = log(t, integ.state());
  }
  integ.AddCounters(&r.stats);
  r.stats.complex_rhs_evals = loop.complex_evals;
  r.ok = ok;
  return r;
}

SimulationResult RunSampled(const RunContext& c) {
  const SimulationOptions& o = c.o;
  const int n = c.plant.dof(), nc = c.controller.num_states();
  const bool exact = o.discretisation == ControllerDiscretisation::kExact;
  SimulationResult r;
  ClosedLoop loop(c.plant, c.controller, c.trajectory, /*integrate_controller=*/exact, /*held=*/true);
  loop.SetGuard(o.stop_when, c.start);
  Sensor sensor(o.measurement);
  const double T = 1.0 / o.sample_rate;
  const long samples = static_cast<long>(std::ceil((o.t_final - o.t0) * o.sample_rate - 1e-9));
  const long decimation = std::max(1L, std::lround(o.output_interval * o.sample_rate));

  std::vector<double> q_meas(static_cast<size_t>(n)), q_m_meas(static_cast<size_t>(n));
  std::vector<double> u_cmd(static_cast<size_t>(n)), u(static_cast<size_t>(n)), e(static_cast<size_t>(n));
  std::vector<double> x_c(static_cast<size_t>(nc)), xc_dot(static_cast<size_t>(nc));
  std::vector<double> ctrl_out(c.controller.output_names().size());
  TrajectoryJet<double> jet = c.trajectory.At(o.t0);
  const double* x0 = c.x_plant0.data();
  sensor.Measure(n, x0, x0 + 2 * n, q_meas.data(), q_m_meas.data());
  c.controller.InitialState(o.t0, jet, q_meas.data(), q_m_meas.data(), x_c.data());
  if (c.held_equilibrium) {
    const std::vector<double> u_held = HeldTorque(c.plant, x0);
    // At the configuration it is held at, not at its quantised sample: with
    // e = 0 exactly every filter has its steady state.
    SettleControllerState(c.controller, o.t0, jet, x0, x0 + 2 * n, u_held.data(), x_c.data());
  }

  std::vector<double> X0 = c.x_plant0;
  if (exact) X0.insert(X0.end(), x_c.begin(), x_c.end());
  r.inter_sample_method = o.inter_sample_method;
  if (o.inter_sample_method == InterSampleMethod::kAuto) {
    // The field of the first period: the first sample's u (saturated) and y held.
    std::vector<double> u0(static_cast<size_t>(n)), xc_dot0(static_cast<size_t>(nc));
    const ControllerStatus s0 =
        c.controller.Evaluate(o.t0, jet, q_meas.data(), q_m_meas.data(), x_c.data(), u0.data(), xc_dot0.data());
    for (int i = 0; i < n && !o.torque_limit.empty(); ++i)
      u0[i] = std::clamp(u0[i], -o.torque_limit[i], o.torque_limit[i]);
    loop.u_held = u0;
    loop.q_held = q_meas;
    loop.q_m_held = q_m_meas;
    r.inter_sample_stiffness = s0.ok ? SpectralRadius(&loop, o.t0, X0) * T : HUGE_VAL;
    r.inter_sample_method = r.inter_sample_stiffness <= kAutoMaxStiffness ? InterSampleMethod::kExplicitRungeKutta
                                                                          : InterSampleMethod::kBdfNewton;
  }
  InterSampleIntegrator integ(&loop, o.t0, X0, o, r.inter_sample_method);
  RowBuilder rows(n, true);
  double* X = integ.state();

  for (long k = 0;; ++k) {
    const double t_k = k == samples ? o.t_final : o.t0 + static_cast<double>(k) * T;
    if (k > 0) sensor.Measure(n, X, X + 2 * n, q_meas.data(), q_m_meas.data());
    if (exact && k > 0) x_c.assign(X + 4 * n, X + 4 * n + nc);
    c.trajectory.Evaluate(t_k, &jet);
    const bool log_row = c.observer && (k % decimation == 0 || k == samples);
    ControllerStatus s =
        c.controller.Evaluate(t_k, jet, q_meas.data(), q_m_meas.data(), x_c.data(), u_cmd.data(), xc_dot.data());
    if (s.ok && log_row)
      s = c.controller.Outputs(t_k, jet, q_meas.data(), q_m_meas.data(), x_c.data(), ctrl_out.data());
    if (!s.ok) {
      r.message = fmt::format("t = {:.9g} s: controller '{}': {}", t_k, c.controller.name(), s.message);
      break;
    }
    if (!AllFinite(X, static_cast<size_t>(4 * n)) || !AllFinite(u_cmd.data(), u_cmd.size()) ||
        !AllFinite(xc_dot.data(), xc_dot.size()) || !AllFinite(x_c.data(), x_c.size()) ||
        !AllFinite(ctrl_out.data(), ctrl_out.size())) {
      r.message = fmt::format("t = {:.9g} s: non-finite state, torque or controller derivative or output", t_k);
      break;
    }
    for (int i = 0; i < n; ++i)
      u[i] = o.torque_limit.empty() ? u_cmd[i] : std::clamp(u_cmd[i], -o.torque_limit[i], o.torque_limit[i]);
    r.t_reached = t_k;
    r.samples = k + 1;
    for (int i = 0; i < n; ++i) e[i] = jet[0][i] - X[i];
    const bool diverged = Diverged(o.stop_when, n, t_k, u_cmd.data(), o.torque_limit.empty() ? "u" : "u_cmd",
                                   e.data(), &r.message, &r.stopped_by);
    if (diverged && c.observer && !log_row)  // the last row of the partial log, outputs included
      c.controller.Outputs(t_k, jet, q_meas.data(), q_m_meas.data(), x_c.data(), ctrl_out.data());
    if (log_row || (diverged && c.observer)) {
      c.observer->Row(rows.Build(t_k, jet, X, u.data(), q_meas.data(), q_m_meas.data(), u_cmd.data(), x_c, ctrl_out));
      c.observer->Progress(t_k);
    }
    if (diverged || loop.WallTimeExceeded(t_k)) {
      if (!diverged) r.message = loop.stop_message, r.stopped_by = loop.stopped_by;
      break;
    }
    if (k == samples) {
      r.ok = true;
      break;
    }

    // Hold u_k (and y_k) over [t_k, t_k+1]; u jumps at t_k, so CVODE restarts.
    const double t_next = k + 1 == samples ? o.t_final : o.t0 + static_cast<double>(k + 1) * T;
    loop.u_held = u;
    loop.q_held = q_meas;
    loop.q_m_held = q_m_meas;
    if (!exact)
      for (int i = 0; i < nc; ++i) x_c[i] += (t_next - t_k) * xc_dot[i];
    if (k > 0) integ.Restart(t_k, &r.stats);
    double t = 0;
    const int flag = integ.Advance(t_next, &t, &r.stats);
    if (flag < 0) {
      r.message = loop.stopped_by.empty() ? integ.Failure(flag, t) : loop.stop_message;
      r.stopped_by = loop.stopped_by;
      break;
    }
  }
  integ.AddTotals(&r.stats);
  r.stats.complex_rhs_evals = loop.complex_evals;
  return r;
}

}  // namespace

double SettleControllerState(const Controller& controller, double t0, const TrajectoryJet<double>& jet,
                             const double* q, const double* q_m, const double* u_held, double* x) {
  const int n = controller.dof(), nc = controller.num_states(), rows = nc + (u_held ? n : 0);
  std::vector<double> u(static_cast<size_t>(n)), f(static_cast<size_t>(nc));
  Eigen::VectorXd r(rows);
  // r = (ẋ, u − u_held); false when the controller fails or is not finite.
  auto residual = [&](const double* at) {
    if (!controller.Evaluate(t0, jet, q, q_m, at, u.data(), f.data()).ok || !AllFinite(f.data(), f.size()) ||
        !AllFinite(u.data(), u.size()))
      return false;
    for (int i = 0; i < nc; ++i) r(i) = f[i];
    for (int i = 0; u_held && i < n; ++i) r(nc + i) = u[i] - u_held[i];
    return true;
  };
  if (!residual(x)) return HUGE_VAL;
  double size = r.lpNorm<Eigen::Infinity>();
  if (rows == 0 || size == 0) return size;
  TrajectoryJet<Complex> jet_c;
  for (int k = 0; k < 5; ++k) jet_c[k].assign(jet[k].begin(), jet[k].end());
  const std::vector<Complex> q_c(q, q + n), q_m_c(q_m, q_m + n);
  std::vector<Complex> x_c(static_cast<size_t>(nc)), u_c(static_cast<size_t>(n)), f_c(static_cast<size_t>(nc));
  std::vector<double> trial(static_cast<size_t>(nc));
  for (int iteration = 0; iteration < 8; ++iteration) {
    const Eigen::VectorXd r0 = r;
    Eigen::MatrixXd J(rows, nc);
    for (int j = 0; j < nc; ++j) {
      for (int i = 0; i < nc; ++i) x_c[i] = x[i];
      x_c[j] += Complex(0, kComplexStep);
      if (!controller.Evaluate(t0, jet_c, q_c.data(), q_m_c.data(), x_c.data(), u_c.data(), f_c.data()).ok)
        return size;
      for (int i = 0; i < nc; ++i) J(i, j) = f_c[i].imag() / kComplexStep;
      for (int i = 0; u_held && i < n; ++i) J(nc + i, j) = u_c[i].imag() / kComplexStep;
    }
    const Eigen::VectorXd step = J.completeOrthogonalDecomposition().solve(-r0);
    for (int i = 0; i < nc; ++i) trial[i] = x[i] + step(i);
    const bool ok = residual(trial.data());
    const double next = ok ? r.lpNorm<Eigen::Infinity>() : HUGE_VAL;
    if (!(next < size)) {  // rounding level reached
      residual(x);
      break;
    }
    std::copy(trial.begin(), trial.end(), x);
    size = next;
    if (size == 0) break;
  }
  return size;
}

std::vector<std::string> LogColumns(int n, SimulationMode mode, const std::vector<std::string>& controller_states,
                                    const std::vector<std::string>& controller_outputs) {
  std::vector<std::string> c = {"t"};
  std::vector<std::string> groups = {"q_d", "q", "q_m", "e", "u", "deflection", "qdot", "q_mdot"};
  if (mode == SimulationMode::kSampledData) groups.insert(groups.end(), {"q_meas", "q_m_meas", "u_cmd"});
  for (const auto& g : groups)
    for (int i = 0; i < n; ++i) c.push_back(g + std::to_string(i + 1));
  c.insert(c.end(), controller_states.begin(), controller_states.end());
  c.insert(c.end(), controller_outputs.begin(), controller_outputs.end());
  return c;
}

SimulationResult Simulate(const Plant& plant, const Controller& controller, const Trajectory& trajectory,
                          const InitialState& initial, const SimulationOptions& options,
                          SimulationObserver* observer) {
  const bool sampled = options.mode == SimulationMode::kSampledData;
  const int N = plant.num_states() +
                ((!sampled || options.discretisation == ControllerDiscretisation::kExact) ? controller.num_states()
                                                                                           : 0);
  Validate(plant, controller, trajectory, options, N);
  const auto start = Clock::now();
  RunContext c{plant, controller, trajectory, options, observer,
               InitialPlantState(plant, trajectory.At(options.t0), initial), start, initial.held_equilibrium};
  if (observer)
    observer->Begin(LogColumns(plant.dof(), options.mode, controller.state_names(), controller.output_names()));
  SimulationResult r = sampled ? RunSampled(c) : RunContinuous(c);
  r.wall_seconds = Seconds(Clock::now() - start);
  return r;
}

}  // namespace rlfj
