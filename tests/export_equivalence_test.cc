// The exported controller (rlfj export controller, compiled as C++17 from the
// folder the build wrote) against the runtime's sampled-data controller over
// a whole scenario run: the simulator's controller is wrapped so that, at
// every sample, the export is given the same sample (its own trajectory
// generator for q_d's jet, the simulator's measured q, q_m and the sample
// period t_k+1 − t_k) and must return the same u, the same status and the
// same next state, bit for bit. Compiled once per export (see CMakeLists):
// RLFJ_EXPORT_HPP, RLFJ_EXPORT_NS, RLFJ_EXPORT_SCENARIO and RLFJ_EXPORT_CASE select it.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include RLFJ_EXPORT_HPP
#include "runtime/generated_controller.h"
#include "runtime/scenario.h"
#include "runtime/simulator.h"

namespace rlfj {
namespace {

namespace ex = RLFJ_EXPORT_NS;

bool SameBits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// Forwards to the runtime's controller and shows every sampled evaluation to
// `on_sample` (in sampled-data mode with the Euler step, Evaluate is called
// once per sample, on the measurements, before the state is advanced).
class WatchedController : public Controller {
 public:
  using Callback = std::function<void(double t, const TrajectoryJet<double>& jet, const double* q, const double* q_m,
                                      const double* x, const double* u, const ControllerStatus& s)>;
  using InitCallback =
      std::function<void(const TrajectoryJet<double>& jet, const double* q, const double* q_m, const double* x0)>;
  WatchedController(const Controller& inner, Callback on_sample, InitCallback on_init)
      : inner_(inner), on_sample_(std::move(on_sample)), on_init_(std::move(on_init)) {}
  std::string name() const override { return inner_.name(); }
  int dof() const override { return inner_.dof(); }
  int num_states() const override { return inner_.num_states(); }
  std::vector<std::string> state_names() const override { return inner_.state_names(); }
  void InitialState(double t0, const TrajectoryJet<double>& qd, const double* q, const double* q_m,
                    double* x) const override {
    inner_.InitialState(t0, qd, q, q_m, x);
    on_init_(qd, q, q_m, x);
  }
  ControllerStatus Evaluate(double t, const TrajectoryJet<double>& qd, const double* q, const double* q_m,
                            const double* x, double* u, double* x_dot) const override {
    const ControllerStatus s = inner_.Evaluate(t, qd, q, q_m, x, u, x_dot);
    on_sample_(t, qd, q, q_m, x, u, s);
    return s;
  }
  ControllerStatus Evaluate(double t, const TrajectoryJet<std::complex<double>>& qd, const std::complex<double>* q,
                            const std::complex<double>* q_m, const std::complex<double>* x, std::complex<double>* u,
                            std::complex<double>* x_dot) const override {
    return inner_.Evaluate(t, qd, q, q_m, x, u, x_dot);
  }

