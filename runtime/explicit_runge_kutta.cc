#include "runtime/explicit_runge_kutta.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rlfj {
namespace {

// Dormand-Prince 5(4) (Hairer, Nørsett, Wanner, Table II.5.2): nodes c,
// stage coefficients a (row i: stage i+1), the 5th-order weights b (= the
// last row of a: FSAL) and e = b - b̂ (b̂ the embedded 4th-order weights).
constexpr double kC[7] = {0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1};
constexpr double kA[7][6] = {
    {0, 0, 0, 0, 0, 0},
    {1.0 / 5, 0, 0, 0, 0, 0},
    {3.0 / 40, 9.0 / 40, 0, 0, 0, 0},
    {44.0 / 45, -56.0 / 15, 32.0 / 9, 0, 0, 0},
    {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729, 0, 0},
    {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656, 0},
    {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84},
};
constexpr double kE[7] = {71.0 / 57600,   0, -71.0 / 16695, 71.0 / 1920, -17253.0 / 339200, 22.0 / 525,
                          -1.0 / 40};

constexpr double kSafety = 0.9, kMaxGrowth = 5, kMinShrink = 0.2, kMinShrinkAfterFail = 0.1;
constexpr int kMaxRhsFailures = 10;

}  // namespace

ExplicitRungeKutta::ExplicitRungeKutta(Rhs f, void* data, double t0, const std::vector<double>& x0, double rtol,
                                       const std::vector<double>& atol, long max_steps)
    : f_(f), data_(data), n_(static_cast<int>(x0.size())), t_(t0), rtol_(rtol), max_steps_(max_steps), x_(x0) {
  if (atol.size() != 1 && atol.size() != x0.size())
    throw std::invalid_argument("explicit Runge-Kutta: atol needs 1 entry or one per state");
  if (!(rtol > 0) || max_steps < 1) throw std::invalid_argument("explicit Runge-Kutta: rtol and max_steps must be positive");
  atol_.resize(x0.size());
  for (size_t i = 0; i < x0.size(); ++i) {
    atol_[i] = atol.size() == 1 ? atol[0] : atol[i];
    if (!(atol_[i] > 0)) throw std::invalid_argument("explicit Runge-Kutta: atol must be positive");
  }
  for (auto* v : {&x_new_, &x_stage_, &err_}) v->resize(x0.size());
  for (auto& k : k_) k.resize(x0.size());
}

void ExplicitRungeKutta::Reset(double t) {
  t_ = t;
  k1_current_ = false;
}

int ExplicitRungeKutta::Eval(double t, const double* x, double* x_dot) {
  ++rhs_evals_;
  return f_(t, x, x_dot, data_);
}

double ExplicitRungeKutta::ErrorNorm(const double* x, const double* e) const {
  double sum = 0;
  for (int i = 0; i < n_; ++i) {
    const double w = e[i] / (rtol_ * std::abs(x[i]) + atol_[static_cast<size_t>(i)]);
    sum += w * w;
  }
  return std::sqrt(sum / n_);
}

// Hairer-Wanner's starting step (Solving ODEs I, II.4): h0 from the sizes of
// x and f, then h1 from an estimate of the second derivative; k_[0] holds f.
double ExplicitRungeKutta::InitialStep(double t_stop) {
  const double* x = x_.data();
  const double d0 = ErrorNorm(x, x), d1 = ErrorNorm(x, k_[0].data());
  double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
  h0 = std::min(h0, t_stop - t_);
  for (int i = 0; i < n_; ++i) x_stage_[i] = x[i] + h0 * k_[0][i];
  if (Eval(t_ + h0, x_stage_.data(), k_[1].data()) != 0) return h0;
  for (int i = 0; i < n_; ++i) err_[i] = (k_[1][i] - k_[0][i]) / h0;
  const double d2 = ErrorNorm(x, err_.data());
  const double m = std::max(d1, d2);
  const double h1 = m <= 1e-15 ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / m, 1.0 / 5);
  return std::min(100 * h0, h1);
}

int ExplicitRungeKutta::Advance(double t_stop, double* t) {
  long attempts = 0;
  int rhs_failures = 0;
  while (t_ < t_stop) {
    if (!k1_current_) {
      if (Eval(t_, x_.data(), k_[0].data()) != 0) {
        *t = t_;
        return kRhsFailed;
      }
      k1_current_ = true;
    }
    if (h_ == 0) h_ = InitialStep(t_stop);
    if (++attempts > max_steps_) {
      *t = t_;
      return kTooManySteps;
    }
    // The last step of the interval lands on t_stop exactly; a step that
    // would leave a sliver below 1e-10 of the interval is stretched to it.
    const double remaining = t_stop - t_;
    const bool last = h_ >= remaining * (1 - 1e-10);
    const double h = last ? remaining : h_;
    if (t_ + h == t_) {
      *t = t_;
      return kStepUnderflow;
    }
    int flag = 0;
    for (int s = 1; s < 7 && flag == 0; ++s) {
      for (int i = 0; i < n_; ++i) {
        double sum = 0;
        for (int j = 0; j < s; ++j) sum += kA[s][j] * k_[j][i];
        x_stage_[i] = x_[i] + h * sum;
      }
      flag = Eval(s == 6 ? t_ + h : t_ + kC[s] * h, x_stage_.data(), k_[s].data());
    }
    if (flag < 0) {
      *t = t_;
      return kRhsFailed;
    }
    if (flag > 0) {
      if (++rhs_failures > kMaxRhsFailures) {
        *t = t_;
        return kRhsRepeatedlyFailed;
      }
      h_ = 0.25 * h;
      continue;
    }
    // x_stage_ is the 5th-order solution (stage 7 evaluates at it).
    for (int i = 0; i < n_; ++i) {
      double e = 0;
      for (int j = 0; j < 7; ++j) e += kE[j] * k_[j][i];
      err_[i] = h * e;
    }
    const double err = ErrorNorm(x_.data(), err_.data());
    if (!(err <= 1)) {
      ++err_test_fails_;
      const double shrink = std::isfinite(err) ? kSafety * std::pow(err, -0.2) : kMinShrinkAfterFail;
      h_ = h * std::clamp(shrink, kMinShrinkAfterFail, 1.0);
      continue;
    }
    ++steps_;
    std::copy(x_stage_.begin(), x_stage_.end(), x_.begin());  // state() stays valid
    k_[0].swap(k_[6]);  // FSAL: f at the new point
    t_ = last ? t_stop : t_ + h;
    const double grow = err == 0 ? kMaxGrowth : kSafety * std::pow(err, -0.2);
    h_ = h * std::clamp(grow, kMinShrink, kMaxGrowth);
  }
  *t = t_;
  return 0;
}

std::string ExplicitRungeKutta::FlagName(int code) {
  switch (code) {
    case 0: return "success";
    case kTooManySteps: return "too many steps (max_steps) in one interval";
    case kStepUnderflow: return "step size underflow";
    case kRhsFailed: return "the right-hand side failed";
    case kRhsRepeatedlyFailed: return "the right-hand side failed repeatedly (recoverably)";
    default: return "unknown code";
  }
}

}  // namespace rlfj
