#include "cli/sweep_command.h"

#include <fmt/core.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

#include "sweep/gain_search.h"
#include "sweep/sbatch.h"
#include "sweep/sweep_merge.h"
#include "sweep/sweep_run.h"
#include "sweep/sweep_spec.h"

namespace rlfj::cli {
namespace {

std::string Duration(double s) {
  if (!std::isfinite(s)) return "?";
  if (s < 60) return fmt::format("{:.0f} s", s);
  if (s < 3600) return fmt::format("{:.0f} min {:02.0f} s", std::floor(s / 60), std::fmod(s, 60));
  return fmt::format("{:.0f} h {:02.0f} min", std::floor(s / 3600), std::fmod(s / 60, 60));
}

// Progress on stderr: a redrawn line on a terminal, else one line per 10 %.
class Progress {
 public:
  explicit Progress(bool tty) : tty_(tty) {}
  void operator()(const SweepProgress& p) {
    const double rate = p.elapsed > 0 ? static_cast<double>(p.ran) / p.elapsed : 0;
    const double eta = rate > 0 ? static_cast<double>(p.total - p.done) / rate : NAN;
    const std::string line =
        fmt::format("rlfj sweep: {}/{} tasks ({:.0f} %), {} not ok, {:.3g} tasks/s, ETA {}", p.done, p.total,
                    100.0 * static_cast<double>(p.done) / static_cast<double>(p.total), p.failed, rate, Duration(eta));
    if (tty_) {
      fmt::print(stderr, "\r{}   ", line);
      if (p.done == p.total) fmt::print(stderr, "\n");
      return;
    }
    const long decile = 10 * p.done / p.total;
    if (decile == last_) return;
    last_ = decile;
    fmt::print(stderr, "{}\n", line);
  }

