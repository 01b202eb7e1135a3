#include "sweep/sweep_summary.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include "core/checked_file.h"
#include "core/number.h"
#include "runtime/gnuplot_quote.h"
#include "runtime/plots.h"
#include "sweep/sweep_task.h"

namespace rlfj {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kHistogramBins = 20;
constexpr int kAxisBins = 10;

std::string Num(double v) { return std::isnan(v) ? "-" : fmt::format("{:.4g}", v); }

// A code span that holds `s` whatever backticks it contains; '|' escaped for tables.
std::string Code(const std::string& s) {
  size_t run = 0, longest = 0;
  for (char c : s) longest = std::max(longest, run = c == '`' ? run + 1 : 0);
  const std::string fence(longest + 1, '`');
  std::string body;
  for (char c : s) body += c == '|' ? std::string("\\|") : std::string(1, c);
  return fence + " " + body + " " + fence;
}

// A column name as part of a file name.
std::string FileStem(const std::string& column) {
  std::string s;
  for (char c : column) s += std::isalnum(static_cast<unsigned char>(c)) || c == '_' ? c : '_';
  return s;
}

// An axis of the failure-rate tables: each grid value, or kAxisBins equal
// bins over a random axis's range.
struct AxisGroups {
  std::string column;
  std::vector<std::string> labels;
  std::vector<long> tasks, failed;
};

std::vector<AxisGroups> FailureByAxis(const SweepSpec& spec, const SweepTable& t) {
  std::vector<AxisGroups> out;
  const int status = t.Find("status");
  // Listed points (a gain search's candidates): kAxisBins bins over the range of each key's values.
  for (size_t k = 0; k < spec.points.keys.size(); ++k) {
    const std::string& key = spec.points.keys[k];
    AxisGroups a{key, {}, std::vector<long>(kAxisBins), std::vector<long>(kAxisBins)};
    const bool log = spec.points.log_scale[k];
    double lo = spec.points.values[0][k], hi = lo;
    for (const auto& row : spec.points.values) lo = std::min(lo, row[k]), hi = std::max(hi, row[k]);
    if (log) lo = std::log(lo), hi = std::log(hi);
    if (!(hi > lo)) hi = lo + 1;  // one value: every row in the first bin
    for (int b = 0; b < kAxisBins; ++b) {
      const double x0 = lo + (hi - lo) * b / kAxisBins, x1 = lo + (hi - lo) * (b + 1) / kAxisBins;
      a.labels.push_back(fmt::format("{:.4g}..{:.4g}", log ? std::exp(x0) : x0, log ? std::exp(x1) : x1));
    }
    const int c = t.Find(key);
    for (size_t r = 0; r < t.text.size(); ++r) {
      double x = t.Number(r, c);
      if (std::isnan(x)) continue;
      if (log) x = std::log(x);
      const int b = std::clamp(static_cast<int>((x - lo) / (hi - lo) * kAxisBins), 0, kAxisBins - 1);
      ++a.tasks[static_cast<size_t>(b)];
      if (t.text[r][static_cast<size_t>(status)] != "ok") ++a.failed[static_cast<size_t>(b)];
    }
    out.push_back(a);
  }
  for (const GridAxis& g : spec.grid) {
    AxisGroups a{g.key, g.values, std::vector<long>(g.values.size()), std::vector<long>(g.values.size())};
    const int c = t.Find(g.key);
    for (size_t r = 0; r < t.text.size(); ++r) {
      const auto it = std::find(g.values.begin(), g.values.end(), t.text[r][static_cast<size_t>(c)]);
      if (it == g.values.end()) continue;
      const size_t k = static_cast<size_t>(it - g.values.begin());
      ++a.tasks[k];
      if (t.text[r][static_cast<size_t>(status)] != "ok") ++a.failed[k];
    }
    out.push_back(a);
  }
  for (const RandomAxis& ra : spec.random)
    for (const std::string& key : ra.entry_keys) {
      AxisGroups a{key, {}, std::vector<long>(kAxisBins), std::vector<long>(kAxisBins)};
      const bool log = ra.distribution == Distribution::kLogUniform;
      const double lo = log ? std::log(ra.low) : ra.low, hi = log ? std::log(ra.high) : ra.high;
      for (int b = 0; b < kAxisBins; ++b) {
        const double x0 = lo + (hi - lo) * b / kAxisBins, x1 = lo + (hi - lo) * (b + 1) / kAxisBins;
        a.labels.push_back(fmt::format("{:.4g}..{:.4g}", log ? std::exp(x0) : x0, log ? std::exp(x1) : x1));
      }
      const int c = t.Find(key);
      for (size_t r = 0; r < t.text.size(); ++r) {
        double x = t.Number(r, c);
        if (std::isnan(x)) continue;
        if (log) x = std::log(x);
        const int b = std::clamp(static_cast<int>((x - lo) / (hi - lo) * kAxisBins), 0, kAxisBins - 1);
        ++a.tasks[static_cast<size_t>(b)];
        if (t.text[r][static_cast<size_t>(status)] != "ok") ++a.failed[static_cast<size_t>(b)];
      }
      out.push_back(a);
    }
  return out;
}

// The numeric metric columns (between stopped_by and reason).
std::vector<std::string> MetricNumberColumns(const SweepSpec& spec) {
  std::vector<std::string> c = MetricColumns(spec);
  return std::vector<std::string>(c.begin() + 2, c.end() - 1);
}

// Values of a column over the rows whose status is (or, with `invert`, is not) `status`.
std::vector<double> Values(const SweepTable& t, const std::string& column, const std::string& status, bool invert) {
  std::vector<double> v;
  const int c = t.Find(column), s = t.Find("status");
  for (size_t r = 0; r < t.text.size(); ++r) {
    if ((t.text[r][static_cast<size_t>(s)] == status) == invert) continue;
    const double x = t.Number(r, c);
    if (!std::isnan(x)) v.push_back(x);
  }
  std::sort(v.begin(), v.end());
  return v;
}

double Quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  return sorted[static_cast<size_t>(std::floor(q * static_cast<double>(sorted.size() - 1) + 0.5))];
}

