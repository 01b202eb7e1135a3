// Nanoseconds per call of the generated PSFB and OFB controllers (u and all
// state derivatives, generated/<robot>/psfb.hpp, ofb.hpp), through the registry as the
// simulator calls it, at random closed-loop points. The baseline measured in
// the same process is one evaluation of the plant's right-hand side of eq. (1)
// for the same robot (runtime's Plant, as the simulator calls it): the ratio
// says what the controller costs inside a simulation. Each benchmark carries
// the flop count of `derivative` from meta.json as the counter "flops".
#include <benchmark/benchmark.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "runtime/plant.h"
#include "runtime/robot_model.h"
#include "bench/registry_derivative.h"
#include "verify/controller_checks.h"

namespace rlfj {
using namespace rlfj::verify;  // verify/
namespace {

constexpr int kPoints = 256;

double DerivativeFlops(const std::string& robot, const char* kind) {
  std::ifstream in(std::string(RLFJ_SOURCE_DIR) + "/generated/" + robot + "/meta.json");
  const nlohmann::json meta = nlohmann::json::parse(in);  // named: the loop below refers into it
  for (const auto& f : meta[kind]["functions"])
    if (f["name"] == "derivative") return f["flops"].get<double>();
  return 0;
}

void BM_ControllerDerivative(benchmark::State& state, const char* name, const char* kind) {
  const RobotModel& r = FindRobot(name);
  bench::TimeRegistryDerivative(state, r, kind, kPoints);
  const GeneratedControllerInfo& c = r.Controller(kind);
  state.counters["flops"] = DerivativeFlops(name, kind);
  state.counters["states"] = c.num_states;
}

void BM_PsfbDerivative(benchmark::State& state, const char* name) { BM_ControllerDerivative(state, name, "psfb"); }
void BM_OfbDerivative(benchmark::State& state, const char* name) { BM_ControllerDerivative(state, name, "ofb"); }

void BM_PlantRhs(benchmark::State& state, const char* name) {
  const RobotModel& r = FindRobot(name);
  const Plant plant(r, TrueParameters(r));
  const std::vector<ClosedLoopPoint> pts = RandomClosedLoopPoints(r, kPoints, 1);
  std::vector<std::vector<double>> X(kPoints);
  for (int k = 0; k < kPoints; ++k)
    for (const auto* v : {&pts[k].q, &pts[k].q_dot, &pts[k].q_m, &pts[k].q_m_dot}) X[k].insert(X[k].end(), v->begin(), v->end());
  const std::vector<double> u(r.dof, 0.0);
  std::vector<double> X_dot(4 * r.dof);
  size_t k = 0;
  for (auto _ : state) {
    plant.Derivative(X[k++ % kPoints].data(), u.data(), X_dot.data());
    benchmark::DoNotOptimize(X_dot.data());
  }
}

BENCHMARK_CAPTURE(BM_PsfbDerivative, imi2, "imi2");
BENCHMARK_CAPTURE(BM_OfbDerivative, imi2, "imi2");
BENCHMARK_CAPTURE(BM_PlantRhs, imi2, "imi2");
BENCHMARK_CAPTURE(BM_PsfbDerivative, spong1, "spong1");
BENCHMARK_CAPTURE(BM_OfbDerivative, spong1, "spong1");
BENCHMARK_CAPTURE(BM_PlantRhs, spong1, "spong1");
BENCHMARK_CAPTURE(BM_PsfbDerivative, planar3, "planar3");
BENCHMARK_CAPTURE(BM_OfbDerivative, planar3, "planar3");
BENCHMARK_CAPTURE(BM_PlantRhs, planar3, "planar3");
BENCHMARK_CAPTURE(BM_PsfbDerivative, puma560, "puma560");
BENCHMARK_CAPTURE(BM_OfbDerivative, puma560, "puma560");
BENCHMARK_CAPTURE(BM_PlantRhs, puma560, "puma560");
BENCHMARK_CAPTURE(BM_PsfbDerivative, ur5e, "ur5e");
BENCHMARK_CAPTURE(BM_OfbDerivative, ur5e, "ur5e");
BENCHMARK_CAPTURE(BM_PlantRhs, ur5e, "ur5e");
BENCHMARK_CAPTURE(BM_PsfbDerivative, panda, "panda");
BENCHMARK_CAPTURE(BM_OfbDerivative, panda, "panda");
BENCHMARK_CAPTURE(BM_PlantRhs, panda, "panda");

}  // namespace
}  // namespace rlfj

BENCHMARK_MAIN();
