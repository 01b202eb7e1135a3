#include "runtime/feedforward.h"

#include <stdexcept>

namespace rlfj {

FlexibleJointFeedforward::FlexibleJointFeedforward(const RobotModel& robot, PlantParameters parameters)
    : robot_(&robot), parameters_(std::move(parameters)) {
  CheckPlantParameters(robot, parameters_);
  theta_b_.resize(static_cast<size_t>(robot.num_base_params));
  robot.f.base_parameters(parameters_.theta.data(), theta_b_.data());
  theta_b_c_.assign(theta_b_.begin(), theta_b_.end());
}

template <typename Scalar>
void FlexibleJointFeedforward::EvaluateT(const ModelFunctions<Scalar>& f, const std::vector<Scalar>& theta_b,
                                         const TrajectoryJet<Scalar>& jet, MotorFeedforward<Scalar>* out) const {
  const int n = robot_->dof, pb = robot_->num_base_params;
  if (static_cast<int>(jet[0].size()) != n)
    throw std::invalid_argument("feedforward: trajectory has " + std::to_string(jet[0].size()) +
                                " joints, robot '" + robot_->name + "' has " + std::to_string(n));
  for (auto* v : {&out->tau_d, &out->tau_d_dot, &out->tau_d_ddot, &out->q_md, &out->qdot_md, &out->qddot_md,
                  &out->u_ff})
    v->assign(static_cast<size_t>(n), Scalar(0.0));
  std::vector<Scalar> Y(static_cast<size_t>(n * pb));
  const Scalar *q = jet[0].data(), *qd = jet[1].data(), *qdd = jet[2].data(), *q3d = jet[3].data(),
               *q4d = jet[4].data();
  auto times_theta_b = [&](std::vector<Scalar>* tau) {
    for (int i = 0; i < n; ++i) {
      Scalar s = 0.0;
      for (int k = 0; k < pb; ++k) s += Y[static_cast<size_t>(i * pb + k)] * theta_b[static_cast<size_t>(k)];
      (*tau)[static_cast<size_t>(i)] = s;
    }
  };
  f.regressor(q, qd, qdd, Y.data());
  times_theta_b(&out->tau_d);
  f.regressor_dot(q, qd, qdd, q3d, Y.data());
  times_theta_b(&out->tau_d_dot);
  f.regressor_ddot(q, qd, qdd, q3d, q4d, Y.data());
  times_theta_b(&out->tau_d_ddot);
  for (size_t i = 0; i < static_cast<size_t>(n); ++i) {
    const double K = parameters_.K_m[i];
    out->q_md[i] = jet[0][i] + out->tau_d[i] / K;
    out->qdot_md[i] = jet[1][i] + out->tau_d_dot[i] / K;
    out->qddot_md[i] = jet[2][i] + out->tau_d_ddot[i] / K;
    // K_m (q_md − q_d) = τ_d.
    out->u_ff[i] = parameters_.J[i] * out->qddot_md[i] + parameters_.B[i] * out->qdot_md[i] + out->tau_d[i];
  }
}

void FlexibleJointFeedforward::Evaluate(const TrajectoryJet<double>& jet, MotorFeedforward<double>* out) const {
  EvaluateT(robot_->f, theta_b_, jet, out);
}

void FlexibleJointFeedforward::Evaluate(const TrajectoryJet<std::complex<double>>& jet,
                                        MotorFeedforward<std::complex<double>>* out) const {
  EvaluateT(robot_->c, theta_b_c_, jet, out);
}

}  // namespace rlfj
