#ifndef RLFJ_TESTS_FAILING_CONTROLLER_H_
#define RLFJ_TESTS_FAILING_CONTROLLER_H_

#include <complex>
#include <string>
#include <vector>

#include "runtime/controller.h"

namespace rlfj::testing {

// A two-joint motor-side P controller with one state (a clock) that reports a
// status error from t = 1 s on: for tests of how a failing run stops.
class FailsAtOneSecond final : public Controller {
 public:
  std::string name() const override { return "fails_at_1"; }
  int dof() const override { return 2; }
  int num_states() const override { return 1; }
  std::vector<std::string> state_names() const override { return {"clock"}; }
  void InitialState(double t0, const TrajectoryJet<double>&, const double*, const double*, double* x) const override {
    x[0] = t0;
  }
  ControllerStatus Evaluate(double t, const TrajectoryJet<double>& qd, const double* q, const double* q_m,
                            const double* x, double* u, double* x_dot) const override {
    return EvaluateT(t, qd, q, q_m, x, u, x_dot);
  }
  ControllerStatus Evaluate(double t, const TrajectoryJet<std::complex<double>>& qd, const std::complex<double>* q,
                            const std::complex<double>* q_m, const std::complex<double>* x, std::complex<double>* u,
                            std::complex<double>* x_dot) const override {
    return EvaluateT(t, qd, q, q_m, x, u, x_dot);
  }

 private:
  template <typename S>
  static ControllerStatus EvaluateT(double t, const TrajectoryJet<S>& qd, const S*, const S* q_m, const S*, S* u,
                                    S* x_dot) {
    for (int i = 0; i < 2; ++i) u[i] = 50.0 * (qd[0][i] - q_m[i]);
    x_dot[0] = 1.0;
    if (t >= 1.0) return {false, "deliberate failure at t >= 1"};
    return {};
  }
};

}  // namespace rlfj::testing

#endif  // RLFJ_TESTS_FAILING_CONTROLLER_H_
