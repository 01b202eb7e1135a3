// Downstream use of rlfj (docs/library.md): the robot compiled in by
// rlfj_add_robot is found by name, checked against one identity of its
// generated model, and simulated under the motor-side PD baseline.
#include <rlfj/sim.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace {

// Y(q, q̇, q̈) θ_b = M(q) q̈ + V_m(q, q̇) q̇ + G(q) + F_d q̇ (eq. 4): the
// regressor times the base parameters of the description's θ equals the
// inverse dynamics at θ, at random points. Both sides come from different
// generated functions (regressor/base_parameters vs inverse_dynamics).
double WorstRegressorResidual(const rlfj::RobotModel& r) {
  const int n = r.dof;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2, 2);
  std::vector<double> theta_b(r.num_base_params), Y(n * r.num_base_params), tau(n);
  r.f.base_parameters(r.theta_true.data(), theta_b.data());
  double worst = 0;
  for (int k = 0; k < 20; ++k) {
    std::vector<double> q(n), qd(n), qdd(n);
    for (int i = 0; i < n; ++i) q[i] = u(rng), qd[i] = u(rng), qdd[i] = u(rng);
    r.f.regressor(q.data(), qd.data(), qdd.data(), Y.data());
    r.f.inverse_dynamics(q.data(), qd.data(), qdd.data(), r.theta_true.data(), tau.data());
    for (int i = 0; i < n; ++i) {
      double y = 0;
      for (int j = 0; j < r.num_base_params; ++j) y += Y[i * r.num_base_params + j] * theta_b[j];
      worst = std::max(worst, std::abs(y - tau[i]) / (1 + std::abs(tau[i])));
    }
  }
  return worst;
}

struct CountRows : rlfj::SimulationObserver {
  long rows = 0;
  void Begin(const std::vector<std::string>&) override {}
  void Row(const std::vector<double>&) override { ++rows; }
};

constexpr const char* kScenario = R"(
robot: downstream2
controller:
  name: rigid_pd
  gains: {K_p: [300, 200], K_d: [40, 30], tau: 0.002, feedforward: rigid}
trajectory: {type: smooth_start_chirp, amplitude: 0.5, omega: 2.0, c: 0.01}
duration: 2
mode: continuous
tolerances: {rtol: 1e-8, atol: 1e-8}
outputs: {log_rate: 100, steady_state_window: 1}
)";

}  // namespace

int main() {
  const rlfj::RobotModel& robot = rlfj::FindRobot("downstream2");
  std::printf("robot %s (%s): %d joints, %d base parameters, psfb %s\n", robot.name.c_str(), robot.origin.c_str(),
              robot.dof, robot.num_base_params, robot.psfb.available ? "generated" : "absent");
  const double residual = WorstRegressorResidual(robot);
  std::printf("max |Y theta_b - tau| / (1 + |tau|) over 20 points: %.3g\n", residual);

  const rlfj::Scenario s = rlfj::ParseScenario(kScenario, "downstream2_pd.yaml");
  const rlfj::Plant plant(*s.robot, s.plant);
  CountRows rows;
  const rlfj::SimulationResult result = rlfj::Simulate(plant, *s.controller, *s.trajectory, s.initial, s.options, &rows);
  std::printf("simulated %.2f s: %s, %ld log rows, %ld CVODE steps\n", result.t_reached, result.ok ? "ok" : "failed",
              rows.rows, result.stats.steps);

  const bool pass = robot.origin == "registered" && robot.psfb.available && residual < 1e-10 && result.ok &&
                    rows.rows == 201;
  std::printf("%s\n", pass ? "PASS" : "FAIL");
  return pass ? 0 : 1;
}
