#ifndef RLFJ_RUNTIME_EXPLICIT_RUNGE_KUTTA_H_
#define RLFJ_RUNTIME_EXPLICIT_RUNGE_KUTTA_H_

#include <string>
#include <vector>

namespace rlfj {

// An adaptive explicit Runge-Kutta integrator, the Dormand-Prince 5(4) pair
// (Hairer, Nørsett, Wanner, Solving ODEs I, Table II.5.2) with local
// extrapolation and FSAL, for a field that jumps at known times and is
// smooth between them: the sampled-data plant with u held. Reset() continues
// from the state after a jump keeping the step size, so a new period costs
// one right-hand side (the first stage at the new u) and no restart: where
// the step the error control allows is longer than the period, each period
// is one step ending on the next sample.
//
// Error control as in SUNDIALS: the local error estimate's weighted RMS norm
// with weights 1/(rtol |x_i| + atol_i) at the start of the step must be <= 1;
// the next step is 0.9 err^(-1/5) times the last, within [0.2, 5] (after a
// rejection, [0.1, 1]).
class ExplicitRungeKutta {
 public:
  // x_dot = f(t, x): 0 on success, > 0 to have the step retried smaller, < 0 to stop.
  using Rhs = int (*)(double t, const double* x, double* x_dot, void* data);

  // Failure codes of Advance (its return value; 0 on success).
  static constexpr int kTooManySteps = -1, kStepUnderflow = -2, kRhsFailed = -3, kRhsRepeatedlyFailed = -4;

  // atol: one value or one per state. max_steps: step attempts per Advance.
  ExplicitRungeKutta(Rhs f, void* data, double t0, const std::vector<double>& x0, double rtol,
                     const std::vector<double>& atol, long max_steps);

  // The state (the pointer stays valid); after Advance, at the time reached.
  // Write it before Reset.
  double* state() { return x_.data(); }
  // The field jumped at t: continue from (t, state()) with the step size kept.
  void Reset(double t);
  // Integrates to t_stop exactly (no step crosses it). Returns 0, or a
  // failure code with *t the time reached (the state is valid there).
  int Advance(double t_stop, double* t);

  // Totals since construction.
  long steps() const { return steps_; }
  long rhs_evals() const { return rhs_evals_; }
  long err_test_fails() const { return err_test_fails_; }
  // The step size the next step will try.
  double step_size() const { return h_; }

  static std::string FlagName(int code);

 private:
  int Eval(double t, const double* x, double* x_dot);
  double InitialStep(double t_stop);
  double ErrorNorm(const double* x, const double* e) const;

  Rhs f_;
  void* data_;
  int n_;
  double t_;
  double rtol_;
  std::vector<double> atol_;
  long max_steps_;
  double h_ = 0;              // 0: not yet chosen
  bool k1_current_ = false;   // k_[0] = f(t_, x_)
  std::vector<double> x_, x_new_, x_stage_, err_;
  std::vector<double> k_[7];
  long steps_ = 0, rhs_evals_ = 0, err_test_fails_ = 0;
};

}  // namespace rlfj

#endif  // RLFJ_RUNTIME_EXPLICIT_RUNGE_KUTTA_H_
