#include "identify/identification.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <limits>

namespace rlfj::identify {
namespace {

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The linear map θ → θ_b (p_b × p), column j = base_parameters(e_j).
Eigen::MatrixXd BaseMap(const RobotModel& robot) {
  Eigen::MatrixXd P(robot.num_base_params, robot.num_params);
  std::vector<double> e(static_cast<size_t>(robot.num_params), 0.0), b(static_cast<size_t>(robot.num_base_params));
  for (int j = 0; j < robot.num_params; ++j) {
    e[static_cast<size_t>(j)] = 1;
    robot.f.base_parameters(e.data(), b.data());
    e[static_cast<size_t>(j)] = 0;
    for (int i = 0; i < robot.num_base_params; ++i) P(i, j) = b[static_cast<size_t>(i)];
  }
  return P;
}

}  // namespace

std::string FormatDirection(const WeakDirection& d) {
  std::string s;
  for (size_t j = 0; j < d.names.size(); ++j)
    s += fmt::format("{}{:+.3g} {}", j == 0 ? "" : ", ", d.coefficients[j], d.names[j]);
  return "(" + s + ")";
}

ParameterLayout MakeLayout(const RobotModel& robot) {
  ParameterLayout l;
  l.dof = robot.dof;
  l.num_base = robot.num_base_params;
  const double inf = std::numeric_limits<double>::infinity();

  // θ_j is a friction parameter when friction(q̇ = 1, e_j) is not zero.
  std::vector<bool> is_friction(static_cast<size_t>(robot.num_params), false);
  {
    std::vector<double> e(static_cast<size_t>(robot.num_params), 0.0), ones(static_cast<size_t>(robot.dof), 1.0),
        f(static_cast<size_t>(robot.dof));
    for (int j = 0; j < robot.num_params; ++j) {
      e[static_cast<size_t>(j)] = 1;
      robot.f.friction(ones.data(), e.data(), f.data());
      e[static_cast<size_t>(j)] = 0;
      is_friction[static_cast<size_t>(j)] = std::any_of(f.begin(), f.end(), [](double v) { return v != 0; });
    }
  }
  const Eigen::MatrixXd P = BaseMap(robot);
  for (int i = 0; i < l.num_base; ++i) {
    l.names.push_back("b" + std::to_string(i + 1));
    l.expressions.push_back(robot.base_param_names[static_cast<size_t>(i)]);
    bool friction = false, other = false;
    for (int j = 0; j < robot.num_params; ++j)
      if (P(i, j) != 0) (is_friction[static_cast<size_t>(j)] ? friction : other) = true;
    l.lower_bounds.push_back(friction && !other ? 0.0 : -inf);
  }
  for (const char* block : {"J", "B", "K_m"})
    for (int i = 0; i < robot.dof; ++i) {
      l.names.push_back(block + std::to_string(i + 1));
      l.expressions.emplace_back();
      l.lower_bounds.push_back(0.0);
    }
  return l;
}

Eigen::VectorXd DescriptionParameters(const RobotModel& robot) {
  const int n = robot.dof, p_b = robot.num_base_params;
  Eigen::VectorXd x(p_b + 3 * n);
  robot.f.base_parameters(robot.theta_true.data(), x.data());
  for (int i = 0; i < n; ++i) {
    x[p_b + i] = robot.J[static_cast<size_t>(i)];
    x[p_b + n + i] = robot.B[static_cast<size_t>(i)];
    x[p_b + 2 * n + i] = robot.K_m[static_cast<size_t>(i)];
  }
  return x;
}

PlantParameters ToPlantParameters(const RobotModel& robot, const Eigen::VectorXd& x) {
  const int n = robot.dof, p_b = robot.num_base_params;
  const Eigen::VectorXd theta = BaseMap(robot).completeOrthogonalDecomposition().solve(x.head(p_b));
  PlantParameters p;
  p.theta.assign(theta.data(), theta.data() + theta.size());
  for (int i = 0; i < n; ++i) {
    p.J.push_back(x[p_b + i]);
    p.B.push_back(x[p_b + n + i]);
    p.K_m.push_back(x[p_b + 2 * n + i]);
  }
  return p;
}

MassMatrixCheck CheckMassMatrix(const RobotModel& robot, const Eigen::VectorXd& theta_b, const Eigen::MatrixXd& q,
                                int max_samples) {
  const int n = robot.dof, p_b = robot.num_base_params;
  MassMatrixCheck c;
  const long K = q.rows();
  if (K == 0 || max_samples <= 0) return c;
  const long stride = std::max(1L, (K + max_samples - 1) / max_samples);
  RowMajorMatrix Y(n, p_b);
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(n), e = zero, qk(n);
  Eigen::MatrixXd M(n, n);
  c.min_eigenvalue = std::numeric_limits<double>::infinity();
  for (long k = 0; k < K; k += stride) {
    qk = q.row(k).transpose();
    robot.f.regressor(qk.data(), zero.data(), zero.data(), Y.data());
    const Eigen::VectorXd g = Y * theta_b;  // G(q): the part of Y θ_b that does not depend on q̈
    for (int j = 0; j < n; ++j) {
      e.setZero();
      e[j] = 1;
      robot.f.regressor(qk.data(), zero.data(), e.data(), Y.data());
      M.col(j) = Y * theta_b - g;
    }
    const double lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M, Eigen::EigenvaluesOnly).eigenvalues()[0];
    c.min_eigenvalue = std::min(c.min_eigenvalue, lambda);
    ++c.samples;
    if (!(lambda > 0)) ++c.not_positive_definite;
  }
  return c;
}

}  // namespace rlfj::identify
