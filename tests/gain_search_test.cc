// The gain search of `rlfj sweep` (sweep/gain_search.h, docs/gain_search.md):
// the Latin hypercube puts one point in each slice of every dimension, the
// refinement stays in the box, the ranking follows survival, limits and the
// objective, a bad search: block is refused with its file, line and key, and
// a search gives the same best candidate and the same files from 1 and 2
// threads, 2 shards and 2 MPI ranks, with the best's objective reproduced by
// an ordinary run of the best.yaml it writes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/input_error.h"
#include "runtime/run_folder.h"
#include "runtime/scenario.h"
#include "sweep/gain_search.h"
#include "sweep/latin_hypercube.h"
#include "sweep/sweep_summary.h"
#include "tests/mpirun_command.h"

namespace rlfj {
namespace {

namespace fs = std::filesystem;

const std::string kBase = std::string(RLFJ_SOURCE_DIR) + "/scenarios/paper_imi2.yaml";

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("rlfj_gain_search_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}

TEST(LatinHypercube, OnePointPerSliceOfEveryDimension) {
  const long n = 37;
  const auto p = LatinHypercube(n, 5, 11);
  ASSERT_EQ(p.size(), static_cast<size_t>(n));
  for (size_t d = 0; d < 5; ++d) {
    std::vector<long> slices;
    for (const auto& x : p) {
      ASSERT_GE(x[d], 0.0);
      ASSERT_LT(x[d], 1.0);
      slices.push_back(static_cast<long>(std::floor(x[d] * n)));
    }
    std::sort(slices.begin(), slices.end());
    for (long i = 0; i < n; ++i) EXPECT_EQ(slices[static_cast<size_t>(i)], i) << "dimension " << d;
  }
  EXPECT_EQ(LatinHypercube(n, 5, 11), p);  // a function of the seed
  EXPECT_NE(LatinHypercube(n, 5, 12), p);
}

TEST(LatinHypercube, ChildrenStayInTheBoxAndNearTheParent) {
  const std::vector<double> parent = {0.02, 0.5, 0.97};
  for (const auto& c : GaussianChildren(parent, 500, 0.7, 3))
    for (double x : c) {
      EXPECT_GE(x, 0.0);
      EXPECT_LE(x, 1.0);
    }
  for (const auto& c : GaussianChildren(parent, 20, 1e-9, 4))
    for (size_t d = 0; d < 3; ++d) EXPECT_NEAR(c[d], parent[d], 1e-8);
}

TEST(GainSearch, LogScaleMapsTheMiddleToTheGeometricMean) {
  SearchGain g;
  g.low = 0.01;
  g.high = 100;
  EXPECT_NEAR(g.At(0.5), 1.0, 1e-14);
  EXPECT_DOUBLE_EQ(g.At(0), 0.01);
  EXPECT_DOUBLE_EQ(g.At(1), 100);
  g.log_scale = false;
  EXPECT_DOUBLE_EQ(g.At(0.5), 50.005);
}

TEST(GainSearch, RanksSurvivalThenLimitsThenObjective) {
  GainSearchSpec spec;
  spec.base.dof = 2;
  spec.limit_u = 100;
  spec.limit_deflection_deg = 5;
  const std::string csv =
      "task,status,stopped_by,max_ss_error_deg_1,max_ss_error_deg_2,max_abs_u_1,max_abs_u_2,max_abs_u_ss_1,"
      "max_abs_u_ss_2,max_abs_deflection_deg_1,max_abs_deflection_deg_2,t_reached,reason\n"
      "0,ok,,0.5,2,10,90,1,1,1,4,6,\"\"\n"           // within: objective 2
      "1,ok,,0.1,0.2,10,150,1,1,1,1,6,\"\"\n"        // u over the limit by 1.5
      "2,failed,stop_when.max_abs_u,1,1,1e4,1,1,1,1,1,2.5,\"x\"\n"
      "3,failed,stop_when.max_abs_u,1,1,1e4,1,1,1,1,1,0.1,\"x\"\n"
      "4,ok,,0.3,0.4,10,10,1,1,1,1,6,\"\"\n"         // within: objective 0.4
      "5,invalid,,,,,,,,,,,\"refused\"\n"
      "6,ok,,0.1,0.1,10,10,1,1,1,10,6,\"\"\n";       // deflection over the limit by 2
  const SweepTable t = ParseSweepTable(csv);
  std::vector<SearchCandidate> c(t.text.size());
  for (size_t r = 0; r < t.text.size(); ++r) {
    c[r].task = static_cast<long>(r);
    ScoreCandidate(spec, t, r, &c[r]);
  }
  EXPECT_EQ(c[0].rank_class, 0);
  EXPECT_DOUBLE_EQ(c[0].score, 2);
  EXPECT_EQ(c[1].rank_class, 1);
  EXPECT_DOUBLE_EQ(c[1].score, 1.5);
  EXPECT_EQ(c[2].rank_class, 2);
  EXPECT_EQ(c[5].rank_class, 3);
  EXPECT_EQ(c[6].rank_class, 1);
  EXPECT_DOUBLE_EQ(c[6].score, 2);
  std::stable_sort(c.begin(), c.end(), RanksBefore);
  std::vector<long> order;
  for (const auto& x : c) order.push_back(x.task);
  EXPECT_EQ(order, (std::vector<long>{4, 0, 1, 6, 2, 3, 5}));
}

// A bad search: block is an InputError at its line and key.
TEST(GainSearch, BadSpecsNameTheLineAndKey) {
  const std::string head = "name: bad\nbase: " + kBase + "\nset: {duration: 0.5}\nsearch:\n";
  const std::string gain = "  gains:\n    - {key: controller.gains.alpha1, low: 0.5, high: 5}\n";
  struct Case {
    std::string body;
    int line;
    std::string key;
  };
  const std::vector<Case> cases = {
      {"  gains:\n    - {key: controller.gains.alpha1, low: 5, high: 0.5}\n  candidates: 4\n", 6,
       "search.gains[0].high"},
      {"  gains:\n    - {key: controller.gains.alpha1, low: 0, high: 5}\n  candidates: 4\n", 6, "search.gains[0].low"},
      {"  gains:\n    - {key: controller.gains.no_such_gain, low: 1, high: 5}\n  candidates: 4\n", 6, "search.gains"},
      // Accepted as numbers, refused by the scenario's own bound on a gain (the box's low corner):
      {"  gains:\n    - {key: controller.gains.alpha1, low: -1, high: 5, scale: linear}\n  candidates: 4\n", 6, "search.gains"},
      {"  gains:\n    - {key: duration, low: 1, high: 5}\n  candidates: 4\n", 6, "search.gains[0].key"},
      {gain + "  candidates: 0\n", 7, "search.candidates"},
      {gain, 5, "search.candidates"},
      {gain + "  candidates: 4\n  refine: {rounds: 1, parents: 0, children: 3}\n", 8, "search.refine.parents"},
      {gain + "  candidates: 4\n  objective: speed\n", 8, "search.objective"},
      {gain + "  candidates: 4\n  limits: {max_abs_u: -1}\n", 8, "search.limits.max_abs_u"},
      {gain + "  candidates: 4\n  confirm: {best: 2, set: {controller.gains.alpha1: 2}}\n", 8,
       "search.confirm.set.controller.gains.alpha1"},
      {gain + "  candidates: 4\n  confirm: {best: 2, set: {duration: -1}}\n", 8, "search.confirm.set"},
      {gain + "  candidates: 4\n  speed: 3\n", 8, "search.speed"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.body);
    try {
      ParseGainSearchSpec(head + c.body, "bad.yaml");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_EQ(e.key(), c.key) << e.what();
    }
  }
  // A search has no axes of its own.
  try {
    ParseGainSearchSpec(head + gain + "  candidates: 4\nsamples: 3\n", "bad.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "samples") << e.what();
  }
}

// ~22 candidates of paper_imi2 (2.5 kHz, quantised) over 1 s: a Latin
// hypercube, a refinement round and a confirm stage over 1.5 s.
std::string SmallSearch() {
  return "name: small\nbase: " + kBase +
         "\nset: {duration: 1, outputs.steady_state_window: 0.25}\n"
         "seed: 7\n"
         "search:\n"
         "  gains:\n"
         "    - {key: \"controller.gains.k[0]\", low: 0.3, high: 30}\n"
         "    - {key: \"controller.gains.k[1]\", low: 0.16, high: 16}\n"
         "    - {key: controller.gains.k_n2, low: 1.5e-5, high: 0.15}\n"
         "  candidates: 12\n"
         "  refine: {rounds: 1, parents: 2, children: 4, step: 0.1}\n"
         "  limits: {max_abs_u: 500}\n"
         "  confirm: {best: 2, set: {duration: 1.5}}\n";
}

TEST(GainSearch, SameBestAndFilesFromOneAndTwoThreads) {
  const fs::path root = TempDir("threads");
  fs::create_directories(root);
  const fs::path spec_file = root / "small.yaml";
  std::ofstream(spec_file) << SmallSearch();
  const GainSearchSpec spec = LoadGainSearchSpec(spec_file.string());
  GainSearchReport r[2];
  for (int t = 0; t < 2; ++t) {
    GainSearchOptions o;
    o.sweep.threads = t + 1;
    o.sweep.plots = false;
    r[t] = RunGainSearch(spec, (root / ("t" + std::to_string(t + 1))).string(), o);
    ASSERT_TRUE(r[t].complete);
  }
  ASSERT_EQ(r[0].stages.size(), 3u);
  EXPECT_EQ(r[0].stages[0].tasks, 12);
  EXPECT_EQ(r[0].stages[1].tasks, 8);
  EXPECT_EQ(r[0].stages[2].tasks, 2);
  ASSERT_TRUE(r[0].found) << "the small box holds sets that survive 1.5 s within 500 N m";
  EXPECT_EQ(r[0].best.stage, 2);  // the best comes from the confirm stage (its longer horizon)
  EXPECT_EQ(r[1].best.stage, r[0].best.stage);
  EXPECT_EQ(r[1].best.task, r[0].best.task);
  EXPECT_EQ(r[1].best.gains, r[0].best.gains);
  for (const char* f : {"candidates.csv", "search.md", "best.yaml", "stage-0.yaml", "stage-1.yaml", "confirm.yaml",
                        "stage-0/results.csv", "stage-1/results.csv", "confirm/results.csv", "confirm/summary.md"})
    EXPECT_EQ(Read(root / "t1" / f), Read(root / "t2" / f)) << f;

  // Refinement children lie near a stage-0 parent, and the confirm stage holds the best screened survivors.
  // The best's objective is what an ordinary run of best.yaml reports.
  const Scenario best = LoadScenario((root / "t1" / "best.yaml").string());
  RunOptions ro;
  const RunOutcome run = RunScenario(best, (root / "best_run").string(), ro);
  ASSERT_TRUE(run.result.ok);
  ASSERT_TRUE(run.has_summary);
  double objective = 0;
  for (const auto& j : run.summary.joints) objective = std::max(objective, j.max_abs_error_ss_deg);
  EXPECT_NEAR(objective, r[0].best.objective, 1e-9 * objective);
  for (size_t g = 0; g < spec.gains.size(); ++g) {
    EXPECT_GE(r[0].best.gains[g], spec.gains[g].low);
    EXPECT_LE(r[0].best.gains[g], spec.gains[g].high);
  }

  // A rerun finds every task done and runs none.
  GainSearchOptions o;
  o.sweep.threads = 1;
  o.sweep.plots = false;
  const GainSearchReport again = RunGainSearch(spec, (root / "t1").string(), o);
  for (const GainSearchStage& s : again.stages) EXPECT_EQ(s.ran, 0) << s.name;
  EXPECT_EQ(again.best.task, r[0].best.task);
  if (!::testing::Test::HasFailure()) fs::remove_all(root);
}

// Each stage is a sweep, so shards (rerun per stage, then a run without
// --shard for the report) and 2 MPI ranks give the same files as 1 thread.
TEST(GainSearch, ShardsAndMpiRanksGiveTheSameFiles) {
  const fs::path root = TempDir("engines");
  fs::create_directories(root);
  const fs::path spec_file = root / "small.yaml";
  std::ofstream(spec_file) << SmallSearch();
  const GainSearchSpec spec = LoadGainSearchSpec(spec_file.string());
  GainSearchOptions o;
  o.sweep.threads = 1;
  o.sweep.plots = false;
  ASSERT_TRUE(RunGainSearch(spec, (root / "ref").string(), o).complete);

  GainSearchOptions shard = o;
  shard.sweep.shard_count = 2;
  int rounds = 0;
  for (bool done = false; !done && rounds < 10; ++rounds) {
    done = true;
    for (int i = 0; i < 2; ++i) {
      shard.sweep.shard_index = i;
      const GainSearchReport r = RunGainSearch(spec, (root / "shards").string(), shard);
      EXPECT_FALSE(r.wrote_report);
      done = done && r.complete;
    }
  }
  EXPECT_EQ(rounds, 3);  // one round per stage: each needs the stage before complete
  EXPECT_FALSE(fs::exists(root / "shards" / "search.md"));
  const GainSearchReport merged = RunGainSearch(spec, (root / "shards").string(), o);
  ASSERT_TRUE(merged.wrote_report);
  for (const GainSearchStage& s : merged.stages) EXPECT_EQ(s.ran, 0) << s.name;
  EXPECT_TRUE(fs::exists(root / "shards" / "stage-1" / "shards" / "shard-1-of-2-t0.csv"));

  std::vector<std::string> engines = {"shards"};
#ifdef RLFJ_HAVE_MPI
  const std::string cmd = MpirunTwoRanks() + std::string(RLFJ_EXE) + " sweep " + spec_file.string() + " -o " +
                          (root / "mpi").string() + " --threads 1 --no-plots >" + (root / "mpi.log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << Read(root / "mpi.log");
  EXPECT_TRUE(fs::exists(root / "mpi" / "stage-0" / "shards" / "mpi-r1-t0.csv"));
  engines.push_back("mpi");
#else
  GTEST_LOG_(INFO) << "built without MPI: the mpirun case is skipped";
#endif
  for (const std::string& e : engines)
    for (const char* f : {"candidates.csv", "search.md", "best.yaml", "stage-0/results.csv", "stage-1/results.csv",
                          "confirm/results.csv"})
      EXPECT_EQ(Read(root / e / f), Read(root / "ref" / f)) << e << ": " << f;
  if (!::testing::Test::HasFailure()) fs::remove_all(root);
}

}  // namespace
}  // namespace rlfj
