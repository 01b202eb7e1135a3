#include "runtime/plant.h"

#include <Eigen/Dense>
#include <stdexcept>

namespace rlfj {

PlantParameters TrueParameters(const RobotModel& robot) {
  return PlantParameters{robot.theta_true, robot.J, robot.B, robot.K_m};
}

void CheckPlantParameters(const RobotModel& robot, const PlantParameters& parameters) {
  const size_t n = static_cast<size_t>(robot.dof);
  if (parameters.theta.size() != static_cast<size_t>(robot.num_params))
    throw std::invalid_argument("plant: theta has " + std::to_string(parameters.theta.size()) +
                                " entries, robot '" + robot.name + "' has " + std::to_string(robot.num_params));
  if (parameters.J.size() != n || parameters.B.size() != n || parameters.K_m.size() != n)
    throw std::invalid_argument("plant: J, B and K_m need one entry per joint (" + std::to_string(n) + ")");
  for (size_t i = 0; i < n; ++i)
    if (!(parameters.J[i] > 0) || !(parameters.K_m[i] > 0))
      throw std::invalid_argument("plant: J and K_m must be positive (joint " + std::to_string(i + 1) + ")");
}

Plant::Plant(const RobotModel& robot, PlantParameters parameters)
    : robot_(&robot), parameters_(std::move(parameters)) {
  if (robot.dof < 1 || robot.dof > kMaxDof)
    throw std::invalid_argument("plant: robot '" + robot.name + "' has " + std::to_string(robot.dof) +
                                " joints; supported are 1.." + std::to_string(kMaxDof));
  CheckPlantParameters(robot, parameters_);
  theta_ = RealAndComplex(parameters_.theta);
}

template <RuntimeScalar Scalar>
void Plant::Derivative(const Scalar* x, const Scalar* u, Scalar* x_dot) const {
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxDof, kMaxDof>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
  const int n = dof();
  const Scalar* q = x;
  const Scalar* qdot = x + n;
  const Scalar* q_m = x + 2 * n;
  const Scalar* q_mdot = x + 3 * n;
  const ModelFunctions<Scalar>& f = Functions<Scalar>(*robot_);
  const Scalar* th = theta_.as<Scalar>().data();

  Matrix M(n, n);
  Vector h(n), friction(n), rhs(n);
  if (f.evaluate_all) {  // one pass: the three share every sin/cos and subexpression
    f.evaluate_all(q, qdot, th, M.data(), h.data(), friction.data());
  } else {
    f.mass_matrix(q, th, M.data());
    f.coriolis_gravity(q, qdot, th, h.data());
    f.friction(qdot, th, friction.data());
  }
  for (int i = 0; i < n; ++i) {
    const Scalar spring = Scalar(parameters_.K_m[i]) * (q_m[i] - q[i]);
    rhs[i] = spring - h[i] - friction[i];
    x_dot[i] = qdot[i];
    x_dot[2 * n + i] = q_mdot[i];
    x_dot[3 * n + i] = (u[i] - Scalar(parameters_.B[i]) * q_mdot[i] - spring) / Scalar(parameters_.J[i]);
  }
  // LU rather than LLT/LDLT: Cholesky conjugates, which would break the
  // holomorphic extension that complex-step differentiation relies on.
  const Vector qddot = Eigen::PartialPivLU<Matrix>(M).solve(rhs);
  for (int i = 0; i < n; ++i) x_dot[n + i] = qddot[i];
}

template void Plant::Derivative(const double*, const double*, double*) const;
template void Plant::Derivative(const std::complex<double>*, const std::complex<double>*,
                                std::complex<double>*) const;

}  // namespace rlfj
