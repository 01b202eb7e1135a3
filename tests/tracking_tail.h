// The tail of a scenario's run for tracking tests: max |e| (deg) and max |u|
// over the last seconds, next to the exact feedforward torque the trajectory
// requires there (runtime/feedforward.h) — what a controller that tracks must
// apply, independent of the controller under test.
#ifndef RLFJ_TESTS_TRACKING_TAIL_H_
#define RLFJ_TESTS_TRACKING_TAIL_H_

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "runtime/feedforward.h"
#include "runtime/scenario.h"
#include "runtime/simulator.h"

namespace rlfj {

struct Tail {
  bool ok = false;
  std::string message;
  std::vector<double> e, u, u_ff;  // per joint
};

class TailObserver : public SimulationObserver {
 public:
  TailObserver(double from, int n) : from_(from), n_(n) {
    tail.e.assign(n, 0.0);
    tail.u.assign(n, 0.0);
    tail.u_ff.assign(n, 0.0);
  }
  void Begin(const std::vector<std::string>& columns) override {
    for (size_t c = 0; c < columns.size(); ++c) {
      if (columns[c] == "e1") e_ = static_cast<int>(c);
      if (columns[c] == "u1") u_ = static_cast<int>(c);
    }
  }
  void Row(const std::vector<double>& v) override {
    if (v[0] < from_) return;
    for (int i = 0; i < n_; ++i) {
      tail.e[i] = std::max(tail.e[i], std::abs(v[e_ + i]) * 180 / M_PI);
      tail.u[i] = std::max(tail.u[i], std::abs(v[u_ + i]));
    }
  }
  Tail tail;

 private:
  double from_;
  int n_, e_ = 0, u_ = 0;
};

// Runs `s` and measures the last `window` seconds.
inline Tail RunTail(const Scenario& s, double window) {
  const double from = s.options.t_final - window;
  const int n = s.robot->dof;
  TailObserver obs(from, n);
  const SimulationResult res = Simulate(Plant(*s.robot, s.plant), *s.controller, *s.trajectory, s.initial, s.options, &obs);
  Tail t = obs.tail;
  t.ok = res.ok;
  t.message = res.message;
  const FlexibleJointFeedforward ff(*s.robot, s.plant);
  for (double time = from; time <= s.options.t_final; time += 1e-3) {
    MotorFeedforward<double> m;
    ff.Evaluate(s.trajectory->At(time), &m);
    for (int i = 0; i < n; ++i) t.u_ff[i] = std::max(t.u_ff[i], std::abs(m.u_ff[i]));
  }
  return t;
}

}  // namespace rlfj

#endif  // RLFJ_TESTS_TRACKING_TAIL_H_
