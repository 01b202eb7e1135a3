// Filtering and differentiation (identify/signal_processing.h): the
// Butterworth response against its closed form, zero phase, the central
// differences' error, the bandwidth estimate, quantised encoder data,
// saturation rejection, the zero-order-hold shift and the errors.
#include "identify/signal_processing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/input_error.h"

namespace rlfj::identify {
namespace {

constexpr double kPi = std::numbers::pi;

// A log of `dof` joints sampled at fs for `duration` s from functions of t.
template <typename Q, typename QM, typename U>
ExperimentLog MakeLog(double fs, double duration, int dof, Q q, QM q_m, U u) {
  ExperimentLog log;
  log.file = "synthetic.csv";
  const long N = std::lround(duration * fs) + 1;
  log.sample_period = 1 / fs;
  log.q.resize(N, dof), log.q_m.resize(N, dof), log.u.resize(N, dof);
  for (long k = 0; k < N; ++k) {
    const double t = static_cast<double>(k) / fs;
    log.t.push_back(t);
    for (int i = 0; i < dof; ++i) log.q(k, i) = q(t, i), log.q_m(k, i) = q_m(t, i), log.u(k, i) = u(t, i);
  }
  return log;
}

double Quantise(double x) {
  const double quantum = 2 * kPi / 20000;  // 5000-line encoder, ×4
  return quantum * std::round(x / quantum);
}

TEST(ButterworthLowPass, ZeroPhaseGainIsTheSquaredButterworthResponse) {
  const double fs = 2500, fc = 5;
  const ButterworthLowPass f(4, fc, fs);
  for (double freq : {0.1, 0.5, 2.0, 5.0, 10.0, 50.0}) {
    const double ratio = std::tan(kPi * freq / fs) / std::tan(kPi * fc / fs);
    EXPECT_NEAR(f.FiltFiltGain(freq), 1 / (1 + std::pow(ratio, 8)), 1e-10) << freq;
  }
  EXPECT_NEAR(f.FiltFiltGain(fc), 0.5, 1e-12);
  const ButterworthLowPass odd(3, fc, fs);
  EXPECT_NEAR(odd.FiltFiltGain(2 * fc), 1 / (1 + std::pow(std::tan(kPi * 2 * fc / fs) / std::tan(kPi * fc / fs), 6)),
              1e-12);
  EXPECT_THROW(ButterworthLowPass(4, fs / 2, fs), std::invalid_argument);
  EXPECT_THROW(ButterworthLowPass(0, fc, fs), std::invalid_argument);
}

TEST(ButterworthLowPass, FiltFiltHasZeroPhase) {
  const double fs = 2500, fc = 5;
  const ButterworthLowPass f(4, fc, fs);
  for (const double freq : {fc / 10, fc}) {
    std::vector<double> x;
    for (int k = 0; k < 20000; ++k) x.push_back(std::sin(2 * kPi * freq * k / fs + 0.3));
    const std::vector<double> y = f.FiltFilt(x, 1500);
    const double gain = f.FiltFiltGain(freq);
    // Away from the ends (the reflection at each end starts a transient that
    // decays as exp(−ζ ω_c t), ζ = sin(π/8) for the slowest pole pair: 1e-5
    // after 0.8 s at f = f_c), y = |H|² x with no phase lag: a lag of 1e-9
    // rad would show.
    double worst = 0;
    for (int k = 5000; k < 15000; ++k)
      worst = std::max(worst, std::abs(y[static_cast<size_t>(k)] - gain * x[static_cast<size_t>(k)]));
    EXPECT_LT(worst, 1e-9) << freq;
  }
}

TEST(CentralDifferences, ErrorIsTheTruncationTermOfTheFormula) {
  const double T = 1.0 / 2500, w = 2 * kPi * 5;
  std::vector<double> x, xd, xdd;
  for (int k = 0; k < 2000; ++k) x.push_back(std::sin(w * k * T));
  CentralDifferences(x, T, &xd, &xdd);
  double e1 = 0, e2 = 0;
  for (int k = 1; k + 1 < 2000; ++k) {
    e1 = std::max(e1, std::abs(xd[static_cast<size_t>(k)] - w * std::cos(w * k * T)) / w);
    e2 = std::max(e2, std::abs(xdd[static_cast<size_t>(k)] + w * w * std::sin(w * k * T)) / (w * w));
  }
  const double wT2 = (w * T) * (w * T);
  EXPECT_NEAR(e1, wT2 / 6, 0.01 * wT2 / 6);
  EXPECT_NEAR(e2, wT2 / 12, 0.01 * wT2 / 12);
  // The one-sided end formulas are exact: ẍ for a cubic, ẋ for a quadratic.
  std::vector<double> c;
  for (int k = 0; k < 10; ++k) c.push_back(std::pow(k * T, 3) - k * T);
  CentralDifferences(c, T, &xd, &xdd);
  EXPECT_NEAR(xdd[0], 0, 1e-9);
  EXPECT_NEAR(xdd[9], 6 * 9 * T, 1e-9);
  std::vector<double> s;
  for (int k = 0; k < 10; ++k) s.push_back(std::pow(k * T, 2));
  CentralDifferences(s, T, &xd, &xdd);
  EXPECT_NEAR(xd[0], 0, 1e-12);
  EXPECT_NEAR(xd[9], 2 * 9 * T, 1e-12);
}

TEST(ExcitationBandwidth, FindsTheHighestHarmonicThatCarriesEnergy) {
  const double fs = 1000;
  Eigen::MatrixXd x(40001, 2);
  for (long k = 0; k < x.rows(); ++k) {
    const double t = static_cast<double>(k) / fs;
    x(k, 0) = std::sin(2 * kPi * 0.2 * t) + 0.3 * std::cos(2 * kPi * 0.5 * t) + 0.01 * t;  // trend removed
    x(k, 1) = 0.5 * std::sin(2 * kPi * 0.2 * t);
  }
  const double band = ExcitationBandwidth(x, fs, 0.999);
  EXPECT_GE(band, 0.5);
  EXPECT_LE(band, 0.55);
  EXPECT_LE(ExcitationBandwidth(x.rightCols(1), fs, 0.999), 0.25);
  EXPECT_EQ(ExcitationBandwidth(Eigen::MatrixXd::Ones(100, 1), fs, 0.999), 0.0);
}

// The filter handles quantised encoder data: 20000 counts/rev steps
// differentiated twice at 2.5 kHz.
TEST(ProcessLog, DifferentiatesQuantisedEncoderData) {
  auto q = [](double t, int) { return 0.8 * std::sin(2 * kPi * 0.3 * t) + 0.4 * std::sin(2 * kPi * 0.5 * t + 1); };
  auto qd = [](double t) {
    return 0.8 * 2 * kPi * 0.3 * std::cos(2 * kPi * 0.3 * t) + 0.4 * 2 * kPi * 0.5 * std::cos(2 * kPi * 0.5 * t + 1);
  };
  auto qdd = [](double t) {
    return -0.8 * std::pow(2 * kPi * 0.3, 2) * std::sin(2 * kPi * 0.3 * t) -
           0.4 * std::pow(2 * kPi * 0.5, 2) * std::sin(2 * kPi * 0.5 * t + 1);
  };
  const ExperimentLog log = MakeLog(
      2500, 40, 1, [&](double t, int i) { return Quantise(q(t, i)); },
      [&](double t, int i) { return Quantise(1.1 * q(t, i)); }, [](double, int) { return 0.0; });
  const ProcessedSignals s = ProcessLog(log, {}, 100);
  double e1 = 0, e2 = 0, r1 = 0, r2 = 0;
  for (int k = 0; k < s.samples(); ++k) {
    const double t = s.t[static_cast<size_t>(k)];
    e1 += std::pow(s.qd(k, 0) - qd(t), 2), r1 += qd(t) * qd(t);
    e2 += std::pow(s.qdd(k, 0) - qdd(t), 2), r2 += qdd(t) * qdd(t);
    EXPECT_NEAR(s.q_mdd(k, 0), 1.1 * qdd(t), 0.02);
  }
  // Measured: 5.5e-5 and 5.8e-4 of the signals' RMS.
  EXPECT_LT(std::sqrt(e1 / r1), 2e-4);
  EXPECT_LT(std::sqrt(e2 / r2), 1e-2);
  // Without the filter, the second difference of the quantised signal is
  // dominated by the quantisation: Δ/T² = 2e3 rad/s² per count (measured
  // worst error 1970 rad/s², against an acceleration of at most 6.8 rad/s²).
  std::vector<double> raw(static_cast<size_t>(log.samples())), d1, d2;
  for (long k = 0; k < log.samples(); ++k) raw[static_cast<size_t>(k)] = log.q(k, 0);
  CentralDifferences(raw, log.sample_period, &d1, &d2);
  double raw_error = 0;
  for (long k = 1; k + 1 < log.samples(); ++k)
    raw_error = std::max(raw_error, std::abs(d2[static_cast<size_t>(k)] - qdd(log.t[static_cast<size_t>(k)])));
  EXPECT_GT(raw_error, 100);
}

TEST(ProcessLog, CutOffDecimationAndEdgesFollowTheDocumentedRules) {
  const ExperimentLog log = MakeLog(
      1000, 30, 2, [](double t, int i) { return std::sin(2 * kPi * (0.2 + 0.2 * i) * t); },
      [](double t, int i) { return 1.2 * std::sin(2 * kPi * (0.2 + 0.2 * i) * t); },
      [](double t, int) { return std::cos(t); });
  const ProcessedSignals s = ProcessLog(log, {}, 100);
  EXPECT_GE(s.bandwidth_hz, 0.4);
  EXPECT_LE(s.bandwidth_hz, 0.5);  // the periodogram's bins are 0.03 Hz wide
  EXPECT_DOUBLE_EQ(s.cutoff_hz, 10 * s.bandwidth_hz);
  EXPECT_EQ(s.decimation, static_cast<int>(std::floor(1000 / (10 * s.cutoff_hz))));
  EXPECT_EQ(s.edge_samples, static_cast<long>(std::ceil(3 * 1000 / s.cutoff_hz)));
  EXPECT_EQ(s.log_row.front(), s.edge_samples);
  for (size_t k = 1; k < s.log_row.size(); ++k) EXPECT_EQ(s.log_row[k] - s.log_row[k - 1], s.decimation);
  EXPECT_LE(s.log_row.back(), log.samples() - 1 - s.edge_samples);
  // u goes through the same filter: cos t at 0.16 Hz passes unchanged.
  for (int k = 0; k < s.samples(); ++k) EXPECT_NEAR(s.u(k, 1), std::cos(s.t[static_cast<size_t>(k)]), 1e-6);

  SignalOptions o;
  o.cutoff_hz = 3;
  o.decimation = 7;
  o.t_start = 5;
  o.t_end = 20;
  const ProcessedSignals w = ProcessLog(log, o, 100);
  EXPECT_EQ(w.cutoff_hz, 3);
  EXPECT_EQ(w.bandwidth_hz, 0);
  EXPECT_EQ(w.window_samples, 15001);
  EXPECT_GE(w.t.front(), 5 + 1.0);  // 3 cut-off periods = 1 s of edge
  EXPECT_LE(w.t.back(), 20 - 1.0);
}

TEST(ProcessLog, RejectsSamplesNearTorqueSaturation) {
  const double fs = 1000;
  const ExperimentLog log = MakeLog(
      fs, 30, 2, [](double t, int i) { return std::sin(2 * kPi * (0.2 + 0.1 * i) * t); },
      [](double t, int i) { return std::sin(2 * kPi * (0.2 + 0.1 * i) * t); },
      [](double t, int i) { return i == 0 ? 10 * std::sin(2 * kPi * 0.2 * t) : 0.0; });
  SignalOptions o;
  o.torque_limit = {9.5};
  o.saturation_margin = 0.02;
  const ProcessedSignals s = ProcessLog(log, o, 10);
  long saturated = 0;
  std::vector<long> saturated_rows;
  for (long k = 0; k < log.samples(); ++k)
    if (std::abs(log.u(k, 0)) >= 0.98 * 9.5) ++saturated, saturated_rows.push_back(k);
  EXPECT_EQ(s.saturated_samples, saturated);
  EXPECT_GT(s.rejected_samples, saturated);
  const long guard = static_cast<long>(std::ceil(fs / s.cutoff_hz));
  for (long row : s.log_row)
    for (long bad : saturated_rows) ASSERT_GT(std::abs(row - bad), guard) << row;
  o.torque_limit = {9.5, 1, 1};
  EXPECT_THROW(ProcessLog(log, o, 10), std::invalid_argument);
}

TEST(EffectiveTorque, ShiftsAHeldTorqueByHalfAHoldPeriod) {
  ExperimentLog log = MakeLog(
      100, 1, 1, [](double t, int) { return t; }, [](double t, int) { return t; }, [](double t, int) { return 3 * t; });
  EXPECT_EQ(EffectiveTorque(log), log.u);
  log.zoh_period = 0.01;
  const Eigen::MatrixXd u = EffectiveTorque(log);
  EXPECT_DOUBLE_EQ(u(0, 0), 0);
  for (long k = 1; k < log.samples(); ++k) EXPECT_NEAR(u(k, 0), 3 * (log.t[static_cast<size_t>(k)] - 0.005), 1e-12);
  log.zoh_period = 0.03;  // one and a half rows
  EXPECT_NEAR(EffectiveTorque(log)(50, 0), 3 * (0.5 - 0.015), 1e-12);
}

TEST(ProcessLog, OptionsThatDoNotFitTheLogAreInputErrors) {
  const ExperimentLog log = MakeLog(
      100, 20, 1, [](double t, int) { return std::sin(t); }, [](double t, int) { return std::sin(t); },
      [](double, int) { return 0.0; });
  auto message = [&](const SignalOptions& o, int min_samples) {
    try {
      ProcessLog(log, o, min_samples);
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "synthetic.csv");
      return std::string(e.what());
    }
    return std::string("no error");
  };
  SignalOptions nyquist;
  nyquist.cutoff_hz = 50;
  EXPECT_NE(message(nyquist, 10).find("half the sample rate"), std::string::npos);
  SignalOptions window;
  window.t_start = 30;
  window.t_end = 40;
  EXPECT_NE(message(window, 10).find("window selects 0 rows"), std::string::npos);
  EXPECT_NE(message({}, 100000).find("too few samples"), std::string::npos);
  const ExperimentLog still = MakeLog(
      100, 20, 1, [](double, int) { return 0.3; }, [](double, int) { return 0.3; }, [](double, int) { return 0.0; });
  EXPECT_THROW(ProcessLog(still, {}, 10), InputError);
}

}  // namespace
}  // namespace rlfj::identify
