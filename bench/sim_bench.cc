// Wall time of the paper-length (60 s) imi2 run under rigid_pd
// (scenarios/rigid_pd_imi2.yaml): continuous mode, and sampled-data mode at
// 2.5 kHz with each controller discretisation and each inter-sample method
// (the BDF/Newton runs are the configuration used before Adams with a
// fixed-point iteration became the default, kept as the baseline; erk is the
// explicit Runge-Kutta method with its step carried across samples). Then
// the shipped sampled-data PSFB, EMK and OFB scenarios as they are (Adams,
// their default) and with erk, in the same process: compare the ratios.
// Counters: the real-time factor (simulated s per wall s, and per CPU s of
// the process), CVODE's (or the ERK's) statistics (totals, and per sample
// period in sampled-data mode), the share of wall time inside CVodeReInit,
// inside CVode, and in the plant's right-hand side (generated model code and
// its n×n LU, timed on its own in the same process and multiplied by the
// count of right-hand-side evaluations).
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <string>
#include <vector>

#include "runtime/plant.h"
#include "runtime/scenario.h"
#include "runtime/simulator.h"

namespace {

using rlfj::ControllerDiscretisation;
using rlfj::InterSampleMethod;
using rlfj::SimulationMode;

// Seconds per Plant::Derivative call at a state of the run (the plant's cost
// does not depend on the state's values).
double PlantSecondsPerCall(const rlfj::Plant& plant) {
  const int N = plant.num_states();
  std::vector<double> x(static_cast<size_t>(N), 0.3), u(static_cast<size_t>(plant.dof()), 1.0),
      x_dot(static_cast<size_t>(N));
  constexpr int kCalls = 200000;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < kCalls; ++k) {
    x[0] = 0.3 + 1e-9 * k;
    plant.Derivative(x.data(), u.data(), x_dot.data());
    benchmark::DoNotOptimize(x_dot.data());
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / kCalls;
}

double CpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Runs the scenario; a run that stops early (a shipped PSFB scenario that
// diverges) is timed over the time it reached.
void RunScenario(benchmark::State& state, const rlfj::Scenario& s) {
  const rlfj::Plant plant(*s.robot, s.plant);
  rlfj::SimulationResult r;
  double cpu = 0;
  for (auto _ : state) {
    const double c0 = CpuSeconds();
    r = rlfj::Simulate(plant, *s.controller, *s.trajectory, s.initial, s.options, nullptr);
    cpu = CpuSeconds() - c0;
    if (!r.ok && r.t_reached <= s.options.t0) state.SkipWithError(r.message.c_str());
  }
  const rlfj::IntegratorStats& st = r.stats;
  const double simulated = (r.ok ? s.options.t_final : r.t_reached) - s.options.t0;
  state.counters["ok"] = r.ok ? 1 : 0;
  state.counters["t_reached"] = r.ok ? s.options.t_final : r.t_reached;
  state.counters["real_time_factor"] = simulated / r.wall_seconds;
  state.counters["real_time_factor_cpu"] = simulated / cpu;
  state.counters["cpu_seconds"] = cpu;
  state.counters["steps"] = static_cast<double>(st.steps);
  state.counters["rhs_evals"] = static_cast<double>(st.rhs_evals);
  state.counters["jac_evals"] = static_cast<double>(st.jac_evals);
  state.counters["err_test_fails"] = static_cast<double>(st.err_test_fails);
  state.counters["nonlin_conv_fails"] = static_cast<double>(st.nonlin_conv_fails);
  state.counters["reinits"] = static_cast<double>(st.reinits);
  state.counters["reinit_share"] = st.reinit_seconds / r.wall_seconds;
  state.counters["cvode_share"] = st.integrate_seconds / r.wall_seconds;
  state.counters["plant_rhs_share"] =
      static_cast<double>(st.rhs_evals) * PlantSecondsPerCall(plant) / r.wall_seconds;
  if (s.options.mode == SimulationMode::kSampledData) {
    const double periods = static_cast<double>(r.samples - 1);
    state.counters["steps_per_period"] = static_cast<double>(st.steps) / periods;
    state.counters["rhs_per_period"] = static_cast<double>(st.rhs_evals) / periods;
    state.counters["jac_per_period"] = static_cast<double>(st.jac_evals) / periods;
    state.counters["etf_per_period"] = static_cast<double>(st.err_test_fails) / periods;
    state.counters["us_per_reinit"] = 1e6 * st.reinit_seconds / static_cast<double>(st.reinits);
  }
}

void Run(benchmark::State& state, SimulationMode mode, ControllerDiscretisation disc, InterSampleMethod method) {
  rlfj::Scenario s = rlfj::LoadScenario(RLFJ_SOURCE_DIR "/scenarios/rigid_pd_imi2.yaml");
  s.options.mode = mode;
  s.options.discretisation = disc;
  s.options.inter_sample_method = method;
  RunScenario(state, s);
}

void Shipped(benchmark::State& state, const char* name, InterSampleMethod method) {
  rlfj::Scenario s = rlfj::LoadScenario(std::string(RLFJ_SOURCE_DIR "/scenarios/") + name + ".yaml");
  s.options.inter_sample_method = method;
  RunScenario(state, s);
}

void BM_Imi2RigidPdContinuous60s(benchmark::State& state) {
  Run(state, SimulationMode::kContinuous, ControllerDiscretisation::kForwardEuler, InterSampleMethod::kBdfNewton);
}
void BM_Imi2RigidPdSampled2500HzEuler60s(benchmark::State& state) {
  Run(state, SimulationMode::kSampledData, ControllerDiscretisation::kForwardEuler,
      InterSampleMethod::kAdamsFixedPoint);
}
void BM_Imi2RigidPdSampled2500HzEulerBdf60s(benchmark::State& state) {
  Run(state, SimulationMode::kSampledData, ControllerDiscretisation::kForwardEuler, InterSampleMethod::kBdfNewton);
}
void BM_Imi2RigidPdSampled2500HzExact60s(benchmark::State& state) {
  Run(state, SimulationMode::kSampledData, ControllerDiscretisation::kExact, InterSampleMethod::kAdamsFixedPoint);
}
void BM_Imi2RigidPdSampled2500HzExactBdf60s(benchmark::State& state) {
  Run(state, SimulationMode::kSampledData, ControllerDiscretisation::kExact, InterSampleMethod::kBdfNewton);
}

void BM_Imi2RigidPdSampled2500HzEulerErk60s(benchmark::State& state) {
  Run(state, SimulationMode::kSampledData, ControllerDiscretisation::kForwardEuler,
      InterSampleMethod::kExplicitRungeKutta);
}
void BM_Imi2RigidPdSampled2500HzExactErk60s(benchmark::State& state) {
  Run(state, SimulationMode::kSampledData, ControllerDiscretisation::kExact, InterSampleMethod::kExplicitRungeKutta);
}

BENCHMARK(BM_Imi2RigidPdContinuous60s)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_Imi2RigidPdSampled2500HzEuler60s)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_Imi2RigidPdSampled2500HzEulerBdf60s)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_Imi2RigidPdSampled2500HzExact60s)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_Imi2RigidPdSampled2500HzExactBdf60s)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_Imi2RigidPdSampled2500HzEulerErk60s)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_Imi2RigidPdSampled2500HzExactErk60s)->Unit(benchmark::kMillisecond)->Iterations(2);