// divergence_time is a failed task's figure; every other metric an ok task's.
bool OverFailed(const std::string& column) { return column == "divergence_time"; }

struct Plot {
  std::string file, title;
};

std::vector<Plot> PlotList(const SweepSpec& spec, const SweepTable& t) {
  std::vector<Plot> p;
  for (const std::string& c : MetricNumberColumns(spec))
    if (!Values(t, c, "ok", OverFailed(c)).empty())
      p.push_back({"hist_" + FileStem(c) + ".png", c + (OverFailed(c) ? " (failed tasks)" : " (ok tasks)")});
  for (const AxisGroups& a : FailureByAxis(spec, t))
    p.push_back({"failure_" + FileStem(a.column) + ".png", "failure rate per " + a.column});
  if (spec.grid.size() == 2) {
    p.push_back({"heatmap_failure.png", "failure rate over " + spec.grid[0].key + " x " + spec.grid[1].key});
    if (t.Find("max_ss_error_deg_1") >= 0)
      p.push_back({"heatmap_max_ss_error_deg_1.png",
                   "median max_ss_error_deg_1 (ok tasks) over " + spec.grid[0].key + " x " + spec.grid[1].key});
  }
  return p;
}

}  // namespace

int SweepTable::Find(const std::string& column) const {
  const auto it = std::find(columns.begin(), columns.end(), column);
  return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
}

double SweepTable::Number(size_t row, int column) const {
  if (column < 0 || row >= text.size()) return kNaN;
  const ParsedNumber p = ParseFiniteNumber(text[row][static_cast<size_t>(column)]);
  return p.ok ? p.value : kNaN;
}

SweepTable ParseSweepTable(const std::string& csv) {
  SweepTable t;
  size_t pos = 0;
  bool first = true;
  while (pos < csv.size()) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (; pos < csv.size(); ++pos) {
      const char c = csv[pos];
      if (quoted) {
        if (c == '"' && pos + 1 < csv.size() && csv[pos + 1] == '"')
          fields.back() += '"', ++pos;
        else if (c == '"')
          quoted = false;
        else
          fields.back() += c;
      } else if (c == '"') {
        quoted = true;
      } else if (c == ',') {
        fields.emplace_back();
      } else if (c == '\n') {
        ++pos;
        break;
      } else {
        fields.back() += c;
      }
    }
    if (first)
      t.columns = fields, first = false;
    else
      t.text.push_back(fields);
  }
  return t;
}

