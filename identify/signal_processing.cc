#include "identify/signal_processing.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <unsupported/Eigen/FFT>

#include "core/input_error.h"

namespace rlfj::identify {

ButterworthLowPass::ButterworthLowPass(int order, double cutoff_hz, double sample_rate_hz)
    : order_(order), cutoff_hz_(cutoff_hz), sample_rate_hz_(sample_rate_hz) {
  if (order < 1 || order > 12) throw std::invalid_argument("Butterworth order must be 1..12");
  if (!(sample_rate_hz > 0) || !(cutoff_hz > 0) || !(cutoff_hz < sample_rate_hz / 2))
    throw std::invalid_argument("Butterworth cut-off must be between 0 and half the sample rate");
  // Bilinear transform s = (1/K)(1 − z⁻¹)/(1 + z⁻¹) with K = tan(π f_c/f_s),
  // which maps the analogue cut-off exactly onto f_c.
  const double K = std::tan(std::numbers::pi * cutoff_hz / sample_rate_hz);
  for (int k = 0; k < order / 2; ++k) {
    // Pole pair k of the analogue prototype: s² + s/Q + 1, 1/Q = 2 sin((2k+1)π/(2N)).
    const double inv_Q = 2 * std::sin((2 * k + 1) * std::numbers::pi / (2.0 * order));
    const double norm = 1 / (1 + K * inv_Q + K * K);
    const double b0 = K * K * norm;
    sections_.push_back({b0, 2 * b0, b0, 2 * (K * K - 1) * norm, (1 - K * inv_Q + K * K) * norm});
  }
  if (order % 2 == 1) {  // the real pole s = −1
    const double b0 = K / (1 + K);
    sections_.push_back({b0, b0, 0, (K - 1) / (K + 1), 0});
  }
}

void ButterworthLowPass::Run(std::vector<double>* x) const {
  if (x->empty()) return;
  for (const Section& s : sections_) {
    // Transposed direct form II, started in the steady state for a constant
    // input x(0) (DC gain 1, so y = x(0)): z2 = (b2 − a2) x0, z1 = (1 − b0) x0.
    const double x0 = (*x)[0];
    double z1 = (1 - s.b0) * x0, z2 = (s.b2 - s.a2) * x0;
    for (double& v : *x) {
      const double in = v;
      const double y = s.b0 * in + z1;
      z1 = s.b1 * in - s.a1 * y + z2;
      z2 = s.b2 * in - s.a2 * y;
      v = y;
    }
  }
}

std::vector<double> ButterworthLowPass::FiltFilt(std::span<const double> x, int padding) const {
  const long N = static_cast<long>(x.size());
  if (padding < 0 || padding >= N) throw std::invalid_argument("FiltFilt: padding must be in [0, size)");
  std::vector<double> ext;
  ext.reserve(static_cast<size_t>(N + 2 * padding));
  for (long k = padding; k >= 1; --k) ext.push_back(2 * x[0] - x[static_cast<size_t>(k)]);
  ext.insert(ext.end(), x.begin(), x.end());
  for (long k = 1; k <= padding; ++k)
    ext.push_back(2 * x[static_cast<size_t>(N - 1)] - x[static_cast<size_t>(N - 1 - k)]);
  Run(&ext);
  std::reverse(ext.begin(), ext.end());
  Run(&ext);
  std::reverse(ext.begin(), ext.end());
  return std::vector<double>(ext.begin() + padding, ext.begin() + padding + N);
}

double ButterworthLowPass::FiltFiltGain(double frequency_hz) const {
  const std::complex<double> z1 = std::polar(1.0, -2 * std::numbers::pi * frequency_hz / sample_rate_hz_);
  std::complex<double> h = 1;
  for (const Section& s : sections_) h *= (s.b0 + s.b1 * z1 + s.b2 * z1 * z1) / (1.0 + s.a1 * z1 + s.a2 * z1 * z1);
  return std::norm(h);
}

void CentralDifferences(std::span<const double> x, double T, std::vector<double>* xd, std::vector<double>* xdd) {
  const size_t N = x.size();
  if (N < 4) throw std::invalid_argument("CentralDifferences: need at least 4 samples");
  xd->resize(N);
  xdd->resize(N);
  for (size_t k = 1; k + 1 < N; ++k) {
    (*xd)[k] = (x[k + 1] - x[k - 1]) / (2 * T);
    (*xdd)[k] = (x[k + 1] - 2 * x[k] + x[k - 1]) / (T * T);
  }
  (*xd)[0] = (-3 * x[0] + 4 * x[1] - x[2]) / (2 * T);
  (*xd)[N - 1] = (3 * x[N - 1] - 4 * x[N - 2] + x[N - 3]) / (2 * T);
  (*xdd)[0] = (2 * x[0] - 5 * x[1] + 4 * x[2] - x[3]) / (T * T);
  (*xdd)[N - 1] = (2 * x[N - 1] - 5 * x[N - 2] + 4 * x[N - 3] - x[N - 4]) / (T * T);
}

double ExcitationBandwidth(const Eigen::MatrixXd& signals, double sample_rate_hz, double energy_fraction) {
  const long N = signals.rows();
  if (N < 4) return 0;
  size_t M = 1;
  while (M < static_cast<size_t>(N)) M *= 2;
  Eigen::FFT<double> fft;
  double band = 0;
  // Least-squares line through each column: the trend of a drifting joint
  // would otherwise look like low-frequency energy.
  const Eigen::VectorXd k = Eigen::VectorXd::LinSpaced(N, 0, static_cast<double>(N - 1));
  const double k_mean = k.mean();
  const double k_var = (k.array() - k_mean).square().sum();
  for (long c = 0; c < signals.cols(); ++c) {
    const Eigen::VectorXd x = signals.col(c);
    const double x_mean = x.mean();
    const double slope = ((k.array() - k_mean) * (x.array() - x_mean)).sum() / k_var;
    std::vector<double> w(M, 0.0);
    double moved = 0;
    for (long j = 0; j < N; ++j) {
      const double hann =
          0.5 - 0.5 * std::cos(2 * std::numbers::pi * static_cast<double>(j) / static_cast<double>(N - 1));
      w[static_cast<size_t>(j)] = hann * (x[j] - x_mean - slope * (k[j] - k_mean));
      moved = std::max(moved, std::abs(w[static_cast<size_t>(j)]));
    }
    // A joint that does not move has no band (rounding of the detrending is not motion).
    if (!(moved > 1e-12 * (x.cwiseAbs().maxCoeff() + 1e-300))) continue;
    std::vector<std::complex<double>> X;
    fft.fwd(X, w);
    std::vector<double> power(M / 2 + 1);
    double total = 0;
    for (size_t j = 0; j <= M / 2; ++j) total += power[j] = std::norm(X[j]);
    double cumulative = 0;
    for (size_t j = 0; j <= M / 2; ++j) {
      cumulative += power[j];
      if (cumulative >= energy_fraction * total) {
        band = std::max(band, static_cast<double>(j) * sample_rate_hz / static_cast<double>(M));
        break;
      }
    }
  }
  return band;
}

Eigen::MatrixXd EffectiveTorque(const ExperimentLog& log) {
  Eigen::MatrixXd u = log.u;
  if (!(log.zoh_period > 0)) return u;
  const double shift = 0.5 * log.zoh_period / log.sample_period;  // in rows
  const long whole = static_cast<long>(std::floor(shift));
  const double frac = shift - static_cast<double>(whole);
  for (long k = 0; k < log.samples(); ++k) {
    const long j = k - whole;  // t_k − shift lies between rows j − 1 and j
    if (j - 1 >= 0) u.row(k) = (1 - frac) * log.u.row(j) + frac * log.u.row(j - 1);
  }
  return u;
}

namespace {

// The rows [first, first + count) of the log inside [t_start, t_end].
struct Window {
  long first = 0, count = 0;
};

Window SelectWindow(const ExperimentLog& log, const SignalOptions& o) {
  const bool to_end = o.t_end <= o.t_start;
  long first = 0, last = log.samples() - 1;
  while (first < log.samples() && log.t[static_cast<size_t>(first)] < o.t_start) ++first;
  if (!to_end)
    while (last >= 0 && log.t[static_cast<size_t>(last)] > o.t_end) --last;
  const long N = last - first + 1;
  if (N < kMinLogSamples)
    throw InputError(log.file, 0, "",
                     "the time window selects " + std::to_string(std::max(0L, N)) + " rows of a log from t = " +
                         std::to_string(log.t.front()) + " to " + std::to_string(log.t.back()) + " s");
  return {first, N};
}

// The cut-off: given, or cutoff_factor × the excitation bandwidth of q and
// q_m (capped at fs/4: well below Nyquist, so that the differences and the
// decimation stay exact). Sets out->cutoff_hz and out->bandwidth_hz.
void ChooseCutoff(const std::string& file, const Eigen::MatrixXd& q, const Eigen::MatrixXd& q_m, double fs,
                  const SignalOptions& o, ProcessedSignals* out) {
  if (o.cutoff_hz > 0) {
    if (!(o.cutoff_hz < fs / 2))
      throw InputError(file, 0, "",
                       "filter cut-off " + std::to_string(o.cutoff_hz) + " Hz is not below half the sample rate (" +
                           std::to_string(fs / 2) + " Hz)");
    out->cutoff_hz = o.cutoff_hz;
    return;
  }
  Eigen::MatrixXd both(q.rows(), 2 * q.cols());
  both << q, q_m;
  out->bandwidth_hz = ExcitationBandwidth(both, fs, o.band_energy);
  if (!(out->bandwidth_hz > 0)) throw InputError(file, 0, "", "no joint moves in the log: there is nothing to identify");
  out->cutoff_hz = std::min(o.cutoff_factor * out->bandwidth_hz, fs / 4);
}

// Rows within 1/f_c of a torque near its limit (1 = rejected). Sets
// out->saturated_samples and out->rejected_samples.
std::vector<char> RejectNearSaturation(const Eigen::MatrixXd& u, double fs, const SignalOptions& o,
                                       ProcessedSignals* out) {
  const long N = u.rows();
  const int n = static_cast<int>(u.cols());
  std::vector<char> reject(static_cast<size_t>(N), 0);
  if (o.torque_limit.empty()) return reject;
  if (o.torque_limit.size() != 1 && static_cast<int>(o.torque_limit.size()) != n)
    throw std::invalid_argument("torque limit: give one value or one per joint (" + std::to_string(n) + ")");
  const long guard = static_cast<long>(std::ceil(fs / out->cutoff_hz));
  for (long k = 0; k < N; ++k) {
    bool saturated = false;
    for (int i = 0; i < n; ++i) {
      const double limit = o.torque_limit.size() == 1 ? o.torque_limit[0] : o.torque_limit[static_cast<size_t>(i)];
      saturated = saturated || std::abs(u(k, i)) >= (1 - o.saturation_margin) * limit;
    }
    if (!saturated) continue;
    ++out->saturated_samples;
    for (long j = std::max(0L, k - guard); j <= std::min(N - 1, k + guard); ++j) reject[static_cast<size_t>(j)] = 1;
  }
  out->rejected_samples = std::count(reject.begin(), reject.end(), 1);
  return reject;
}

// The kept window rows: inside the edges, not rejected, on the decimation
// grid; InputError when fewer than min_samples remain.
std::vector<long> KeptRows(const std::string& file, long N, const std::vector<char>& reject, int min_samples,
                           const ProcessedSignals& out) {
  std::vector<long> keep;
  for (long k = out.edge_samples; k < N - out.edge_samples; k += out.decimation)
    if (!reject[static_cast<size_t>(k)]) keep.push_back(k);
  const int K = static_cast<int>(keep.size());
  if (K < min_samples)
    throw InputError(file, 0, "",
                     "too few samples: " + std::to_string(K) + " remain after discarding " +
                         std::to_string(out.edge_samples) + " rows at each end (filter transients, cut-off " +
                         std::to_string(out.cutoff_hz) + " Hz), " + std::to_string(out.rejected_samples) +
                         " near saturation and decimating by " + std::to_string(out.decimation) + "; at least " +
                         std::to_string(min_samples) + " are needed (a longer log or a smaller --decimation)");
  return keep;
}

// Filters q, q_m and u of the window forward and backward, differentiates q
// and q_m, and keeps the rows `keep`.
void FilterAndDifferentiate(const Eigen::MatrixXd& q, const Eigen::MatrixXd& q_m, const Eigen::MatrixXd& u,
                            const std::vector<long>& keep, double T, const ButterworthLowPass& filter, int padding,
                            ProcessedSignals* out) {
  const long N = q.rows();
  const int n = static_cast<int>(q.cols()), K = static_cast<int>(keep.size());
  for (Eigen::MatrixXd* m : {&out->q, &out->qd, &out->qdd, &out->q_m, &out->q_md, &out->q_mdd, &out->u})
    m->resize(K, n);
  std::vector<double> col(static_cast<size_t>(N)), d1, d2;
  // Column i of x minus its first value x0, filtered (the filter is linear
  // and has unit DC gain, so x0 is added back to positions only). The
  // differences then see no offset: a joint held still at q0 has exactly
  // zero velocity and acceleration, where differencing filtered q0 + 0 would
  // leave rounding noise of order 1e-16 q0 / T² that column scaling would
  // blow up to unit norm and hide from the rank test.
  auto filter_column = [&](const Eigen::MatrixXd& x, int i, double* x0) {
    *x0 = x(0, i);
    for (long k = 0; k < N; ++k) col[static_cast<size_t>(k)] = x(k, i) - *x0;
    return filter.FiltFilt(col, padding);
  };
  double x0 = 0;
  for (int i = 0; i < n; ++i) {
    const std::vector<double> qf = filter_column(q, i, &x0);
    CentralDifferences(qf, T, &d1, &d2);
    for (int j = 0; j < K; ++j) {
      const size_t k = static_cast<size_t>(keep[static_cast<size_t>(j)]);
      out->q(j, i) = x0 + qf[k], out->qd(j, i) = d1[k], out->qdd(j, i) = d2[k];
    }
    const std::vector<double> q_mf = filter_column(q_m, i, &x0);
    CentralDifferences(q_mf, T, &d1, &d2);
    for (int j = 0; j < K; ++j) {
      const size_t k = static_cast<size_t>(keep[static_cast<size_t>(j)]);
      out->q_m(j, i) = x0 + q_mf[k], out->q_md(j, i) = d1[k], out->q_mdd(j, i) = d2[k];
    }
    std::vector<double> uf = filter_column(u, i, &x0);
    for (double& v : uf) v += x0;
    for (int j = 0; j < K; ++j) out->u(j, i) = uf[static_cast<size_t>(keep[static_cast<size_t>(j)])];
  }
}

}  // namespace

ProcessedSignals ProcessLog(const ExperimentLog& log, const SignalOptions& o, int min_samples) {
  ProcessedSignals out;
  out.file = log.file;
  out.filter_order = o.filter_order;
  out.sample_rate_hz = 1 / log.sample_period;
  const double fs = out.sample_rate_hz, T = log.sample_period;

  const Window w = SelectWindow(log, o);
  const long N = w.count;
  out.window_samples = N;
  auto window = [&](const Eigen::MatrixXd& m) { return Eigen::MatrixXd(m.middleRows(w.first, N)); };
  const Eigen::MatrixXd q = window(log.q), q_m = window(log.q_m);
  const Eigen::MatrixXd u = window(EffectiveTorque(log));

  ChooseCutoff(log.file, q, q_m, fs, o, &out);
  const ButterworthLowPass filter(o.filter_order, out.cutoff_hz, fs);
  out.edge_samples = static_cast<long>(std::ceil(o.edge_cutoff_periods * fs / out.cutoff_hz));
  const int padding = static_cast<int>(std::min(out.edge_samples, N - 1));
  out.decimation =
      o.decimation > 0 ? o.decimation : std::max(1, static_cast<int>(std::floor(fs / (10 * out.cutoff_hz))));

  const std::vector<char> reject = RejectNearSaturation(u, fs, o, &out);
  const std::vector<long> keep = KeptRows(log.file, N, reject, min_samples, out);
  const size_t K = keep.size();
  out.t.resize(K);
  out.log_row.resize(K);
  for (size_t j = 0; j < K; ++j) {
    out.log_row[j] = w.first + keep[j];
    out.t[j] = log.t[static_cast<size_t>(w.first + keep[j])];
  }
  FilterAndDifferentiate(q, q_m, u, keep, T, filter, padding, &out);
  return out;
}

}  // namespace rlfj::identify
