#ifndef RLFJ_VERIFY_CONTROLLER_CHECKS_H_
#define RLFJ_VERIFY_CONTROLLER_CHECKS_H_

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/robot_model.h"
#include "verify/check_result.h"

namespace rlfj::verify {

// One point of the closed loop: plant state, controller state, desired jet
// (q_d^(0..5), the fifth only to move the jet along time) and packed gains.
struct ClosedLoopPoint {
  std::string kind = "psfb";  // the generated controller whose state x and gains these are
  std::vector<double> q, q_dot, q_m, q_m_dot, x;
  std::vector<double> jet;  // 6n: jet[k*n + i] = q_d,i^(k), k = 0..5
  std::vector<double> gains;
};

struct ControllerCheckOptions {
  std::string kind = "psfb";  // the generated controller to check: psfb or ofb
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
//
// For ofb (Section 5, docs/ofb.md): Ẏ_dx, Ÿ_dx; q̇_md = Ω1 + Ω2 η (92); ẏ (22);
// Φ̂̇_v (30); x̂̇1 = x̂2 − k_o η (the corrected observer 86–88); ẋ_2d = Ω3 + Ω4 η
// (93); the closed-loop error dynamics η̇_L = −k_s η_L − k_n7 Ω2K Ω2Kᵀ η_L + η_a
// + (Ω2 + k_o) η with Ω2K = Ω2 + k_o + K_m, and η̇_a = −k_s η_a − η_L + Ω4 η −
// k_n8 Ω4 Ω4ᵀ η_a; and the observer error x̃̇1 = x̃2 + k_o η, J x̃̇2 = −K_m x̃1 −
// B x̃2 with the true plant.
VerifyReport VerifyController(const RobotModel& robot, const ControllerCheckOptions& options = {});

// Random closed-loop points as used by VerifyController, for controller `kind`.
std::vector<ClosedLoopPoint> RandomClosedLoopPoints(const RobotModel& robot, int count, uint64_t seed,
                                                    std::string_view kind = "psfb");

}  // namespace rlfj::verify

#endif  // RLFJ_VERIFY_CONTROLLER_CHECKS_H_
