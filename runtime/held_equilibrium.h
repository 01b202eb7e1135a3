#ifndef RLFJ_RUNTIME_HELD_EQUILIBRIUM_H_
#define RLFJ_RUNTIME_HELD_EQUILIBRIUM_H_

#include <cstddef>
#include <vector>

#include "runtime/robot_model.h"

namespace rlfj {

// The motor positions that hold the links at rest at q against gravity:
// K_m (q_m − q) = G(q), i.e. q_m = q + K_m⁻¹ G(q) (eq. 1 at rest).
inline std::vector<double> HeldMotorPosition(const RobotModel& robot, const std::vector<double>& theta,
                                             const std::vector<double>& K_m, const double* q) {
  const size_t n = K_m.size();
  std::vector<double> G(n), q_m(n);
  robot.f.gravity(q, theta.data(), G.data());
  for (size_t i = 0; i < n; ++i) q_m[i] = q[i] + G[i] / K_m[i];
  return q_m;
}

}  // namespace rlfj

#endif  // RLFJ_RUNTIME_HELD_EQUILIBRIUM_H_
