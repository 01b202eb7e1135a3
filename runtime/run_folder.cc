#include "runtime/run_folder.h"

#include <Eigen/Core>
#include <fmt/core.h>
#include <ginac/version.h>
#include <sundials/sundials_config.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <set>
#include <stdexcept>

#include "core/input_error.h"
#include "core/output_folder.h"
#include "runtime/csv_log.h"
#include "runtime/generated_controller.h"
#include "runtime/plots.h"

namespace rlfj {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The paper's Table I, "Proposed Controller" column.
struct PaperTableI {
  double max_ss_error_deg[2] = {0.09, 0.25};
  double max_torque[2] = {40.0, 3.5};
  double K_m[2] = {150, 18};
};

bool IsPaperRobot(const std::string& robot) { return robot == "imi2" || robot == "imi2_printed"; }

// What rlfj writes into a run folder; anything else a user put there is
// carried over into the new folder.
const std::set<std::string> kOwnedEntries = {"log.csv", "meta.json", "summary.md", "plots"};

json Versions() {
  return {{"rlfj", RLFJ_VERSION},
          {"sundials", SUNDIALS_VERSION},
          {"ginac", fmt::format("{}.{}.{}", GINACLIB_MAJOR_VERSION, GINACLIB_MINOR_VERSION, GINACLIB_MICRO_VERSION)},
          {"eigen", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
          {"fmt", FMT_VERSION},
          {"compiler", __VERSION__}};
}

json OptionsJson(const SimulationOptions& o) {
  json j = {{"mode", o.mode == SimulationMode::kContinuous ? "continuous" : "sampled"},
            {"t0", o.t0},
            {"t_final", o.t_final},
            {"output_interval", o.output_interval},
            {"rtol", o.rtol},
            {"atol", o.atol},
            {"max_steps", o.max_steps},
            {"stability_limit_detection", o.stability_limit_detection},
            {"stop_when",
             {{"max_abs_u", o.stop_when.max_abs_u},
              {"max_abs_error", o.stop_when.max_abs_error},
              {"max_wall_seconds", o.stop_when.max_wall_seconds}}},
            {"output_at_steps", o.output_at_steps},
            {"integrator", "CVODE BDF, Newton, dense direct (LAPACK dgetrf/dgetrs), complex-step Jacobian"}};
  if (o.mode == SimulationMode::kSampledData) {
    switch (o.inter_sample_method) {
      case InterSampleMethod::kAdamsFixedPoint:
        j["integrator"] = "CVODE Adams, fixed-point iteration (SUNNonlinSol_FixedPoint), CVodeReInit at each sample";
        j["inter_sample_method"] = "adams";
        break;
      case InterSampleMethod::kBdfNewton:
        j["integrator"] =
            "CVODE BDF, Newton, dense direct (LAPACK dgetrf/dgetrs), complex-step Jacobian, CVodeReInit at each sample";
        j["inter_sample_method"] = "bdf";
        break;
      case InterSampleMethod::kExplicitRungeKutta:
        j["integrator"] = "explicit Runge-Kutta, Dormand-Prince 5(4), step size kept across samples";
        j["inter_sample_method"] = "erk";
        break;
      case InterSampleMethod::kAuto:
        j["integrator"] = "auto: explicit Runge-Kutta (erk) if rho T <= 1 at t0, else CVODE BDF (bdf)";
        j["inter_sample_method"] = "auto";
        break;
    }
    j["sample_rate"] = o.sample_rate;
    j["controller_discretisation"] = o.discretisation == ControllerDiscretisation::kForwardEuler ? "euler" : "exact";
    j["measurement"] = {{"link_counts_per_rev", o.measurement.link_counts_per_rev},
                        {"motor_counts_per_rev", o.measurement.motor_counts_per_rev},
                        {"link_noise_std", o.measurement.link_noise_std},
                        {"motor_noise_std", o.measurement.motor_noise_std},
                        {"seed", o.measurement.noise_seed}};
    j["torque_limit"] = o.torque_limit;
  }
  return j;
}

// The generated controller's gains as it runs them, defaults included (the
// OFB's known J, B, K_m and k_o, the PSFB's bounds), by block; {} for others.
json ControllerGainsJson(const Controller& c) {
  const auto* generated = dynamic_cast<const GeneratedController*>(&c);
  json gains = json::object();
  if (!generated) return gains;
  for (const BlockInfo& b : generated->info().gain_blocks)
    gains[b.name] = std::vector<double>(generated->gains().begin() + b.offset,
                                        generated->gains().begin() + b.offset + b.size());
  return gains;
}

json PlantJson(const Scenario& s) {
  json theta = json::object();
  for (size_t k = 0; k < s.plant.theta.size(); ++k) theta[s.robot->param_names[k]] = s.plant.theta[k];
  return {{"theta", theta},
          {"J", s.plant.J},
          {"B", s.plant.B},
          {"K_m", s.plant.K_m},
          {"overridden", s.overridden}};
}

json StatsJson(const SimulationResult& r) {
  const IntegratorStats& s = r.stats;
  return {{"steps", s.steps},
          {"rhs_evals", s.rhs_evals},
          {"jac_evals", s.jac_evals},
          {"complex_rhs_evals", s.complex_rhs_evals},
          {"err_test_fails", s.err_test_fails},
          {"nonlin_iters", s.nonlin_iters},
          {"nonlin_conv_fails", s.nonlin_conv_fails},
          {"lin_setups", s.lin_setups},
          {"guard_evals", s.guard_evals},
          {"reinits", s.reinits},
          {"reinit_seconds", s.reinit_seconds},
          {"integrate_seconds", s.integrate_seconds}};
}

json FeedforwardJson(const FeedforwardRequirement& f) {
  return {{"what", "exact inverse-dynamics feedforward on the plant: u_ff = J qdd_md + B qd_md + K_m (q_md - q_d)"},
          {"max_abs_u_ff", f.max_abs_u_ff},
          {"t_max_abs_u_ff", f.t_max_abs_u_ff},
          {"max_abs_u_ff_steady_state", f.max_abs_u_ff_ss},
          {"max_abs_required_deflection_deg", f.max_abs_deflection_deg},
          {"max_abs_required_deflection_steady_state_deg", f.max_abs_deflection_ss_deg}};
}

json SummaryJson(const RunSummary& s) {
  json joints = json::array();
  for (const JointSummary& j : s.joints)
    joints.push_back({{"max_abs_error_steady_state_deg", j.max_abs_error_ss_deg},
                      {"rms_error_steady_state_deg", j.rms_error_ss_deg},
                      {"max_abs_u", j.max_abs_u},
                      {"max_abs_u_steady_state", j.max_abs_u_ss},
                      {"max_abs_deflection_deg", j.max_abs_deflection_deg}});
  return {{"t_first", s.t_first}, {"t_last", s.t_last}, {"window_start", s.window_start}, {"joints", joints}};
}

std::string Num(double v) { return fmt::format("{:.4g}", v); }

// summary.md from meta.json and the log's summary (so `rlfj report` can
// rebuild it from a run folder alone).
std::string SummaryMarkdown(const json& meta, const RunSummary* summary) {
  const int n = meta["robot"]["dof"].get<int>();
  const std::string robot = meta["robot"]["name"].get<std::string>();
  const bool paper = IsPaperRobot(robot) && n == 2;
  const PaperTableI table;
  const json& opt = meta["options"];
  std::string md = fmt::format("# Run summary: {}\n\n", meta["scenario"]["name"].get<std::string>());
  md += fmt::format("- scenario: `{}`\n", meta["scenario"]["file"].get<std::string>());
  md += fmt::format("- robot: {}; controller: {}; mode: {}", robot, meta["controller"]["name"].get<std::string>(),
                    opt["mode"].get<std::string>());
  if (opt["mode"] == "sampled")
    md += fmt::format(" at {} Hz ({} controller discretisation)", Num(opt["sample_rate"].get<double>()),
                      opt["controller_discretisation"].get<std::string>());
  md += fmt::format("; CVODE rtol {}\n", Num(opt["rtol"].get<double>()));
  md += fmt::format("- trajectory: {}\n", meta["trajectory"]["description"].get<std::string>());
  if (!meta["plant"]["overridden"].empty())
    md += fmt::format("- plant parameters overridden: {}\n", meta["plant"]["overridden"].dump());
  const std::string status = meta["status"].get<std::string>();
  md += fmt::format("- simulated {} to {} s: **{}**", Num(opt["t0"].get<double>()),
                    Num(meta.value("t_reached", opt["t0"].get<double>())), status);
  if (status != "ok") md += " — " + meta.value("message", std::string());
  md += "\n";
  if (meta.contains("wall_seconds") && meta.contains("real_time_factor"))
    md += fmt::format("- wall time {:.3g} s (real-time factor {:.3g})\n", meta["wall_seconds"].get<double>(),
                      meta["real_time_factor"].get<double>());

  auto header = [&](const std::string& first) {
    std::string h = "| " + first + " |";
    std::string sep = "|---|";
    for (int i = 1; i <= n; ++i) h += fmt::format(" link {} |", i), sep += "---:|";
    if (paper) h += " paper link 1 | paper link 2 |", sep += "---:|---:|";
    return h + "\n" + sep + "\n";
  };
  auto row = [&](const std::string& what, auto value, const double* paper_values) {
    std::string r = "| " + what + " |";
    for (int i = 0; i < n; ++i) r += " " + value(i) + " |";
    if (paper) r += paper_values ? fmt::format(" {} | {} |", Num(paper_values[0]), Num(paper_values[1])) : " | |";
    return r + "\n";
  };

  const double window = meta["steady_state_window"].get<double>();
  md += "\n## Table I layout\n\n";
  if (!summary) {
    md += "No rows were logged.\n";
  } else {
    if (summary->window_start > summary->t_first)
      md += fmt::format("Steady state: the last {} s of the log ({} to {} s).\n\n", Num(window),
                        Num(summary->window_start), Num(summary->t_last));
    else
      md += fmt::format("Steady state: the whole log ({} to {} s; it is shorter than the {} s window).\n\n",
                        Num(summary->t_first), Num(summary->t_last), Num(window));
    md += header("");
    const json& K_m = meta["plant"]["K_m"];
    md += row("Spring constant K_m (N m/rad)", [&](int i) { return Num(K_m[i].get<double>()); }, table.K_m);
    md += row("Maximum steady-state tracking error (deg)",
              [&](int i) { return Num(summary->joints[i].max_abs_error_ss_deg); }, table.max_ss_error_deg);
    md += row("Maximum required torque (N m)", [&](int i) { return Num(summary->joints[i].max_abs_u); },
              table.max_torque);
    md += row("RMS steady-state tracking error (deg)", [&](int i) { return Num(summary->joints[i].rms_error_ss_deg); },
              nullptr);
    md += row("Maximum steady-state torque (N m)", [&](int i) { return Num(summary->joints[i].max_abs_u_ss); },
              nullptr);
    md += row("Maximum deflection q_m − q (deg)",
              [&](int i) { return Num(summary->joints[i].max_abs_deflection_deg); }, nullptr);
  }

  if (meta.contains("feedforward")) {
    const json& f = meta["feedforward"];
    md += "\n## What the trajectory requires\n\n";
    md += "Exact inverse dynamics of the plant model along q_d (any controller that tracks exactly must apply "
          "this): u_ff = J q̈_md + B q̇_md + K_m (q_md − q_d), q_md = q_d + K_m⁻¹ (M q̈_d + V_m q̇_d + G + F_d q̇_d).\n\n";
    md += header("");
    md += row("max \\|u_ff\\| over the run (N m)",
              [&](int i) {
                return fmt::format("{} (t = {} s)", Num(f["max_abs_u_ff"][i].get<double>()),
                                   Num(f["t_max_abs_u_ff"][i].get<double>()));
              },
              table.max_torque);
    md += row("max \\|u_ff\\| in steady state (N m)",
              [&](int i) { return Num(f["max_abs_u_ff_steady_state"][i].get<double>()); }, table.max_torque);
    md += row("max required deflection \\|q_md − q_d\\| (deg)",
              [&](int i) { return Num(f["max_abs_required_deflection_deg"][i].get<double>()); }, nullptr);
    md += row("... in steady state (deg)",
              [&](int i) { return Num(f["max_abs_required_deflection_steady_state_deg"][i].get<double>()); },
              nullptr);
  }
  if (paper)
    md += "\nPaper values: Table I, proposed (adaptive PSFB) controller, on the IMI arm at 2.5 kHz.\n";
  md += AccuracyMarkdown(meta);
  return md;
}

json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
}

// Observer that logs to CSV and reports progress.
class RunObserver final : public SimulationObserver {
 public:
  RunObserver(CsvLogWriter* csv, const RunOptions& o, double t0, double t1) : csv_(csv), o_(o), t0_(t0), t1_(t1) {}
  void Begin(const std::vector<std::string>& columns) override {
    csv_->Begin(columns);
    if (o_.log_observer) o_.log_observer->Begin(columns);
  }
  void Row(const std::vector<double>& values) override {
    csv_->Row(values);
    if (o_.log_observer) o_.log_observer->Row(values);
  }
  void Progress(double t) override {
    if (o_.progress) o_.progress(t, t0_, t1_);
  }

