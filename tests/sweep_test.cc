// `rlfj sweep` (sweep/, docs/sweep.md): a bad spec is refused with its file,
// line and key; a task is a pure function of (spec, index) whose overrides
// reach the parsed scenario exactly; the draws follow their distributions;
// and the results are the same bytes from 1 thread, 2 threads, 2 Slurm
// shards (run through the emitted job scripts) + merge, and 2 MPI ranks,
// also after a kill -9 and a resume that reruns no finished task.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/input_error.h"
#include "runtime/plant.h"
#include "runtime/scenario.h"
#include "sweep/sbatch.h"
#include "sweep/sweep_spec.h"
#include "sweep/sweep_summary.h"
#include "sweep/sweep_task.h"
#include "tests/mpirun_command.h"

extern char** environ;

namespace rlfj {
namespace {

namespace fs = std::filesystem;

const std::string kBase = std::string(RLFJ_SOURCE_DIR) + "/scenarios/ofb_imi2.yaml";

// 2 x 2 grid x 6 samples = 24 tasks of 1 s of ofb_imi2 at 2.5 kHz; the
// stop_when.max_abs_u = 100 half fails (the OFB's start needs far more torque
// than 100 N m), the other half runs through.
std::string EngineSpec() {
  return "name: engines\n"
         "base: " +
         kBase +
         "\n"
         "set: {duration: 1, outputs.steady_state_window: 0.5}\n"
         "grid:\n"
         "  - {key: controller.gains.k_s, values: [20, 32.5605]}\n"
         "  - {key: stop_when.max_abs_u, values: [1e6, 100]}\n"
         "random:\n"
         "  - {key: plant.J, distribution: uniform, low: 0.8, high: 1.2, relative: true}\n"
         "  - {key: plant.K_m, distribution: normal, mean: 1, std: 0.1, low: 0.7, high: 1.3, relative: true}\n"
         "  - {key: measurement.link_noise_std, distribution: log_uniform, low: 1e-6, high: 1e-4}\n"
         "samples: 6\n"
         "seed: 42\n";
}

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("rlfj_sweep_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  // Runs a command line (our own paths only) with output into *out; returns the exit status.
  int Run(const std::string& cmd, std::string* out = nullptr) const {
    const fs::path log = dir_ / "cmd_output.txt";
    const int status = std::system((cmd + " >" + log.string() + " 2>&1").c_str());
    if (out) *out = Read(log);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string Sweep(const std::string& args) const { return std::string(RLFJ_EXE) + " sweep " + args; }
  fs::path dir_;
};

// ---------------------------------------------------------------- the spec

struct BadSpec {
  const char* what;
  std::string text;
  int line;
  const char* key;  // a part of the error's key path
};

TEST_F(SweepTest, RefusesBadSpecsWithFileLineAndKey) {
  const std::string base = "base: " + kBase + "\n";
  const std::vector<BadSpec> cases = {
      {"unknown top-level key", base + "smaples: 3\n", 2, "smaples"},
      {"missing base", "samples: 3\n", 1, "base"},
      {"base file missing", "base: /nonexistent/x.yaml\n", 1, "base"},
      {"key path the schema lacks", base + "grid:\n  - key: controller.gains.nope\n    values: [1]\n", 4,
       "grid[0].values[0]"},
      {"value out of ScenarioLimits", base + "grid:\n  - {key: sample_rate, values: [2500, 1e9]}\n", 3,
       "grid[0].values[1]"},
      {"non-finite value", base + "grid:\n  - key: duration\n    values:\n      - .inf\n", 5, "grid[0].values[0]"},
      {"malformed key path", base + "grid:\n  - {key: 'a..b', values: [1]}\n", 3, "grid[0].key"},
      {"random range empty",
       base + "random:\n  - {key: plant.J, distribution: uniform, low: 1.2, high: 0.8, relative: true}\n", 3,
       "random[0].high"},
      {"random end out of range",
       base + "random:\n  - {key: sample_rate, distribution: uniform, low: 1000, high: 1e7}\n", 3, "random[0]"},
      {"relative without a base value",
       base + "random:\n  - {key: torque_limit, distribution: uniform, low: 0.8, high: 1.2, relative: true}\n", 3,
       "random[0].key"},
      {"normal without mass in the bounds",
       base +
           "random:\n  - {key: plant.J, distribution: normal, mean: 1, std: 0.01, low: 2, high: 3, relative: true}\n",
       3, "random[0].low"},
      {"unknown distribution", base + "random:\n  - {key: plant.J, distribution: cauchy, low: 0.8, high: 1.2}\n", 3,
       "random[0].distribution"},
      {"swept twice", base + "set: {duration: 1}\ngrid:\n  - {key: duration, values: [1, 2]}\n", 4, "grid[0].key"},
      {"unknown metric", base + "metrics: [max_abs_u, nope]\n", 2, "metrics[1]"},
      {"samples zero", base + "samples: 0\n", 2, "samples"},
      {"set refused by the scenario", base + "set: {duration: -1}\n", 2, "set"},
  };
  for (const BadSpec& c : cases) {
    const std::string file = Write("bad.yaml", c.text);
    try {
      LoadSweepSpec(file);
      ADD_FAILURE() << c.what << ": accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), file) << c.what << ": " << e.what();
      EXPECT_EQ(e.line(), c.line) << c.what << ": " << e.what();
      EXPECT_NE(e.key().find(c.key), std::string::npos) << c.what << ": key '" << e.key() << "': " << e.what();
    }
  }
  // The command line: exit 2 and "rlfj: error: FILE:LINE: 'KEY': ...".
  const std::string file = Write("bad.yaml", cases[4].text);
  std::string out;
  EXPECT_EQ(Run(Sweep(file + " -o " + (dir_ / "out").string()), &out), 2) << out;
  EXPECT_NE(out.find("rlfj: error: " + file + ":3: 'grid[0].values[1]'"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// ---------------------------------------------------------------- the tasks

TEST_F(SweepTest, TaskSeedIsSplitMix64) {
  // SplitMix64 (Steele, Lea, Flood 2014) from state 0: first outputs, as in
  // the reference implementation (prng.di.unimi.it/splitmix64.c).
  EXPECT_EQ(TaskSeed(0, 0), 0xe220a8397b1dcdafull);
  EXPECT_EQ(TaskSeed(0, 1), 0x6e789e6aa1b965f4ull);
  EXPECT_EQ(TaskSeed(0, 2), 0x06c45d188009454full);
}

TEST_F(SweepTest, TaskIsAPureFunctionAndItsOverridesReachTheScenario) {
  const SweepSpec spec = LoadSweepSpec(Write("spec.yaml", EngineSpec()));
  ASSERT_EQ(spec.num_tasks(), 24);
  const Scenario base = LoadScenario(kBase);
  const std::vector<std::string> columns = AxisColumns(spec);
  const std::vector<std::string> expected = {
      "task",       "seed",         "controller.gains.k_s", "stop_when.max_abs_u",       "plant.J[0]",
      "plant.J[1]", "plant.K_m[0]", "plant.K_m[1]",         "measurement.link_noise_std"};
  EXPECT_EQ(columns, expected);
  for (long i : {0L, 7L, 23L}) {
    const SweepTask a = MakeTask(spec, i), b = MakeTask(spec, i);
    EXPECT_EQ(a.axis_values, b.axis_values);
    EXPECT_EQ(a.seed, TaskSeed(42, i));
    const Scenario s = TaskScenario(spec, a);
    // Grid point i / 6 of the 2 x 2 grid, last axis fastest.
    EXPECT_EQ(a.axis_values[0], (i / 6) / 2 == 0 ? "20" : "32.5605");
    EXPECT_EQ(s.options.stop_when.max_abs_u, (i / 6) % 2 == 0 ? 1e6 : 100.0);
    // Relative draws multiply the robot's true values (the base overrides none).
    for (size_t j = 0; j < 2; ++j) {
      EXPECT_EQ(s.plant.J[j], base.plant.J[j] * std::stod(a.axis_values[2 + j]));
      EXPECT_EQ(s.plant.K_m[j], base.plant.K_m[j] * std::stod(a.axis_values[4 + j]));
      EXPECT_EQ(s.plant.B[j], base.plant.B[j]);
    }
    EXPECT_EQ(s.options.measurement.link_noise_std, std::stod(a.axis_values[6]));
    EXPECT_EQ(s.options.measurement.noise_seed, TaskSeed(42, i) >> 15);
    EXPECT_EQ(s.options.t_final, 1.0);
  }
  EXPECT_NE(MakeTask(spec, 0).axis_values[2], MakeTask(spec, 1).axis_values[2]);
}

TEST_F(SweepTest, DrawsFollowTheirDistributions) {
  const SweepSpec spec = LoadSweepSpec(Write(
      "spec.yaml",
      "base: " + kBase +
          "\n"
          "random:\n"
          "  - {key: 'plant.J[0]', distribution: uniform, low: 0.8, high: 1.2, relative: true}\n"
          "  - {key: 'plant.K_m[1]', distribution: normal, mean: 1, std: 0.1, low: 0.8, high: 1.2, relative: true}\n"
          "  - {key: measurement.link_noise_std, distribution: log_uniform, low: 1e-6, high: 1e-4}\n"
          "  - {key: measurement.link_counts_per_rev, distribution: uniform, low: 1000, high: 1010, integer: true}\n"
          "samples: 4000\n"));
  const long n = spec.num_tasks();
  std::vector<double> u, z, l, c;
  for (long i = 0; i < n; ++i) {
    const SweepTask t = MakeTask(spec, i);
    u.push_back(std::stod(t.axis_values[0]));
    z.push_back(std::stod(t.axis_values[1]));
    l.push_back(std::log10(std::stod(t.axis_values[2])));
    c.push_back(std::stod(t.axis_values[3]));
  }
  auto mean = [](const std::vector<double>& v) {
    return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  };
  auto var = [&](const std::vector<double>& v) {
    const double m = mean(v);
    double s = 0;
    for (double x : v) s += (x - m) * (x - m);
    return s / static_cast<double>(v.size() - 1);
  };
  // Uniform on [0.8, 1.2]: mean 1, variance 0.4^2/12; 4000 draws: standard error 0.0018.
  EXPECT_NEAR(mean(u), 1.0, 0.008);
  EXPECT_NEAR(var(u), 0.16 / 12, 0.0015);
  for (double x : u) EXPECT_TRUE(x >= 0.8 && x < 1.2) << x;
  // Normal(1, 0.1) truncated at ±2σ: mean 1, variance σ²(1 − 2·2φ(2)/(2Φ(2) − 1)) = 0.774 σ².
  EXPECT_NEAR(mean(z), 1.0, 0.006);
  EXPECT_NEAR(var(z), 0.774 * 0.01, 0.0008);
  for (double x : z) EXPECT_TRUE(x >= 0.8 && x <= 1.2) << x;
  // Log-uniform on [1e-6, 1e-4]: log10 uniform on [-6, -4].
  EXPECT_NEAR(mean(l), -5.0, 0.04);
  EXPECT_NEAR(var(l), 4.0 / 12, 0.03);
  // Integer draws: whole numbers in [1000, 1010], the inner ones about equally often.
  for (double x : c) EXPECT_TRUE(x == std::round(x) && x >= 1000 && x <= 1010) << x;
  EXPECT_NEAR(static_cast<double>(std::count(c.begin(), c.end(), 1005.0)) / static_cast<double>(n), 0.1, 0.02);
  // The one-entry axis leaves the other joint at its true value.
  const Scenario base = LoadScenario(kBase);
  const Scenario s = TaskScenario(spec, MakeTask(spec, 3));
  EXPECT_EQ(s.plant.J[1], base.plant.J[1]);
  EXPECT_EQ(s.plant.K_m[0], base.plant.K_m[0]);
  EXPECT_EQ(s.options.measurement.link_counts_per_rev, c[3]);
}

TEST_F(SweepTest, ShellQuoteKeepsEveryCharacter) {
  EXPECT_EQ(ShellQuote("a b"), "'a b'");
  EXPECT_EQ(ShellQuote("it's $(x)"), "'it'\\''s $(x)'");
}

// ---------------------------------------------------------------- the engines

int CountDataLines(const fs::path& dir) {
  int lines = 0;
  for (const auto& e : fs::directory_iterator(dir / "shards")) {
    const std::string text = Read(e.path());
    lines += static_cast<int>(std::count(text.begin(), text.end(), '\n')) - 1;  // minus the header
  }
  return lines;
}

TEST_F(SweepTest, SameResultsFromThreadsShardsMpiAndAfterAKill) {
  const std::string spec = Write("spec.yaml", EngineSpec());
  std::string out;
  // 1 thread: the reference.
  ASSERT_EQ(Run(Sweep(spec + " -o " + (dir_ / "t1").string() + " --threads 1"), &out), 0) << out;
  const std::string reference = Read(dir_ / "t1" / "results.csv");
  const SweepTable table = ParseSweepTable(reference);
  ASSERT_EQ(table.text.size(), 24u);
  const int status = table.Find("status"), limit = table.Find("stop_when.max_abs_u"), u1 = table.Find("max_abs_u_1"),
            stopped = table.Find("stopped_by"), diverged = table.Find("divergence_time");
  for (size_t r = 0; r < table.text.size(); ++r) {
    EXPECT_EQ(table.text[r][0], std::to_string(r));
    if (table.text[r][static_cast<size_t>(limit)] == "100") {
      // |u| reaches more than 100 N m in every unlimited run, so every limited run stops.
      EXPECT_EQ(table.text[r][static_cast<size_t>(status)], "failed") << r;
      EXPECT_EQ(table.text[r][static_cast<size_t>(stopped)], "stop_when.max_abs_u") << r;
      EXPECT_GE(table.Number(r, diverged), 0.0) << r;
      EXPECT_LT(table.Number(r, diverged), 1.0) << r;
    } else {
      EXPECT_EQ(table.text[r][static_cast<size_t>(status)], "ok") << r;
      EXPECT_GT(table.Number(r, u1), 100.0) << r;
      EXPECT_TRUE(std::isnan(table.Number(r, diverged))) << r;
    }
  }
  const std::string summary = Read(dir_ / "t1" / "summary.md");
  EXPECT_NE(summary.find("**12 ok, 12 failed, 0 invalid**"), std::string::npos) << summary;
  EXPECT_TRUE(fs::exists(dir_ / "t1" / "plots" / "heatmap_failure.dat"));
  EXPECT_GT(fs::file_size(dir_ / "t1" / "plots" / "hist_max_ss_error_deg_1.png"), 1000u);

  // 2 threads, with the failed tasks rerun into run folders.
  ASSERT_EQ(Run(Sweep(spec + " -o " + (dir_ / "t2").string() + " --threads 2 --keep-failed-logs"), &out), 0) << out;
  EXPECT_EQ(Read(dir_ / "t2" / "results.csv"), reference);
  EXPECT_EQ(Read(dir_ / "t2" / "summary.md"), summary);
  for (int i = 0; i < 24; ++i) {
    const fs::path meta = dir_ / "t2" / "failed" / ("task-" + std::to_string(i)) / "meta.json";
    EXPECT_EQ(fs::exists(meta), (i / 6) % 2 == 1) << i;
    if ((i / 6) % 2 == 1) {
      EXPECT_NE(Read(meta).find("\"stopped_by\": \"stop_when.max_abs_u\""), std::string::npos) << i;
    }
  }

  // 2 Slurm shards, run here through the emitted array script, then its merge script.
  ASSERT_EQ(Run(Sweep(spec + " -o " + (dir_ / "slurm").string() + " --emit-sbatch 2"), &out), 0) << out;
  const std::string array = Read(dir_ / "slurm" / "slurm" / "array.sbatch");
  EXPECT_NE(array.find("#SBATCH --array=0-1\n"), std::string::npos) << array;
  EXPECT_NE(Read(dir_ / "slurm" / "slurm" / "submit.sh").find("--dependency=afterok:"), std::string::npos);
  for (int i = 0; i < 2; ++i)
    ASSERT_EQ(Run("SLURM_ARRAY_TASK_ID=" + std::to_string(i) + " bash " +
                      (dir_ / "slurm" / "slurm" / "array.sbatch").string(),
                  &out),
              0)
        << out;
  EXPECT_FALSE(fs::exists(dir_ / "slurm" / "results.csv"));
  ASSERT_EQ(Run("bash " + (dir_ / "slurm" / "slurm" / "merge.sbatch").string(), &out), 0) << out;
  EXPECT_EQ(Read(dir_ / "slurm" / "results.csv"), reference);
  EXPECT_EQ(Read(dir_ / "slurm" / "summary.md"), summary);

#ifdef RLFJ_HAVE_MPI
  // 2 MPI ranks, one thread each.
  ASSERT_EQ(Run(MpirunTwoRanks() + Sweep(spec + " -o " + (dir_ / "mpi").string() + " --threads 1"), &out), 0)
      << out;
  EXPECT_NE(out.find("on 1 thread x 2 ranks"), std::string::npos) << out;
  EXPECT_EQ(Read(dir_ / "mpi" / "results.csv"), reference);
  EXPECT_TRUE(fs::exists(dir_ / "mpi" / "shards" / "mpi-r1-t0.csv"));
#else
  GTEST_LOG_(INFO) << "built without MPI: the mpirun case is skipped";
#endif

  // kill -9 during a run, a torn last line, then a resume.
  const fs::path resumed = dir_ / "resumed";
  std::string exe = RLFJ_EXE, sweep = "sweep", o = "-o", dir = resumed.string(), threads = "--threads", one = "1";
  char* argv[] = {exe.data(), sweep.data(), const_cast<char*>(spec.c_str()), o.data(), dir.data(), threads.data(),
                  one.data(), nullptr};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv, environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  const fs::path shard = resumed / "shards" / "local-t0.csv";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    std::error_code ec;
    if (fs::exists(shard, ec) && CountDataLines(resumed) >= 5) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int wstatus = 0;
  ASSERT_EQ(::waitpid(pid, &wstatus, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(wstatus)) << "the sweep finished before it could be killed";
  const int finished = CountDataLines(resumed);
  ASSERT_GE(finished, 5);
  ASSERT_LT(finished, 24);
  EXPECT_FALSE(fs::exists(resumed / "results.csv"));
  { std::ofstream(shard, std::ios::app) << "23,1234,32.5"; }  // a line torn by the kill
  ASSERT_EQ(Run(Sweep(spec + " -o " + resumed.string() + " --threads 2"), &out), 0) << out;
  EXPECT_NE(out.find("ran " + std::to_string(24 - finished) + " ("), std::string::npos) << out;
  EXPECT_NE(out.find(std::to_string(finished) + " were done before"), std::string::npos) << out;
  EXPECT_EQ(CountDataLines(resumed), 24);  // no finished task ran twice, the torn line is gone
  EXPECT_EQ(Read(resumed / "results.csv"), reference);

  // Another sweep into the same folder is refused, and nothing is run.
  const std::string other = Write("other.yaml", std::regex_replace(EngineSpec(), std::regex("seed: 42"), "seed: 43"));
  EXPECT_EQ(Run(Sweep(other + " -o " + resumed.string()), &out), 1) << out;
  EXPECT_NE(out.find("holds the results of another sweep"), std::string::npos) << out;
}

}  // namespace
}  // namespace rlfj
