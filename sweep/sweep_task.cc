#include "sweep/sweep_task.h"

#include <fmt/core.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "core/input_error.h"
#include "core/uniform.h"
#include "core/yaml_load.h"
#include "runtime/csv_log.h"
#include "runtime/plant.h"
#include "runtime/run_summary.h"
#include "runtime/simulator.h"
#include "sweep/key_path.h"

namespace rlfj {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr long kMaxNormalDraws = 1000000;  // the spec guarantees >= 1e-3 of the mass in [low, high]

bool IsPerLink(const std::string& metric) {
  return metric == "max_ss_error_deg" || metric == "rms_ss_error_deg" || metric == "max_abs_u" ||
         metric == "max_abs_u_ss" || metric == "max_abs_deflection_deg";
}

std::string Number(double v) { return std::isnan(v) ? std::string() : fmt::format("{}", v); }

double Draw(const RandomAxis& a, Uniform* u) {
  double x = 0;
  switch (a.distribution) {
    case Distribution::kUniform:
      x = (*u)(a.low, a.high);
      break;
    case Distribution::kLogUniform:
      x = std::exp((*u)(std::log(a.low), std::log(a.high)));
      x = std::min(std::max(x, a.low), a.high);  // exp(log(x)) may round outside by an ulp
      break;
    case Distribution::kNormal:
      // Box-Muller on Uniform (std::normal_distribution differs between
      // standard libraries); draws outside [low, high] are drawn again.
      for (long k = 0;; ++k) {
        if (k == kMaxNormalDraws) throw std::runtime_error("no normal draw inside [low, high] for " + a.key);
        const double u1 = 1.0 - (*u)(0, 1), u2 = (*u)(0, 1);
        x = a.mean + a.std * std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
        if (x >= a.low && x <= a.high) break;
      }
      break;
  }
  if (a.integer) x = std::min(std::max(std::round(x), std::ceil(a.low)), std::floor(a.high));
  return x;
}

// Keeps only t, e<i>, u<i>, deflection<i> of each row: what SummariseLog reads.
class MetricsObserver final : public SimulationObserver {
 public:
  explicit MetricsObserver(int n) : n_(n) {}
  void Begin(const std::vector<std::string>& columns) override {
    log.columns = {"t"};
    for (const char* prefix : {"e", "u", "deflection"})
      for (int i = 1; i <= n_; ++i) log.columns.push_back(prefix + std::to_string(i));
    for (const std::string& c : log.columns) {
      const auto it = std::find(columns.begin(), columns.end(), c);
      if (it == columns.end()) throw std::logic_error("log has no column " + c);
      index_.push_back(static_cast<size_t>(it - columns.begin()));
    }
  }
  void Row(const std::vector<double>& values) override {
    std::vector<double> row;
    row.reserve(index_.size());
    for (size_t k : index_) row.push_back(values[k]);
    log.rows.push_back(std::move(row));
  }
  LogTable log;

 private:
  int n_;
  std::vector<size_t> index_;
};

std::string CsvQuoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"')
      q += "\"\"";
    else if (c == '\n' || c == '\r')
      q += ' ';
    else
      q += c;
  }
  return q + "\"";
}

}  // namespace

