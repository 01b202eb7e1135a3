#ifndef RLFJ_VERIFY_CONTROLLER_CHECKS_H_
#define RLFJ_VERIFY_CONTROLLER_CHECKS_H_

#include <cstdint>
#include <functional>
#include <vector>

#include "runtime/robot_model.h"
#include "verify/check_result.h"

namespace rlfj {

// One point of the closed loop: plant state, controller state, desired jet
// (q_d^(0..5), the fifth only to move the jet along time) and packed gains.
struct ClosedLoopPoint {
  std::vector<double> q, q_dot, q_m, q_m_dot, x;
  std::vector<double> jet;  // 6n: jet[k*n + i] = q_d,i^(k), k = 0..5
  std::vector<double> gains;
};

struct ControllerCheckOptions {
  int points = 100;
  uint64_t seed = 20261214;
  // Where to check; by default `points` random points (random gains, states
  // with |y_i| <= 0.8, random jets). A caller can supply points instead, e.g.
  // states along a simulated trajectory.
  std::vector<ClosedLoopPoint> at;
};

// Checks every time derivative the PSFB derivation produced against
// complex-step and central finite differences along the closed-loop vector
// field with the true plant (eq. 1): Ẏ_dx and Ÿ_dx; q̇_md = a + Ω1 η with η
// from the true q̇; ẏ of eq. (22); Φ̂̇_v = Γ Y_dxᵀ η (30); η̇_L of eq. (68);
// η̇_m = Ω2 + Y_f θ_f + Ω3 η + Ω4 r̃2 − u (70) with r̃2 and θ_f true (checked on
// u̇_m = η̇_m + u − k_f2 v01, so that a large u cannot hide a wrong term);
// r̃̇ = A0 r̃ (49); plus Y_L θ_L (56), v̇02 (43) and the update laws (61), (73)
// directly. Residuals are relative to the largest term of each identity.
VerifyReport VerifyController(const RobotModel& robot, const ControllerCheckOptions& options = {});

// Random closed-loop points as used by VerifyController.
std::vector<ClosedLoopPoint> RandomClosedLoopPoints(const RobotModel& robot, int count, uint64_t seed);

}  // namespace rlfj

#endif  // RLFJ_VERIFY_CONTROLLER_CHECKS_H_
