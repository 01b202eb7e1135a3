#ifndef RLFJ_IDENTIFY_IDENTIFICATION_H_
#define RLFJ_IDENTIFY_IDENTIFICATION_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/input_error.h"
#include "runtime/plant.h"
#include "runtime/robot_model.h"

namespace rlfj::identify {

// The unknowns of eq. (1) that are identified, in this order: the base
// parameters θ_b of the link dynamics (p_b; Y θ_b = M q̈ + V_m q̇ + G + F_d q̇,
// friction included), then the actuator diagonals J, B, K_m (n each).
struct ParameterLayout {
  int dof = 0, num_base = 0;
  // "b1".."b<p_b>" (the names of generated/<robot>/meta.json), "J1".., "B1"..,
  // "K_m1"..
  std::vector<std::string> names;
  // What each base parameter is in θ (e.g. "xx2 - yy2 + 0.18645124*m2 ..."),
  // empty for the actuator parameters.
  std::vector<std::string> expressions;
  // Physical consistency: J, B, K_m and the base parameters that are link
  // friction coefficients (θ_b entries that combine only friction parameters
  // of θ) are >= 0; the others are free (−inf).
  std::vector<double> lower_bounds;

  int size() const { return num_base + 3 * dof; }
  int J(int i) const { return num_base + i; }
  int B(int i) const { return num_base + dof + i; }
  int K_m(int i) const { return num_base + 2 * dof + i; }
};

ParameterLayout MakeLayout(const RobotModel& robot);

// x = (θ_b, J, B, K_m) of a robot's description.
Eigen::VectorXd DescriptionParameters(const RobotModel& robot);

// The plant parameters with these identified values: θ is the minimum-norm
// solution of base_parameters(θ) = θ_b. Every θ with the same θ_b gives the
// same M, V_m, G and F_d (that is what makes θ_b the base parameters), so the
// choice does not change the plant.
PlantParameters ToPlantParameters(const RobotModel& robot, const Eigen::VectorXd& x);

// Whether M(q) built from identified θ_b is positive definite at the samples:
// column j of M(q) is Y(q, 0, e_j) θ_b − Y(q, 0, 0) θ_b (the regressor is
// linear in q̈), so no θ is needed.
struct MassMatrixCheck {
  int samples = 0;                // samples checked
  int not_positive_definite = 0;  // of those, where M(q) has an eigenvalue <= 0
  double min_eigenvalue = 0;      // smallest eigenvalue over the samples (kg m²)
};
MassMatrixCheck CheckMassMatrix(const RobotModel& robot, const Eigen::VectorXd& theta_b, const Eigen::MatrixXd& q,
                                int max_samples);

// A combination of the unknowns that a log determines least well: a right
// singular vector of the column-scaled weighted regressor (IDIM-LS) for one
// of its smallest singular values, mapped to physical units. Moving the
// unknowns along it by one unit changes the scaled equations by
// relative_singular_value × what the best-determined direction does.
struct WeakDirection {
  double relative_singular_value = 0;  // σ_i / σ_max
  // The unknowns that take part (|v_j| >= 0.1 max_j |v_j| in scaled
  // coordinates), in layout order, and their physical coefficients, scaled
  // so that the largest in magnitude among them is ±1.
  std::vector<std::string> names;
  std::vector<double> coefficients;
};

// "(+1 b1, -0.5 b2)".
std::string FormatDirection(const WeakDirection& d);

// The result of an identification method.
struct Identification {
  std::string method;  // "idim-ls" or "output-error"
  ParameterLayout layout;
  Eigen::VectorXd value;       // layout order
  Eigen::VectorXd std_dev;     // standard deviations from the covariance, same order
  std::vector<bool> at_bound;  // the physical-consistency bound is active
  // Of the column-scaled (unit column norms) weighted regressor, σ_max/σ_min.
  double condition_number = 0;
  // IDIM-LS: the combinations for its smallest singular values, smallest
  // first (at most IdimOptions::weak_directions); empty for the output error.
  std::vector<WeakDirection> weakest;
  int samples = 0;     // samples of the log used
  long equations = 0;  // scalar equations (residuals)
  // RMS residual per equation, in the units of the residual: for IDIM-LS the
  // link equations 1..n then the actuator equations 1..n (N m); for the output
  // error q_1..q_n then q_m1..q_mn (rad).
  std::vector<std::string> residual_names;
  std::vector<double> residual_rms;
  MassMatrixCheck mass_matrix;
  std::string solver_report;  // Ceres' one-line summary
  int iterations = 0;
  double seconds = 0;  // wall time of the method (without reading and filtering)
};

// A log that does not determine some parameters: the column-scaled regressor
// is rank deficient. parameters() are the names that take part in the null
// space; the message also gives the null-space combinations.
class NotIdentifiableError : public InputError {
 public:
  NotIdentifiableError(const std::string& file, const std::string& message, std::vector<std::string> parameters)
      : InputError(file, 0, "", message), parameters_(std::move(parameters)) {}
  const std::vector<std::string>& parameters() const { return parameters_; }

 private:
  std::vector<std::string> parameters_;
};

}  // namespace rlfj::identify

#endif  // RLFJ_IDENTIFY_IDENTIFICATION_H_
