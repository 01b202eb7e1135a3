#ifndef RLFJ_RUNTIME_TRAJECTORY_H_
#define RLFJ_RUNTIME_TRAJECTORY_H_

#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "runtime/controller.h"
#include "runtime/time_expression.h"

namespace rlfj {

// A desired link trajectory q_d(t) with its first four time derivatives,
// all exact (closed forms or symbolic differentiation; never finite
// differences). The controller of the paper needs q_d to be four times
// differentiable (Property 3).
//
// Each trajectory is also evaluated at complex t with the same formulas, so
// that jet[k+1] can be checked against the complex-step derivative of jet[k].
class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual int dof() const = 0;
  // One line for logs and reports, e.g. "1 sin(2.5 t (1 - exp(-0.01 t^4)))".
  virtual std::string description() const = 0;
  // Fills jet[k][i] = d^k q_d,i/dt^k at t (k = 0..4); resizes as needed.
  virtual void Evaluate(double t, TrajectoryJet<double>* jet) const = 0;
  virtual void Evaluate(std::complex<double> t, TrajectoryJet<std::complex<double>>* jet) const = 0;

  TrajectoryJet<double> At(double t) const {
    TrajectoryJet<double> jet;
    Evaluate(t, &jet);
    return jet;
  }
};

// Per-joint constants of the smooth-start sinusoids of eq. (98).
struct SmoothStartParameters {
  std::vector<double> amplitude;  // A (rad)
  std::vector<double> omega;      // ω (rad/s)
  std::vector<double> c;          // c (1/s^4), the start-up rate
};

// Eq. (98) as printed: q_d = A sin(ω t (1 − e^{−c t⁴})). The exponential
// ramps the phase, so this is a chirp: its instantaneous frequency
// ω (1 − e^{−c t⁴} + 4 c t⁴ e^{−c t⁴}) overshoots ω during the start
// (to about 2ω near t ≈ 3 s for c = 0.01) before settling to ω.
class SmoothStartChirp final : public Trajectory {
 public:
  explicit SmoothStartChirp(SmoothStartParameters p);
  const SmoothStartParameters& parameters() const { return p_; }
  int dof() const override { return static_cast<int>(p_.amplitude.size()); }
  std::string description() const override;
  void Evaluate(double t, TrajectoryJet<double>* jet) const override;
  void Evaluate(std::complex<double> t, TrajectoryJet<std::complex<double>>* jet) const override;

 private:
  SmoothStartParameters p_;
};

// The amplitude-envelope reading of eq. (98): q_d = A sin(ω t)(1 − e^{−c t⁴}).
// Same steady state as the chirp, no frequency overshoot.
class SmoothStartEnvelope final : public Trajectory {
 public:
  explicit SmoothStartEnvelope(SmoothStartParameters p);
  const SmoothStartParameters& parameters() const { return p_; }
  int dof() const override { return static_cast<int>(p_.amplitude.size()); }
  std::string description() const override;
  void Evaluate(double t, TrajectoryJet<double>* jet) const override;
  void Evaluate(std::complex<double> t, TrajectoryJet<std::complex<double>>* jet) const override;

 private:
  SmoothStartParameters p_;
};

// One joint of a Fourier-series excitation trajectory:
//   q_d = offset + Σ_{k=1..K} a_k sin(k ω_f t) + b_k cos(k ω_f t).
struct FourierJoint {
  double offset = 0;
  std::vector<double> a, b;  // same length K
};

// Periodic excitation trajectory (the usual choice for identification
// experiments), with base frequency ω_f shared by all joints.
class FourierTrajectory final : public Trajectory {
 public:
  // Throws std::invalid_argument when a joint's a and b differ in length or
  // ω_f is not positive.
  FourierTrajectory(double omega_f, std::vector<FourierJoint> joints);
  double omega_f() const { return omega_f_; }
  const std::vector<FourierJoint>& joints() const { return joints_; }
  int dof() const override { return static_cast<int>(joints_.size()); }
  std::string description() const override;
  void Evaluate(double t, TrajectoryJet<double>* jet) const override;
  void Evaluate(std::complex<double> t, TrajectoryJet<std::complex<double>>* jet) const override;

 private:
  double omega_f_;
  std::vector<FourierJoint> joints_;
};

// The Fourier series with the start envelope of eq. (98) on its excursion:
//   q_d = offset + (1 − e^{−c t⁴}) Σ_k (a_k sin(k ω_f t) + b_k cos(k ω_f t)).
// With b = 0 every derivative q̇_d..q_d^(4) is 0 at t = 0, so a plant that
// starts at rest at the offset starts on the desired motion.
class SmoothStartFourier final : public Trajectory {
 public:
  // Throws std::invalid_argument as FourierTrajectory does, or for c <= 0.
  SmoothStartFourier(double omega_f, std::vector<FourierJoint> joints, double c);
  const FourierTrajectory& series() const { return series_; }
  double c() const { return c_; }
  int dof() const override { return series_.dof(); }
  std::string description() const override;
  void Evaluate(double t, TrajectoryJet<double>* jet) const override;
  void Evaluate(std::complex<double> t, TrajectoryJet<std::complex<double>>* jet) const override;

 private:
  FourierTrajectory series_;
  double c_;
};

// A user expression q_d,i(t) per joint (TimeExpression: parsed once, its
// derivatives by truncated Taylor arithmetic, exact up to rounding).
class ExpressionTrajectory final : public Trajectory {
 public:
  // Throws InputError (naming source file, line and key) as TimeExpression does.
  explicit ExpressionTrajectory(const std::vector<ExpressionSource>& joints);
  int dof() const override { return static_cast<int>(joints_.size()); }
  std::string description() const override;
  void Evaluate(double t, TrajectoryJet<double>* jet) const override;
  void Evaluate(std::complex<double> t, TrajectoryJet<std::complex<double>>* jet) const override;

 private:
  std::vector<TimeExpression> joints_;
};

}  // namespace rlfj

#endif  // RLFJ_RUNTIME_TRAJECTORY_H_
