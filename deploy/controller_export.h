#ifndef RLFJ_DEPLOY_CONTROLLER_EXPORT_H_
#define RLFJ_DEPLOY_CONTROLLER_EXPORT_H_

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "runtime/robot_model.h"
#include "runtime/trajectory.h"

namespace rlfj::deploy {

// A scenario's desired trajectory, for the exported generator (the shipped
// closed-form kinds; an `expression` trajectory is not exported).
struct ExportTrajectory {
  std::string type;  // smooth_start_chirp, smooth_start_envelope or fourier
  SmoothStartParameters smooth;
  double omega_f = 0;
  std::vector<FourierJoint> joints;
};

struct ControllerExport {
  const RobotModel* robot = nullptr;
  std::string controller;  // psfb, emk or ofb
  // Packed gains (meta.json layout) compiled in as the default gains: what
  // the simulator runs for a scenario (PackGains, and EmkGains for emk).
  std::vector<double> gains;
  std::string gains_from;  // for the header comment: a scenario's path, or the defaults' origin
  std::optional<ExportTrajectory> trajectory;  // the scenario's, compiled in as the scenario trajectory
};

// The generated controller `kind` of psfb/emk/ofb.
std::string GeneratedKind(const std::string& controller);

// Gains without a scenario: the description's J_bar, K_m_bar (and for ofb J,
// B, K_m), everything else zero; for emk the estimates at the truth and no
// adaptation (EmkGains). The control gains must then be set at run time.
std::vector<double> DescriptionGains(const RobotModel& robot, const std::string& controller);

// The files of `rlfj export controller` (file name -> contents): <p>.h, the
// C interface (extern "C", plain structs, no includes); <p>.hpp, the C++17
// interface over it; <p>.cpp, the implementation (C++17, <cmath> only, no
// allocation, exceptions or I/O); export.json, what was exported from what.
// <p> is <robot>_<controller>. step() is the simulator's sampled-data
// controller (runtime/simulator.cc, forward Euler): u_k from the sample,
// the same domain check as a status code, x_k+1 = x_k + dt ẋ_k. The
// arithmetic is the generated header's own (RetargetGeneratedFunction), so it
// is bit-identical to the runtime's at the same floating-point settings.
// Deterministic. Throws InputError for a robot or block name that is not a
// portable identifier, a non-finite gain, or a robot without the generated
// controller; std::runtime_error when the embedded sources are missing or
// disagree with the compiled controller.
std::map<std::string, std::string> RenderControllerExport(const ControllerExport& e);

}  // namespace rlfj::deploy

#endif  // RLFJ_DEPLOY_CONTROLLER_EXPORT_H_