std::string SweepSummaryMarkdown(const SweepSpec& spec, const SweepTable& t, bool with_plots) {
  const int status = t.Find("status"), stopped = t.Find("stopped_by"), reason = t.Find("reason");
  long ok = 0, failed = 0, invalid = 0;
  std::map<std::string, std::pair<long, long>> reasons;  // group -> (count, first task)
  for (size_t r = 0; r < t.text.size(); ++r) {
    const std::string& s = t.text[r][static_cast<size_t>(status)];
    if (s == "ok") {
      ++ok;
      continue;
    }
    (s == "failed" ? failed : invalid)++;
    std::string group = t.text[r][static_cast<size_t>(stopped)];
    if (group.empty()) {
      const std::string& why = t.text[r][static_cast<size_t>(reason)];
      group = why.substr(0, std::min(why.find_first_of("0123456789"), size_t{60}));
    }
    auto& g = reasons[s + ": " + group];
    if (g.first++ == 0) g.second = static_cast<long>(r);
  }
  std::string md = "# Sweep " + Code(spec.name) + "\n\n";
  // File names only: the same summary whichever folder the sweep or the merge ran from.
  md += "- spec: " + Code(fs::path(spec.file).filename().string()) +
        "; base scenario: " + Code(fs::path(spec.base_file).filename().string()) + "\n";
  std::string shape;
  if (!spec.points.empty()) shape += fmt::format("{} listed points x ", spec.points.values.size());
  for (const GridAxis& g : spec.grid) shape += fmt::format("{} values of {} x ", g.values.size(), Code(g.key));
  md += fmt::format("- tasks: {} ({}{} sample{} per grid point); master seed {}\n", spec.num_tasks(), shape,
                    spec.samples, spec.samples == 1 ? "" : "s", spec.seed);
  for (const RandomAxis& a : spec.random)
    md += fmt::format("- random: {} {} in [{}, {}]{}\n", Code(a.key),
                      a.distribution == Distribution::kUniform  ? "uniform"
                      : a.distribution == Distribution::kNormal ? fmt::format("normal({}, {})", a.mean, a.std)
                                                                : "log-uniform",
                      a.low, a.high, a.relative ? " x the base value" : "");
  md += fmt::format(
      "- **{} ok, {} failed, {} invalid** ({:.3g} % not ok)\n", ok, failed, invalid,
      t.text.empty() ? 0.0 : 100.0 * static_cast<double>(failed + invalid) / static_cast<double>(t.text.size()));
  md += "\nAll rows: `results.csv` (one per task, sorted by task index).\n";
  if (!reasons.empty()) {
    md += "\n## Why tasks did not finish\n\n| status: cause | tasks | first task |\n|---|---:|---:|\n";
    for (const auto& [group, g] : reasons)
      md += fmt::format("| {} | {} | {} |\n", Code(group), g.first, t.text[static_cast<size_t>(g.second)][0]);
  }
  md +=
      "\n## Metrics\n\nOver the ok tasks (divergence_time: over the failed ones).\n\n"
      "| metric | tasks | min | median | 90 % | max |\n|---|---:|---:|---:|---:|---:|\n";
  for (const std::string& c : MetricNumberColumns(spec)) {
    const std::vector<double> v = Values(t, c, "ok", OverFailed(c));
    md += fmt::format("| {} | {} | {} | {} | {} | {} |\n", c, v.size(), Num(Quantile(v, 0)), Num(Quantile(v, 0.5)),
                      Num(Quantile(v, 0.9)), Num(Quantile(v, 1)));
  }
  const std::vector<AxisGroups> axes = FailureByAxis(spec, t);
  if (!axes.empty()) md += "\n## Failure rate per axis value\n";
  for (const AxisGroups& a : axes) {
    md += "\n### " + Code(a.column) + "\n\n| value | tasks | not ok | rate |\n|---|---:|---:|---:|\n";
    for (size_t k = 0; k < a.labels.size(); ++k)
      md += fmt::format("| {} | {} | {} | {} |\n", a.labels[k], a.tasks[k], a.failed[k],
                        a.tasks[k] ? Num(static_cast<double>(a.failed[k]) / static_cast<double>(a.tasks[k])) : "-");
  }
  if (with_plots) {
    md += "\n## Plots\n\n";
    for (const Plot& p : PlotList(spec, t)) md += "![" + p.title + "](plots/" + p.file + ")\n\n";
  }
  return md;
}

