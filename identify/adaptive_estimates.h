#ifndef RLFJ_IDENTIFY_ADAPTIVE_ESTIMATES_H_
#define RLFJ_IDENTIFY_ADAPTIVE_ESTIMATES_H_

#include <Eigen/Core>

#include "identify/log_reader.h"

namespace rlfj::identify {

// The adaptive PSFB controller's final estimates, read from the last line of
// a log that has them, mapped back to physical parameters:
//   θ̂_L = (Ĵ_i, B̂_i, K̂_mi) (eq. 61), states theta_L_hat[3i..3i+2]: directly;
//   θ̂_f = (B_i/J_i, K_mi/J_i, 1/J_i) (eq. 73), states theta_f_hat[3i..3i+2]:
//         J = 1/θ̂_f3, B = θ̂_f1/θ̂_f3, K_m = θ̂_f2/θ̂_f3 (NaN when θ̂_f3 <= 0);
//   Φ̂_v = K_mx⁻¹ θ_x (eq. 20), n blocks of p, each an estimate of θ_b/K_mi:
//         the controller output Phi_v_hat[0..np-1] that `rlfj simulate` logs
//         (Φ̂_v(0) + Γ (Y_dxᵀ e + w), Remark 2: not a state). Block i gives
//         its own estimate of θ_b, K̂_mi Φ̂_v,i, with the controller's own
//         K̂_mi from θ̂_L, or, for a controller that knows K_m (the OFB), that
//         K_m (NaN without either); the n estimates of the same θ_b are
//         separate and need not agree.
struct AdaptiveEstimates {
  double t = 0;  // time of the last line
  bool has_theta_L = false;
  Eigen::VectorXd J_L, B_L, K_m_L;
  bool has_theta_f = false;
  Eigen::VectorXd J_f, B_f, K_m_f;
  bool has_Phi_v = false;
  Eigen::MatrixXd Phi_v;    // p × n: column i is the block of joint i
  Eigen::MatrixXd theta_b;  // p × n: column i is K̂_mi Φ̂_v,i
  bool K_m_known = false;   // theta_b from the controller's known K_m, not θ̂_L
};

// Looks for theta_L_hat[0..3n-1], theta_f_hat[0..3n-1] and
// Phi_v_hat[0..n·p-1] (or the styles PREFIX1..) in the log's header, p =
// num_base_params; a block is absent when any of its columns is missing or
// its last value is not finite. `known_K_m` (n entries; may be empty) is the
// K_m a controller without θ̂_L used (the OFB's, from the run's meta.json).
AdaptiveEstimates ReadAdaptiveEstimates(const ExperimentLog& log, int num_base_params,
                                        const std::vector<double>& known_K_m = {});

// The "K_m" gain block of the controller a run folder's meta.json records
// (controller.gains, written by rlfj simulate) next to `log_path`; empty when
// there is no meta.json or it records no K_m.
std::vector<double> RunFolderKnownKm(const std::string& log_path);

}  // namespace rlfj::identify

#endif  // RLFJ_IDENTIFY_ADAPTIVE_ESTIMATES_H_
