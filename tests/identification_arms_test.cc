// IDIM-LS (identify/idim_ls.h) on the shipped 6-DOF arm (robots/ur5e.yaml,
// model only: the excitation runs under rigid_pd): a short closed-loop,
// noise-free log of scenarios/excitation_ur5e.yaml identified to 1 %, and
// the rank diagnosis on a log with the base joint held still, whose
// unidentifiable parameters follow from the structure of eq. (4).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "excitation_logs.h"
#include "identify/idim_ls.h"
#include "identify/log_reader.h"
#include "identify/signal_processing.h"
#include "runtime/scenario.h"

namespace rlfj::identify {
namespace {

using testing::SimulateExcitationLog;
using testing::TempDir;
using testing::WriteExactSampleLog;
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// (θ_b, J, B, K_m) of the simulated plant, from its parameters (θ_b by the
// generated base-parameter map, not by the code under test).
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

// The shipped UR5e excitation, first 10 s (two periods of the trajectory)
// logged at 1 kHz, noise-free, identified to 1 % worst relative error. The
// UR5e description's inertia tensors are diagonal with the COMs on the DH
// axes, so 18 of its 42 base parameters are 0 (e.g. xy2, mx4): their
// relative error is undefined, and their share of the link torques is
// bounded instead, max over joints i of rms_k(Y_ij θ̂_j) / rms_k(τ_i).
TEST(IdentificationArms, Ur5eNoiseFreeClosedLoopLogIsWithinOnePercent) {
  Scenario s = LoadScenario("scenarios/excitation_ur5e.yaml");
  ASSERT_EQ(s.robot->dof, 6);
  ASSERT_EQ(s.options.mode, SimulationMode::kContinuous);
  s.options.t_final = 10;
  const TempDir tmp("arms_ur5e");
  const std::string path = tmp.path() + "/log.csv";
  ASSERT_TRUE(SimulateExcitationLog(s, path).ok);
  const RobotModel& robot = *s.robot;
  const ProcessedSignals sig = ProcessLog(ReadExperimentLog(path, robot.dof), {}, MinIdimSamples(robot));
  const Identification id = IdentifyIdimLs(robot, sig, {});
  const Eigen::VectorXd truth = Truth(robot, s.plant);
  const int n = robot.dof, p_b = robot.num_base_params;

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
  double worst = 0, worst_share = 0;
  for (int j = 0; j < truth.size(); ++j) {
    const std::string& name = id.layout.names[static_cast<size_t>(j)];
    EXPECT_FALSE(id.at_bound[static_cast<size_t>(j)]) << name;
    if (truth[j] != 0) {
      EXPECT_NEAR(id.value[j], truth[j], 0.01 * std::abs(truth[j])) << name;
      worst = std::max(worst, std::abs(id.value[j] - truth[j]) / std::abs(truth[j]));
    } else {
      ++zero;
      double share = 0;
      for (int i = 0; i < n; ++i)
        share = std::max(share, std::sqrt(col2(i, j)) * std::abs(id.value[j]) / std::sqrt(tau2[i]));
      EXPECT_LT(share, 0.01) << name;
      worst_share = std::max(worst_share, share);
    }
  }
  EXPECT_EQ(zero, 18);

  // The least-determined combination is the scale of joint 6: its link
  // torque is almost only friction (the flange's COM is on the axis, zz6 =
  // 3.7e-4 kg m^2), τ6 ≈ fv6 q̇6, so scaling fv6 and K_m6 by (1 + ε) leaves the
  // link equation unchanged and, with B6 lowered by ε fv6, changes the
  // actuator equation only by ε (zz6 (...) − fv6 δ̇6), since q̇_m6 ≈ q̇6. In
  // physical units, with K_m6's coefficient 1: (+fv6/K_m6 b42, −fv6/K_m6 B6,
  // +1 K_m6).
  ASSERT_FALSE(id.weakest.empty());
  const WeakDirection& w = id.weakest[0];
  ASSERT_EQ(w.names, (std::vector<std::string>{"b42", "B6", "K_m6"})) << FormatDirection(w);
  const double ratio = truth[p_b - 1] / truth[p_b + 2 * n + 5];  // fv6 / K_m6
  const double sign = w.coefficients[2];                        // the direction's sign is arbitrary
  EXPECT_NEAR(std::abs(sign), 1, 1e-12);
  EXPECT_NEAR(w.coefficients[0] * sign, ratio, 0.01 * ratio) << FormatDirection(w);
  EXPECT_NEAR(w.coefficients[1] * sign, -ratio, 0.01 * ratio) << FormatDirection(w);
  EXPECT_LT(w.relative_singular_value, 0.01);
  EXPECT_EQ(id.weakest.size(), 3u);
  EXPECT_EQ(id.mass_matrix.not_positive_definite, 0);
  EXPECT_GT(id.condition_number, 1);
  RecordProperty("worst_relative_error", std::to_string(worst));
  RecordProperty("worst_zero_share", std::to_string(worst_share));
  RecordProperty("condition_number", std::to_string(id.condition_number));
}

// UR5e with joint 1 (the vertical base axis, along gravity) held still,
// exact samples of eq. (1). With q̇1 = q̈1 = 0, a base parameter is lost when
// it enters eq. (4) only through M11 (the inertia about axis 1) and the
// velocity products that come from it, and so only multiplied by q̈1, q̇1² or
// q̇1 q̇j; or through the friction of joint 1:
//  - b1 (zz1 + ...), the constant part of M11, and b37 (fv1): columns q̈1 e_1
//    and q̇1 e_1;
//  - xx_k - yy_k and xy_k of every link k whose axis and whose ancestors'
//    axes other than axis 1 are all parallel: the UR5e's joints 2, 3 and 4
//    are parallel (shoulder, elbow, wrist 1), so for links 2, 3, 4 these
//    products of inertia describe the inertia about directions normal to
//    that common axis, which only a rotation about axis 1 exercises: b2, b3
//    (link 2), b9, b10 (link 3), b16, b17 (link 4). Link 5's axis is normal
//    to axis 4, so its b23, b24 stay visible through joints 2..4.
// The products xz_k, yz_k couple axis 1 with the parallel axes (M1j, j =
// 2..4) and are seen by the base joint's spring, which measures the reaction
// torque about axis 1; J1, B1, K_m1 are seen through q_m1 = q1 + τ1/K_m1,
// which moves with that reaction torque. So exactly those eight are named,
// each a direction of its own (a zero column).
TEST(IdentificationArms, Ur5eBaseJointHeldStillNamesItsUnidentifiableParameters) {
  const RobotModel& robot = FindRobot("ur5e");
  const Scenario s = LoadScenario("scenarios/excitation_ur5e.yaml");
  const auto* fourier = dynamic_cast<const FourierTrajectory*>(s.trajectory.get());
  ASSERT_NE(fourier, nullptr);
  std::vector<FourierJoint> joints = fourier->joints();
  joints[0] = {0.3, {}, {}};  // held at 0.3 rad
  const FourierTrajectory held(fourier->omega_f(), joints);
  const TempDir tmp("arms_rank");
  const std::string path = tmp.path() + "/log.csv";
  WriteExactSampleLog(robot, TrueParameters(robot), held, 10, 1000, path);
  try {
    IdentifyIdimLs(robot, ProcessLog(ReadExperimentLog(path, robot.dof), {}, MinIdimSamples(robot)), {});
    FAIL() << "expected NotIdentifiableError";
  } catch (const NotIdentifiableError& e) {
    EXPECT_EQ(e.parameters(), (std::vector<std::string>{"b1", "b2", "b3", "b9", "b10", "b16", "b17", "b37"}));
    EXPECT_EQ(e.file(), path);
    const std::string what = e.what();
    EXPECT_NE(what.find("8 singular value(s)"), std::string::npos) << what;
    EXPECT_NE(what.find("b37 (fv1)"), std::string::npos) << what;
    for (const char* direction : {"(+1 b1)", "(+1 b2)", "(+1 b3)", "(+1 b9)", "(+1 b10)", "(+1 b16)", "(+1 b17)", "(+1 b37)"})
      EXPECT_NE(what.find(direction), std::string::npos) << direction << ": " << what;
  }
}

// The filter and the differences of ProcessLog give a joint held still at a
// non-zero angle exactly zero velocity and acceleration (and its position
// back to rounding), so that its columns are exactly zero for the rank test.
TEST(IdentificationArms, AJointHeldStillHasExactlyZeroDerivatives) {
  const RobotModel& robot = FindRobot("ur5e");
  const FourierTrajectory held(1.2566370614359172, {{0.3, {}, {}},
                                                    {-1.2, {0.3, 0.15}, {-0.2, 0.1}},
                                                    {1.2, {-0.3, 0.2}, {0.2, -0.1}},
                                                    {-1.5, {0.5, -0.2}, {0.3, 0.2}},
                                                    {1.2, {0.4, 0.25}, {-0.2, 0.15}},
                                                    {0.1, {0.6, -0.3}, {0.2, 0.3}}});
  const TempDir tmp("arms_held");
  const std::string path = tmp.path() + "/log.csv";
  WriteExactSampleLog(robot, TrueParameters(robot), held, 5, 1000, path);
  const ProcessedSignals sig = ProcessLog(ReadExperimentLog(path, robot.dof), {}, 1);
  ASSERT_GT(sig.samples(), 100);
  EXPECT_EQ(sig.qd.col(0).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(sig.qdd.col(0).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_NEAR(sig.q.col(0).minCoeff(), 0.3, 1e-15);
  EXPECT_NEAR(sig.q.col(0).maxCoeff(), 0.3, 1e-15);
  // The moving joints keep their velocity: q̇2(t) = Σ k ω (a_k cos − b_k sin).
  EXPECT_GT(sig.qd.col(1).cwiseAbs().maxCoeff(), 0.1);
}

}  // namespace
}  // namespace rlfj::identify
