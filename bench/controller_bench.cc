// Nanoseconds per call of the generated PSFB controller (u and all state
// derivatives, generated/<robot>/psfb.hpp), through the registry as the
// simulator calls it, at random closed-loop points. The baseline measured in
// the same process is one evaluation of the plant's right-hand side of eq. (1)
// for the same robot (M, V_m q̇ + G, F_d q̇ and a dense solve for q̈): the ratio
// says what the controller costs inside a simulation. Each benchmark carries
// the flop count of `derivative` from meta.json as the counter "flops".
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <fstream>
#include <nlohmann/json.hpp>

#include "runtime/robot_model.h"
#include "verify/controller_checks.h"

namespace rlfj {
namespace {

constexpr int kPoints = 256;

double DerivativeFlops(const std::string& robot) {
  std::ifstream in(std::string(RLFJ_SOURCE_DIR) + "/generated/" + robot + "/meta.json");
  const nlohmann::json meta = nlohmann::json::parse(in);  // named: the loop below refers into it
  for (const auto& f : meta["psfb"]["functions"])
    if (f["name"] == "derivative") return f["flops"].get<double>();
  return 0;
}

void BM_PsfbDerivative(benchmark::State& state, const char* name) {
  const RobotModel& r = FindRobot(name);
  const std::vector<ClosedLoopPoint> pts = RandomClosedLoopPoints(r, kPoints, 1);
  std::vector<double> u(r.dof), x_dot(r.psfb.num_states);
  size_t k = 0;
  for (auto _ : state) {
    const ClosedLoopPoint& p = pts[k++ % kPoints];
    benchmark::DoNotOptimize(
        r.psfb.f.derivative(p.jet.data(), p.q.data(), p.q_m.data(), p.x.data(), p.gains.data(), u.data(), x_dot.data()));
    benchmark::DoNotOptimize(u.data());
    benchmark::DoNotOptimize(x_dot.data());
  }
  state.counters["flops"] = DerivativeFlops(name);
  state.counters["states"] = r.psfb.num_states;
}

void BM_PlantRhs(benchmark::State& state, const char* name) {
  const RobotModel& r = FindRobot(name);
  const int n = r.dof;
  const std::vector<ClosedLoopPoint> pts = RandomClosedLoopPoints(r, kPoints, 1);
  std::vector<double> M(n * n), h(n), f(n);
  Eigen::MatrixXd Mm(n, n);
  Eigen::VectorXd rhs(n), qdd(n);
  size_t k = 0;
  for (auto _ : state) {
    const ClosedLoopPoint& p = pts[k++ % kPoints];
    r.f.mass_matrix(p.q.data(), r.theta_true.data(), M.data());
    r.f.coriolis_gravity(p.q.data(), p.q_dot.data(), r.theta_true.data(), h.data());
    r.f.friction(p.q_dot.data(), r.theta_true.data(), f.data());
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) Mm(i, j) = M[i * n + j];
      rhs[i] = r.K_m[i] * (p.q_m[i] - p.q[i]) - h[i] - f[i];
    }
    qdd = Mm.llt().solve(rhs);
    benchmark::DoNotOptimize(qdd.data());
  }
}

BENCHMARK_CAPTURE(BM_PsfbDerivative, imi2, "imi2");
BENCHMARK_CAPTURE(BM_PlantRhs, imi2, "imi2");
BENCHMARK_CAPTURE(BM_PsfbDerivative, spong1, "spong1");
BENCHMARK_CAPTURE(BM_PlantRhs, spong1, "spong1");
BENCHMARK_CAPTURE(BM_PsfbDerivative, planar3, "planar3");
BENCHMARK_CAPTURE(BM_PlantRhs, planar3, "planar3");

}  // namespace
}  // namespace rlfj

BENCHMARK_MAIN();
