#ifndef RLFJ_TESTS_EXCITATION_LOGS_H_
#define RLFJ_TESTS_EXCITATION_LOGS_H_

// Logs for the identification tests, with known truth:
//  - SimulateExcitationLog: the closed loop of a scenario (plant of eq. (1),
//    rigid_pd, Fourier trajectory) simulated by rlfj::Simulate and written by
//    CsvLogWriter, i.e. exactly what `rlfj simulate` writes;
//  - WriteExactSampleLog: samples of eq. (1) computed directly from a desired
//    link motion q(t) (no simulation): τ = Y θ_b, τ̇ = Ẏ θ_b, τ̈ = Ÿ θ_b
//    (generated regressor and its time derivatives), q_m = q + K_m⁻¹ τ (and
//    its derivatives), u = J q̈_m + B q̇_m + τ.

#include <fmt/format.h>
#include <unistd.h>

#include <Eigen/Core>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "runtime/csv_log.h"
#include "runtime/plant.h"
#include "runtime/scenario.h"
#include "runtime/simulator.h"
#include "runtime/trajectory.h"

namespace rlfj::testing {

// A fresh, empty temporary folder for one test, removed with its contents
// when the object goes out of scope (also when the test fails).
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_((std::filesystem::temp_directory_path() /
               fmt::format("rlfj_identify_{}_{}", name, static_cast<long>(::getpid())))
                  .string()) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;  // a destructor must not throw; nothing to do if removal fails
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Simulates `s` (its options as given, after the caller's edits) into a CSV
// log at `path`; returns the simulator's result.
inline SimulationResult SimulateExcitationLog(const Scenario& s, const std::string& path) {
  CsvLogWriter csv(path);
  const Plant plant(*s.robot, s.plant);
  return Simulate(plant, *s.controller, *s.trajectory, s.initial, s.options, &csv);
}

// Exact samples of eq. (1) along `trajectory` (taken as the link motion q)
// for the plant `p`, every 1/rate s over [0, duration]: columns t, q1.., q_m1..,
// u1... Position noise of standard deviation sigma (rad, on q and q_m) is
// optional.
inline void WriteExactSampleLog(const RobotModel& robot, const PlantParameters& p, const Trajectory& trajectory,
                                double duration, double rate, const std::string& path, double sigma = 0,
                                unsigned seed = 1) {
  const int n = robot.dof, p_b = robot.num_base_params;
  std::vector<double> theta_b(static_cast<size_t>(p_b));
  robot.f.base_parameters(p.theta.data(), theta_b.data());
  const Eigen::Map<const Eigen::VectorXd> th(theta_b.data(), p_b);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMajor Y(n, p_b), Yd(n, p_b), Ydd(n, p_b);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 1);
  std::ofstream out(path);
  out << "t";
  for (const char* g : {"q", "q_m", "u"})
    for (int i = 0; i < n; ++i) out << "," << g << i + 1;
  out << "\n";
  const long rows = static_cast<long>(std::llround(duration * rate));
  for (long k = 0; k <= rows; ++k) {
    const double t = static_cast<double>(k) / rate;
    const TrajectoryJet<double> j = trajectory.At(t);
    robot.f.regressor(j[0].data(), j[1].data(), j[2].data(), Y.data());
    robot.f.regressor_dot(j[0].data(), j[1].data(), j[2].data(), j[3].data(), Yd.data());
    robot.f.regressor_ddot(j[0].data(), j[1].data(), j[2].data(), j[3].data(), j[4].data(), Ydd.data());
    const Eigen::VectorXd tau = Y * th, tau_d = Yd * th, tau_dd = Ydd * th;
    std::vector<double> q(static_cast<size_t>(n)), q_m(q), u(q);
    for (int i = 0; i < n; ++i) {
      const double K = p.K_m[static_cast<size_t>(i)];
      q[static_cast<size_t>(i)] = j[0][static_cast<size_t>(i)];
      q_m[static_cast<size_t>(i)] = j[0][static_cast<size_t>(i)] + tau[i] / K;
      const double q_md = j[1][static_cast<size_t>(i)] + tau_d[i] / K;
      const double q_mdd = j[2][static_cast<size_t>(i)] + tau_dd[i] / K;
      u[static_cast<size_t>(i)] = p.J[static_cast<size_t>(i)] * q_mdd + p.B[static_cast<size_t>(i)] * q_md + tau[i];
    }
    out << fmt::format("{:.17g}", t);
    for (double v : q) out << fmt::format(",{:.17g}", v + sigma * noise(rng));
    for (double v : q_m) out << fmt::format(",{:.17g}", v + sigma * noise(rng));
    for (double v : u) out << fmt::format(",{:.17g}", v);
    out << "\n";
  }
}

}  // namespace rlfj::testing

#endif  // RLFJ_TESTS_EXCITATION_LOGS_H_
