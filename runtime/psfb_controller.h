#ifndef RLFJ_RUNTIME_PSFB_CONTROLLER_H_
#define RLFJ_RUNTIME_PSFB_CONTROLLER_H_

#include <string>
#include <vector>

#include "runtime/controller.h"
#include "runtime/robot_model.h"

namespace rlfj {

// The generated adaptive PSFB controller of a robot (generated/<robot>/psfb.hpp)
// as an rlfj::Controller, with packed gains (see psfb_gains.h). Also serves the
// emk variant, which is the same controller with EmkGains().
class PsfbController : public Controller {
 public:
  PsfbController(const RobotModel& robot, std::vector<double> gains, std::string name = "psfb");

  std::string name() const override { return name_; }
  int dof() const override { return robot_.dof; }
  int num_states() const override { return robot_.psfb.num_states; }
  std::vector<std::string> state_names() const override { return robot_.psfb.state_names; }
  // The intermediate Phi_v_hat (n·p): Φ̂_v = Φ̂_v(0) + Γ (Y_dxᵀ e + w), the
  // link-parameter estimate, which is not a state (w is).
  std::vector<std::string> output_names() const override;
  ControllerStatus Outputs(double t, const TrajectoryJet<double>& qd, const double* q, const double* q_m,
                           const double* x, double* out) const override;
  void InitialState(double t0, const TrajectoryJet<double>& qd, const double* q, const double* q_m,
                    double* x) const override;
  ControllerStatus Evaluate(double t, const TrajectoryJet<double>& qd, const double* q, const double* q_m,
                            const double* x, double* u, double* x_dot) const override;
  ControllerStatus Evaluate(double t, const TrajectoryJet<std::complex<double>>& qd, const std::complex<double>* q,
                            const std::complex<double>* q_m, const std::complex<double>* x, std::complex<double>* u,
                            std::complex<double>* x_dot) const override;

  // Every named intermediate (layout robot.psfb.intermediate_blocks).
  ControllerStatus Intermediates(const TrajectoryJet<double>& qd, const double* q, const double* q_m,
                                 const double* x, double* out) const;

  const std::vector<double>& gains() const { return gains_; }

 private:
  const RobotModel& robot_;
  std::vector<double> gains_;
  std::vector<std::complex<double>> cgains_;
  std::string name_;
  BlockInfo phi_v_hat_;  // the block of Phi_v_hat in the intermediates
};

// Flattens a jet as the generated code expects it: jet[k*n + i].
template <typename Scalar>
std::vector<Scalar> FlattenJet(const TrajectoryJet<Scalar>& jet) {
  std::vector<Scalar> flat;
  for (const auto& d : jet) flat.insert(flat.end(), d.begin(), d.end());
  return flat;
}

// The status of a generated PSFB call: 0, or i+1 when y_i left (−1, 1).
ControllerStatus PsfbStatus(int code, const char* what);

}  // namespace rlfj

#endif  // RLFJ_RUNTIME_PSFB_CONTROLLER_H_