std::string WriteSweepPlots(const SweepSpec& spec, const SweepTable& t, const std::string& folder) {
  const fs::path dir = fs::absolute(folder);  // gnuplot runs there; its stderr file is named from there
  fs::create_directories(dir);
  std::string gp = "# generated by rlfj sweep; run with: gnuplot plots.gp (from this folder)\n";
  gp += "set terminal pngcairo noenhanced size 900,550 font 'DejaVu Sans,10'\nset grid\nset style fill solid 0.6\n";
  const std::vector<Plot> plots = PlotList(spec, t);
  size_t p = 0;
  for (const std::string& c : MetricNumberColumns(spec)) {
    const std::vector<double> v = Values(t, c, "ok", OverFailed(c));
    if (v.empty()) continue;
    const double lo = v.front(), hi = v.back(), width = hi > lo ? (hi - lo) / kHistogramBins : 1.0;
    std::vector<long> counts(kHistogramBins);
    for (double x : v)
      ++counts[static_cast<size_t>(std::clamp(static_cast<int>((x - lo) / width), 0, kHistogramBins - 1))];
    std::string data;
    for (int b = 0; b < kHistogramBins; ++b)
      data += fmt::format("{:.17g} {}\n", lo + (b + 0.5) * width, counts[static_cast<size_t>(b)]);
    const std::string file = "hist_" + FileStem(c) + ".dat";
    WriteFileChecked((dir / file).string(), data);
    gp += fmt::format(
        "set output {}\nset title {}\nset xlabel {}\nset ylabel 'tasks'\nset boxwidth {:.17g}\n"
        "plot {} using 1:2 with boxes notitle\nunset output\n",
        GnuplotQuote(plots[p].file), GnuplotQuote(plots[p].title), GnuplotQuote(c), width, GnuplotQuote(file));
    ++p;
  }
  const std::vector<AxisGroups> axes = FailureByAxis(spec, t);
  for (const AxisGroups& a : axes) {
    std::string data, tics;
    for (size_t k = 0; k < a.labels.size(); ++k) {
      data += fmt::format("{} {:.17g}\n", k,
                          a.tasks[k] ? static_cast<double>(a.failed[k]) / static_cast<double>(a.tasks[k]) : 0.0);
      tics += fmt::format("{}{} {}", k ? ", " : "", GnuplotQuote(a.labels[k]), k);
    }
    const std::string file = "failure_" + FileStem(a.column) + ".dat";
    WriteFileChecked((dir / file).string(), data);
    gp += fmt::format(
        "set output {}\nset title {}\nset xlabel {}\nset ylabel 'failure rate'\nset yrange [0:1]\n"
        "set boxwidth 0.8\nset xtics ({}) rotate by -30\nplot {} using 1:2 with boxes notitle\n"
        "unset output\nset autoscale y\nset xtics autofreq norotate\n",
        GnuplotQuote(plots[p].file), GnuplotQuote(plots[p].title), GnuplotQuote(a.column), tics, GnuplotQuote(file));
    ++p;
  }
  if (spec.grid.size() == 2) {
    const GridAxis &gx = spec.grid[0], &gy = spec.grid[1];
    const int cx = t.Find(gx.key), cy = t.Find(gy.key), status = t.Find("status"), e1 = t.Find("max_ss_error_deg_1");
    std::vector<std::vector<double>> fail(gx.values.size(), std::vector<double>(gy.values.size())), count = fail;
    std::vector<std::vector<std::vector<double>>> err(gx.values.size(),
                                                      std::vector<std::vector<double>>(gy.values.size()));
    for (size_t r = 0; r < t.text.size(); ++r) {
      const size_t ix = static_cast<size_t>(
          std::find(gx.values.begin(), gx.values.end(), t.text[r][static_cast<size_t>(cx)]) - gx.values.begin());
      const size_t iy = static_cast<size_t>(
          std::find(gy.values.begin(), gy.values.end(), t.text[r][static_cast<size_t>(cy)]) - gy.values.begin());
      if (ix >= gx.values.size() || iy >= gy.values.size()) continue;
      count[ix][iy] += 1;
      if (t.text[r][static_cast<size_t>(status)] != "ok")
        fail[ix][iy] += 1;
      else if (e1 >= 0 && !std::isnan(t.Number(r, e1)))
        err[ix][iy].push_back(t.Number(r, e1));
    }
    std::string xt, yt;
    for (size_t k = 0; k < gx.values.size(); ++k)
      xt += fmt::format("{}{} {}", k ? ", " : "", GnuplotQuote(gx.values[k]), k);
    for (size_t k = 0; k < gy.values.size(); ++k)
      yt += fmt::format("{}{} {}", k ? ", " : "", GnuplotQuote(gy.values[k]), k);
    auto heatmap = [&](const std::string& stem, auto value) {
      std::string data;
      for (size_t ix = 0; ix < gx.values.size(); ++ix) {
        for (size_t iy = 0; iy < gy.values.size(); ++iy) data += fmt::format("{} {} {:.17g}\n", ix, iy, value(ix, iy));
        data += "\n";
      }
      WriteFileChecked((dir / (stem + ".dat")).string(), data);
      gp += fmt::format(
          "set output {}\nset title {}\nset xlabel {}\nset ylabel {}\nset xtics ({})\nset ytics ({})\n"
          "set view map\nplot {} using 1:2:3 with image notitle\nunset output\n"
          "set xtics autofreq\nset ytics autofreq\n",
          GnuplotQuote(plots[p].file), GnuplotQuote(plots[p].title), GnuplotQuote(gx.key), GnuplotQuote(gy.key), xt, yt,
          GnuplotQuote(stem + ".dat"));
      ++p;
    };
    heatmap("heatmap_failure",
            [&](size_t ix, size_t iy) { return count[ix][iy] ? fail[ix][iy] / count[ix][iy] : kNaN; });
    if (e1 >= 0)
      heatmap("heatmap_max_ss_error_deg_1", [&](size_t ix, size_t iy) {
        std::sort(err[ix][iy].begin(), err[ix][iy].end());
        return Quantile(err[ix][iy], 0.5);
      });
  }
  return RunPlotScript(dir.string(), gp);
}

}  // namespace rlfj
