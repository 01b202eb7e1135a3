// Wall time of the paper-length (60 s) imi2 run under rigid_pd
// (scenarios/rigid_pd_imi2.yaml): continuous mode, and sampled-data mode at
// 2.5 kHz with each controller discretisation and each inter-sample CVODE
// method (the BDF/Newton runs are the configuration used before Adams with a
// fixed-point iteration became the default, kept as the baseline). Counters:
// the real-time factor (simulated s per wall s), CVODE's statistics (totals,
// and per sample period in sampled-data mode), the share of wall time inside
// CVodeReInit, inside CVode, and in the plant's right-hand side (generated
// model code and its n×n LU, timed on its own in the same process and
// multiplied by CVODE's count of right-hand-side evaluations).
#include <benchmark/benchmark.h>

#include <chrono>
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

void Run(benchmark::State& state, SimulationMode mode, ControllerDiscretisation disc, InterSampleMethod method) {
  rlfj::Scenario s = rlfj::LoadScenario(RLFJ_SOURCE_DIR "/scenarios/rigid_pd_imi2.yaml");
  s.options.mode = mode;
  s.options.discretisation = disc;
  s.options.inter_sample_method = method;
  const rlfj::Plant plant(*s.robot, s.plant);
  rlfj::SimulationResult r;
  for (auto _ : state) {
    r = rlfj::Simulate(plant, *s.controller, *s.trajectory, s.initial, s.options, nullptr);
    if (!r.ok) state.SkipWithError(r.message.c_str());
  }
  const rlfj::IntegratorStats& st = r.stats;
  state.counters["real_time_factor"] = (s.options.t_final - s.options.t0) / r.wall_seconds;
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
  if (mode == SimulationMode::kSampledData) {
    const double periods = static_cast<double>(r.samples - 1);
    state.counters["steps_per_period"] = static_cast<double>(st.steps) / periods;
    state.counters["rhs_per_period"] = static_cast<double>(st.rhs_evals) / periods;
    state.counters["jac_per_period"] = static_cast<double>(st.jac_evals) / periods;
    state.counters["etf_per_period"] = static_cast<double>(st.err_test_fails) / periods;
    state.counters["us_per_reinit"] = 1e6 * st.reinit_seconds / static_cast<double>(st.reinits);
  }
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

}  // namespace

BENCHMARK_MAIN();
