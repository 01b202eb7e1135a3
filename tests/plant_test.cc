// The plant of eq. (1) and the exact inverse-dynamics feedforward: residuals
// of both lines of eq. (1) evaluated with the generated inverse dynamics, the
// complex-step Jacobian of the plant against central differences, and the
// feedforward's motor trajectory against the plant itself.
#include "runtime/plant.h"

#include <gtest/gtest.h>

#include <complex>
#include <random>
#include <vector>

#include "core/complex_step.h"
#include "runtime/feedforward.h"
#include "runtime/robot_model.h"
#include "runtime/trajectory.h"

namespace rlfj {
namespace {

using Complex = std::complex<double>;

std::vector<double> Random(std::mt19937_64& rng, size_t n, double scale) {
  std::uniform_real_distribution<double> d(-scale, scale);
  std::vector<double> v(n);
  for (double& x : v) x = d(rng);
  return v;
}

// Both lines of eq. (1) hold for the plant's ẋ: the link side checked with the
// generated inverse dynamics M q̈ + V_m q̇ + G + F_d q̇, the actuator side by hand.
TEST(PlantTest, DerivativeSatisfiesBothLinesOfEq1) {
  std::mt19937_64 rng(7);
  for (const char* name : {"imi2", "spong1", "puma560"}) {
    SCOPED_TRACE(name);
    const RobotModel& robot = FindRobot(name);
    PlantParameters p = TrueParameters(robot);
    p.K_m[0] *= 1.7;  // an override must be used, not the description's value
    const Plant plant(robot, p);
    const int n = robot.dof;
    for (int trial = 0; trial < 20; ++trial) {
      const std::vector<double> x = Random(rng, 4 * n, 1.5), u = Random(rng, n, 20.0);
      std::vector<double> xd(4 * n), tau(n);
      plant.Derivative(x.data(), u.data(), xd.data());
      robot.f.inverse_dynamics(x.data(), x.data() + n, xd.data() + n, p.theta.data(), tau.data());
      for (int i = 0; i < n; ++i) {
        const double spring = p.K_m[i] * (x[2 * n + i] - x[i]);
        EXPECT_EQ(xd[i], x[n + i]);
        EXPECT_EQ(xd[2 * n + i], x[3 * n + i]);
        EXPECT_NEAR(tau[i], spring, 1e-9 * (1 + std::abs(spring)));
        EXPECT_NEAR(p.J[i] * xd[3 * n + i] + p.B[i] * x[3 * n + i] + spring, u[i], 1e-12 * (1 + std::abs(u[i])));
      }
    }
  }
}

// The complex overload is the holomorphic extension of the real one: its
// complex-step Jacobian equals central differences (to their O(h²) error) and
// its real part equals the real evaluation.
TEST(PlantTest, ComplexStepJacobianMatchesCentralDifferences) {
  std::mt19937_64 rng(11);
  for (const char* name : {"imi2", "puma560"}) {
    SCOPED_TRACE(name);
    const RobotModel& robot = FindRobot(name);
    const Plant plant(robot, TrueParameters(robot));
    const int n = robot.dof, N = 4 * n;
    const std::vector<double> x = Random(rng, N, 1.0), u = Random(rng, n, 5.0);
    std::vector<double> f0(N);
    plant.Derivative(x.data(), u.data(), f0.data());
    std::vector<Complex> uc(u.begin(), u.end()), fc(N);
    for (int j = 0; j < N; ++j) {
      std::vector<Complex> xc(x.begin(), x.end());
      xc[j] += Complex(0, kComplexStep);
      plant.Derivative(xc.data(), uc.data(), fc.data());
      std::vector<double> xp = x, xm = x, fp(N), fm(N);
      // Central differences lose digits to rounding below h ~ 1e-4 here (the
      // puma560 mass matrix is poorly conditioned at some random q).
      const double h = 1e-4;
      xp[j] += h;
      xm[j] -= h;
      plant.Derivative(xp.data(), u.data(), fp.data());
      plant.Derivative(xm.data(), u.data(), fm.data());
      for (int i = 0; i < N; ++i) {
        EXPECT_NEAR(fc[i].real(), f0[i], 1e-12 * (1 + std::abs(f0[i])));
        const double fd = (fp[i] - fm[i]) / (2 * h), cs = fc[i].imag() / kComplexStep;
        EXPECT_NEAR(cs, fd, 1e-5 * (1 + std::abs(fd))) << "d f" << i << "/d x" << j;
      }
    }
  }
}

TEST(PlantTest, RejectsInconsistentParameters) {
  const RobotModel& robot = FindRobot("imi2");
  PlantParameters p = TrueParameters(robot);
  p.J.pop_back();
  EXPECT_THROW(Plant(robot, p), std::invalid_argument);
  p = TrueParameters(robot);
  p.K_m[1] = 0;
  EXPECT_THROW(Plant(robot, p), std::invalid_argument);
}

// Driving the plant with u_ff from the state (q_d, q̇_d, q_md, q̇_md) gives
// exactly (q̇_d, q̈_d, q̇_md, q̈_md): the desired motion solves eq. (1).
TEST(FeedforwardTest, DesiredMotionSolvesEq1) {
  for (const char* name : {"imi2", "spong1", "puma560"}) {
    SCOPED_TRACE(name);
    const RobotModel& robot = FindRobot(name);
    const int n = robot.dof;
    const PlantParameters p = TrueParameters(robot);
    const Plant plant(robot, p);
    const FlexibleJointFeedforward ff(robot, p);
    const SmoothStartChirp trajectory({std::vector<double>(n, 0.8), std::vector<double>(n, 2.5),
                                       std::vector<double>(n, 0.01)});
    for (double t : {0.7, 2.9, 3.4, 11.0}) {
      const TrajectoryJet<double> jet = trajectory.At(t);
      MotorFeedforward<double> m;
      ff.Evaluate(jet, &m);
      std::vector<double> x, xd(4 * n);
      for (const std::vector<double>* v : std::initializer_list<const std::vector<double>*>{
               &jet[0], &jet[1], &m.q_md, &m.qdot_md})
        x.insert(x.end(), v->begin(), v->end());
      plant.Derivative(x.data(), m.u_ff.data(), xd.data());
      for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(xd[n + i], jet[2][i], 1e-9 * (1 + std::abs(jet[2][i])));
        EXPECT_NEAR(xd[3 * n + i], m.qddot_md[i], 1e-9 * (1 + std::abs(m.qddot_md[i])));
      }
    }
  }
}

// τ̇_d and τ̈_d (from the generated regressor derivatives) against the
// complex-step time derivatives of τ_d and τ̇_d along the trajectory.
TEST(FeedforwardTest, TorqueDerivativesMatchComplexStepInTime) {
  const RobotModel& robot = FindRobot("imi2");
  const FlexibleJointFeedforward ff(robot, TrueParameters(robot));
  const SmoothStartChirp trajectory({{1.0, 1.0}, {2.5, 2.5}, {0.01, 0.01}});
  const double h = kComplexStep;
  for (double t : {0.9, 3.1, 7.3}) {
    MotorFeedforward<double> m;
    ff.Evaluate(trajectory.At(t), &m);
    TrajectoryJet<Complex> jet_c;
    trajectory.Evaluate(Complex(t, h), &jet_c);
    MotorFeedforward<Complex> mc;
    ff.Evaluate(jet_c, &mc);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(mc.tau_d[i].imag() / h, m.tau_d_dot[i], 1e-11 * (1 + std::abs(m.tau_d_dot[i])));
      EXPECT_NEAR(mc.tau_d_dot[i].imag() / h, m.tau_d_ddot[i], 1e-11 * (1 + std::abs(m.tau_d_ddot[i])));
      EXPECT_NEAR(mc.q_md[i].imag() / h, m.qdot_md[i], 1e-11 * (1 + std::abs(m.qdot_md[i])));
    }
  }
}

}  // namespace
}  // namespace rlfj
