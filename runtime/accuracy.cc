#include "runtime/accuracy.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "runtime/run_summary.h"

namespace rlfj {
namespace {

using nlohmann::json;

// Keeps the reference run's rows that fall in [t0, t1].
class WindowLog final : public SimulationObserver {
 public:
  WindowLog(double t0, double t1) : t0_(t0), t1_(t1) {}
  void Begin(const std::vector<std::string>& columns) override { log.columns = columns; }
  void Row(const std::vector<double>& values) override {
    if (values[0] >= t0_ && values[0] <= t1_) log.rows.push_back(values);
  }
  LogTable log;

 private:
  double t0_, t1_;
};

// The Table I figures and how they are read from a JointSummary.
struct MetricField {
  const char* name;
  const char* label;  // as in summary.md's Table I layout
  double JointSummary::*field;
};
constexpr MetricField kMetrics[] = {
    {"max_abs_error_ss_deg", "Maximum steady-state tracking error (deg)", &JointSummary::max_abs_error_ss_deg},
    {"max_abs_u", "Maximum required torque (N m)", &JointSummary::max_abs_u},
    {"rms_error_ss_deg", "RMS steady-state tracking error (deg)", &JointSummary::rms_error_ss_deg},
    {"max_abs_u_ss", "Maximum steady-state torque (N m)", &JointSummary::max_abs_u_ss},
    {"max_abs_deflection_deg", "Maximum deflection q_m − q (deg)", &JointSummary::max_abs_deflection_deg},
};

std::string Num(double v) { return fmt::format("{:.4g}", v); }
std::string Err(double v) { return fmt::format("{:.2g}", v); }

}  // namespace

AccuracyReport CheckAccuracy(const Plant& plant, const Controller& controller, const Trajectory& trajectory,
                             const InitialState& initial, const SimulationOptions& options, const LogTable& run_log,
                             const AccuracyOptions& accuracy, double steady_state_window) {
  if (run_log.rows.empty()) throw std::invalid_argument("accuracy check: the run's log has no rows");
  AccuracyReport rep;
  const double first = run_log.rows.front()[0], last = run_log.rows.back()[0];
  rep.t0 = accuracy.has_window ? std::max(accuracy.window_t0, first) : first;
  rep.t1 = accuracy.has_window ? std::min(accuracy.window_t1, last) : last;
  rep.whole_run = rep.t0 <= first && rep.t1 >= last;
  rep.tighten = accuracy.tighten;
  rep.rtol = options.rtol;

  SimulationOptions ref = options;
  ref.rtol /= accuracy.tighten;
  for (double& a : ref.atol) a /= accuracy.tighten;
  rep.reference_rtol = ref.rtol;
  // The run's output grid is t0 + k·output_interval: ending the reference at
  // the window's end keeps every row time of the window on the same grid.
  ref.t_final = std::max(rep.t1, options.t0 + options.output_interval * 1e-6);
  // Tighter tolerances take more steps per output interval (per period).
  ref.max_steps = options.max_steps > std::numeric_limits<long>::max() / 16 ? options.max_steps
                                                                           : options.max_steps * 16;
  const double slack = 1e-9 * options.output_interval;
  WindowLog window(rep.t0 - slack, rep.t1 + slack);
  rep.reference = Simulate(plant, controller, trajectory, initial, ref, &window);
  rep.reference_ok = rep.reference.ok;
  rep.message = rep.reference.message;

  // Rows of both logs at the same times, columns by name.
  const LogTable& R = window.log;
  std::vector<int> ref_col(run_log.columns.size(), -1);
  for (size_t c = 0; c < run_log.columns.size(); ++c) ref_col[c] = R.Find(run_log.columns[c]);
  LogTable a{run_log.columns, {}}, b{run_log.columns, {}};
  size_t j = 0;
  for (const auto& row : run_log.rows) {
    const double t = row[0];
    if (t < rep.t0 - slack || t > rep.t1 + slack) continue;
    while (j < R.rows.size() && R.rows[j][0] < t - slack) ++j;
    if (j == R.rows.size() || std::abs(R.rows[j][0] - t) > slack) continue;
    std::vector<double> matched(row.size(), std::numeric_limits<double>::quiet_NaN());
    for (size_t c = 0; c < row.size(); ++c)
      if (ref_col[c] >= 0) matched[c] = R.rows[j][static_cast<size_t>(ref_col[c])];
    a.rows.push_back(row);
    b.rows.push_back(matched);
  }
  rep.rows = static_cast<long>(a.rows.size());
  for (size_t c = 1; c < run_log.columns.size(); ++c) {
    QuantityAccuracy q;
    q.name = run_log.columns[c];
    for (size_t r = 0; r < a.rows.size(); ++r) {
      const double d = std::abs(a.rows[r][c] - b.rows[r][c]);
      // A NaN difference (a column the reference lacks) is reported as such.
      if (d > q.max_abs_difference || std::isnan(d)) q.max_abs_difference = d, q.t_max = a.rows[r][0];
      q.max_abs_value = std::max(q.max_abs_value, std::abs(b.rows[r][c]));
    }
    rep.quantities.push_back(q);
  }
  if (!a.rows.empty()) {
    const int n = plant.dof();
    const RunSummary sa = SummariseLog(a, n, steady_state_window), sb = SummariseLog(b, n, steady_state_window);
    for (const MetricField& m : kMetrics) {
      MetricAccuracy ma;
      ma.name = m.name;
      for (int i = 0; i < n; ++i) {
        ma.value.push_back(sa.joints[i].*m.field);
        ma.reference.push_back(sb.joints[i].*m.field);
        ma.difference.push_back(std::abs(ma.value.back() - ma.reference.back()));
      }
      rep.metrics.push_back(ma);
    }
  }
  return rep;
}

json AccuracyJson(const AccuracyReport& r) {
  json quantities = json::array(), metrics = json::array();
  for (const QuantityAccuracy& q : r.quantities)
    quantities.push_back({{"name", q.name},
                          {"max_abs_difference", q.max_abs_difference},
                          {"bound", q.bound()},
                          {"t", q.t_max},
                          {"max_abs_value", q.max_abs_value}});
  for (const MetricAccuracy& m : r.metrics)
    metrics.push_back({{"name", m.name},
                       {"value", m.value},
                       {"reference", m.reference},
                       {"difference", m.difference},
                       {"bound", [&] {
                          std::vector<double> b;
                          for (size_t i = 0; i < m.difference.size(); ++i) b.push_back(m.bound(i));
                          return b;
                        }()}});
  return {{"what", "largest |run - reference| over the window; the reference is the same run at rtol and atol / "
                   "tighten; bound = " + Num(kBoundFactor) + " x difference (docs/accuracy.md)"},
          {"window", {r.t0, r.t1}},
          {"whole_run", r.whole_run},
          {"tighten", r.tighten},
          {"rtol", r.rtol},
          {"reference_rtol", r.reference_rtol},
          {"reference_status", r.reference_ok ? "ok" : "failed"},
          {"reference_message", r.message},
          {"reference_wall_seconds", r.reference.wall_seconds},
          {"reference_steps", r.reference.stats.steps},
          {"rows", r.rows},
          {"quantities", quantities},
          {"metrics", metrics}};
}

std::string AccuracyMarkdown(const json& meta) {
  if (!meta.contains("accuracy")) return "";
  const json& a = meta["accuracy"];
  const int n = meta["robot"]["dof"].get<int>();
  std::string md = fmt::format("\n## Accuracy: the run against itself at {}x tighter tolerances\n\n",
                               Num(a["tighten"].get<double>()));
  md += fmt::format(
      "Reference: rtol {} (the run: {}) over {} to {} s, {} rows compared; {} CVODE steps, {:.3g} s wall. A figure "
      "reads value ± {} |run − reference|, a bound on the run's own integration error if the tighter run at "
      "least halves it (see docs/accuracy.md).\n",
      Num(a["reference_rtol"].get<double>()), Num(a["rtol"].get<double>()), Num(a["window"][0].get<double>()),
      Num(a["window"][1].get<double>()), a["rows"].get<long>(), a["reference_steps"].get<long>(),
      a["reference_wall_seconds"].get<double>(), Num(kBoundFactor));
  if (a["reference_status"] != "ok")
    md += "\n**The reference run failed** (" + a["reference_message"].get<std::string>() +
          "): rows up to there are compared.\n";
  if (!a["whole_run"].get<bool>())
    md += "\nThe window is part of the run: the figures below are those of the window's rows, not the Table I "
          "figures above.\n";
  md += "\n| |";
  std::string sep = "|---|";
  for (int i = 1; i <= n; ++i) md += fmt::format(" link {} |", i), sep += "---:|";
  md += "\n" + sep + "\n";
  for (const json& m : a["metrics"]) {
    const std::string name = m["name"].get<std::string>();
    const MetricField* f = nullptr;
    for (const MetricField& k : kMetrics)
      if (name == k.name) f = &k;
    md += fmt::format("| {} |", f ? f->label : name.c_str());
    for (int i = 0; i < n; ++i)
      md += fmt::format(" {} ± {} |", Num(m["value"][i].get<double>()),
                        Err(kBoundFactor * m["difference"][i].get<double>()));
    md += "\n";
  }
  // Plant and tracking columns one by one; the controller's states and
  // outputs (dozens) by their worst relative difference.
  std::set<std::string> controller_columns;
  if (meta.contains("controller"))
    for (const char* k : {"states", "outputs"})
      if (meta["controller"].contains(k))
        for (const json& c : meta["controller"][k]) controller_columns.insert(c.get<std::string>());
  md += "\n| logged quantity | max \\|run − reference\\| | at t (s) | max \\|value\\| |\n|---|---:|---:|---:|\n";
  std::string worst_name;
  double worst_rel = -1, worst_abs = 0;
  for (const json& q : a["quantities"]) {
    const std::string name = q["name"].get<std::string>();
    const double d = q["max_abs_difference"].is_number() ? q["max_abs_difference"].get<double>() : NAN;
    const double v = q["max_abs_value"].get<double>();
    if (controller_columns.count(name)) {
      const double rel = d / std::max(v, kRelativeFloor);
      if (rel > worst_rel || std::isnan(rel)) worst_rel = rel, worst_name = name, worst_abs = d;
      continue;
    }
    md += fmt::format("| {} | {} | {} | {} |\n", name, Err(d), Num(q["t"].get<double>()), Num(v));
  }
  if (!worst_name.empty())
    md += fmt::format("\nController states and outputs: the largest relative difference is {} in `{}` ({} "
                      "absolute); meta.json lists every column.\n",
                      Err(worst_rel), worst_name, Err(worst_abs));
  return md;
}

}  // namespace rlfj