std::uint64_t TaskSeed(std::uint64_t master, long i) {
  std::uint64_t z = master + 0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(i) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::vector<std::string> AxisColumns(const SweepSpec& spec) {
  std::vector<std::string> c = {"task", "seed"};
  c.insert(c.end(), spec.points.keys.begin(), spec.points.keys.end());
  for (const GridAxis& g : spec.grid) c.push_back(g.key);
  for (const RandomAxis& r : spec.random) c.insert(c.end(), r.entry_keys.begin(), r.entry_keys.end());
  return c;
}

std::vector<std::string> MetricColumns(const SweepSpec& spec) {
  std::vector<std::string> c = {"status", "stopped_by"};
  for (const std::string& m : spec.metrics) {
    if (!IsPerLink(m)) {
      c.push_back(m);
      continue;
    }
    for (int i = 1; i <= spec.dof; ++i) c.push_back(m + "_" + std::to_string(i));
  }
  c.push_back("reason");
  return c;
}

std::pair<std::string, YAML::Node> RandomAxisOverride(const RandomAxis& a, const std::vector<double>& draws) {
  auto num = [](double v) { return YAML::Node(fmt::format("{}", v)); };
  switch (a.shape) {
    case RandomAxis::Shape::kScalar:
      return {a.target_key, num(a.relative ? a.base_values[0] * draws[0] : draws[0])};
    case RandomAxis::Shape::kList: {
      YAML::Node list(YAML::NodeType::Sequence);
      for (size_t i = 0; i < draws.size(); ++i) list.push_back(num(a.base_values[i] * draws[i]));
      return {a.target_key, list};
    }
    case RandomAxis::Shape::kOneOfList: {
      YAML::Node list(YAML::NodeType::Sequence);
      for (size_t i = 0; i < a.base_values.size(); ++i)
        list.push_back(num(i == a.only_entry ? a.base_values[i] * draws[0] : a.base_values[i]));
      return {a.target_key, list};
    }
    case RandomAxis::Shape::kMap: {
      YAML::Node map(YAML::NodeType::Map);
      for (size_t i = 0; i < draws.size(); ++i)
        map[a.entry_keys[i].substr(a.key.size() + 1)] = num(a.base_values[i] * draws[i]);
      return {a.target_key, map};
    }
  }
  throw std::logic_error("RandomAxisOverride");
}

std::uint64_t NoiseSeed(std::uint64_t task_seed) { return task_seed >> 15; }

SweepTask MakeTask(const SweepSpec& spec, long i) {
  if (i < 0 || i >= spec.num_tasks()) throw std::out_of_range("task index " + std::to_string(i));
  SweepTask t;
  t.index = i;
  t.seed = TaskSeed(spec.seed, i);
  t.scenario = LoadYamlStrict(spec.base_text, spec.base_file);
  spec.ApplySet(t.scenario);
  // Grid point: mixed radix, last axis fastest; listed points slowest of all.
  long point = i / spec.samples;
  long grid_points = 1;
  for (const GridAxis& g : spec.grid) grid_points *= static_cast<long>(g.values.size());
  if (!spec.points.empty()) {
    const std::vector<double>& row = spec.points.values[static_cast<size_t>(point / grid_points)];
    for (size_t k = 0; k < row.size(); ++k) {
      t.axis_values.push_back(fmt::format("{}", row[k]));
      SetAtKeyPath(t.scenario, spec.points.keys[k], YAML::Node(t.axis_values.back()));
    }
    point %= grid_points;
  }
  std::vector<size_t> digits(spec.grid.size());
  for (size_t g = spec.grid.size(); g-- > 0;) {
    const long size = static_cast<long>(spec.grid[g].values.size());
    digits[g] = static_cast<size_t>(point % size);
    point /= size;
  }
  for (size_t g = 0; g < spec.grid.size(); ++g) {
    const std::string& v = spec.grid[g].values[digits[g]];
    t.axis_values.push_back(v);
    SetAtKeyPath(t.scenario, spec.grid[g].key, YAML::Node(v));
  }
  Uniform u(t.seed);
  for (const RandomAxis& a : spec.random) {
    std::vector<double> draws;
    for (size_t e = 0; e < a.entry_keys.size(); ++e) {
      draws.push_back(Draw(a, &u));
      t.axis_values.push_back(fmt::format("{}", draws.back()));
    }
    const auto [key, node] = RandomAxisOverride(a, draws);
    SetAtKeyPath(t.scenario, key, node);
  }
  if (spec.sampled && !spec.grid_sets_noise_seed)
    SetAtKeyPath(t.scenario, "measurement.seed", YAML::Node(std::to_string(NoiseSeed(t.seed))));
  return t;
}

Scenario TaskScenario(const SweepSpec& spec, const SweepTask& task) {
  return ParseScenarioNode(task.scenario, spec.base_file, spec.base_text);
}

TaskResult RunTask(const SweepSpec& spec, const SweepTask& task) {
  TaskResult out;
  const size_t columns = MetricColumns(spec).size() - 3;
  out.metrics.assign(columns, kNaN);
  Scenario s;
  try {
    s = TaskScenario(spec, task);
  } catch (const InputError& e) {
    out.status = "invalid";
    out.reason = e.what();
    return out;
  }
  const int n = s.robot->dof;
  MetricsObserver obs(n);
  SimulationResult r;
  try {
    const Plant plant(*s.robot, s.plant);
    r = Simulate(plant, *s.controller, *s.trajectory, s.initial, s.options, &obs);
  } catch (const std::invalid_argument& e) {
    out.status = "invalid";
    out.reason = e.what();
    return out;
  }
  out.status = r.ok ? "ok" : "failed";
  out.stopped_by = r.stopped_by;
  out.reason = r.message;
  RunSummary summary;
  const bool has_rows = !obs.log.rows.empty();
  if (has_rows) summary = SummariseLog(obs.log, n, s.steady_state_window);
  size_t k = 0;
  for (const std::string& m : spec.metrics) {
    if (IsPerLink(m)) {
      for (int i = 0; i < n; ++i, ++k) {
        if (!has_rows) continue;
        const JointSummary& j = summary.joints[static_cast<size_t>(i)];
        out.metrics[k] = m == "max_ss_error_deg"   ? j.max_abs_error_ss_deg
                         : m == "rms_ss_error_deg" ? j.rms_error_ss_deg
                         : m == "max_abs_u"        ? j.max_abs_u
                         : m == "max_abs_u_ss"     ? j.max_abs_u_ss
                                                   : j.max_abs_deflection_deg;
      }
      continue;
    }
    const IntegratorStats& st = r.stats;
    out.metrics[k++] = m == "divergence_time"  ? (r.ok ? kNaN : r.t_reached - s.options.t0)
                       : m == "t_reached"      ? r.t_reached
                       : m == "steps"          ? static_cast<double>(st.steps)
                       : m == "rhs_evals"      ? static_cast<double>(st.rhs_evals)
                       : m == "err_test_fails" ? static_cast<double>(st.err_test_fails)
                                               : static_cast<double>(st.nonlin_conv_fails);
  }
  return out;
}

std::string ResultHeader(const SweepSpec& spec) {
  std::string h;
  for (const std::string& c : AxisColumns(spec)) h += (h.empty() ? "" : ",") + c;
  for (const std::string& c : MetricColumns(spec)) h += "," + c;
  return h;
}

std::string ResultRow(const SweepSpec&, const SweepTask& task, const TaskResult& result) {
  std::string row = fmt::format("{},{}", task.index, task.seed);
  for (const std::string& v : task.axis_values) row += "," + v;
  row += "," + result.status + "," + result.stopped_by;
  for (double m : result.metrics) row += "," + Number(m);
  return row + "," + CsvQuoted(result.reason);
}

}  // namespace rlfj
