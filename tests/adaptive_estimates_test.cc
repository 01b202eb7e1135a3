// The PSFB's final estimates mapped back to J, B, K_m (identify/adaptive_estimates.h).
#include "identify/adaptive_estimates.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

#include "excitation_logs.h"
#include "runtime/psfb_gains.h"
#include "runtime/scenario.h"

namespace rlfj::identify {
namespace {

namespace fs = std::filesystem;

// A two-joint log header with the generated state names and the estimates
// at their true values (runtime/psfb_gains.h's layout) in the last row.
ExperimentLog LogWithEstimates(const std::vector<double>& theta_L, const std::vector<double>& theta_f) {
  ExperimentLog log;
  log.t = {0, 1, 2};
  log.time_column = "t";
  log.q = Eigen::MatrixXd::Zero(3, 2);
  log.columns = {"t", "q1", "q2"};
  log.last_row = {2.5, 0, 0};  // the last line (after a dropped short interval)
  for (size_t k = 0; k < theta_L.size(); ++k) {
    log.columns.push_back("theta_L_hat[" + std::to_string(k) + "]");
    log.last_row.push_back(theta_L[k]);
  }
  for (size_t k = 0; k < theta_f.size(); ++k) {
    log.columns.push_back("theta_f_hat[" + std::to_string(k) + "]");
    log.last_row.push_back(theta_f[k]);
  }
  return log;
}

TEST(AdaptiveEstimates, MapsThetaLAndThetaFBackToJBKm) {
  const RobotModel& robot = FindRobot("imi2");
  const PsfbTruth truth = TruePsfbParameters(robot);
  const AdaptiveEstimates a =
      ReadAdaptiveEstimates(LogWithEstimates(truth.theta_L, truth.theta_f), robot.num_base_params);
  ASSERT_TRUE(a.has_theta_L);
  ASSERT_TRUE(a.has_theta_f);
  EXPECT_EQ(a.t, 2.5);
  for (int i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(a.J_L[i], robot.J[static_cast<size_t>(i)]);
    EXPECT_DOUBLE_EQ(a.B_L[i], robot.B[static_cast<size_t>(i)]);
    EXPECT_DOUBLE_EQ(a.K_m_L[i], robot.K_m[static_cast<size_t>(i)]);
    EXPECT_NEAR(a.J_f[i], robot.J[static_cast<size_t>(i)], 1e-14);
    EXPECT_NEAR(a.B_f[i], robot.B[static_cast<size_t>(i)], 1e-14);
    EXPECT_NEAR(a.K_m_f[i], robot.K_m[static_cast<size_t>(i)], 1e-12);
  }
}

TEST(AdaptiveEstimates, AbsentOrUnusableBlocks) {
  const AdaptiveEstimates none = ReadAdaptiveEstimates(LogWithEstimates({}, {}), 5);
  EXPECT_FALSE(none.has_theta_L);
  EXPECT_FALSE(none.has_theta_f);
  // θ̂_L incomplete (5 of 6), θ̂_f with a non-positive estimate of 1/J2.
  const AdaptiveEstimates a = ReadAdaptiveEstimates(LogWithEstimates({1, 2, 3, 4, 5}, {0.5, 60, 0.4, 4, 90, -1}), 5);
  EXPECT_FALSE(a.has_theta_L);
  ASSERT_TRUE(a.has_theta_f);
  EXPECT_DOUBLE_EQ(a.J_f[0], 2.5);
  EXPECT_DOUBLE_EQ(a.B_f[0], 1.25);
  EXPECT_DOUBLE_EQ(a.K_m_f[0], 150);
  EXPECT_TRUE(std::isnan(a.J_f[1]));
  ExperimentLog nan = LogWithEstimates({1, 2, 3, 4, 5, 6}, {});
  nan.last_row.back() = std::nan("");
  EXPECT_FALSE(ReadAdaptiveEstimates(nan, 5).has_theta_L);
}

// End to end through the simulator's log: the emk controller (estimates fixed
// at the truth, adaptation gains zero) logs Φ̂_v, θ̂_L, θ̂_f; mapped back they
// must be the description's θ_b, J, B, K_m (robots/imi2.yaml through the
// generated base-parameter map, not through runtime/psfb_gains), to the 15
// significant digits of the log.
TEST(AdaptiveEstimates, EmkRunMapsBackToTheDescriptionsParameters) {
  Scenario s = LoadScenario("scenarios/paper_imi2_tuned_emk.yaml");
  s.options.t_final = 0.5;
  const testing::TempDir tmp("adaptive_emk");
  const std::string path = tmp.path() + "/log.csv";
  ASSERT_TRUE(testing::SimulateExcitationLog(s, path).ok);
  const RobotModel& robot = *s.robot;
  const int n = robot.dof, p = robot.num_base_params;
  const AdaptiveEstimates a = ReadAdaptiveEstimates(ReadExperimentLog(path, n), p);
  ASSERT_TRUE(a.has_theta_L && a.has_theta_f && a.has_Phi_v);
  EXPECT_DOUBLE_EQ(a.t, 0.5);
  std::vector<double> theta_b(static_cast<size_t>(p));
  robot.f.base_parameters(robot.theta_true.data(), theta_b.data());
  ASSERT_EQ(a.Phi_v.rows(), p);
  ASSERT_EQ(a.Phi_v.cols(), n);
  const double tol = 1e-13;  // relative: two rounded 15-digit values per product
  for (int i = 0; i < n; ++i) {
    const size_t si = static_cast<size_t>(i);
    EXPECT_NEAR(a.J_L[i], robot.J[si], tol * robot.J[si]);
    EXPECT_NEAR(a.B_L[i], robot.B[si], tol * robot.B[si]);
    EXPECT_NEAR(a.K_m_L[i], robot.K_m[si], tol * robot.K_m[si]);
    EXPECT_NEAR(a.J_f[i], robot.J[si], tol * robot.J[si]);
    EXPECT_NEAR(a.B_f[i], robot.B[si], tol * robot.B[si]);
    EXPECT_NEAR(a.K_m_f[i], robot.K_m[si], tol * robot.K_m[si]);
    for (int j = 0; j < p; ++j) {
      const double truth = theta_b[static_cast<size_t>(j)];
      EXPECT_NEAR(a.theta_b(j, i), truth, tol * std::abs(truth)) << "block " << i << ", b" << j + 1;
      EXPECT_NEAR(a.Phi_v(j, i), truth / robot.K_m[si], tol * std::abs(truth / robot.K_m[si]));
    }
  }
}

// Without θ̂_L there is no K̂_m to scale Φ̂_v by; with it, block i is scaled
// by its own joint's K̂_mi.
TEST(AdaptiveEstimates, ThetaBFromPhiVUsesEachBlocksOwnKmEstimate) {
  auto with_phi = [](ExperimentLog log) {
    for (int k = 0; k < 4; ++k) {
      log.columns.push_back("Phi_v_hat[" + std::to_string(k) + "]");
      log.last_row.push_back(k + 1);
    }
    return log;
  };
  const ExperimentLog log = with_phi(LogWithEstimates({1, 2, 10, 3, 4, 20}, {}));
  const AdaptiveEstimates a = ReadAdaptiveEstimates(log, 2);
  ASSERT_TRUE(a.has_Phi_v);
  EXPECT_EQ(a.theta_b(0, 0), 10);  // K̂_m1 = 10 × Φ̂_v[0] = 1
  EXPECT_EQ(a.theta_b(1, 0), 20);
  EXPECT_EQ(a.theta_b(0, 1), 60);  // K̂_m2 = 20 × Φ̂_v[2] = 3
  EXPECT_EQ(a.theta_b(1, 1), 80);
  EXPECT_FALSE(ReadAdaptiveEstimates(log, 3).has_Phi_v);  // 6 columns needed
  const AdaptiveEstimates b = ReadAdaptiveEstimates(with_phi(LogWithEstimates({}, {})), 2);
  ASSERT_TRUE(b.has_Phi_v);
  EXPECT_FALSE(b.has_theta_L);
  EXPECT_TRUE(std::isnan(b.theta_b(0, 0)));
  EXPECT_EQ(b.Phi_v(1, 1), 4);
  EXPECT_FALSE(b.K_m_known);
  // A controller that knows K_m (the OFB): block i scaled by its K_mi; θ̂_L,
  // when the log has it, still wins; a K_m of the wrong size is ignored.
  const AdaptiveEstimates c = ReadAdaptiveEstimates(with_phi(LogWithEstimates({}, {})), 2, {100, 7});
  ASSERT_TRUE(c.K_m_known);
  EXPECT_EQ(c.theta_b(0, 0), 100);  // 100 × Φ̂_v[0] = 1
  EXPECT_EQ(c.theta_b(1, 1), 28);   // 7 × Φ̂_v[3] = 4
  const AdaptiveEstimates d = ReadAdaptiveEstimates(log, 2, {100, 7});
  EXPECT_FALSE(d.K_m_known);
  EXPECT_EQ(d.theta_b(0, 1), 60);
  EXPECT_FALSE(ReadAdaptiveEstimates(with_phi(LogWithEstimates({}, {})), 2, {100}).K_m_known);
}

// rlfj simulate records the generated controller's gains, defaults included,
// in meta.json; RunFolderKnownKm reads the K_m block back.
TEST(AdaptiveEstimates, KnownKmComesFromTheRunFoldersControllerGains) {
  const fs::path dir = fs::temp_directory_path() / "rlfj_known_km";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    std::ofstream meta(dir / "meta.json");
    meta << R"({"controller": {"name": "ofb", "gains": {"k_o": [1, 2], "K_m": [150, 18]}}})";
  }
  EXPECT_EQ(RunFolderKnownKm((dir / "log.csv").string()), (std::vector<double>{150, 18}));
  {
    std::ofstream meta(dir / "meta.json");
    meta << R"({"controller": {"name": "rigid_pd", "gains": {}}})";
  }
  EXPECT_TRUE(RunFolderKnownKm((dir / "log.csv").string()).empty());
  EXPECT_TRUE(RunFolderKnownKm((dir / "nowhere" / "log.csv").string()).empty());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rlfj::identify
