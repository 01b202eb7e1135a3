// Run folders and the `rlfj simulate` / `rlfj report` commands: what a run
// writes, that a failed run leaves a readable partial log and a non-zero
// exit code, that a non-empty folder is not overwritten without --force, and
// that bad input exits with 2 naming file and line.
#include "runtime/run_folder.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "runtime/controller_registry.h"
#include "runtime/csv_log.h"
#include "runtime/plots.h"
#include "runtime/scenario.h"
#include "tests/failing_controller.h"

namespace rlfj {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class RunFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rlfj_run_folder_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  std::string Write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  static std::string Read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  // Runs the rlfj executable; returns its exit status, output in *out.
  int Rlfj(const std::string& args, std::string* out) const {
    const fs::path log = dir_ / "cli_output.txt";
    const std::string cmd = std::string(RLFJ_EXE) + " " + args + " >" + log.string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    *out = Read(log);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  fs::path dir_;
};

const char* kShort = R"(name: short_pd
robot: imi2
controller:
  name: rigid_pd
  gains: {K_p: [400, 40], K_d: [60, 4], feedforward: rigid}
trajectory: {type: smooth_start_chirp}
duration: 2
tolerances: {rtol: 1e-8, atol: 1e-8}
outputs: {log_rate: 50, steady_state_window: 1}
)";

TEST_F(RunFolderTest, WritesLogMetaSummaryAndPlots) {
  const Scenario s = ParseScenario(kShort, "short.yaml");
  const fs::path run = dir_ / "run";
  const RunOutcome out = RunScenario(s, run.string(), {});
  ASSERT_TRUE(out.result.ok) << out.result.message;
  EXPECT_EQ(out.plot_warning, "");

  const LogTable log = ReadLogCsv((run / "log.csv").string());
  EXPECT_EQ(log.rows.size(), 101u);  // 2 s at 50 Hz, both ends
  EXPECT_EQ(log.columns.size(), 1u + 8 * 2 + 2);
  EXPECT_EQ(log.columns.back(), "xi2");

  const json meta = json::parse(Read(run / "meta.json"));
  EXPECT_EQ(meta["status"], "ok");
  EXPECT_EQ(meta["scenario"]["yaml"], kShort);
  EXPECT_GT(meta["cvode"]["steps"].get<long>(), 0);
  EXPECT_GT(meta["cvode"]["jac_evals"].get<long>(), 0);
  EXPECT_EQ(meta["options"]["rtol"].get<double>(), 1e-8);
  EXPECT_TRUE(meta["versions"].contains("sundials"));
  EXPECT_EQ(meta["feedforward"]["max_abs_u_ff"].size(), 2u);
  EXPECT_FALSE(fs::exists(run / "meta.json.tmp"));

  // The steady-state error in meta.json is the max over the last second of the log.
  double worst = 0;
  for (const auto& row : log.rows)
    if (row[0] >= 1.0 - 1e-12) worst = std::max(worst, std::abs(row[log.Find("e1")]) * 180 / M_PI);
  EXPECT_NEAR(meta["summary"]["joints"][0]["max_abs_error_steady_state_deg"].get<double>(), worst, 1e-9 * worst);

  const std::string md = Read(run / "summary.md");
  EXPECT_NE(md.find("Table I"), std::string::npos);
  EXPECT_NE(md.find("| 0.09 | 0.25 |"), std::string::npos) << md;
  EXPECT_NE(md.find("What the trajectory requires"), std::string::npos);
  for (const char* png : {"tracking_error.png", "deflection.png", "torque.png"})
    EXPECT_GT(fs::file_size(run / "plots" / png), 1000u) << png;
}