 private:
  CsvLogWriter* csv_;
  const RunOptions& o_;
  double t0_, t1_;
};

}  // namespace

RunOutcome RunScenario(const Scenario& s, const std::string& run_dir, const RunOptions& options) {
  OutputFolder folder(run_dir);
  if (!folder.TargetEmpty() && !options.force)
    throw std::runtime_error("run folder " + folder.target() + " is not empty; use --force to replace its results");
  const fs::path dir(folder.path());
  const SimulationOptions& o = s.options;
  RunOutcome out;
  out.feedforward =
      ComputeFeedforwardRequirement(*s.robot, s.plant, *s.trajectory, o.t0, o.t_final, s.steady_state_window);

  json meta = {{"status", "running"},
               {"scenario",
                {{"file", s.file}, {"name", s.name}, {"description", s.description}, {"yaml", s.source_text}}},
               {"robot", {{"name", s.robot->name}, {"dof", s.robot->dof}, {"source_hash", s.robot->source_hash}}},
               {"controller", {{"name", s.controller_name},
                 {"states", s.controller->state_names()},
                 {"outputs", s.controller->output_names()},
                 {"gains", ControllerGainsJson(*s.controller)}}},
               {"trajectory", {{"type", s.trajectory_type}, {"description", s.trajectory->description()}}},
               {"options", OptionsJson(o)},
               {"plant", PlantJson(s)},
               {"steady_state_window", s.steady_state_window},
               {"versions", Versions()},
               {"feedforward", FeedforwardJson(out.feedforward)}};
  // In the new folder while the run goes on, for a look at a long run.
  folder.WriteFile("meta.json", meta.dump(2) + "\n");

  {
    CsvLogWriter csv(folder.Path("log.csv"));
    RunObserver observer(&csv, options, o.t0, o.t_final);
    try {
      const Plant plant(*s.robot, s.plant);
      out.result = Simulate(plant, *s.controller, *s.trajectory, s.initial, o, &observer);
    } catch (const WriteError&) {
      throw;  // the output cannot be written: stop, leave the previous folder as it is
    } catch (const InputError&) {
      throw;  // bad input: nothing is written
    } catch (const std::exception& e) {
      // Inconsistent inputs found by the simulator: still leave a complete run folder.
      out.result.ok = false;
      out.result.t_reached = o.t0;
      out.result.message = e.what();
    }
    csv.Close();
  }

  const SimulationResult& r = out.result;
  meta["status"] = r.ok ? "ok" : "failed";
  meta["message"] = r.message;
  if (!r.stopped_by.empty()) meta["stopped_by"] = r.stopped_by;
  meta["t_reached"] = r.t_reached;
  meta["samples"] = r.samples;
  meta["wall_seconds"] = r.wall_seconds;
  meta["real_time_factor"] = r.wall_seconds > 0 ? (r.t_reached - o.t0) / r.wall_seconds : 0.0;
  meta["cvode"] = StatsJson(r);
  if (o.mode == SimulationMode::kSampledData) {
    const InterSampleMethod m = r.inter_sample_method;
    meta["inter_sample_method_used"] = m == InterSampleMethod::kAdamsFixedPoint ? "adams"
                                       : m == InterSampleMethod::kBdfNewton     ? "bdf"
                                                                                : "erk";
    if (o.inter_sample_method == InterSampleMethod::kAuto) meta["inter_sample_stiffness"] = r.inter_sample_stiffness;
  }

  const LogTable log = ReadLogCsv(folder.Path("log.csv"));
  if (!log.rows.empty()) {
    out.summary = SummariseLog(log, s.robot->dof, s.steady_state_window);
    out.has_summary = true;
    meta["summary"] = SummaryJson(out.summary);
    if (s.accuracy.Enabled(o.t_final - o.t0)) {
      const Plant plant(*s.robot, s.plant);
      out.accuracy = CheckAccuracy(plant, *s.controller, *s.trajectory, s.initial, o, log, s.accuracy,
                                   s.steady_state_window);
      meta["accuracy"] = AccuracyJson(*out.accuracy);
    }
  }
  folder.WriteFile("meta.json", meta.dump(2) + "\n");
  folder.WriteFile("summary.md", SummaryMarkdown(meta, out.has_summary ? &out.summary : nullptr));
  if (s.plots && out.has_summary) out.plot_warning = WritePlots(dir.string(), log, s.robot->dof, s.name);
  folder.KeepOtherEntries(kOwnedEntries);
  folder.Commit();
  return out;
}

std::string RebuildReport(const std::string& run_dir, bool plots) {
  OutputFolder folder(run_dir);
  const fs::path dir(folder.target());
  const json meta = ReadJson(dir / "meta.json");
  const LogTable log = ReadLogCsv((dir / "log.csv").string());
  const int n = meta["robot"]["dof"].get<int>();
  RunSummary summary;
  if (!log.rows.empty()) summary = SummariseLog(log, n, meta["steady_state_window"].get<double>());
  folder.WriteFile("summary.md", SummaryMarkdown(meta, log.rows.empty() ? nullptr : &summary));
  // log.csv, meta.json and the user's files are carried over; plots are remade or, without plots, kept.
  folder.KeepOtherEntries(plots && !log.rows.empty() ? std::set<std::string>{"summary.md", "plots"}
                                                     : std::set<std::string>{"summary.md"});
  std::string warning;
  if (plots && !log.rows.empty())
    warning = WritePlots(folder.path(), log, n, meta["scenario"]["name"].get<std::string>());
  folder.Commit();
  return warning;
}

}  // namespace rlfj
