// The PSFB's final estimates mapped back to J, B, K_m (identify/adaptive_estimates.h).
#include "identify/adaptive_estimates.h"

#include <gtest/gtest.h>

#include <cmath>

#include "runtime/psfb_gains.h"

namespace rlfj::identify {
namespace {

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
  const AdaptiveEstimates a = ReadAdaptiveEstimates(LogWithEstimates(truth.theta_L, truth.theta_f));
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
  const AdaptiveEstimates none = ReadAdaptiveEstimates(LogWithEstimates({}, {}));
  EXPECT_FALSE(none.has_theta_L);
  EXPECT_FALSE(none.has_theta_f);
  // θ̂_L incomplete (5 of 6), θ̂_f with a non-positive estimate of 1/J2.
  const AdaptiveEstimates a = ReadAdaptiveEstimates(LogWithEstimates({1, 2, 3, 4, 5}, {0.5, 60, 0.4, 4, 90, -1}));
  EXPECT_FALSE(a.has_theta_L);
  ASSERT_TRUE(a.has_theta_f);
  EXPECT_DOUBLE_EQ(a.J_f[0], 2.5);
  EXPECT_DOUBLE_EQ(a.B_f[0], 1.25);
  EXPECT_DOUBLE_EQ(a.K_m_f[0], 150);
  EXPECT_TRUE(std::isnan(a.J_f[1]));
  ExperimentLog nan = LogWithEstimates({1, 2, 3, 4, 5, 6}, {});
  nan.last_row.back() = std::nan("");
  EXPECT_FALSE(ReadAdaptiveEstimates(nan).has_theta_L);
}

}  // namespace
}  // namespace rlfj::identify