TEST_F(RunFolderTest, RefusesNonEmptyFolderWithoutForce) {
  const Scenario s = ParseScenario(kShort, "short.yaml");
  const fs::path run = dir_ / "run";
  fs::create_directories(run);
  Write("run/notes.txt", "keep me");
  EXPECT_THROW(RunScenario(s, run.string(), {}), std::runtime_error);
  EXPECT_FALSE(fs::exists(run / "log.csv"));
  RunOptions force;
  force.force = true;
  EXPECT_TRUE(RunScenario(s, run.string(), force).result.ok);
  EXPECT_EQ(Read(run / "notes.txt"), "keep me");
}

// (d) A controller that fails at t = 1 s: the run stops there, log.csv holds
// every row before it, meta.json and summary.md say why.
TEST_F(RunFolderTest, FailedRunLeavesReadablePartialLog) {
  RegisterController("fails_at_1", [](const RobotModel&, const YamlField&) {
    return std::make_unique<testing::FailsAtOneSecond>();
  });
  const Scenario s = ParseScenario(R"(robot: imi2
controller: {name: fails_at_1}
trajectory: {type: smooth_start_envelope}
duration: 5
tolerances: {rtol: 1e-8, atol: 1e-8}
)",
                                   "fails.yaml");
  const fs::path run = dir_ / "run";
  const RunOutcome out = RunScenario(s, run.string(), {});
  EXPECT_FALSE(out.result.ok);
  const LogTable log = ReadLogCsv((run / "log.csv").string());
  ASSERT_EQ(log.rows.size(), 100u);  // t = 0, 0.01, ..., 0.99
  EXPECT_NEAR(log.rows.back()[0], 0.99, 1e-12);
  EXPECT_EQ(log.columns.back(), "clock");
  const json meta = json::parse(Read(run / "meta.json"));
  EXPECT_EQ(meta["status"], "failed");
  EXPECT_NE(meta["message"].get<std::string>().find("deliberate failure"), std::string::npos);
  EXPECT_NE(Read(run / "summary.md").find("**failed**"), std::string::npos);
}

