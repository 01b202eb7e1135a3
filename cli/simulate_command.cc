#include "cli/simulate_command.h"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/output_folder.h"
#include "runtime/run_comparison.h"
#include "runtime/run_folder.h"
#include "runtime/scenario.h"

namespace rlfj::cli {
namespace {

// Progress on stderr: a redrawn bar on a terminal, otherwise one plain line
// per 10 % (logs and CI output stay readable).
class Progress {
 public:
  Progress() : tty_(isatty(STDERR_FILENO) != 0) {}
  void operator()(double t, double t0, double t1) {
    const double f = t1 > t0 ? (t - t0) / (t1 - t0) : 1.0;
    if (tty_) {
      const int width = 40, filled = static_cast<int>(f * width + 0.5);
      if (filled == last_ && f < 1.0) return;
      last_ = filled;
      fmt::print(stderr, "\r[{}{}] {:3.0f}%  t = {:.2f} / {:.2f} s", std::string(filled, '#'),
                 std::string(width - filled, '.'), 100 * f, t, t1);
      if (f >= 1.0) fmt::print(stderr, "\n"), done_ = true;
    } else {
      const int decile = static_cast<int>(f * 10 + 1e-9);
      if (decile == last_) return;
      last_ = decile;
      fmt::print(stderr, "rlfj simulate: {:3d}%  t = {:.2f} s\n", 10 * decile, t);
    }
  }
  void Finish() {
    if (tty_ && last_ >= 0 && !done_) fmt::print(stderr, "\n");
  }