// The shipped sampled-data scenarios (60 s each; paper_imi2 and
// paper_imi2_tuned diverge before the end and are timed to where they stop).
#define RLFJ_SHIPPED(name)                                                                                   \
  void BM_##name##Adams(benchmark::State& state) { Shipped(state, #name, InterSampleMethod::kAdamsFixedPoint); } \
  void BM_##name##Erk(benchmark::State& state) { Shipped(state, #name, InterSampleMethod::kExplicitRungeKutta); } \
  BENCHMARK(BM_##name##Adams)->Unit(benchmark::kMillisecond)->Iterations(1);                                   \
  BENCHMARK(BM_##name##Erk)->Unit(benchmark::kMillisecond)->Iterations(2)
RLFJ_SHIPPED(paper_imi2_rigid_pd);
RLFJ_SHIPPED(ofb_imi2);
RLFJ_SHIPPED(paper_imi2);
RLFJ_SHIPPED(paper_imi2_tuned);
RLFJ_SHIPPED(paper_imi2_tuned_emk);
RLFJ_SHIPPED(psfb_imi2_30khz);
RLFJ_SHIPPED(psfb_puma560_gravity_1khz);  // 6-DOF PSFB at 1 kHz, 20 s
#undef RLFJ_SHIPPED

}  // namespace

BENCHMARK_MAIN();
