#ifndef RLFJ_RUNTIME_PLANT_H_
#define RLFJ_RUNTIME_PLANT_H_

#include <complex>
#include <vector>

#include "runtime/robot_model.h"

namespace rlfj {

// The physical constants of eq. (1) that the plant uses: the link parameters
// θ (size p, in the robot's parameter order; they include F_d) and the
// actuator diagonals J, B, K_m (size n each).
struct PlantParameters {
  std::vector<double> theta;
  std::vector<double> J, B, K_m;
};

// The values from the robot's description (its "truth").
PlantParameters TrueParameters(const RobotModel& robot);

// Throws std::invalid_argument when the sizes do not match the robot or a J or
// K_m entry is not positive.
void CheckPlantParameters(const RobotModel& robot, const PlantParameters& parameters);

// Largest number of joints the plant (and the helpers that share its
// fixed-capacity linear algebra) supports.
inline constexpr int kMaxDof = 12;

// Rigid-link flexible-joint plant of eq. (1),
//   M(q) q̈ + V_m(q, q̇) q̇ + G(q) + F_d q̇ = K_m (q_m − q)      (link side)
//   J q̈_m + B q̇_m + K_m (q_m − q) = u                         (actuator side)
// as a first-order system in the state x = (q, q̇, q_m, q̇_m) of size 4n.
//
// The complex overload evaluates the same expressions in complex arithmetic
// without conjugation (the mass matrix is factored by LU with partial
// pivoting, never by Cholesky), so the result is the holomorphic extension of
// the real vector field and complex-step derivatives of it are exact to
// rounding.
class Plant {
 public:
  // Throws as CheckPlantParameters does, and for more than kMaxDof joints.
  Plant(const RobotModel& robot, PlantParameters parameters);

  const RobotModel& robot() const { return *robot_; }
  const PlantParameters& parameters() const { return parameters_; }
  int dof() const { return robot_->dof; }
  int num_states() const { return 4 * robot_->dof; }

  // ẋ = f(x, u).
  void Derivative(const double* x, const double* u, double* x_dot) const;
  void Derivative(const std::complex<double>* x, const std::complex<double>* u, std::complex<double>* x_dot) const;

 private:
  template <typename Scalar>
  void DerivativeT(const ModelFunctions<Scalar>& f, const Scalar* x, const Scalar* u, Scalar* x_dot) const;

  const double* Theta(double) const { return parameters_.theta.data(); }
  const std::complex<double>* Theta(std::complex<double>) const { return theta_c_.data(); }

  const RobotModel* robot_;
  PlantParameters parameters_;
  std::vector<std::complex<double>> theta_c_;  // θ for the complex overload
};

}  // namespace rlfj

#endif  // RLFJ_RUNTIME_PLANT_H_
