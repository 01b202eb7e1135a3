#ifndef RLFJ_IDENTIFY_IDIM_LS_H_
#define RLFJ_IDENTIFY_IDIM_LS_H_

#include "identify/identification.h"
#include "identify/signal_processing.h"
#include "runtime/robot_model.h"

namespace rlfj::identify {

struct IdimOptions {
  // 0: least squares. > 0: Huber loss with this threshold, in units of each
  // equation's residual standard deviation (1.345 gives 95 % efficiency for
  // Gaussian residuals).
  double huber_delta = 0;
  // The log is rejected as rank deficient when a singular value of the
  // column-scaled regressor is below rank_tolerance × the largest.
  double rank_tolerance = 1e-8;
  int max_iterations = 100;
  // How many of the least-determined combinations (Identification::weakest)
  // to report.
  int weak_directions = 3;
  // Samples at which M(q) > 0 is checked for the identified θ_b.
  int mass_matrix_samples = 1000;
};

// Fewest samples IdentifyIdimLs accepts for a robot: 10 equations per unknown.
int MinIdimSamples(const RobotModel& robot);

// Inverse dynamic identification model, least squares (IDIM-LS), on both
// equations of eq. (1) at every sample, stacked:
//   link:      Y(q, q̇, q̈) θ_b − K_m (q_m − q) = 0
//   actuator:  J q̈_m + B q̇_m + K_m (q_m − q) = u
// with the filtered signals of ProcessLog. The link equations alone are
// homogeneous in (θ_b, K_m) and determine only θ_b/K_m; the actuator
// equations, whose right side is the measured torque, fix the scale, and
// K_m couples the two. All unknowns enter linearly.
//
// Weighting (Gautier's weighted LS): an unweighted solution gives each
// equation's residual scale σ_e (1.4826 × median absolute deviation: the
// standard deviation for Gaussian residuals, robust to outliers); the rows
// are then divided by σ_e. The columns are scaled to unit norm; the condition number and the
// rank test refer to that matrix. Ceres then solves the weighted problem
// (warm-started at the unconstrained solution, projected on the bounds) with
// the physical-consistency bounds J, B, K_m, link friction >= 0 and the
// optional Huber loss; the standard deviations are the square roots of the
// diagonal of s² (AᵀA)⁻¹ from ceres::Covariance at the solution, s² = weighted
// residual sum of squares / (equations − unknowns) (the wrap-up shared with
// the output error, identify/estimate_summary.h: NaN when the covariance
// cannot be computed). They assume white
// residuals, which filtered data only approximate (decimation helps).
//
// Throws NotIdentifiableError for a rank-deficient regressor (naming the
// parameters and the null-space combinations) and InputError for fewer than
// MinIdimSamples samples.
Identification IdentifyIdimLs(const RobotModel& robot, const ProcessedSignals& signals, const IdimOptions& options);

}  // namespace rlfj::identify

#endif  // RLFJ_IDENTIFY_IDIM_LS_H_
