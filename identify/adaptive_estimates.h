#ifndef RLFJ_IDENTIFY_ADAPTIVE_ESTIMATES_H_
#define RLFJ_IDENTIFY_ADAPTIVE_ESTIMATES_H_

#include <Eigen/Core>

#include "identify/log_reader.h"

namespace rlfj::identify {

// The adaptive PSFB controller's final estimates of the actuator parameters,
// read from the last line of a log that has its states, mapped back to J, B,
// K_m per joint:
//   θ̂_L = (Ĵ_i, B̂_i, K̂_mi) (eq. 61), states theta_L_hat[3i..3i+2]: directly;
//   θ̂_f = (B_i/J_i, K_mi/J_i, 1/J_i) (eq. 73), states theta_f_hat[3i..3i+2]:
//         J = 1/θ̂_f3, B = θ̂_f1/θ̂_f3, K_m = θ̂_f2/θ̂_f3 (NaN when θ̂_f3 <= 0).
// The link-parameter estimate Φ̂_v = Φ̂_v(0) + Γ (Y_dxᵀ e + w) (Remark 2) is
// not a state (w is) and needs the gains and the desired trajectory, so θ_b
// is not reconstructed from a log.
struct AdaptiveEstimates {
  double t = 0;  // time of the last line
  bool has_theta_L = false;
  Eigen::VectorXd J_L, B_L, K_m_L;
  bool has_theta_f = false;
  Eigen::VectorXd J_f, B_f, K_m_f;
};

// Looks for theta_L_hat[0..3n-1] and theta_f_hat[0..3n-1] (or
// theta_L_hat1..3n) in the log's header; a block is absent when any of its
// columns is missing or its last value is not finite.
AdaptiveEstimates ReadAdaptiveEstimates(const ExperimentLog& log);

}  // namespace rlfj::identify

#endif  // RLFJ_IDENTIFY_ADAPTIVE_ESTIMATES_H_