TEST_F(RunFolderTest, CliSimulateReportAndExitCodes) {
  const std::string scenario = Write("short.yaml", kShort);
  const fs::path run = dir_ / "run";
  std::string out;
  ASSERT_EQ(Rlfj("simulate " + scenario + " -o " + run.string() + " --no-plots", &out), 0) << out;
  EXPECT_NE(out.find("ok"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(run / "summary.md"));

  // A second run into the same folder needs --force.
  EXPECT_EQ(Rlfj("simulate " + scenario + " -o " + run.string(), &out), 1) << out;
  EXPECT_NE(out.find("not empty"), std::string::npos) << out;

  // report rebuilds summary.md from log.csv and meta.json.
  fs::remove(run / "summary.md");
  ASSERT_EQ(Rlfj("report " + run.string() + " --no-plots", &out), 0) << out;
  EXPECT_NE(Read(run / "summary.md").find("Maximum steady-state tracking error"), std::string::npos);

  // A CVODE failure (step limit): exit 1, partial log with the initial row.
  std::string failing = kShort;
  failing.replace(failing.find("atol: 1e-8}"), 11, "atol: 1e-8, max_steps: 2}");
  const fs::path run2 = dir_ / "run2";
  EXPECT_EQ(Rlfj("simulate " + Write("fails.yaml", failing) + " -o " + run2.string() + " --no-plots", &out), 1)
      << out;
  EXPECT_NE(out.find("CV_TOO_MUCH_WORK"), std::string::npos) << out;
  EXPECT_EQ(ReadLogCsv((run2 / "log.csv").string()).rows.size(), 1u);
  EXPECT_EQ(json::parse(Read(run2 / "meta.json"))["status"], "failed");

  // Bad input: exit 2, file and line named.
  const std::string bad = Write("bad.yaml", std::string(kShort) + "durration: 3\n");
  EXPECT_EQ(Rlfj("simulate " + bad + " -o " + (dir_ / "run3").string(), &out), 2) << out;
  EXPECT_NE(out.find("bad.yaml:10: 'durration': unknown key"), std::string::npos) << out;
}

TEST_F(RunFolderTest, LogReaderDropsOnlyAnIncompleteLastLine) {
  const std::string truncated = Write("t.csv", "t,x\n0,1\n0.5,2\n1,3");
  const LogTable log = ReadLogCsv(truncated);
  ASSERT_EQ(log.rows.size(), 2u);
  EXPECT_EQ(log.rows[1], (std::vector<double>{0.5, 2}));
  EXPECT_EQ(ReadLogCsv(Write("c.csv", "t,x\n0,1\n1,3\n")).rows.size(), 2u);
  EXPECT_THROW(ReadLogCsv(Write("m.csv", "t,x\n0,1\n0.5\n1,3\n")), std::runtime_error);
}

// A 6-DOF arm's PSFB logs 252 entries of Φ̂_v: plotted series by series,
// gnuplot re-read the 661-column log for each (70 s for 20 s of the PUMA at
// 100 Hz). Large blocks go to one data file with a block per entry, which
// must hold the log's values; small blocks keep one titled series each.
TEST_F(RunFolderTest, LargeEstimateBlocksArePlottedFromOneDataFile) {
  LogTable log;
  log.columns = {"t", "e1", "deflection1", "u1"};
  const int big = static_cast<int>(kTitledEstimateSeries) + 18, small = 3;
  for (int k = 0; k < big; ++k) log.columns.push_back("Phi_v_hat[" + std::to_string(k) + "]");
  for (int k = 0; k < small; ++k) log.columns.push_back("theta_L_hat[" + std::to_string(k) + "]");
  const int rows = 50;
  for (int r = 0; r < rows; ++r) {
    std::vector<double> row = {0.01 * r, 1e-3 * r, 2e-3 * r, 0.5 + 0.01 * r};
    for (int k = 0; k < big + small; ++k) row.push_back(k + 0.001 * r);
    log.rows.push_back(row);
  }
  const fs::path run = dir_ / "run";
  fs::create_directories(run);
  {
    CsvLogWriter csv((run / "log.csv").string());  // what plots.gp reads for the per-joint figures
    csv.Begin(log.columns);
    for (const auto& row : log.rows) csv.Row(row);
    csv.Close();
  }
  ASSERT_EQ(WritePlots(run.string(), log, 1, "fixture"), "");
  const std::string gp = Read(run / "plots" / "plots.gp");
  size_t from_dat = 0, titled = 0;
  for (size_t at = gp.find("'Phi_v_hat.dat'"); at != std::string::npos; at = gp.find("'Phi_v_hat.dat'", at + 1))
    ++from_dat;
  for (size_t at = gp.find("title 'theta_L_hat["); at != std::string::npos; at = gp.find("title 'theta_L_hat[", at + 1))
    ++titled;
  EXPECT_EQ(from_dat, 1u) << gp;
  EXPECT_EQ(titled, static_cast<size_t>(small)) << gp;
  EXPECT_EQ(gp.find("title 'Phi_v_hat["), std::string::npos) << gp;
  EXPECT_GT(fs::file_size(run / "plots" / "link_estimates.png"), 1000u);

  // Block k holds "t,Φ̂_v[k],k" for every row, each block ended by a blank line.
  std::ifstream in(run / "plots" / "Phi_v_hat.dat");
  std::string line;
  int blocks = 0, r = 0;
  while (std::getline(in, line)) {
    if (line.empty()) {
      EXPECT_EQ(r, rows) << "block " << blocks;
      ++blocks, r = 0;
      continue;
    }
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream cells(line);
    double t = 0, v = 0;
    int k = -1;
    cells >> t >> v >> k;
    EXPECT_EQ(k, blocks);
    EXPECT_NEAR(t, log.rows[r][0], 1e-9);
    EXPECT_NEAR(v, log.rows[r][4 + blocks], 1e-8 * std::abs(log.rows[r][4 + blocks]));
    ++r;
  }
  EXPECT_EQ(blocks, big);
}

}  // namespace
}  // namespace rlfj
