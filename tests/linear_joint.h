// The linear flexible joint with a closed-form solution, shared by the
// simulator's and the accuracy check's tests.
#ifndef RLFJ_TESTS_LINEAR_JOINT_H_
#define RLFJ_TESTS_LINEAR_JOINT_H_

#include <Eigen/Dense>

#include "runtime/plant.h"
#include "runtime/rigid_pd.h"
#include "runtime/robot_model.h"

namespace rlfj {

// A single flexible joint with linear dynamics: spong1 with its gravity
// parameter set to zero, I q̈ + f_v q̇ = K (q_m − q), J q̈_m + B q̇_m + K (q_m − q) = u,
// under rigid_pd (no feedforward), which is linear:
//   u = −K_p δ − K_d (δ − ξ)/τ,  ξ̇ = (δ − ξ)/τ,  δ = q_m − q_d.
struct LinearJoint {
  const RobotModel& robot = FindRobot("spong1");
  PlantParameters p = [this] {
    PlantParameters q = TrueParameters(robot);
    q.theta[1] = 0.0;  // mgl: no gravity, G = 0
    return q;
  }();
  double I = p.theta[0], fv = p.theta[2], J = p.J[0], B = p.B[0], K = p.K_m[0];
  RigidPdGains gains{{30.0}, {5.0}, {0.01}, RigidPdFeedforward::kNone};
  double Kp = 30.0, Kd = 5.0, tau = 0.01;

  // ẋ = A x + b q_d for x = (q, q̇, q_m, q̇_m, ξ), built from the physics above.
  Eigen::Matrix<double, 5, 5> A() const {
    Eigen::Matrix<double, 5, 5> a = Eigen::Matrix<double, 5, 5>::Zero();
    a(0, 1) = 1;
    a(1, 0) = -K / I, a(1, 1) = -fv / I, a(1, 2) = K / I;
    a(2, 3) = 1;
    a(3, 0) = K / J, a(3, 2) = (-Kp - Kd / tau - K) / J, a(3, 3) = -B / J, a(3, 4) = Kd / tau / J;
    a(4, 2) = 1 / tau, a(4, 4) = -1 / tau;
    return a;
  }
  Eigen::Matrix<double, 5, 1> b() const {
    Eigen::Matrix<double, 5, 1> v = Eigen::Matrix<double, 5, 1>::Zero();
    v(3) = (Kp + Kd / tau) / J;
    v(4) = -1 / tau;
    return v;
  }
};

}  // namespace rlfj

#endif  // RLFJ_TESTS_LINEAR_JOINT_H_
