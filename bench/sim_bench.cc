// Wall time of the paper-length (60 s) imi2 run under rigid_pd
// (scenarios/rigid_pd_imi2.yaml): continuous mode, and sampled-data mode at
// 2.5 kHz with each controller discretisation. Counters: the real-time
// factor (simulated s per wall s), CVODE's statistics, and the share of wall
// time spent inside CVodeReInit (once per sample period).
#include <benchmark/benchmark.h>

#include <string>

#include "runtime/plant.h"
#include "runtime/scenario.h"
#include "runtime/simulator.h"

namespace {

using rlfj::ControllerDiscretisation;
using rlfj::SimulationMode;

void Run(benchmark::State& state, SimulationMode mode, ControllerDiscretisation disc) {
  rlfj::Scenario s = rlfj::LoadScenario(RLFJ_SOURCE_DIR "/scenarios/rigid_pd_imi2.yaml");
  s.options.mode = mode;
  s.options.discretisation = disc;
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
}

void BM_Imi2RigidPdContinuous60s(benchmark::State& state) {
  Run(state, SimulationMode::kContinuous, ControllerDiscretisation::kForwardEuler);
}
void BM_Imi2RigidPdSampled2500HzEuler60s(benchmark::State& state) {
  Run(state, SimulationMode::kSampledData, ControllerDiscretisation::kForwardEuler);
}
void BM_Imi2RigidPdSampled2500HzExact60s(benchmark::State& state) {
  Run(state, SimulationMode::kSampledData, ControllerDiscretisation::kExact);
}

BENCHMARK(BM_Imi2RigidPdContinuous60s)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_Imi2RigidPdSampled2500HzEuler60s)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_Imi2RigidPdSampled2500HzExact60s)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