 private:
  const Controller& inner_;
  Callback on_sample_;
  InitCallback on_init_;
};

// One sample as the export sees it, and what the runtime answered.
struct Pending {
  bool valid = false;
  double t = 0;
  ex::Sample sample{};
  std::vector<double> u;
  ControllerStatus status;
};

// Named after the scenario (RLFJ_EXPORT_CASE), so that the four executables' tests differ.
TEST(ExportEquivalence, RLFJ_EXPORT_CASE) {
  Scenario s = LoadScenario(RLFJ_EXPORT_SCENARIO);
  // The diverging scenarios are here for the controller's own failure (the
  // tanh filter leaving its domain, a status code of step): the divergence
  // guard, which would stop them a few samples earlier, is lifted.
  s.options.stop_when.max_abs_u = s.options.stop_when.max_abs_error = 1e300;
  // At most 3e5 samples (the first 10 s at 30 kHz; the 2.5 kHz cases whole):
  // every one is compared bit for bit, and the 60 s at 30 kHz took 70-80 s.
  s.options.t_final = std::min(s.options.t_final, s.options.t0 + 3e5 / s.options.sample_rate);
  ASSERT_EQ(s.options.mode, SimulationMode::kSampledData);
  ASSERT_EQ(s.options.discretisation, ControllerDiscretisation::kForwardEuler);
  const auto* runtime = dynamic_cast<const GeneratedController*>(s.controller.get());
  ASSERT_NE(runtime, nullptr);
  const int n = s.robot->dof, N = runtime->num_states();
  ASSERT_EQ(ex::kDof, n);
  ASSERT_EQ(ex::kNumStates, N);
  ASSERT_EQ(sizeof(ex::X), N * sizeof(double));

  // The compiled-in gains are the simulator's, bit for bit.
  ex::Gains gains;
  ex::default_gains(&gains);
  std::vector<double> packed(ex::kNumGains);
  ex::gains_to_array(&gains, packed.data());
  ASSERT_EQ(packed.size(), runtime->gains().size());
  for (size_t k = 0; k < packed.size(); ++k)
    ASSERT_TRUE(SameBits(packed[k], runtime->gains()[k])) << "gain " << k;

  ex::State state;
  Pending pending;
  long samples = 0, mismatches = 0;
  std::vector<double> x(static_cast<size_t>(N));
  auto expect_state = [&](const double* want, const char* when) {
    ex::x_to_array(&state.x, x.data());
    for (int j = 0; j < N; ++j)
      if (!SameBits(x[j], want[j]) && mismatches++ < 5)
        ADD_FAILURE() << when << ", state " << runtime->state_names()[j] << ": export " << x[j] << ", runtime "
                      << want[j];
  };
  auto fill_sample = [&](double t, const TrajectoryJet<double>& jet, const double* q, const double* q_m) {
    ex::Sample sample{};
    ex::scenario_trajectory(t, &sample);  // the export's own generator ...
    for (int k = 0; k < 5; ++k)
      for (int i = 0; i < n; ++i)
        if (!SameBits(sample.qd_jet[k][i], jet[k][i]) && mismatches++ < 5)  // ... is the runtime's
          ADD_FAILURE() << "t = " << t << ": q_d jet[" << k << "][" << i << "] " << sample.qd_jet[k][i] << " vs "
                        << jet[k][i];
    for (int i = 0; i < n; ++i) sample.q[i] = q[i], sample.q_m[i] = q_m[i];
    return sample;
  };
  // Steps the export through the pending sample with period dt, compares u and status.
  auto step_pending = [&](double dt) {
    pending.sample.dt = dt;
    ex::Output out;
    const int status = ex::step(&pending.sample, &state, &out);
    ++samples;
    if (pending.status.ok) {
      if (status != ex::kOk && mismatches++ < 5) ADD_FAILURE() << "t = " << pending.t << ": export status " << status;
    } else {
      // The runtime reports "tanh-filter output y_i ... has left (-1, 1)".
      const std::string want = "y_" + std::to_string(status) + " ";
      EXPECT_GT(status, 0) << pending.status.message;
      EXPECT_NE(pending.status.message.find(want), std::string::npos)
          << "export status " << status << ", runtime: " << pending.status.message;
      for (int i = 0; i < n; ++i) EXPECT_EQ(out.u[i], 0.0);
      return;
    }
    for (int i = 0; i < n; ++i)
      if (!SameBits(out.u[i], pending.u[i]) && mismatches++ < 5)
        ADD_FAILURE() << "t = " << pending.t << ": u" << i + 1 << " export " << out.u[i] << ", runtime "
                      << pending.u[i];
  };

  const WatchedController watched(
      *runtime,
      [&](double t, const TrajectoryJet<double>& jet, const double* q, const double* q_m, const double* xc,
          const double* u, const ControllerStatus& st) {
        if (pending.valid) step_pending(t - pending.t);  // the simulator's t_next − t_k
        expect_state(xc, "before the sample");
        pending.valid = true;
        pending.t = t;
        pending.sample = fill_sample(t, jet, q, q_m);
        pending.u.assign(u, u + n);
        pending.status = st;
      },
      [&](const TrajectoryJet<double>& jet, const double* q, const double* q_m, const double* x0) {
        const ex::Sample first = fill_sample(s.options.t0, jet, q, q_m);
        ex::init(&gains, &first, &state);
        expect_state(x0, "x(0)");
      });

  const Plant plant(*s.robot, s.plant);
  const SimulationResult r = Simulate(plant, watched, *s.trajectory, s.initial, s.options, nullptr);
  ASSERT_TRUE(pending.valid);
  step_pending(0.0);  // the last sample: u (or the failure) only
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(samples, r.samples + (r.ok ? 0 : 1)) << r.message;
  std::printf("%s: %ld samples compared, run %s%s\n", RLFJ_EXPORT_SCENARIO, samples, r.ok ? "completed" : "stopped: ",
              r.message.c_str());
#ifdef RLFJ_EXPORT_EXPECT_COMPLETE
  EXPECT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.t_reached, s.options.t_final);
#endif
}

}  // namespace
}  // namespace rlfj
