#include "runtime/trajectory.h"

#include <fmt/core.h>

#include <cmath>
#include <stdexcept>


namespace rlfj {
namespace {

// e^z − 1 without the cancellation of exp(z) − 1 near 0 (the start of eq. 98
// lives there: 1 − e^{−c t⁴} ≈ c t⁴). The complex version keeps the real part
// accurate as e^a cos b − 1 = expm1(a) cos b − 2 sin²(b/2).
double Expm1(double x) { return std::expm1(x); }
std::complex<double> Expm1(std::complex<double> z) {
  const double a = z.real(), b = z.imag();
  const double s = std::sin(0.5 * b);
  return {std::expm1(a) * std::cos(b) - 2.0 * s * s, std::exp(a) * std::sin(b)};
}

void Resize(int n, auto* jet) {
  for (auto& v : *jet) v.resize(static_cast<size_t>(n));
}

// g = e^{p}, p = −c t⁴, and its first four derivatives (complete Bell
// polynomials in p', p'', p''', p''''), with 1 − g computed accurately.
template <typename S>
struct StartRamp {
  S g[5];
  S one_minus_g;
  StartRamp(double c, S t) {
    const S t2 = t * t, t3 = t2 * t, t4 = t2 * t2;
    const S p1 = -4.0 * c * t3, p2 = -12.0 * c * t2, p3 = -24.0 * c * t;
    const double p4 = -24.0 * c;
    const S e = std::exp(-c * t4);
    g[0] = e;
    g[1] = p1 * e;
    g[2] = (p2 + p1 * p1) * e;
    g[3] = (p3 + 3.0 * p1 * p2 + p1 * p1 * p1) * e;
    g[4] = (p4 + 4.0 * p1 * p3 + 3.0 * p2 * p2 + 6.0 * p1 * p1 * p2 + p1 * p1 * p1 * p1) * e;
    one_minus_g = -Expm1(-c * t4);
  }
};

// d^k/dt^k of A sin(φ(t)), φ = ω t (1 − g), by Faà di Bruno's formula.
template <typename S>
void ChirpJet(double A, double w, double c, S t, S out[5]) {
  const StartRamp<S> r(c, t);
  // s = t g, s^(k) = t g^(k) + k g^(k−1); φ = ω (t − s). φ' = ω (1 − s') is
  // formed as ω ((1 − g) − t g') to keep its accuracy at small t.
  const S s2 = 2.0 * r.g[1] + t * r.g[2], s3 = 3.0 * r.g[2] + t * r.g[3], s4 = 4.0 * r.g[3] + t * r.g[4];
  const S phi = w * t * r.one_minus_g;
  const S f1 = w * (r.one_minus_g - t * r.g[1]), f2 = -w * s2, f3 = -w * s3, f4 = -w * s4;
  const S sn = std::sin(phi), cs = std::cos(phi);
  out[0] = A * sn;
  out[1] = A * cs * f1;
  out[2] = A * (cs * f2 - sn * f1 * f1);
  out[3] = A * (cs * f3 - 3.0 * sn * f1 * f2 - cs * f1 * f1 * f1);
  out[4] = A * (cs * f4 - 4.0 * sn * f1 * f3 - 3.0 * sn * f2 * f2 - 6.0 * cs * f1 * f1 * f2 +
                sn * f1 * f1 * f1 * f1);
}

// d^k/dt^k of A sin(ω t)(1 − g), by Leibniz's rule.
template <typename S>
void EnvelopeJet(double A, double w, double c, S t, S out[5]) {
  const StartRamp<S> r(c, t);
  const S sn = std::sin(w * t), cs = std::cos(w * t);
  const S sine[5] = {sn, w * cs, -w * w * sn, -w * w * w * cs, w * w * w * w * sn};
  const S env[5] = {r.one_minus_g, -r.g[1], -r.g[2], -r.g[3], -r.g[4]};
  static constexpr double kBinomial[5][5] = {
      {1, 0, 0, 0, 0}, {1, 1, 0, 0, 0}, {1, 2, 1, 0, 0}, {1, 3, 3, 1, 0}, {1, 4, 6, 4, 1}};
  for (int k = 0; k < 5; ++k) {
    S sum = 0.0;
    for (int j = 0; j <= k; ++j) sum += kBinomial[k][j] * sine[j] * env[k - j];
    out[k] = A * sum;
  }
}

void CheckSmoothStart(const SmoothStartParameters& p) {
  const size_t n = p.amplitude.size();
  if (n == 0 || p.omega.size() != n || p.c.size() != n)
    throw std::invalid_argument("smooth-start trajectory: amplitude, omega and c need one entry per joint");
  for (size_t i = 0; i < n; ++i)
    if (!(p.c[i] > 0)) throw std::invalid_argument("smooth-start trajectory: c must be positive");
}

template <typename S, typename JetFn>
void FillSmoothStart(const SmoothStartParameters& p, S t, TrajectoryJet<S>* jet, JetFn fn) {
  const int n = static_cast<int>(p.amplitude.size());
  Resize(n, jet);
  for (int i = 0; i < n; ++i) {
    S out[5];
    fn(p.amplitude[i], p.omega[i], p.c[i], t, out);
    for (int k = 0; k < 5; ++k) (*jet)[k][i] = out[k];
  }
}

std::string SmoothStartText(const SmoothStartParameters& p, bool chirp) {
  std::string s;
  for (size_t i = 0; i < p.amplitude.size(); ++i) {
    if (i) s += "; ";
    s += chirp ? fmt::format("q_d{} = {:g} sin({:g} t (1 - exp(-{:g} t^4)))", i + 1, p.amplitude[i], p.omega[i],
                             p.c[i])
               : fmt::format("q_d{} = {:g} sin({:g} t) (1 - exp(-{:g} t^4))", i + 1, p.amplitude[i], p.omega[i],
                             p.c[i]);
  }
  return s;
}

template <typename S>
void FourierJet(double omega_f, const std::vector<FourierJoint>& joints, S t, TrajectoryJet<S>* jet) {
  Resize(static_cast<int>(joints.size()), jet);
  for (size_t i = 0; i < joints.size(); ++i) {
    const FourierJoint& j = joints[i];
    S out[5] = {S(j.offset), 0.0, 0.0, 0.0, 0.0};
    for (size_t k = 0; k < j.a.size(); ++k) {
      const double w = static_cast<double>(k + 1) * omega_f;
      const S sn = std::sin(w * t), cs = std::cos(w * t);
      // d^m sin = w^m {sin, cos, −sin, −cos}[m mod 4]; d^m cos = w^m {cos, −sin, −cos, sin}[m mod 4].
      const S sin_cycle[4] = {sn, cs, -sn, -cs}, cos_cycle[4] = {cs, -sn, -cs, sn};
      double wm = 1.0;
      for (int m = 0; m < 5; ++m, wm *= w) out[m] += wm * (j.a[k] * sin_cycle[m % 4] + j.b[k] * cos_cycle[m % 4]);
    }
    for (int m = 0; m < 5; ++m) (*jet)[m][i] = out[m];
  }
}

// q_d = offset + g s with g = 1 − e^{−c t⁴} and s the series' excursion, by
// Leibniz's rule on the series' own jet.
template <typename S>
void SmoothStartFourierJet(const FourierTrajectory& series, double c, S t, TrajectoryJet<S>* jet) {
  series.Evaluate(t, jet);
  const StartRamp<S> r(c, t);
  const S env[5] = {r.one_minus_g, -r.g[1], -r.g[2], -r.g[3], -r.g[4]};
  static constexpr double kBinomial[5][5] = {
      {1, 0, 0, 0, 0}, {1, 1, 0, 0, 0}, {1, 2, 1, 0, 0}, {1, 3, 3, 1, 0}, {1, 4, 6, 4, 1}};
  for (size_t i = 0; i < series.joints().size(); ++i) {
    const double offset = series.joints()[i].offset;
    const S s[5] = {(*jet)[0][i] - offset, (*jet)[1][i], (*jet)[2][i], (*jet)[3][i], (*jet)[4][i]};
    for (int k = 0; k < 5; ++k) {
      S sum = 0.0;
      for (int j = 0; j <= k; ++j) sum += kBinomial[k][j] * env[j] * s[k - j];
      (*jet)[k][i] = k == 0 ? offset + sum : sum;
    }
  }
}

}  // namespace

SmoothStartChirp::SmoothStartChirp(SmoothStartParameters p) : p_(std::move(p)) { CheckSmoothStart(p_); }
std::string SmoothStartChirp::description() const { return SmoothStartText(p_, true); }
void SmoothStartChirp::Evaluate(double t, TrajectoryJet<double>* jet) const {
  FillSmoothStart(p_, t, jet, ChirpJet<double>);
}
void SmoothStartChirp::Evaluate(std::complex<double> t, TrajectoryJet<std::complex<double>>* jet) const {
  FillSmoothStart(p_, t, jet, ChirpJet<std::complex<double>>);
}

SmoothStartEnvelope::SmoothStartEnvelope(SmoothStartParameters p) : p_(std::move(p)) { CheckSmoothStart(p_); }
std::string SmoothStartEnvelope::description() const { return SmoothStartText(p_, false); }
void SmoothStartEnvelope::Evaluate(double t, TrajectoryJet<double>* jet) const {
  FillSmoothStart(p_, t, jet, EnvelopeJet<double>);
}
void SmoothStartEnvelope::Evaluate(std::complex<double> t, TrajectoryJet<std::complex<double>>* jet) const {
  FillSmoothStart(p_, t, jet, EnvelopeJet<std::complex<double>>);
}

FourierTrajectory::FourierTrajectory(double omega_f, std::vector<FourierJoint> joints)
    : omega_f_(omega_f), joints_(std::move(joints)) {
  if (!(omega_f_ > 0)) throw std::invalid_argument("Fourier trajectory: omega_f must be positive");
  if (joints_.empty()) throw std::invalid_argument("Fourier trajectory: no joints");
  for (const auto& j : joints_)
    if (j.a.size() != j.b.size())
      throw std::invalid_argument("Fourier trajectory: a and b must have the same number of harmonics");
}
std::string FourierTrajectory::description() const {
  std::string s = fmt::format("Fourier series, omega_f = {:g} rad/s:", omega_f_);
  for (size_t i = 0; i < joints_.size(); ++i)
    s += fmt::format(" q_d{}: offset {:g}, {} harmonics;", i + 1, joints_[i].offset, joints_[i].a.size());
  s.pop_back();
  return s;
}
void FourierTrajectory::Evaluate(double t, TrajectoryJet<double>* jet) const {
  FourierJet(omega_f_, joints_, t, jet);
}
void FourierTrajectory::Evaluate(std::complex<double> t, TrajectoryJet<std::complex<double>>* jet) const {
  FourierJet(omega_f_, joints_, t, jet);
}

SmoothStartFourier::SmoothStartFourier(double omega_f, std::vector<FourierJoint> joints, double c)
    : series_(omega_f, std::move(joints)), c_(c) {
  if (!(c_ > 0)) throw std::invalid_argument("Fourier trajectory: the start rate c must be positive");
}
std::string SmoothStartFourier::description() const {
  return series_.description() + fmt::format("; excursion times (1 - exp(-{:g} t^4))", c_);
}
void SmoothStartFourier::Evaluate(double t, TrajectoryJet<double>* jet) const {
  SmoothStartFourierJet(series_, c_, t, jet);
}
void SmoothStartFourier::Evaluate(std::complex<double> t, TrajectoryJet<std::complex<double>>* jet) const {
  SmoothStartFourierJet(series_, c_, t, jet);
}

// A straight-line program for one expression in t: each instruction writes
// one register; common subexpressions share a register.
ExpressionTrajectory::ExpressionTrajectory(const std::vector<ExpressionSource>& joints) {
  if (joints.empty()) throw std::invalid_argument("expression trajectory: no joints");
  for (const ExpressionSource& src : joints) joints_.emplace_back(src);
}

std::string ExpressionTrajectory::description() const {
  std::string s;
  for (size_t i = 0; i < joints_.size(); ++i)
    s += (i ? "; q_d" : "q_d") + std::to_string(i + 1) + " = " + joints_[i].text();
  return s;
}

void ExpressionTrajectory::Evaluate(double t, TrajectoryJet<double>* jet) const {
  Resize(dof(), jet);
  for (int i = 0; i < dof(); ++i) {
    const TimeExpression::Jet<double> d = joints_[i].Evaluate(t);
    for (int k = 0; k < 5; ++k) (*jet)[k][i] = d[k];
  }
}

void ExpressionTrajectory::Evaluate(std::complex<double> t, TrajectoryJet<std::complex<double>>* jet) const {
  Resize(dof(), jet);
  for (int i = 0; i < dof(); ++i) {
    const TimeExpression::Jet<std::complex<double>> d = joints_[i].Evaluate(t);
    for (int k = 0; k < 5; ++k) (*jet)[k][i] = d[k];
  }
}

}  // namespace rlfj