 private:
  bool tty_;
  bool done_ = false;
  int last_ = -1;
};

// The accuracy check's figures next to the run's (runtime/accuracy.h).
void PrintAccuracy(const AccuracyReport& a) {
  fmt::print("  accuracy: against a run at rtol {:.3g} ({:g}x tighter) over {:.4g} to {:.4g} s ({}, {:.3g} s wall):\n",
             a.reference_rtol, a.tighten, a.t0, a.t1, a.reference_ok ? "ok" : "reference FAILED", a.reference.wall_seconds);
  auto metric = [&](const char* name) -> const MetricAccuracy* {
    for (const MetricAccuracy& m : a.metrics)
      if (m.name == name) return &m;
    return nullptr;
  };
  const MetricAccuracy *e = metric("max_abs_error_ss_deg"), *u = metric("max_abs_u");
  if (e && u)
    for (size_t i = 0; i < u->value.size(); ++i)
      fmt::print("    link {}: max steady-state |e| {:.4g} +- {:.2g} deg, max |u| {:.4g} +- {:.2g} N m{}\n", i + 1,
                 e->value[i], e->bound(i), u->value[i], u->bound(i), a.whole_run ? "" : " (window)");
  const QuantityAccuracy* worst = nullptr;
  for (const QuantityAccuracy& q : a.quantities)
    if (!worst || q.max_abs_difference / std::max(q.max_abs_value, kRelativeFloor) >
                      worst->max_abs_difference / std::max(worst->max_abs_value, kRelativeFloor))
      worst = &q;
  if (worst)
    fmt::print("    largest relative difference of a logged quantity: {} ({:.2g} of max {:.4g}, at t = {:.4g} s)\n",
               worst->name, worst->max_abs_difference, worst->max_abs_value, worst->t_max);
}

int Simulate(const std::string& scenario_path, const std::string& run_dir, bool force, bool plots, bool accuracy) {
  Scenario s = LoadScenario(scenario_path);
  s.plots = s.plots && plots;
  if (accuracy) s.accuracy.check = AccuracyOptions::Check::kOn;
  RunOptions o;
  o.force = force;
  auto progress = std::make_shared<Progress>();
  o.progress = [progress](double t, double t0, double t1) { (*progress)(t, t0, t1); };
  const RunOutcome out = RunScenario(s, run_dir, o);
  progress->Finish();
  const SimulationResult& r = out.result;
  const IntegratorStats& st = r.stats;
  fmt::print("rlfj simulate: {} -> {} ({}, {:.3g} s simulated in {:.3g} s wall)\n", scenario_path, run_dir,
             r.ok ? "ok" : "FAILED", r.t_reached - s.options.t0, r.wall_seconds);
  const bool sampled = s.options.mode == SimulationMode::kSampledData;
  const bool erk = sampled && r.inter_sample_method == InterSampleMethod::kExplicitRungeKutta;
  if (sampled && s.options.inter_sample_method == InterSampleMethod::kAuto)
    fmt::print("  inter_sample_method auto: rho T = {:.3g} at t0 -> {}\n", r.inter_sample_stiffness,
               erk ? "erk" : "bdf");
  fmt::print("  {}: {} steps, {} RHS, {} Jacobians, {} error-test failures, {} convergence failures",
             erk ? "explicit Runge-Kutta" : "CVODE", st.steps, st.rhs_evals, st.jac_evals, st.err_test_fails,
             st.nonlin_conv_fails);
  if (st.reinits && erk) fmt::print(", {} resets", st.reinits);
  if (st.reinits && !erk) fmt::print(", {} re-inits ({:.3g} s)", st.reinits, st.reinit_seconds);
  fmt::print("\n");
  if (out.has_summary)
    for (size_t i = 0; i < out.summary.joints.size(); ++i)
      fmt::print("  link {}: max steady-state |e| {:.4g} deg, max |u| {:.4g} N m, "
                 "exact feedforward max |u_ff| {:.4g} N m\n",
                 i + 1, out.summary.joints[i].max_abs_error_ss_deg, out.summary.joints[i].max_abs_u,
                 out.feedforward.max_abs_u_ff[i]);
  if (out.accuracy) PrintAccuracy(*out.accuracy);
  if (!out.plot_warning.empty()) fmt::print(stderr, "rlfj simulate: warning: {}\n", out.plot_warning);
  if (!r.ok) {
    fmt::print(stderr, "rlfj: error: simulation failed: {}\n", r.message);
    return 1;
  }
  return 0;
}

}  // namespace

std::function<int()> AddSimulateCommand(CLI::App& app) {
  struct Options {
    std::string scenario, run_dir;
    std::vector<std::string> run_dirs;
    bool force = false, no_plots = false, accuracy = false;
    std::string compare;
  };
  auto o = std::make_shared<Options>();
  auto* sim = app.add_subcommand("simulate", "run a scenario (closed loop with CVODE) into a run folder");
  sim->add_option("scenario", o->scenario, "scenario (scenarios/X.yaml)")->required()->check(CLI::ExistingFile);
  sim->add_option("-o,--output", o->run_dir, "run folder (log.csv, meta.json, summary.md, plots/)")->required();
  sim->add_flag("--force", o->force, "replace the results in a non-empty run folder");
  sim->add_flag("--no-plots", o->no_plots, "do not run gnuplot");
  sim->add_flag("--accuracy", o->accuracy,
                "rerun at 100x tighter tolerances (or the scenario's accuracy: settings) and report each logged "
                "quantity's and Table I figure's difference (on by default for runs of at most 2 s)");

  auto* report = app.add_subcommand("report", "rebuild summary.md and plots of existing run folders from log.csv");
  report->add_option("run_dirs", o->run_dirs, "run folders")->required()->check(CLI::ExistingDirectory);
  report->add_flag("--no-plots", o->no_plots, "do not run gnuplot");
  report->add_option("--compare", o->compare, "also write a comparison of the runs next to Table I (markdown) here");

  return [o, sim, report]() -> int {
    if (*sim) return Simulate(o->scenario, o->run_dir, o->force, !o->no_plots, o->accuracy);
    if (!*report) return -1;
    for (const std::string& dir : o->run_dirs) {
      const std::string warning = RebuildReport(dir, !o->no_plots);
      fmt::print("rlfj report: {}/summary.md\n", dir);
      if (!warning.empty()) fmt::print(stderr, "rlfj report: warning: {}: {}\n", dir, warning);
    }
    if (!o->compare.empty()) {
      const std::string table = CompareRunsMarkdown(o->run_dirs);
      WriteOutputFile(o->compare, table);
      fmt::print("{}", table);
    }
    return 0;
  };
}

}  // namespace rlfj::cli
