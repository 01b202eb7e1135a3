#ifndef RLFJ_DEPLOY_TRAJECTORY_EXPORT_H_
#define RLFJ_DEPLOY_TRAJECTORY_EXPORT_H_

#include <optional>
#include <string>

#include "deploy/controller_export.h"

namespace rlfj::deploy {

// The exported trajectory generator, so that a loop can run standalone: the
// smooth-start chirp and envelope of eq. (98) for any parameters, the Fourier
// series when the scenario uses one, and <p>_scenario_trajectory when the
// scenario's trajectory is one of these. The formulas are those of
// runtime/trajectory.cc, written operation for operation in the same order
// (tests compare the jets bit for bit).
struct TrajectoryCode {
  std::string c_declarations;  // for <p>.h
  std::string cpp_definitions; // for <p>.cpp (helpers in an unnamed namespace, then extern "C")
  std::string cpp_interface;   // for <p>.hpp, inside its namespace
};

// `prefix` is the C prefix (rlfj_<robot>_<controller>), `n` the joints.
// Throws std::invalid_argument for a scenario trajectory
// whose size does not match n.
TrajectoryCode RenderTrajectoryCode(const std::string& prefix, int n, const std::optional<ExportTrajectory>& scenario);

}  // namespace rlfj::deploy

#endif  // RLFJ_DEPLOY_TRAJECTORY_EXPORT_H_
