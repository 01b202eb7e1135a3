// The parameter layout, bounds and plant mapping of identify/identification.h.
#include "identify/identification.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

namespace rlfj::identify {
namespace {

TEST(ParameterLayout, NamesAndBoundsImi2) {
  const ParameterLayout l = MakeLayout(FindRobot("imi2"));
  EXPECT_EQ(l.size(), 11);
  EXPECT_EQ(l.names, (std::vector<std::string>{"b1", "b2", "b3", "b4", "b5", "J1", "J2", "B1", "B2", "K_m1", "K_m2"}));
  EXPECT_EQ(l.expressions[3], "t4");
  EXPECT_EQ(l.J(1), 6);
  EXPECT_EQ(l.B(0), 7);
  EXPECT_EQ(l.K_m(1), 10);
  // t4, t5 are F_d (robots/imi2.yaml: friction: [t4, t5]).
  for (int j = 0; j < 3; ++j) EXPECT_TRUE(std::isinf(l.lower_bounds[static_cast<size_t>(j)])) << j;
  for (int j = 3; j < 11; ++j) EXPECT_EQ(l.lower_bounds[static_cast<size_t>(j)], 0.0) << j;
}

TEST(ParameterLayout, FrictionBaseParametersOfThePuma) {
  const ParameterLayout l = MakeLayout(FindRobot("puma560"));
  int bounded = 0;
  for (int j = 0; j < l.num_base; ++j)
    if (l.lower_bounds[static_cast<size_t>(j)] == 0) {
      ++bounded;
      EXPECT_EQ(l.expressions[static_cast<size_t>(j)].substr(0, 2), "fv") << l.expressions[static_cast<size_t>(j)];
    }
  EXPECT_EQ(bounded, 6);
}

// Any θ with the right θ_b gives the same plant: the minimum-norm θ of
// ToPlantParameters has the puma's θ_b and the same vector field as the truth.
TEST(ToPlantParameters, PreservesTheBaseParametersAndTheDynamics) {
  const RobotModel& robot = FindRobot("puma560");
  const Eigen::VectorXd x = DescriptionParameters(robot);
  const PlantParameters p = ToPlantParameters(robot, x);
  std::vector<double> theta_b(static_cast<size_t>(robot.num_base_params));
  robot.f.base_parameters(p.theta.data(), theta_b.data());
  for (int j = 0; j < robot.num_base_params; ++j) EXPECT_NEAR(theta_b[static_cast<size_t>(j)], x[j], 1e-12) << j;
  EXPECT_GT(Eigen::Map<const Eigen::VectorXd>(p.theta.data(), robot.num_params).cwiseAbs().maxCoeff(), 0);
  const Plant identified(robot, p), truth(robot, TrueParameters(robot));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-1, 1);
  std::vector<double> state(24), u(6), f1(24), f2(24);
  for (int trial = 0; trial < 20; ++trial) {
    for (double& v : state) v = d(rng);
    for (double& v : u) v = 10 * d(rng);
    identified.Derivative(state.data(), u.data(), f1.data());
    truth.Derivative(state.data(), u.data(), f2.data());
    for (int i = 0; i < 24; ++i)
      EXPECT_NEAR(f1[static_cast<size_t>(i)], f2[static_cast<size_t>(i)],
                  1e-9 * (1 + std::abs(f2[static_cast<size_t>(i)])));
  }
}

TEST(CheckMassMatrix, AgreesWithTheGeneratedMassMatrix) {
  const RobotModel& robot = FindRobot("puma560");
  const Eigen::VectorXd x = DescriptionParameters(robot);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> d(-3, 3);
  Eigen::MatrixXd q(50, 6);
  double smallest = 1e300;
  for (int k = 0; k < 50; ++k) {
    for (int i = 0; i < 6; ++i) q(k, i) = d(rng);
    Eigen::Matrix<double, 6, 6, Eigen::RowMajor> M;
    const Eigen::VectorXd qk = q.row(k).transpose();
    robot.f.mass_matrix(qk.data(), robot.theta_true.data(), M.data());
    smallest = std::min(smallest, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues()[0]);
  }
  const MassMatrixCheck c = CheckMassMatrix(robot, x.head(robot.num_base_params), q, 1000);
  EXPECT_EQ(c.samples, 50);
  EXPECT_EQ(c.not_positive_definite, 0);
  EXPECT_NEAR(c.min_eigenvalue, smallest, 1e-12);
  // A negative inertia: b1 enters M11 only (it is yy1 + ...), so lowering it
  // by 10 kg m² makes M indefinite everywhere.
  Eigen::VectorXd bad = x.head(robot.num_base_params);
  bad[0] -= 10;
  const MassMatrixCheck c2 = CheckMassMatrix(robot, bad, q, 10);
  EXPECT_EQ(c2.samples, 10);
  EXPECT_EQ(c2.not_positive_definite, 10);
  EXPECT_LT(c2.min_eigenvalue, 0);
}

}  // namespace
}  // namespace rlfj::identify