 private:
  bool tty_;
  long last_ = -1;
};

int Merge(const std::string& dir, bool plots) {
  const SweepSpec spec = LoadSweepOfFolder(dir);
  const MergeReport m = MergeSweep(spec, dir, plots);
  if (!m.complete) {
    fmt::print(stderr, "rlfj: error: {}: {} of {} tasks done; run the missing shards (or the sweep) again\n", dir,
               m.done, m.tasks);
    return 1;
  }
  fmt::print("rlfj sweep --merge: {} tasks ({} ok, {} failed, {} invalid) -> {}/results.csv, {}/summary.md\n", m.tasks,
             m.ok, m.failed, m.invalid, dir, dir);
  if (!m.plot_warning.empty()) fmt::print(stderr, "rlfj sweep: warning: {}\n", m.plot_warning);
  return 0;
}

// A spec with a search: block (sweep/gain_search.h): one sweep per stage.
int Search(const std::string& path, const std::string& dir, const SweepRunOptions& ro) {
  const GainSearchSpec spec = LoadGainSearchSpec(path);
  GainSearchOptions go;
  go.sweep = ro;
  go.stage_started = [](const std::string& name, long n) {
    fmt::print(stderr, "rlfj sweep: gain search, {}: {} candidates\n", name, n);
  };
  const GainSearchReport r = RunGainSearch(spec, dir, go);
  if (r.rank != 0) return 0;
  if (!r.complete) {
    fmt::print("rlfj sweep: gain search {}: this shard's share of {} is done; rerun every shard once all are "
               "done (each stage needs the one before)\n",
               path, r.waiting);
    return 0;
  }
  long n = 0;
  for (const GainSearchStage& s : r.stages) n += s.tasks;
  fmt::print("rlfj sweep: gain search {} -> {}: {} candidates in {} stage{}, {:.3g} s wall\n", path, dir, n,
             r.stages.size(), r.stages.size() == 1 ? "" : "s", r.wall_seconds);
  if (r.found)
    fmt::print("  best: stage {} task {}: objective {:.6g} deg, max |u| {:.6g} N m -> {}/best.yaml\n", r.best.stage,
               r.best.task, r.best.objective, r.best.max_u, dir);
  else
    fmt::print("  no candidate survived within the limits (best ranked: stage {} task {}, t reached {:.6g} s)\n",
               r.best.stage, r.best.task, r.best.t_reached);
  if (!r.plot_warning.empty()) fmt::print(stderr, "rlfj sweep: warning: {}\n", r.plot_warning);
  if (r.wrote_report) fmt::print("  report: {}/search.md, {}/candidates.csv\n", dir, dir);
  else fmt::print("  every stage is done; run without --shard to write the report\n");
  return 0;
}

}  // namespace

std::function<int()> AddSweepCommand(CLI::App& app) {
  struct Options {
    std::string spec, dir, shard, merge;
    int threads = 0, emit_sbatch = 0, cpus_per_task = 1;
    bool progress = false, keep_failed_logs = false, no_plots = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("sweep",
                                 "run a study of many scenario variants (grid and random axes) as tasks "
                                 "on threads, MPI ranks (mpirun) or Slurm shards (docs/sweep.md)");
  cmd->add_option("spec", o->spec, "sweep spec (SPEC.yaml)")->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", o->dir, "results folder (resumed when it holds this sweep)");
  cmd->add_option("--threads", o->threads, "threads per process (default: every core)")->check(CLI::Range(1, 4096));
  cmd->add_option("--shard", o->shard, "run only shard i of N (tasks with index % N == i), e.g. --shard 3/16");
  cmd->add_option("--emit-sbatch", o->emit_sbatch,
                  "write DIR/slurm/ (array job of N shards, merge job with --dependency=afterok, submit.sh); "
                  "runs nothing")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--cpus-per-task", o->cpus_per_task, "with --emit-sbatch: cores (threads) per array task")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--merge", o->merge, "merge the shards of a results folder into results.csv and summary.md")
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("--progress", o->progress, "progress on stderr even when it is not a terminal");
  cmd->add_flag("--no-plots", o->no_plots, "do not run gnuplot (summary.md without figures)");
  cmd->add_flag("--keep-failed-logs", o->keep_failed_logs, "rerun each failed task into DIR/failed/task-<i>/");

  return [o, cmd]() -> int {
    if (!*cmd) return -1;
    if (!o->merge.empty()) {
      if (!o->spec.empty() || !o->dir.empty()) {
        fmt::print(stderr, "rlfj: error: --merge DIR takes no spec and no -o\n");
        return 2;
      }
      return Merge(o->merge, !o->no_plots);
    }
    if (o->spec.empty() || o->dir.empty()) {
      fmt::print(stderr, "rlfj: error: sweep needs SPEC.yaml and -o DIR (or --merge DIR)\n");
      return 2;
    }
    const bool search = IsGainSearchSpec(o->spec);
    if (search && o->emit_sbatch > 0) {
      fmt::print(stderr, "rlfj: error: --emit-sbatch is for sweeps; a gain search runs stage by stage (docs/gain_search.md)\n");
      return 2;
    }
    const SweepSpec spec = search ? SweepSpec{} : LoadSweepSpec(o->spec);
    if (o->emit_sbatch > 0) {
      SbatchOptions so;
      so.shards = o->emit_sbatch;
      so.cpus_per_task = o->cpus_per_task;
      so.rlfj = std::filesystem::read_symlink("/proc/self/exe").string();
      const std::string submit = EmitSbatch(spec, o->dir, so);
      fmt::print("rlfj sweep: {} tasks in {} shards; submit with: {}\n", spec.num_tasks(), so.shards, submit);
      return 0;
    }
    SweepRunOptions ro;
    ro.threads = o->threads;
    ro.keep_failed_logs = o->keep_failed_logs;
    ro.plots = !o->no_plots;
    if (!o->shard.empty()) {
      int i = -1, n = 0;
      char tail = 0;
      if (std::sscanf(o->shard.c_str(), "%d/%d%c", &i, &n, &tail) != 2 || n < 1 || i < 0 || i >= n) {
        fmt::print(stderr, "rlfj: error: --shard: expected i/N with 0 <= i < N, got '{}'\n", o->shard);
        return 2;
      }
      ro.shard_index = i;
      ro.shard_count = n;
    }
    const bool tty = isatty(STDERR_FILENO) != 0;
    if (tty || o->progress) {
      auto p = std::make_shared<Progress>(tty);
      ro.progress = [p](const SweepProgress& s) { (*p)(s); };
    }
    if (search) return Search(o->spec, o->dir, ro);
    const SweepRunReport r = RunSweep(spec, o->dir, ro);
    if (r.rank != 0) return 0;
    // Rank 0's times stand for the job: every rank starts together and the merge waits for all.
    fmt::print(
        "rlfj sweep: {} -> {}: {} tasks; this {} ran {} ({} not ok), {} were done before; {:.3g} s wall "
        "({:.3g} s in tasks: {:.3g} tasks/s on {} thread{} x {} rank{})\n",
        o->spec, o->dir, r.tasks,
        r.ranks > 1          ? "job"
        : ro.shard_count > 1 ? "shard"
                             : "run",
        r.job_ran, r.job_failed, r.ranks > 1 ? r.tasks - r.job_ran : r.skipped, r.wall_seconds, r.task_seconds,
        r.task_seconds > 0 ? static_cast<double>(r.job_ran) / r.task_seconds : 0.0, r.threads,
        r.threads == 1 ? "" : "s", r.ranks, r.ranks == 1 ? "" : "s");
    if (r.merged)
      fmt::print("  results: {}/results.csv, {}/summary.md\n", o->dir, o->dir);
    else if (ro.shard_count > 1)
      fmt::print("  shard {}/{} done; merge with: rlfj sweep --merge {}\n", ro.shard_index, ro.shard_count, o->dir);
    if (!r.plot_warning.empty()) fmt::print(stderr, "rlfj sweep: warning: {}\n", r.plot_warning);
    return 0;
  };
}

}  // namespace rlfj::cli
