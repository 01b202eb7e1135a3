#ifndef RLFJ_RUNTIME_PSFB_GAINS_H_
#define RLFJ_RUNTIME_PSFB_GAINS_H_

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/robot_model.h"

namespace rlfj {

// Gains of a generated PSFB controller by block name (meta.json "psfb.gains":
// k, Psi, k_L, k_m per joint; alpha1..3, k_f1, k_f2, k_n2..k_n6, J_bar, K_m_bar
// scalars; Gamma (n·p), Gamma_L, Gamma_f (3n) diagonals; Phi_v_hat0,
// theta_L_hat0, theta_f_hat0 initial estimates).
using PsfbGainMap = std::map<std::string, std::vector<double>>;

// Packs `gains` into the layout of the robot's generated controller `kind`
// (psfb or ofb). A block given as one value is broadcast to its size; the
// initial estimates default to zero, J_bar and K_m_bar to the description's
// bounds, and ofb's known actuator parameters J, B, K_m to the description's
// values. Throws std::invalid_argument naming the block for an unknown,
// missing, wrongly sized or (for gains) negative entry.
std::vector<double> PackGains(const RobotModel& robot, std::string_view kind, const PsfbGainMap& gains);

inline std::vector<double> PackPsfbGains(const RobotModel& robot, const PsfbGainMap& gains) {
  return PackGains(robot, "psfb", gains);
}

// The exact-model-knowledge variant (emk): the same gains with the estimates
// fixed at the true values, Φ_v = K_mx⁻¹ θ_x (eq. 20), θ_L = (J_i, B_i, K_mi),
// θ_f = (B_i/J_i, K_mi/J_i, 1/J_i), and the adaptation gains set to zero.
std::vector<double> EmkGains(const RobotModel& robot, std::vector<double> packed);

// True values of the adapted quantities, in the layout of the estimates:
// Φ_v (n·p), θ_L (3n), θ_f (3n).
struct PsfbTruth {
  std::vector<double> Phi_v, theta_L, theta_f;
};
PsfbTruth TruePsfbParameters(const RobotModel& robot);

}  // namespace rlfj

#endif  // RLFJ_RUNTIME_PSFB_GAINS_H_
