// Identification time on a 60 s log at 2.5 kHz (150 001 rows): the shipped
// excitation scenario (scenarios/excitation_imi2.yaml) and a puma560
// closed-loop excitation with gravity, each simulated once into a CSV log
// before the benchmarks. Reading, filtering/differentiation and the IDIM-LS
// solve are timed separately and together (target for IDIM-LS: <= 1 s in
// total); the output-error refinement with 3 segments once.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "identify/idim_ls.h"
#include "identify/log_reader.h"
#include "identify/output_error.h"
#include "identify/signal_processing.h"
#include "runtime/csv_log.h"
#include "runtime/scenario.h"
#include "runtime/simulator.h"

namespace {

using namespace rlfj;
using namespace rlfj::identify;

// The logs written by LogPath, removed when the program ends.
struct TempLogs {
  std::map<std::string, std::string> paths;
  ~TempLogs() {
    std::error_code ec;
    for (const auto& [robot, path] : paths) std::filesystem::remove(path, ec);
  }
};

// The 60 s, 2.5 kHz log of `robot`, simulated on first use.
const std::string& LogPath(const std::string& robot) {
  static TempLogs logs;
  std::map<std::string, std::string>& paths = logs.paths;
  auto it = paths.find(robot);
  if (it != paths.end()) return it->second;
  const Scenario s = robot == "imi2" ? LoadScenario(RLFJ_SOURCE_DIR "/scenarios/excitation_imi2.yaml")
                                     : LoadScenario(RLFJ_SOURCE_DIR "/scenarios/excitation_puma560.yaml");
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("rlfj_identify_bench_" + robot + "_" + std::to_string(getpid()) + ".csv"))
                               .string();
  {
    CsvLogWriter csv(path);
    const Plant plant(*s.robot, s.plant);
    const SimulationResult r = Simulate(plant, *s.controller, *s.trajectory, s.initial, s.options, &csv);
    if (!r.ok) throw std::runtime_error("bench log: " + r.message);
  }
  return paths[robot] = path;
}

void BM_ReadLog(benchmark::State& state, const std::string& robot) {
  const RobotModel& model = FindRobot(robot);
  const std::string& path = LogPath(robot);
  for (auto _ : state) benchmark::DoNotOptimize(ReadExperimentLog(path, model.dof));
  state.counters["rows"] = ReadExperimentLog(path, model.dof).samples();
}

void BM_ProcessLog(benchmark::State& state, const std::string& robot) {
  const RobotModel& model = FindRobot(robot);
  const ExperimentLog log = ReadExperimentLog(LogPath(robot), model.dof);
  for (auto _ : state) benchmark::DoNotOptimize(ProcessLog(log, {}, MinIdimSamples(model)));
}

void BM_IdimLsSolve(benchmark::State& state, const std::string& robot) {
  const RobotModel& model = FindRobot(robot);
  const ProcessedSignals s = ProcessLog(ReadExperimentLog(LogPath(robot), model.dof), {}, MinIdimSamples(model));
  Identification id;
  for (auto _ : state) id = IdentifyIdimLs(model, s, {});
  state.counters["samples"] = s.samples();
  state.counters["unknowns"] = id.layout.size();
  state.counters["condition_number"] = id.condition_number;
}

// What `rlfj identify --method idim-ls` does before writing the report.
void BM_IdimLsTotal(benchmark::State& state, const std::string& robot) {
  const RobotModel& model = FindRobot(robot);
  const std::string& path = LogPath(robot);
  for (auto _ : state) {
    const ExperimentLog log = ReadExperimentLog(path, model.dof);
    benchmark::DoNotOptimize(IdentifyIdimLs(model, ProcessLog(log, {}, MinIdimSamples(model)), {}));
  }
}

void BM_OutputError3Segments(benchmark::State& state, const std::string& robot) {
  const RobotModel& model = FindRobot(robot);
  const ExperimentLog log = ReadExperimentLog(LogPath(robot), model.dof);
  const ProcessedSignals s = ProcessLog(log, {}, MinIdimSamples(model));
  const Identification idim = IdentifyIdimLs(model, s, {});
  OutputErrorOptions o;
  o.max_segments = 3;
  Identification oe;
  for (auto _ : state) oe = RefineOutputError(model, log, s, idim, o);
  state.counters["iterations"] = oe.iterations;
}

BENCHMARK_CAPTURE(BM_ReadLog, imi2, std::string("imi2"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ProcessLog, imi2, std::string("imi2"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_IdimLsSolve, imi2, std::string("imi2"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_IdimLsTotal, imi2, std::string("imi2"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadLog, puma560, std::string("puma560"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ProcessLog, puma560, std::string("puma560"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_IdimLsSolve, puma560, std::string("puma560"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_IdimLsTotal, puma560, std::string("puma560"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OutputError3Segments, imi2, std::string("imi2"))->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
