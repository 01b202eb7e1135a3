#include "runtime/psfb_controller.h"

#include <algorithm>
#include <stdexcept>

namespace rlfj {

ControllerStatus PsfbStatus(int code, const char* what) {
  if (code == 0) return {};
  return {false, std::string(what) + ": tanh-filter output y_" + std::to_string(code) +
                     " = Tanh(e_f) has left (-1, 1); the filter of eq. (34) has no solution beyond this point"};
}

PsfbController::PsfbController(const RobotModel& robot, std::vector<double> gains, std::string name)
    : robot_(robot), gains_(std::move(gains)), name_(std::move(name)) {
  if (!robot.psfb.available) throw std::invalid_argument("robot '" + robot.name + "' has no generated PSFB controller");
  if (static_cast<int>(gains_.size()) != robot.psfb.num_gains)
    throw std::invalid_argument("PSFB gains: expected " + std::to_string(robot.psfb.num_gains) + " values");
  cgains_.assign(gains_.begin(), gains_.end());
  phi_v_hat_ = PsfbInfo::Find(robot.psfb.intermediate_blocks, "Phi_v_hat");
}

std::vector<std::string> PsfbController::output_names() const {
  const auto first = robot_.psfb.intermediate_names.begin() + phi_v_hat_.offset;
  return {first, first + phi_v_hat_.size()};
}

ControllerStatus PsfbController::Outputs(double, const TrajectoryJet<double>& qd, const double* q, const double* q_m,
                                         const double* x, double* out) const {
  std::vector<double> all(static_cast<size_t>(robot_.psfb.num_intermediates));
  const ControllerStatus s = Intermediates(qd, q, q_m, x, all.data());
  if (s.ok) std::copy_n(all.begin() + phi_v_hat_.offset, phi_v_hat_.size(), out);
  return s;
}

void PsfbController::InitialState(double, const TrajectoryJet<double>& qd, const double* q, const double* q_m,
                                  double* x) const {
  const std::vector<double> jet = FlattenJet(qd);
  robot_.psfb.f.initial_state(jet.data(), q, q_m, gains_.data(), x);
}

ControllerStatus PsfbController::Evaluate(double, const TrajectoryJet<double>& qd, const double* q, const double* q_m,
                                          const double* x, double* u, double* x_dot) const {
  const std::vector<double> jet = FlattenJet(qd);
  return PsfbStatus(robot_.psfb.f.derivative(jet.data(), q, q_m, x, gains_.data(), u, x_dot), name_.c_str());
}

ControllerStatus PsfbController::Evaluate(double, const TrajectoryJet<std::complex<double>>& qd,
                                          const std::complex<double>* q, const std::complex<double>* q_m,
                                          const std::complex<double>* x, std::complex<double>* u,
                                          std::complex<double>* x_dot) const {
  const std::vector<std::complex<double>> jet = FlattenJet(qd);
  return PsfbStatus(robot_.psfb.c.derivative(jet.data(), q, q_m, x, cgains_.data(), u, x_dot), name_.c_str());
}

ControllerStatus PsfbController::Intermediates(const TrajectoryJet<double>& qd, const double* q, const double* q_m,
                                               const double* x, double* out) const {
  const std::vector<double> jet = FlattenJet(qd);
  return PsfbStatus(robot_.psfb.f.intermediates(jet.data(), q, q_m, x, gains_.data(), out), name_.c_str());
}

}  // namespace rlfj
