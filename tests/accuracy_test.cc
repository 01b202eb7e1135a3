// A run's own error estimate (runtime/accuracy.h): on the linear flexible
// joint, whose closed form gives the true error of every logged quantity, the
// reported differences must cover it; on the stiff Table II variant the
// reported error of the logged torque must be large where an independent,
// still tighter run shows that it is; the scenario key and summary.md.
#include "runtime/accuracy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "core/input_error.h"
#include "runtime/run_folder.h"
#include "runtime/scenario.h"
#include "tests/linear_joint.h"

namespace rlfj {
namespace {

namespace fs = std::filesystem;

// Keeps a log in memory as a LogTable.
class MemoryLog final : public SimulationObserver {
 public:
  void Begin(const std::vector<std::string>& columns) override { log.columns = columns; }
  void Row(const std::vector<double>& values) override { log.rows.push_back(values); }
  LogTable log;
};

const QuantityAccuracy& Quantity(const AccuracyReport& r, const std::string& name) {
  for (const QuantityAccuracy& q : r.quantities)
    if (q.name == name) return q;
  ADD_FAILURE() << "no quantity " << name;
  return r.quantities.front();
}

// The sinusoid of simulator_test (q_d = a sin ωt from rest) at loose
// tolerances, so that the integration error is far above rounding.
TEST(AccuracyCheck, CoversTheTrueErrorOfTheLinearJoint) {
  LinearJoint lj;
  const Plant plant(lj.robot, lj.p);
  const RigidPdController controller(lj.robot, lj.gains);
  const double a = 0.4, w = 3.0;
  const FourierTrajectory sine(w, {{0.0, {a}, {0.0}}});
  const InitialState rest{{0.0}, {0.0}, {0.0}, {0.0}};
  using C = std::complex<double>;
  const Eigen::Matrix<double, 5, 5> A = lj.A();
  const Eigen::Matrix<C, 5, 1> X =
      (C(0, w) * Eigen::Matrix<C, 5, 5>::Identity() - A.cast<C>()).partialPivLu().solve(lj.b().cast<C>() * a);
  auto exact = [&](double t) -> Eigen::Matrix<double, 5, 1> {
    const Eigen::Matrix<double, 5, 1> xp = (X * std::exp(C(0, w * t))).imag();
    return xp - (A * t).exp() * X.imag();  // x(0) = 0
  };
  for (const double tol : {1e-5, 1e-7}) {
    SimulationOptions o;
    o.t_final = 5;
    o.output_interval = 0.05;
    o.rtol = tol;
    o.atol = {tol};
    MemoryLog run;
    ASSERT_TRUE(Simulate(plant, controller, sine, rest, o, &run).ok);
    const AccuracyReport rep = CheckAccuracy(plant, controller, sine, rest, o, run.log, AccuracyOptions{}, 1.0);
    ASSERT_TRUE(rep.reference_ok) << rep.message;
    EXPECT_TRUE(rep.whole_run);
    EXPECT_EQ(rep.rows, static_cast<long>(run.log.rows.size()));
    // True error per quantity, from the closed form.
    std::map<std::string, double> truth;
    const char* names[] = {"q1", "qdot1", "q_m1", "q_mdot1", "xi1"};
    for (const auto& row : run.log.rows) {
      const Eigen::Matrix<double, 5, 1> x = exact(row[0]);
      for (int s = 0; s < 5; ++s) {
        const int c = run.log.Find(names[s]);
        truth[names[s]] = std::max(truth[names[s]], std::abs(row[static_cast<size_t>(c)] - x(s)));
      }
      const double delta = x(2) - row[static_cast<size_t>(run.log.Find("q_d1"))];
      const double u = -lj.Kp * delta - lj.Kd * (delta - x(4)) / lj.tau;
      truth["u1"] = std::max(truth["u1"], std::abs(row[static_cast<size_t>(run.log.Find("u1"))] - u));
    }
    for (const auto& [name, err] : truth) {
      const double reported = Quantity(rep, name).bound();
      RecordProperty(name + "_tol" + std::to_string(static_cast<int>(-std::log10(tol))) + "_true_vs_reported",
                     ::testing::PrintToString(err) + " " + ::testing::PrintToString(reported));
      EXPECT_GE(reported, err) << name << " at tolerance " << tol;  // covers the true error
      EXPECT_LE(reported, 3 * err) << name << " at tolerance " << tol;  // and is not vacuous
      EXPECT_GT(err, 100 * 1e-15 * (1 + Quantity(rep, name).max_abs_value)) << "above rounding";
    }
  }
}

TEST(AccuracyCheck, AWindowComparesTheSameRowsAsTheWholeRun) {
  LinearJoint lj;
  const Plant plant(lj.robot, lj.p);
  const RigidPdController controller(lj.robot, lj.gains);
  const FourierTrajectory sine(3.0, {{0.0, {0.4}, {0.0}}});
  const InitialState rest{{0.0}, {0.0}, {0.0}, {0.0}};
  SimulationOptions o;
  o.t_final = 2;
  o.output_interval = 0.05;
  o.rtol = 1e-6;
  o.atol = {1e-6};
  MemoryLog run;
  ASSERT_TRUE(Simulate(plant, controller, sine, rest, o, &run).ok);
  AccuracyOptions window;
  window.has_window = true;
  window.window_t0 = 0.5;
  window.window_t1 = 1.0;
  const AccuracyReport whole = CheckAccuracy(plant, controller, sine, rest, o, run.log, AccuracyOptions{}, 1.0);
  const AccuracyReport part = CheckAccuracy(plant, controller, sine, rest, o, run.log, window, 1.0);
  EXPECT_EQ(part.rows, 11);  // 0.5, 0.55, ..., 1.0
  EXPECT_FALSE(part.whole_run);
  // The reference is the same run up to 1 s in both, so each window
  // difference is one of the whole run's.
  for (size_t i = 0; i < part.quantities.size(); ++i) EXPECT_LE(part.quantities[i].max_abs_difference,
                                                               whole.quantities[i].max_abs_difference);
  EXPECT_GE(Quantity(part, "q1").t_max, 0.5);
  EXPECT_LE(Quantity(part, "q1").t_max, 1.0);
  EXPECT_GT(Quantity(part, "q1").max_abs_difference, 0);
}

// The stiff variant of issue 16: u is ~1e12 times more sensitive to the state
// than the state is to the tolerance. The check must report a u error that is
// a sizeable fraction of u where a run 1000x tighter (independent of the
// check's own reference) confirms it, while the states stay accurate.
TEST(AccuracyCheck, StiffVariantReportsItsLargeTorqueError) {
  Scenario s = LoadScenario("scenarios/paper_imi2_stiff.yaml");
  s.options.t_final = 0.1;  // the first 0.1 s: u2 is already off by several times its size
  s.options.output_at_steps = false;
  const Plant plant(*s.robot, s.plant);
  MemoryLog run, truth;
  ASSERT_TRUE(Simulate(plant, *s.controller, *s.trajectory, s.initial, s.options, &run).ok);
  const AccuracyReport rep =
      CheckAccuracy(plant, *s.controller, *s.trajectory, s.initial, s.options, run.log, AccuracyOptions{}, 0.5);
  ASSERT_TRUE(rep.reference_ok) << rep.message;
  SimulationOptions tight = s.options;
  tight.rtol /= 1000;
  for (double& x : tight.atol) x /= 1000;
  ASSERT_TRUE(Simulate(plant, *s.controller, *s.trajectory, s.initial, tight, &truth).ok);
  ASSERT_EQ(truth.log.rows.size(), run.log.rows.size());
  for (const char* name : {"u1", "u2", "q1", "q2", "q_m1", "q_m2"}) {
    const int c = run.log.Find(name);
    double err = 0, scale = 0;
    for (size_t r = 0; r < run.log.rows.size(); ++r) {
      err = std::max(err, std::abs(run.log.rows[r][c] - truth.log.rows[r][c]));
      scale = std::max(scale, std::abs(truth.log.rows[r][c]));
    }
    const QuantityAccuracy& q = Quantity(rep, name);
    RecordProperty(std::string(name) + "_true_reported_scale", ::testing::PrintToString(err) + " " +
                                                                   ::testing::PrintToString(q.max_abs_difference) +
                                                                   " " + ::testing::PrintToString(scale));
    EXPECT_GE(q.bound(), err) << name;  // the reported bound covers the error
    EXPECT_LE(q.max_abs_difference, 4 * err) << name;
  }
  const QuantityAccuracy& u2 = Quantity(rep, "u2");
  EXPECT_GT(u2.max_abs_difference, 1e-3 * u2.max_abs_value);     // large: at least 0.1 % of max |u2|
  EXPECT_LT(Quantity(rep, "q2").max_abs_difference, 1e-6);      // while the states are fine
}

// Logged rows at CVODE's step points instead of its interpolant: on the
// stiff variant the logged u is much closer to a 1000x tighter run. The
// error of a single row depends on where CVODE's steps happen to fall (at
// 100 rows/s the largest step-point error moved from 4e-6 to 0.016 N m when
// rtol changed by 1e-6 to 10 %, sometimes above the interpolant's), so the
// claim is checked on the RMS over 100 rows and for several tolerances.
TEST(OutputAtSteps, StiffTorqueIsFarMoreAccurateAtStepPoints) {
  Scenario s = LoadScenario("scenarios/paper_imi2_stiff.yaml");
  s.options.t_final = 0.1;
  s.options.output_interval = 1e-3;
  const Plant plant(*s.robot, s.plant);
  auto run = [&](bool at_steps, double tighten) {
    SimulationOptions o = s.options;
    o.output_at_steps = at_steps;
    o.rtol /= tighten;
    for (double& x : o.atol) x /= tighten;
    MemoryLog log;
    EXPECT_TRUE(Simulate(plant, *s.controller, *s.trajectory, s.initial, o, &log).ok);
    return log.log;
  };
  const LogTable truth = run(true, 1000);
  auto rms_error = [&](const LogTable& l) {
    const int c = l.Find("u2");
    double sum = 0;
    for (size_t r = 0; r < l.rows.size(); ++r) sum += std::pow(l.rows[r][c] - truth.rows[r][c], 2);
    return std::sqrt(sum / l.rows.size());
  };
  for (const double loosen : {1.0, 1.1}) {
    const LogTable interpolated = run(false, 1 / loosen), stepped = run(true, 1 / loosen);
    ASSERT_EQ(interpolated.rows.size(), truth.rows.size());
    ASSERT_EQ(stepped.rows.size(), truth.rows.size());
    const double wi = rms_error(interpolated), ws = rms_error(stepped);
    RecordProperty("u2_rms_error_interpolated_vs_steps_" + ::testing::PrintToString(loosen),
                   ::testing::PrintToString(wi) + " " + ::testing::PrintToString(ws));
    EXPECT_LT(ws, 0.5 * wi) << "rtol x " << loosen;
  }
}

TEST(AccuracyScenarioKey, ReadsAndRejects) {
  const std::string base = R"(robot: imi2
controller:
  name: rigid_pd
  gains: {K_p: [400, 40], K_d: [60, 4], feedforward: rigid}
trajectory: {type: smooth_start_chirp}
duration: 3
)";
  const Scenario s =
      ParseScenario(base + "accuracy: {check: true, window: [1, 2.5], tighten: 50, output_at_steps: true}\n", "a.yaml");
  EXPECT_EQ(s.accuracy.check, AccuracyOptions::Check::kOn);
  EXPECT_TRUE(s.options.output_at_steps);
  EXPECT_TRUE(s.accuracy.has_window);
  EXPECT_EQ(s.accuracy.window_t1, 2.5);
  EXPECT_EQ(s.accuracy.tighten, 50);
  EXPECT_FALSE(ParseScenario(base, "b.yaml").accuracy.Enabled(3.0));  // auto: longer than 2 s
  EXPECT_TRUE(ParseScenario(base, "b.yaml").accuracy.Enabled(1.0));
  for (const char* bad : {"accuracy: {tighten: 1}\n", "accuracy: {window: [2, 4]}\n", "accuracy: {window: [2, 1]}\n",
                          "accuracy: {check: maybe}\n", "accuracy: {tolerance: 3}\n"}) {
    try {
      ParseScenario(base + bad, "bad.yaml");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.yaml:7"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("accuracy"), std::string::npos) << e.what();
    }
  }
}

TEST(AccuracyRunFolder, SummaryShowsEachFigureWithItsError) {
  const fs::path dir = fs::temp_directory_path() / ("rlfj_accuracy_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const Scenario s = ParseScenario(R"(name: short_pd
robot: imi2
controller:
  name: rigid_pd
  gains: {K_p: [400, 40], K_d: [60, 4], feedforward: rigid}
trajectory: {type: smooth_start_chirp}
duration: 1
tolerances: {rtol: 1e-8, atol: 1e-8}
outputs: {log_rate: 50, steady_state_window: 0.5, plots: false}
)",
                                   "short.yaml");
  const RunOutcome out = RunScenario(s, dir.string(), {});
  ASSERT_TRUE(out.result.ok);
  ASSERT_TRUE(out.accuracy.has_value());  // a 1 s run is checked by default
  std::ifstream in(dir / "meta.json");
  const nlohmann::json meta = nlohmann::json::parse(in);
  ASSERT_TRUE(meta.contains("accuracy"));
  EXPECT_EQ(meta["accuracy"]["rows"].get<long>(), 51);
  std::ifstream md_in(dir / "summary.md");
  std::stringstream md;
  md << md_in.rdbuf();
  EXPECT_NE(md.str().find("| Maximum required torque (N m) | "), std::string::npos);
  EXPECT_NE(md.str().find(" ± "), std::string::npos);
  EXPECT_NE(md.str().find("## Accuracy"), std::string::npos);
  // Rebuilding the report keeps the section (it is read from meta.json).
  RebuildReport(dir.string(), false);
  std::ifstream again(dir / "summary.md");
  std::stringstream md2;
  md2 << again.rdbuf();
  EXPECT_EQ(md2.str(), md.str());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rlfj
