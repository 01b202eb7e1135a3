// IDIM-LS (identify/idim_ls.h) on logs with known truth: closed-loop
// simulations of the shipped excitation scenario (imi2, noise-free and with
// quantised, noisy encoders), a puma560 closed-loop simulation with gravity,
// and exact samples of eq. (1) for rank deficiency, bounds and outliers.
#include "identify/idim_ls.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "excitation_logs.h"
#include "identify/log_reader.h"
#include "identify/signal_processing.h"
#include "runtime/scenario.h"

namespace rlfj::identify {
namespace {

using testing::SimulateExcitationLog;
using testing::TempDir;
using testing::WriteExactSampleLog;

// (θ_b, J, B, K_m) of the plant that was simulated: computed here from the
// plant parameters, not by the code under test.
Eigen::VectorXd Truth(const RobotModel& robot, const PlantParameters& p) {
  const int n = robot.dof, p_b = robot.num_base_params;
  Eigen::VectorXd x(p_b + 3 * n);
  robot.f.base_parameters(p.theta.data(), x.data());
  for (int i = 0; i < n; ++i) {
    x[p_b + i] = p.J[static_cast<size_t>(i)];
    x[p_b + n + i] = p.B[static_cast<size_t>(i)];
    x[p_b + 2 * n + i] = p.K_m[static_cast<size_t>(i)];
  }
  return x;
}

Identification Identify(const RobotModel& robot, const std::string& log_path) {
  const ExperimentLog log = ReadExperimentLog(log_path, robot.dof);
  return IdentifyIdimLs(robot, ProcessLog(log, {}, MinIdimSamples(robot)), {});
}

double MaxRelativeError(const Identification& id, const Eigen::VectorXd& truth) {
  double worst = 0;
  for (int j = 0; j < truth.size(); ++j) worst = std::max(worst, std::abs(id.value[j] - truth[j]) / std::abs(truth[j]));
  return worst;
}

// The shipped excitation scenario, shortened to 30 s.
Scenario ImiExcitation() {
  Scenario s = LoadScenario("scenarios/excitation_imi2.yaml");
  s.options.t_final = 30;
  return s;
}

TEST(IdimLs, NoiseFreeImi2ClosedLoopLogIsWithinOnePercent) {
  const Scenario s = ImiExcitation();
  const TempDir tmp("idim_clean");
  const std::string log = tmp.path() + "/log.csv";
  ASSERT_TRUE(SimulateExcitationLog(s, log).ok);
  const Identification id = Identify(*s.robot, log);
  const Eigen::VectorXd truth = Truth(*s.robot, s.plant);
  for (int j = 0; j < truth.size(); ++j) {
    EXPECT_NEAR(id.value[j], truth[j], 0.01 * std::abs(truth[j])) << id.layout.names[static_cast<size_t>(j)];
    EXPECT_FALSE(id.at_bound[static_cast<size_t>(j)]);
  }
  // Measured: worst 1.6e-5 (b5). Noise-free data leave only the filter's and
  // the differences' errors, so the bound is far tighter than the target.
  EXPECT_LT(MaxRelativeError(id, truth), 1e-4);
  EXPECT_GT(id.condition_number, 1);
  EXPECT_LT(id.condition_number, 100);
  EXPECT_EQ(id.mass_matrix.not_positive_definite, 0);
  EXPECT_GT(id.mass_matrix.samples, 100);
}

TEST(IdimLs, QuantisedNoisySampledDataImi2LogIsWithinFivePercent) {
  Scenario s = ImiExcitation();
  s.options.mode = SimulationMode::kSampledData;
  s.options.sample_rate = 2500;
  s.options.output_interval = 1.0 / 2500;
  s.options.measurement.link_counts_per_rev = 20000;
  s.options.measurement.motor_counts_per_rev = 20000;
  s.options.measurement.link_noise_std = 1e-4;
  s.options.measurement.motor_noise_std = 1e-4;
  s.options.measurement.noise_seed = 7;
  const TempDir tmp("idim_noisy");
  const std::string log = tmp.path() + "/log.csv";
  ASSERT_TRUE(SimulateExcitationLog(s, log).ok);
  // The reader picks the measured columns of a sampled-data log.
  const ExperimentLog read = ReadExperimentLog(log, 2);
  EXPECT_EQ(read.q_columns, (std::vector<std::string>{"q_meas1", "q_meas2"}));
  EXPECT_EQ(read.q_m_columns, (std::vector<std::string>{"q_m_meas1", "q_m_meas2"}));
  EXPECT_NEAR(read.zoh_period, 1.0 / 2500, 1e-12);  // no meta.json: the row interval

  const Identification id = Identify(*s.robot, log);
  const Eigen::VectorXd truth = Truth(*s.robot, s.plant);
  for (int j = 0; j < truth.size(); ++j) {
    const std::string& name = id.layout.names[static_cast<size_t>(j)];
    EXPECT_NEAR(id.value[j], truth[j], 0.05 * std::abs(truth[j])) << name;
    // The covariance's standard deviations describe the actual errors
    // (measured: all within 1.1 σ).
    EXPECT_GT(id.std_dev[j], 0) << name;
    EXPECT_LT(std::abs(id.value[j] - truth[j]), 6 * id.std_dev[j]) << name;
  }
  EXPECT_LT(MaxRelativeError(id, truth), 0.005);  // measured: 0.03 % (b4)
}

// PUMA 560 with gravity, flexible joints, a closed-loop simulation (20 s at
// 1 kHz): every base parameter within 2 %. 16 of the 42 true base
// parameters are 0 for the Corke–Armstrong data (e.g. xy4): for those the
// relative error is undefined, and the test bounds their share of the link
// torques instead: max over joints i of rms_k(Y_ij θ̂_j) / rms_k(τ_i) <= 2 %.
TEST(IdimLs, Puma560WithGravityClosedLoopBaseParametersWithinTwoPercent) {
  // The shipped excitation, first 20 s logged at 1 kHz.
  Scenario s = LoadScenario("scenarios/excitation_puma560.yaml");
  s.options.t_final = 20;
  s.options.output_interval = 1e-3;
  const TempDir tmp("idim_puma");
  const std::string path = tmp.path() + "/log.csv";
  ASSERT_TRUE(SimulateExcitationLog(s, path).ok);
  const RobotModel& robot = *s.robot;
  const ExperimentLog log = ReadExperimentLog(path, robot.dof);
  const ProcessedSignals sig = ProcessLog(log, {}, MinIdimSamples(robot));
  const Identification id = IdentifyIdimLs(robot, sig, {});
  const Eigen::VectorXd truth = Truth(robot, s.plant);
  const int n = robot.dof, p_b = robot.num_base_params;

  // Link torques and per-parameter contributions at the identification samples.
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMajor Y(n, p_b);
  Eigen::VectorXd tau2 = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd col2 = Eigen::MatrixXd::Zero(n, p_b);
  for (int k = 0; k < sig.samples(); ++k) {
    const Eigen::VectorXd q = sig.q.row(k).transpose(), qd = sig.qd.row(k).transpose(),
                          qdd = sig.qdd.row(k).transpose();
    robot.f.regressor(q.data(), qd.data(), qdd.data(), Y.data());
    tau2 += (Y * truth.head(p_b)).cwiseAbs2();
    col2 += Y.cwiseAbs2();
  }
  int zero = 0;
  for (int j = 0; j < truth.size(); ++j) {
    const std::string& name = id.layout.names[static_cast<size_t>(j)];
    if (truth[j] != 0) {
      EXPECT_NEAR(id.value[j], truth[j], 0.02 * std::abs(truth[j])) << name;  // measured: at most 0.61 % (K_m6)
    } else {
      ++zero;
      double share = 0;
      for (int i = 0; i < n; ++i)
        share = std::max(share, std::sqrt(col2(i, j)) * std::abs(id.value[j]) / std::sqrt(tau2[i]));
      EXPECT_LT(share, 0.02) << name;  // measured: at most 1.3e-5
    }
  }
  EXPECT_EQ(zero, 16);
  EXPECT_EQ(id.mass_matrix.not_positive_definite, 0);
}

// The imi2 regressor with q2 ≡ 0: Y = [[q̈1, 0, 2q̈1, q̇1, 0], [0, q̈1, q̈1, 0,
// 0]]: the t5 column vanishes and t3 = 2 t1 + t2 column-wise, so b1, b2, b3
// and b5 are not identifiable (J, B, K_m of both joints still are).
TEST(IdimLs, RankDeficientLogNamesTheParametersItCannotIdentify) {
  const RobotModel& robot = FindRobot("imi2");
  const FourierTrajectory q_link1_only(0.6283185307179586,
                                       {{0.0, {0.5, -0.3, 0.2, 0.1}, {0.2, 0.15, -0.1, 0.05}}, {0.0, {}, {}}});
  const TempDir tmp("idim_rank");
  const std::string path = tmp.path() + "/log.csv";
  WriteExactSampleLog(robot, TrueParameters(robot), q_link1_only, 20, 500, path);
  try {
    Identify(robot, path);
    FAIL() << "expected NotIdentifiableError";
  } catch (const NotIdentifiableError& e) {
    EXPECT_EQ(e.parameters(), (std::vector<std::string>{"b1", "b2", "b3", "b5"}));
    EXPECT_EQ(e.file(), path);
    const std::string what = e.what();
    EXPECT_NE(what.find("not identifiable"), std::string::npos) << what;
    EXPECT_NE(what.find("b5 (t5)"), std::string::npos) << what;
  }
}

// A plant whose link-2 friction is negative (not physical): the bound keeps
// the estimate at 0 and says so.
TEST(IdimLs, LinkFrictionIsBoundedBelowByZero) {
  const RobotModel& robot = FindRobot("imi2");
  PlantParameters p = TrueParameters(robot);
  p.theta[4] = -0.05;
  const FourierTrajectory q(0.6283185307179586, {{0.0, {0.5, -0.3, 0.2, 0.1, -0.08}, {0.2, 0.15, -0.1, 0.05, 0.04}},
                                                 {0.3, {0.4, 0.25, -0.15, 0.1, 0.06}, {-0.3, 0.1, 0.12, -0.08, 0.05}}});
  const TempDir tmp("idim_bound");
  const std::string path = tmp.path() + "/log.csv";
  WriteExactSampleLog(robot, p, q, 20, 500, path);
  const Identification id = Identify(robot, path);
  const ParameterLayout& l = id.layout;
  EXPECT_EQ(l.lower_bounds[4], 0.0);
  EXPECT_TRUE(id.at_bound[4]);
  EXPECT_GE(id.value[4], 0.0);
  EXPECT_LT(id.value[4], 1e-9);
  for (int j = 0; j < l.size(); ++j) {
    if (j == 4) continue;
    EXPECT_FALSE(id.at_bound[static_cast<size_t>(j)]) << l.names[static_cast<size_t>(j)];
  }
}

// Torque spikes (50 N m for 2 ms, every 2 s) in an exact log: least squares
// follows them, the Huber loss does not.
TEST(IdimLs, HuberLossResistsTorqueOutliers) {
  const RobotModel& robot = FindRobot("imi2");
  const FourierTrajectory q(0.6283185307179586, {{0.0, {0.5, -0.3, 0.2, 0.1, -0.08}, {0.2, 0.15, -0.1, 0.05, 0.04}},
                                                 {0.3, {0.4, 0.25, -0.15, 0.1, 0.06}, {-0.3, 0.1, 0.12, -0.08, 0.05}}});
  const TempDir tmp("idim_huber");
  const std::string path = tmp.path() + "/log.csv";
  WriteExactSampleLog(robot, TrueParameters(robot), q, 40, 1000, path);
  ExperimentLog log = ReadExperimentLog(path, robot.dof);
  for (long k = 1000; k < log.samples(); k += 2000)
    for (long j = k; j < k + 2; ++j) log.u(j, 1) += 50;
  const ProcessedSignals sig = ProcessLog(log, {}, MinIdimSamples(robot));
  const Eigen::VectorXd truth = Truth(robot, TrueParameters(robot));
  const double ls = MaxRelativeError(IdentifyIdimLs(robot, sig, {}), truth);
  IdimOptions huber;
  huber.huber_delta = 1.345;
  const double robust = MaxRelativeError(IdentifyIdimLs(robot, sig, huber), truth);
  EXPECT_GT(ls, 0.01);      // measured: 7.6 %
  EXPECT_LT(robust, 0.01);  // measured: 0.43 %
  EXPECT_LT(robust, ls / 3);
}

TEST(IdimLs, TooFewSamplesIsAnInputError) {
  const RobotModel& robot = FindRobot("imi2");
  const FourierTrajectory q(0.6283185307179586, {{0.0, {0.5}, {0.2}}, {0.3, {0.4}, {-0.3}}});
  const TempDir tmp("idim_few");
  const std::string path = tmp.path() + "/log.csv";
  WriteExactSampleLog(robot, TrueParameters(robot), q, 20, 500, path);
  SignalOptions o;
  o.decimation = 400;  // 20 samples
  const ProcessedSignals sig = ProcessLog(ReadExperimentLog(path, 2), o, 1);
  try {
    IdentifyIdimLs(robot, sig, {});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("too few samples"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rlfj::identify
