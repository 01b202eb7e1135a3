// Desired trajectories: every derivative in the jet against the complex-step
// and central-difference derivatives of the order below it, the hand-derived
// eq. (98) formulas against GiNaC's symbolic derivatives of the same
// expression, and the "smooth start" and chirp properties of eq. (98).
#include "runtime/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "core/complex_step.h"
#include "core/input_error.h"

namespace rlfj {
namespace {

using Complex = std::complex<double>;

SmoothStartParameters Eq98(int n) {
  return SmoothStartParameters{std::vector<double>(n, 1.0), std::vector<double>(n, 2.5), std::vector<double>(n, 0.01)};
}

std::unique_ptr<Trajectory> Expression(const std::vector<std::string>& text) {
  std::vector<ExpressionSource> src;
  for (size_t i = 0; i < text.size(); ++i) src.push_back({text[i], "test", 1, "q_d[" + std::to_string(i) + "]"});
  return std::make_unique<ExpressionTrajectory>(src);
}

struct Case {
  std::string name;
  std::shared_ptr<Trajectory> trajectory;
};

std::vector<Case> AllTrajectories() {
  SmoothStartParameters mixed{{1.0, -0.7}, {2.5, 1.3}, {0.01, 0.2}};
  return {
      {"chirp", std::make_shared<SmoothStartChirp>(mixed)},
      {"envelope", std::make_shared<SmoothStartEnvelope>(mixed)},
      {"fourier", std::make_shared<FourierTrajectory>(0.7, std::vector<FourierJoint>{
                                                              {0.2, {0.5, -0.1, 0.05}, {0.0, 0.3, -0.02}},
                                                              {-0.4, {0.1}, {0.2}}})},
      {"fourier_smooth_start",
       std::make_shared<SmoothStartFourier>(0.7, std::vector<FourierJoint>{{0.2, {0.5, -0.1, 0.05}, {0.0, 0.3, -0.02}},
                                                                           {-0.4, {0.1}, {0.2}}},
                                            0.3)},
      {"expression", std::shared_ptr<Trajectory>(
                         Expression({"0.3*sin(2*t)*exp(-t/5) + atan(t - 1) + abs(t - 2.5)^3",
                                     "sqrt(1 + t^2) - log(2 + cos(t)) + tanh(t/3)/(1 + t^2)"}))},
  };
}

// jet[k+1] against Im jet[k](t + ih)/h (no subtraction, so h = 1e-30 is
// exact to rounding) and against a central difference.
TEST(TrajectoryTest, EachDerivativeMatchesComplexStepAndCentralDifferences) {
  const double kTimes[] = {0.05, 0.4, 1.7, 3.3, 6.1, 13.0, 41.5};
  for (const Case& c : AllTrajectories()) {
    SCOPED_TRACE(c.name);
    double worst_cs = 0, worst_fd = 0;
    for (double t : kTimes) {
      const TrajectoryJet<double> jet = c.trajectory->At(t);
      TrajectoryJet<Complex> jet_c;
      const double h = kComplexStep;
      c.trajectory->Evaluate(Complex(t, h), &jet_c);
      const double dt = 1e-5;
      const TrajectoryJet<double> plus = c.trajectory->At(t + dt), minus = c.trajectory->At(t - dt);
      for (int k = 0; k < 4; ++k)
        for (int i = 0; i < c.trajectory->dof(); ++i) {
          const double exact = jet[k + 1][i];
          const double scale = std::max(1.0, std::abs(exact));
          // The real part at t + ih is the value at t (to O(h²)).
          EXPECT_NEAR(jet_c[k][i].real(), jet[k][i], 1e-14 * std::max(1.0, std::abs(jet[k][i])));
          const double cs = jet_c[k][i].imag() / h;
          const double fd = (plus[k][i] - minus[k][i]) / (2 * dt);
          worst_cs = std::max(worst_cs, std::abs(cs - exact) / scale);
          worst_fd = std::max(worst_fd, std::abs(fd - exact) / scale);
          EXPECT_NEAR(cs, exact, 1e-12 * scale) << "t=" << t << " k=" << k + 1 << " i=" << i;
          EXPECT_NEAR(fd, exact, 1e-6 * scale) << "t=" << t << " k=" << k + 1 << " i=" << i;
        }
    }
    RecordProperty(c.name + "_worst_complex_step", ::testing::PrintToString(worst_cs));
    RecordProperty(c.name + "_worst_central_difference", ::testing::PrintToString(worst_fd));
  }
}

// The hand-derived Faà di Bruno / Leibniz formulas against GiNaC
// differentiating the printed expression symbolically.
TEST(TrajectoryTest, SmoothStartFormulasMatchSymbolicDerivatives) {
  const SmoothStartChirp chirp(Eq98(1));
  const SmoothStartEnvelope envelope(Eq98(1));
  const auto chirp_expr = Expression({"1.0*sin(2.5*t*(1 - exp(-0.01*t^4)))"});
  const auto envelope_expr = Expression({"1.0*sin(2.5*t)*(1 - exp(-0.01*t^4))"});
  for (double t = 0.0; t <= 60.0; t += 0.37) {
    const auto a = chirp.At(t), b = chirp_expr->At(t), c = envelope.At(t), d = envelope_expr->At(t);
    for (int k = 0; k < 5; ++k) {
      EXPECT_NEAR(a[k][0], b[k][0], 1e-11 * std::max(1.0, std::abs(b[k][0]))) << "chirp t=" << t << " k=" << k;
      EXPECT_NEAR(c[k][0], d[k][0], 1e-11 * std::max(1.0, std::abs(d[k][0]))) << "envelope t=" << t << " k=" << k;
    }
  }
}

TEST(TrajectoryTest, FourierMatchesSymbolicDerivatives) {
  const FourierTrajectory f(0.9, {{0.25, {0.5, -0.2}, {0.1, 0.3}}});
  const auto e = Expression({"0.25 + 0.5*sin(0.9*t) + 0.1*cos(0.9*t) - 0.2*sin(1.8*t) + 0.3*cos(1.8*t)"});
  for (double t = -3.0; t <= 20.0; t += 0.53) {
    const auto a = f.At(t), b = e->At(t);
    for (int k = 0; k < 5; ++k) EXPECT_NEAR(a[k][0], b[k][0], 1e-12) << "t=" << t << " k=" << k;
  }
}

// The Fourier series with the start envelope (fourier with c) against GiNaC
// differentiating the same expression; with sine terms only it starts at rest
// at its offsets: q_d = offset, every derivative 0 at t = 0.
TEST(TrajectoryTest, SmoothStartFourierMatchesSymbolicDerivativesAndStartsAtRest) {
  const SmoothStartFourier f(0.9, {{0.25, {0.5, -0.2}, {0.1, 0.3}}}, 0.05);
  const auto e = Expression(
      {"0.25 + (1 - exp(-0.05*t^4))*(0.5*sin(0.9*t) + 0.1*cos(0.9*t) - 0.2*sin(1.8*t) + 0.3*cos(1.8*t))"});
  for (double t = -3.0; t <= 20.0; t += 0.53) {
    const auto a = f.At(t), b = e->At(t);
    for (int k = 0; k < 5; ++k)
      EXPECT_NEAR(a[k][0], b[k][0], 1e-11 * std::max(1.0, std::abs(b[k][0]))) << "t=" << t << " k=" << k;
  }
  const auto rest = SmoothStartFourier(0.9, {{0.25, {0.5, -0.2}, {0, 0}}, {-1.0, {0.1}, {0}}}, 0.05).At(0.0);
  EXPECT_EQ(rest[0][0], 0.25);
  EXPECT_EQ(rest[0][1], -1.0);
  for (int k = 1; k < 5; ++k)
    for (double v : rest[k]) EXPECT_EQ(v, 0.0) << "k=" << k;
  EXPECT_THROW(SmoothStartFourier(0.9, {{0.0, {0.5}, {0}}}, 0.0), std::invalid_argument);
}

// "Smooth start": q_d and its first four derivatives vanish at t = 0 (both
// readings behave like ω c t⁵ there), so a controller started at rest on
// q_d(0) sees no jump in any signal it uses.
TEST(TrajectoryTest, SmoothStartJetVanishesAtZero) {
  for (const auto& jet : {SmoothStartChirp(Eq98(2)).At(0.0), SmoothStartEnvelope(Eq98(2)).At(0.0)})
    for (int k = 0; k < 5; ++k)
      for (double v : jet[k]) EXPECT_EQ(v, 0.0) << "k=" << k;
  // Leading term A ω c t⁵: small t checks the accurate 1 − e^{−ct⁴}.
  const double t = 1e-3;
  EXPECT_NEAR(SmoothStartChirp(Eq98(1)).At(t)[0][0], 2.5 * 0.01 * std::pow(t, 5), 1e-12 * 2.5 * 0.01 * std::pow(t, 5));
}

// Eq. (98) as printed is a chirp: the phase rate φ' = ω(1 − e^{−x} + 4x e^{−x}),
// x = c t⁴, peaks at x = 5/4, i.e. at ω (1 + 4 e^{−5/4}) ≈ 2.15 ω when
// t = (5/(4c))^{1/4} ≈ 3.34 s, and settles to ω.
TEST(TrajectoryTest, PrintedEq98OvershootsItsFrequency) {
  const auto phase = Expression({"2.5*t*(1 - exp(-0.01*t^4))"});
  double best = 0, t_best = 0;
  for (double t = 0; t < 10; t += 1e-3) {
    const double rate = phase->At(t)[1][0];
    if (rate > best) best = rate, t_best = t;
  }
  EXPECT_NEAR(best, 2.5 * (1 + 4 * std::exp(-1.25)), 1e-6);
  EXPECT_NEAR(t_best, std::pow(1.25 / 0.01, 0.25), 2e-3);
  EXPECT_NEAR(phase->At(60.0)[1][0], 2.5, 1e-12);
}

TEST(TrajectoryTest, ExpressionErrorsNameSourceAndKey) {
  try {
    ExpressionTrajectory({{"sin(x*t)", "s.yaml", 7, "trajectory.q_d[1]"}});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "s.yaml");
    EXPECT_EQ(e.line(), 7);
    EXPECT_EQ(e.key(), "trajectory.q_d[1]");
    EXPECT_NE(std::string(e.what()).find("'x'"), std::string::npos) << e.what();
  }
  try {
    ExpressionTrajectory({{"zeta(t)", "s.yaml", 9, "trajectory.q_d[0]"}});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 9);
    EXPECT_NE(std::string(e.what()).find("zeta"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rlfj
