// Output-error refinement (identify/output_error.h): from a start 5 % off
// the truth, fitting simulated to logged q and q_m recovers the parameters
// of a noise-free closed-loop imi2 log.
#include "identify/output_error.h"

#include <gtest/gtest.h>

#include <cmath>

#include "excitation_logs.h"
#include "identify/idim_ls.h"
#include "runtime/scenario.h"

namespace rlfj::identify {
namespace {

using testing::SimulateExcitationLog;
using testing::TempDir;

TEST(OutputError, ConvergesToTheTruthFromAPerturbedStart) {
  Scenario s = LoadScenario("scenarios/excitation_imi2.yaml");
  s.options.t_final = 12;
  const TempDir tmp("output_error");
  const std::string path = tmp.path() + "/log.csv";
  ASSERT_TRUE(SimulateExcitationLog(s, path).ok);
  const RobotModel& robot = *s.robot;
  const ExperimentLog log = ReadExperimentLog(path, robot.dof);
  const ProcessedSignals sig = ProcessLog(log, {}, MinIdimSamples(robot));
  // The start: the truth (computed here from the scenario's plant) with
  // every parameter 5 % off, alternately up and down.
  Identification start;
  start.layout = MakeLayout(robot);
  const int n = robot.dof, p_b = robot.num_base_params;
  Eigen::VectorXd truth(p_b + 3 * n);
  robot.f.base_parameters(s.plant.theta.data(), truth.data());
  for (int i = 0; i < n; ++i) {
    truth[p_b + i] = s.plant.J[static_cast<size_t>(i)];
    truth[p_b + n + i] = s.plant.B[static_cast<size_t>(i)];
    truth[p_b + 2 * n + i] = s.plant.K_m[static_cast<size_t>(i)];
  }
  start.value = truth;
  for (int j = 0; j < truth.size(); ++j) start.value[j] *= j % 2 ? 1.05 : 0.95;
  start.std_dev = Eigen::VectorXd::Zero(truth.size());

  OutputErrorOptions o;
  o.max_segments = 3;
  const Identification oe = RefineOutputError(robot, log, sig, start, o);
  EXPECT_EQ(oe.method, "output-error");
  for (int j = 0; j < truth.size(); ++j) {
    const std::string& name = oe.layout.names[static_cast<size_t>(j)];
    EXPECT_NEAR(oe.value[j], truth[j], 0.01 * std::abs(truth[j])) << name;
    EXPECT_NEAR(oe.value[j], truth[j], 1e-4 * std::abs(truth[j])) << name;  // measured: 3e-6
    EXPECT_TRUE(std::isfinite(oe.std_dev[j])) << name;
  }
  // 3 segments of 2 s compared at 100 Hz: 201 rows each, q and q_m of 2 joints.
  EXPECT_EQ(oe.samples, 3 * 201);
  EXPECT_EQ(oe.equations, 3 * 201 * 4);
  for (double r : oe.residual_rms) EXPECT_LT(r, 1e-6);  // rad
  EXPECT_EQ(oe.mass_matrix.not_positive_definite, 0);
}

TEST(OutputError, ALogShorterThanOneSegmentIsAnInputError) {
  Scenario s = LoadScenario("scenarios/excitation_imi2.yaml");
  s.options.t_final = 3;
  const TempDir tmp("output_error_short");
  const std::string path = tmp.path() + "/log.csv";
  ASSERT_TRUE(SimulateExcitationLog(s, path).ok);
  const RobotModel& robot = *s.robot;
  const ExperimentLog log = ReadExperimentLog(path, robot.dof);
  SignalOptions so;
  so.decimation = 10;
  const ProcessedSignals sig = ProcessLog(log, so, MinIdimSamples(robot));
  const Identification idim = IdentifyIdimLs(robot, sig, {});
  OutputErrorOptions o;
  o.segment_seconds = 5;
  EXPECT_THROW(RefineOutputError(robot, log, sig, idim, o), InputError);
}

}  // namespace
}  // namespace rlfj::identify
