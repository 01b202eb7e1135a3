#ifndef RLFJ_RUNTIME_FEEDFORWARD_H_
#define RLFJ_RUNTIME_FEEDFORWARD_H_

#include <complex>
#include <vector>

#include "runtime/controller.h"
#include "runtime/plant.h"
#include "runtime/robot_model.h"

namespace rlfj {

// The motor trajectory and torque along which q ≡ q_d solves eq. (1) exactly
// (exact model knowledge inverse dynamics of the flexible-joint plant):
//   τ_d  = M(q_d) q̈_d + V_m(q_d, q̇_d) q̇_d + G(q_d) + F_d q̇_d
//   q_md = q_d + K_m⁻¹ τ_d                     (link side solved for q_m)
//   u_ff = J q̈_md + B q̇_md + K_m (q_md − q_d)  (actuator side)
// so q_md − q_d = K_m⁻¹ τ_d is the joint deflection the trajectory requires.
template <typename Scalar>
struct MotorFeedforward {
  std::vector<Scalar> tau_d, tau_d_dot, tau_d_ddot;
  std::vector<Scalar> q_md, qdot_md, qddot_md;
  std::vector<Scalar> u_ff;
};

// Evaluates MotorFeedforward from a trajectory jet (q_d up to its fourth
// derivative). τ̇_d and τ̈_d are exact: τ_d = Y(q_d, q̇_d, q̈_d) θ_b, so
// τ̇_d = Ẏ θ_b and τ̈_d = Ÿ θ_b with the generated regressor_dot and
// regressor_ddot (total time derivatives along the trajectory).
class FlexibleJointFeedforward {
 public:
  FlexibleJointFeedforward(const RobotModel& robot, PlantParameters parameters);

  void Evaluate(const TrajectoryJet<double>& jet, MotorFeedforward<double>* out) const;
  void Evaluate(const TrajectoryJet<std::complex<double>>& jet, MotorFeedforward<std::complex<double>>* out) const;

 private:
  template <typename Scalar>
  void EvaluateT(const ModelFunctions<Scalar>& f, const std::vector<Scalar>& theta_b,
                 const TrajectoryJet<Scalar>& jet, MotorFeedforward<Scalar>* out) const;

  const RobotModel* robot_;
  PlantParameters parameters_;
  std::vector<double> theta_b_;
  std::vector<std::complex<double>> theta_b_c_;
};

}  // namespace rlfj

#endif  // RLFJ_RUNTIME_FEEDFORWARD_H_
