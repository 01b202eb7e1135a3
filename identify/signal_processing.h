#ifndef RLFJ_IDENTIFY_SIGNAL_PROCESSING_H_
#define RLFJ_IDENTIFY_SIGNAL_PROCESSING_H_

#include <Eigen/Core>
#include <span>
#include <string>
#include <vector>

#include "identify/log_reader.h"

namespace rlfj::identify {

// Digital Butterworth low-pass filter as a cascade of second-order sections
// (and one first-order section for odd orders), designed by the bilinear
// transform with the cut-off pre-warped. Sections instead of one transfer
// function because the cut-offs used here are ~1e-3 of the sample rate, where
// the coefficients of a single high-order polynomial lose most of their
// digits.
class ButterworthLowPass {
 public:
  // Throws std::invalid_argument unless 1 <= order <= 12 and
  // 0 < cutoff_hz < sample_rate_hz / 2.
  ButterworthLowPass(int order, double cutoff_hz, double sample_rate_hz);

  int order() const { return order_; }
  double cutoff_hz() const { return cutoff_hz_; }

  // Zero-phase filtering: the signal is run through the filter forwards and
  // then backwards, so the phase cancels and the amplitude response is |H|²
  // (FiltFiltGain). The ends are extended by odd reflection (x(−k) =
  // 2x(0) − x(k)) over `padding` samples and each section starts in its steady
  // state for the first value, which keeps the start-up transients small; the
  // caller still discards the first and last samples (see ProcessLog).
  // Requires x.size() > padding.
  std::vector<double> FiltFilt(std::span<const double> x, int padding) const;

  // |H(e^{iωT})|² at `frequency_hz`: the gain of FiltFilt. For the analogue
  // prototype this is 1/(1 + (f/f_c)^{2·order}).
  double FiltFiltGain(double frequency_hz) const;

 private:
  struct Section {
    double b0, b1, b2, a1, a2;  // y = b0 x + z1; z1' = b1 x − a1 y + z2; z2' = b2 x − a2 y
  };
  void Run(std::vector<double>* x) const;

  int order_;
  double cutoff_hz_, sample_rate_hz_;
  std::vector<Section> sections_;
};

// First and second derivatives of a uniformly sampled signal by central
// differences, ẋ_k = (x_{k+1} − x_{k−1})/(2T) and ẍ_k = (x_{k+1} − 2x_k +
// x_{k−1})/T², one-sided (second order) at the two ends. Their relative error
// for a sinusoid of frequency f is (2πfT)²/6 and (2πfT)²/12: 1e-6 for f = 1 Hz
// at 2.5 kHz, so the differences add nothing measurable to the error of a
// band-limited signal.
void CentralDifferences(std::span<const double> x, double T, std::vector<double>* xd, std::vector<double>* xdd);

// The excitation bandwidth of the columns of `signals` (sampled at
// sample_rate_hz): the smallest frequency below which `energy_fraction` of the
// energy of every column lies, after removing each column's mean and linear
// trend and applying a Hann window (periodogram zero-padded to a power of two).
double ExcitationBandwidth(const Eigen::MatrixXd& signals, double sample_rate_hz, double energy_fraction);

// The torque that acts at each row of the log: a torque held from t_k for
// log.zoh_period acts on average half a hold period later, so u at t_k is the
// logged torque at t_k − zoh/2 (linear interpolation between rows; rows with
// no predecessor keep their own value). Without this shift the torque of a
// sampled-data log lags q_m by zoh/2, which the fit absorbs into B and J
// (0.5 % and 0.3 % for the noisy imi2 example of the README). The log's
// torque when zoh_period is 0.
Eigen::MatrixXd EffectiveTorque(const ExperimentLog& log);

// How a log is turned into the samples of the identification equations.
struct SignalOptions {
  // Butterworth order; the filter is applied forward-backward (zero phase),
  // so the effective order is twice this.
  int filter_order = 4;
  // Cut-off of the position filter. 0: cutoff_factor × the excitation
  // bandwidth of q and q_m (ExcitationBandwidth with band_energy). The rule
  // follows common IDIM practice (cut-off 5–10 × the bandwidth of the
  // motion): at 1/10 of the cut-off the zero-phase gain of an order-4 filter
  // is 1 − 1e-8, so the filter leaves the excitation intact while the
  // differentiated noise, whose power grows as f_c^5 for q̈, stays small.
  double cutoff_hz = 0;
  double cutoff_factor = 10;
  double band_energy = 0.999;
  // Samples kept per second after filtering are sample_rate / decimation.
  // 0: the largest integer decimation that keeps 10 × cutoff samples per
  // second (the filtered signals have nothing left above twice the cut-off:
  // −48 dB at order 4, so nothing aliases).
  int decimation = 0;
  // Part of the log to use (seconds; t_end <= t_start means to the end).
  double t_start = -1e300, t_end = 1e300;
  // Samples near torque saturation are rejected: where |u_i| >=
  // (1 − saturation_margin)·torque_limit_i for some joint, and within one
  // filter settling time (1/cutoff) of such a sample, whose filtered values it
  // affects. One value applies to every joint; empty: no limit.
  std::vector<double> torque_limit;
  double saturation_margin = 0.02;
  // Seconds discarded at each end after filtering (filter start-up
  // transients): edge_cutoff_periods / cutoff.
  double edge_cutoff_periods = 3;
};

// The log after filtering, differentiation, decimation and rejection: the
// signals of the identification equations at the kept samples.
struct ProcessedSignals {
  std::string file;
  std::vector<double> t;             // K kept sample times
  std::vector<long> log_row;         // their rows in the log
  Eigen::MatrixXd q, qd, qdd;        // K × n: filtered q and its derivatives
  Eigen::MatrixXd q_m, q_md, q_mdd;  // K × n: filtered q_m and its derivatives
  Eigen::MatrixXd u;                 // K × n: u through the same filter (parallel filtering)
  double sample_rate_hz = 0;         // of the log
  double bandwidth_hz = 0;           // measured excitation bandwidth (0 when cutoff was given)
  double cutoff_hz = 0;              // filter cut-off used
  int filter_order = 0;
  int decimation = 0;
  long window_samples = 0;     // log rows in [t_start, t_end]
  long edge_samples = 0;       // rows discarded at each end of the window
  long saturated_samples = 0;  // rows at or near saturation (before decimation)
  long rejected_samples = 0;   // rows rejected for saturation incl. the guard band

  int samples() const { return static_cast<int>(t.size()); }
  int dof() const { return static_cast<int>(q.cols()); }
};

// Zero-phase low-pass of q and q_m (ButterworthLowPass::FiltFilt), central
// differences for q̇, q̈, q̇_m, q̈_m, the same filter on u (so that both sides
// of the linear actuator equation see the same filter, and the link equation
// sees it on signals that have no content above the cut-off), then the edge
// samples and the samples near saturation are dropped and the rest decimated.
// Throws rlfj::InputError naming the log for options that do not fit it
// (window outside the log, cut-off at or above Nyquist) and for too few
// samples left (fewer than min_samples).
ProcessedSignals ProcessLog(const ExperimentLog& log, const SignalOptions& options, int min_samples);

}  // namespace rlfj::identify

#endif  // RLFJ_IDENTIFY_SIGNAL_PROCESSING_H_
