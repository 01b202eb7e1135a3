#include "sweep/gain_search.h"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "core/checked_file.h"
#include "core/output_folder.h"
#include "core/yaml_load.h"
#include "runtime/gnuplot_quote.h"
#include "runtime/plots.h"
#include "sweep/key_path.h"
#include "sweep/latin_hypercube.h"
#include "sweep/mpi_world.h"
#include "sweep/shard_file.h"
#include "sweep/sweep_merge.h"
#include "sweep/sweep_task.h"

namespace rlfj {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kBins = 10;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string Num(double v) { return std::isnan(v) ? "-" : fmt::format("{:.4g}", v); }
std::string Exact(double v) { return std::isnan(v) ? std::string() : fmt::format("{}", v); }

// The largest of the per-link columns PREFIX_1..PREFIX_n of a row (NaN when none is a number).
double MaxOverLinks(const SweepTable& t, size_t row, const std::string& prefix, int dof) {
  double m = kNaN;
  for (int i = 1; i <= dof; ++i) {
    const double x = t.Number(row, t.Find(prefix + "_" + std::to_string(i)));
    if (!std::isnan(x)) m = std::isnan(m) ? x : std::max(m, x);
  }
  return m;
}

// The merged settings of a stage: set, a fixed noise seed, and confirm.set on top.
std::vector<std::pair<std::string, std::string>> StageSet(const GainSearchSpec& spec, bool confirm) {
  std::vector<std::pair<std::string, std::string>> set = spec.base.set;
  auto put = [&](const std::string& k, const std::string& v) {
    for (auto& kv : set)
      if (kv.first == k) {
        kv.second = v;
        return;
      }
    set.emplace_back(k, v);
  };
  if (spec.base.sampled && !spec.base.grid_sets_noise_seed)
    put("measurement.seed", std::to_string(NoiseSeed(TaskSeed(spec.base.seed, 0))));
  if (confirm)
    for (const auto& [k, v] : spec.confirm_set) put(k, v);
  return set;
}

std::string StageName(const GainSearchSpec& spec, int stage) {
  return stage <= spec.refine_rounds ? fmt::format("stage-{}", stage) : std::string("confirm");
}

// The candidates of one stage's results, scored.
std::vector<SearchCandidate> ReadStage(const GainSearchSpec& spec, const SweepSpec& stage_spec, const std::string& dir,
                                       int stage, const std::vector<std::vector<double>>& z, bool* complete) {
  const std::string header = ResultHeader(stage_spec);
  std::map<long, std::string> rows;
  for (const std::string& f : ShardFiles(dir)) {
    for (auto& [task, line] : ReadShard(f, header, stage_spec.num_tasks(), /*strict=*/true)) rows.emplace(task, line);
  }
  *complete = static_cast<long>(rows.size()) == stage_spec.num_tasks();
  if (!*complete) return {};
  std::string csv = header + "\n";
  for (const auto& [task, line] : rows) csv += line + "\n";
  const SweepTable table = ParseSweepTable(csv);
  std::vector<SearchCandidate> out;
  for (size_t r = 0; r < table.text.size(); ++r) {
    SearchCandidate c;
    c.stage = stage;
    c.task = static_cast<long>(r);
    c.z = z[r];
    for (size_t g = 0; g < spec.gains.size(); ++g) c.gains.push_back(spec.gains[g].At(c.z[g]));
    ScoreCandidate(spec, table, r, &c);
    out.push_back(std::move(c));
  }
  return out;
}

// Writes `text` to `path` unless it is already there; a different file there is an error.
void WriteStageSpec(const std::string& path, const std::string& text) {
  std::error_code ec;
  if (fs::exists(path, ec)) {
    if (ReadText(path) != text)
      throw std::runtime_error(path + " belongs to another search (or an earlier version of this spec): "
                               "use another -o folder, or remove it");
    return;
  }
  WriteOutputFile(path, text);
}

// The folder is new, empty, or a search's (it has stage-0.yaml).
void CheckSearchFolder(const std::string& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec)) throw std::runtime_error(dir + " is not a folder");
  if (fs::exists(fs::path(dir) / "stage-0.yaml", ec) || fs::is_empty(dir, ec)) return;
  // Another shard may be writing stage-0.yaml right now (its temporary and lock files).
  bool only_stage0_in_progress = true;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind(".stage-0.yaml", 0) != 0) only_stage0_in_progress = false;
  if (only_stage0_in_progress) return;
  throw std::runtime_error(dir + " is not empty and is not a gain search's folder (no stage-0.yaml): "
                           "use another -o folder");
}

std::string BestYaml(const GainSearchSpec& spec, const SearchCandidate& best, bool confirm) {
  YAML::Node tree = LoadYamlStrict(spec.base.base_text, spec.base.base_file);
  for (const auto& [k, v] : StageSet(spec, confirm)) SetAtKeyPath(tree, k, YAML::Load(v));
  for (size_t g = 0; g < spec.gains.size(); ++g)
    SetAtKeyPath(tree, spec.gains[g].key, YAML::Node(fmt::format("{}", best.gains[g])));
  YAML::Emitter out;
  out << tree;
  return fmt::format(
             "# Written by rlfj sweep (gain search {}): the base scenario {} with the search's settings and\n"
             "# the best candidate (stage {}, task {}): objective {} = {} deg, max |u| = {} N m,\n"
             "# max |deflection| = {} deg.\n",
             spec.base.name, fs::path(spec.base.base_file).filename().string(), best.stage, best.task,
             spec.objective, Num(best.objective), Num(best.max_u), Num(best.max_deflection_deg)) +
         out.c_str() + "\n";
}

}  // namespace

std::string WriteGainSearchPlots(const GainSearchSpec& spec, const GainSearchReport& report,
                                 const std::string& folder) {
  const fs::path dir = fs::absolute(folder);  // gnuplot runs there
  fs::create_directories(dir);
  // candidates.dat: one line per candidate: the gains, t reached, class, stage.
  std::string data;
  for (const SearchCandidate& c : report.candidates) {
    for (double g : c.gains) data += fmt::format("{:.17g} ", g);
    data += fmt::format("{:.17g} {} {}\n", std::isnan(c.t_reached) ? 0.0 : c.t_reached, c.rank_class, c.stage);
  }
  WriteFileChecked((dir / "candidates.dat").string(), data);
  const size_t n = spec.gains.size(), t = n + 1, cls = n + 2, stage = n + 3;  // gnuplot columns (1-based)
  const int cols = n <= 4 ? static_cast<int>(n) : 4, rows = static_cast<int>((n + 3) / 4);
  std::string gp = "# generated by rlfj sweep (gain search); run with: gnuplot plots.gp (from this folder)\n";
  gp += fmt::format("set terminal pngcairo noenhanced size {},{} font 'DejaVu Sans,8'\nset grid\n",
                    260 * cols, 190 * rows + 30);
  gp += fmt::format(
      "set output 'reached.png'\nset multiplot layout {},{} title {}\n", rows, cols,
      GnuplotQuote("time reached (s) per gain, " + spec.base.name +
                   ": grey = Latin hypercube, orange = refinement, blue = reached the horizon"));
  for (size_t g = 0; g < n; ++g) {
    gp += spec.gains[g].log_scale ? "set logscale x\n" : "unset logscale x\n";
    gp += fmt::format(
        "set title {}\nset xrange [{:.17g}:{:.17g}]\n"
        "plot 'candidates.dat' using {}:((${} >= 2 && ${} == 0) ? ${} : 1/0) with dots lc rgb '#909090' notitle, "
        "'' using {}:((${} >= 2 && ${} > 0) ? ${} : 1/0) with dots lc rgb '#e08000' notitle, "
        "'' using {}:(${} < 2 ? ${} : 1/0) with points pt 6 ps 0.5 lc rgb '#2040c0' notitle\n",
        GnuplotQuote(spec.gains[g].key), spec.gains[g].low, spec.gains[g].high, g + 1, cls, stage, t, g + 1, cls,
        stage, t, g + 1, cls, t);
  }
  gp += "unset multiplot\nunset output\nunset logscale x\nset xrange [*:*]\n";
  // The distribution of the failure times.
  std::vector<double> fail;
  for (const SearchCandidate& c : report.candidates)
    if (c.stage == 0 && c.rank_class == 2 && !std::isnan(c.t_reached)) fail.push_back(c.t_reached);
  if (!fail.empty()) {
    const double hi = std::max(*std::max_element(fail.begin(), fail.end()), 1e-9);
    const int bins = 60;
    std::vector<long> count(bins, 0);
    for (double x : fail) ++count[static_cast<size_t>(std::clamp(static_cast<int>(x / hi * bins), 0, bins - 1))];
    std::string h;
    for (int b = 0; b < bins; ++b) h += fmt::format("{:.17g} {}\n", hi * (b + 0.5) / bins, count[static_cast<size_t>(b)]);
    WriteFileChecked((dir / "failure_times.dat").string(), h);
    gp += fmt::format(
        "set terminal pngcairo noenhanced size 900,500 font 'DejaVu Sans,10'\nset output 'failure_times.png'\n"
        "set title {}\nset xlabel 'time reached (s)'\nset ylabel 'candidates'\nset logscale y\nset style fill solid 0.6\n"
        "set boxwidth {:.17g}\nplot 'failure_times.dat' using 1:($2 > 0 ? $2 : 1/0) with boxes notitle\nunset output\n",
        GnuplotQuote("when the Latin-hypercube candidates of " + spec.base.name + " stopped"), hi / bins);
  }
  return RunPlotScript(dir.string(), gp);
}

bool RanksBefore(const SearchCandidate& a, const SearchCandidate& b) {
  return std::tie(a.rank_class, a.score, a.stage, a.task) < std::tie(b.rank_class, b.score, b.stage, b.task);
}

void ScoreCandidate(const GainSearchSpec& spec, const SweepTable& t, size_t row, SearchCandidate* c) {
  const int dof = spec.base.dof;
  c->status = t.text[row][static_cast<size_t>(t.Find("status"))];
  c->stopped_by = t.text[row][static_cast<size_t>(t.Find("stopped_by"))];
  c->t_reached = t.Number(row, t.Find("t_reached"));
  c->objective = MaxOverLinks(t, row, spec.objective, dof);
  c->max_u = MaxOverLinks(t, row, "max_abs_u", dof);
  c->max_u_ss = MaxOverLinks(t, row, "max_abs_u_ss", dof);
  c->max_deflection_deg = MaxOverLinks(t, row, "max_abs_deflection_deg", dof);
  if (c->status == "invalid") {
    c->rank_class = 3;
    c->score = 0;
    return;
  }
  if (c->status != "ok" || std::isnan(c->objective)) {
    c->rank_class = 2;
    c->score = std::isnan(c->t_reached) ? 0 : -c->t_reached;
    return;
  }
  double violation = 0;
  const std::pair<double, double> limits[] = {
      {c->max_u, spec.limit_u}, {c->max_u_ss, spec.limit_u_ss}, {c->max_deflection_deg, spec.limit_deflection_deg}};
  for (const auto& [value, limit] : limits)
    if (limit > 0) violation = std::max(violation, std::isnan(value) ? HUGE_VAL : value / limit);
  if (violation > 1) {
    c->rank_class = 1;
    c->score = violation;
  } else {
    c->rank_class = 0;
    c->score = c->objective;
  }
}

std::string StageSpecYaml(const GainSearchSpec& spec, const std::string& stage_name,
                          const std::vector<std::vector<double>>& gains, bool confirm) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << spec.base.name + "-" + stage_name;
  out << YAML::Key << "base" << YAML::Value << fs::absolute(spec.base.base_file).lexically_normal().string();
  const auto set = StageSet(spec, confirm);
  if (!set.empty()) {
    out << YAML::Key << "set" << YAML::Value << YAML::BeginMap;
    for (const auto& [k, v] : set) out << YAML::Key << k << YAML::Value << YAML::Flow << YAML::Load(v);
    out << YAML::EndMap;
  }
  out << YAML::Key << "seed" << YAML::Value << spec.base.seed;
  out << YAML::Key << "points" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "keys" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const SearchGain& g : spec.gains) out << g.key;
  out << YAML::EndSeq;
  out << YAML::Key << "scale" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const SearchGain& g : spec.gains) out << (g.log_scale ? "log" : "linear");
  out << YAML::EndSeq;
  out << YAML::Key << "values" << YAML::Value << YAML::BeginSeq;
  for (const auto& row : gains) {
    out << YAML::Flow << YAML::BeginSeq;
    for (double v : row) out << fmt::format("{}", v);
    out << YAML::EndSeq;
  }
  out << YAML::EndSeq << YAML::EndMap << YAML::EndMap;
  return fmt::format("# Stage {} of the gain search {}: written by rlfj sweep, do not edit\n", stage_name,
                     spec.base.name) +
         out.c_str() + "\n";
}

GainSearchReport RunGainSearch(const GainSearchSpec& spec, const std::string& dir, const GainSearchOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  MpiWorld world;  // held for the whole search: each stage's sweep shares it
  GainSearchReport report;
  report.rank = world.rank();
  const bool sharded = options.sweep.shard_count > 1;
  std::string error;
  if (world.rank() == 0) {
    try {
      CheckSearchFolder(dir);
      fs::create_directories(dir);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  if (!world.AllTrue(error.empty())) throw std::runtime_error(error.empty() ? "rank 0 could not prepare " + dir : error);

  const int dims = static_cast<int>(spec.gains.size());
  const int last_stage = spec.refine_rounds + (spec.confirm_best > 0 ? 1 : 0);
  for (int stage = 0; stage <= last_stage; ++stage) {
    const bool confirm = stage > spec.refine_rounds;
    // This stage's candidates in unit coordinates: a function of the spec and the stages before.
    std::vector<std::vector<double>> z;
    if (stage == 0) {
      z = LatinHypercube(spec.candidates, dims, spec.base.seed);
    } else {
      std::vector<SearchCandidate> ranked = report.candidates;
      std::stable_sort(ranked.begin(), ranked.end(), RanksBefore);
      if (confirm) {
        for (const SearchCandidate& c : ranked)
          if (c.rank_class <= 1 && static_cast<long>(z.size()) < spec.confirm_best) z.push_back(c.z);
        if (z.empty()) {
          report.confirm_skipped = true;
          break;
        }
      } else {
        const double step = spec.step * std::pow(spec.shrink, stage - 1);
        long parents = 0;
        for (const SearchCandidate& c : ranked) {
          if (c.rank_class > 2 || parents == spec.parents) continue;
          const auto kids = GaussianChildren(c.z, spec.children, step, TaskSeed(TaskSeed(spec.base.seed, -stage), parents));
          z.insert(z.end(), kids.begin(), kids.end());
          ++parents;
        }
        if (z.empty()) break;  // every candidate was refused: nothing to refine
      }
    }
    std::vector<std::vector<double>> gains;
    for (const auto& p : z) {
      std::vector<double> g;
      for (int d = 0; d < dims; ++d) g.push_back(spec.gains[static_cast<size_t>(d)].At(p[static_cast<size_t>(d)]));
      gains.push_back(std::move(g));
    }
    const std::string name = StageName(spec, stage);
    const std::string spec_path = (fs::path(dir) / (name + ".yaml")).string();
    const std::string stage_dir = (fs::path(dir) / name).string();
    const std::string text = StageSpecYaml(spec, name, gains, confirm);
    if (world.rank() == 0 && !sharded) {
      try {
        WriteStageSpec(spec_path, text);
      } catch (const std::exception& e) {
        error = e.what();
      }
    } else if (sharded) {
      // Every shard writes or checks the same bytes; one that finds another writing it checks theirs.
      try {
        WriteStageSpec(spec_path, text);
      } catch (const std::exception&) {
        if (ReadText(spec_path) != text) throw;
      }
    }
    if (!world.AllTrue(error.empty())) throw std::runtime_error(error.empty() ? "rank 0 failed" : error);
    const SweepSpec stage_spec = ParseSweepSpec(text, spec_path);
    if (world.rank() == 0 && options.stage_started) options.stage_started(name, stage_spec.num_tasks());
    const SweepRunReport r = RunSweep(stage_spec, stage_dir, options.sweep);
    GainSearchStage st;
    st.name = name;
    st.tasks = r.tasks;
    st.ran = r.job_ran;
    st.skipped = r.skipped;
    bool complete = false;
    const std::vector<SearchCandidate> scored = ReadStage(spec, stage_spec, stage_dir, stage, z, &complete);
    if (!complete) {
      report.waiting = name;
      report.stages.push_back(st);
      report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return report;
    }
    for (const SearchCandidate& c : scored) ++st.counts[c.rank_class];
    report.stages.push_back(st);
    report.candidates.insert(report.candidates.end(), scored.begin(), scored.end());
  }
  report.complete = true;

  // The best: of the confirm stage when it ran (the full horizon), else of every stage.
  const bool confirmed = last_stage > spec.refine_rounds && !report.confirm_skipped;
  const SearchCandidate* best = nullptr;
  for (const SearchCandidate& c : report.candidates)
    if ((!confirmed || c.stage == last_stage) && (!best || RanksBefore(c, *best))) best = &c;
  if (best) {
    report.best = *best;
    report.found = best->rank_class == 0;
  }
  if (world.rank() == 0 && !sharded) {
    WriteOutputFile((fs::path(dir) / "candidates.csv").string(), CandidatesCsv(spec, report.candidates));
    if (report.found)
      WriteOutputFile((fs::path(dir) / "best.yaml").string(), BestYaml(spec, report.best, confirmed));
    report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (options.sweep.plots) report.plot_warning = WriteGainSearchPlots(spec, report, (fs::path(dir) / "plots").string());
    WriteOutputFile((fs::path(dir) / "search.md").string(),
                    GainSearchMarkdown(spec, report, options.sweep.plots && report.plot_warning.empty()));
    report.wrote_report = true;
  }
  report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

std::string CandidatesCsv(const GainSearchSpec& spec, const std::vector<SearchCandidate>& candidates) {
  std::string csv = "stage,task";
  for (const SearchGain& g : spec.gains) csv += "," + g.key;
  csv += ",class,score,status,stopped_by,t_reached," + spec.objective +
         ",max_abs_u,max_abs_u_ss,max_abs_deflection_deg\n";
  for (const SearchCandidate& c : candidates) {
    csv += fmt::format("{},{}", c.stage, c.task);
    for (double g : c.gains) csv += "," + Exact(g);
    csv += fmt::format(",{},{},{},{},{},{},{},{},{}\n", c.rank_class, Exact(c.score), c.status, c.stopped_by,
                       Exact(c.t_reached), Exact(c.objective), Exact(c.max_u), Exact(c.max_u_ss),
                       Exact(c.max_deflection_deg));
  }
  return csv;
}

std::string GainSearchMarkdown(const GainSearchSpec& spec, const GainSearchReport& report, bool with_plots) {
  static const char* kClass[] = {"survived within the limits", "survived over a limit", "stopped early", "refused"};
  std::string md = "# Gain search `" + spec.base.name + "`\n\n";
  md += "- spec: `" + fs::path(spec.base.file).filename().string() + "`; base scenario: `" +
        fs::path(spec.base.base_file).filename().string() + "`; seed " + std::to_string(spec.base.seed) + "\n";
  md += fmt::format("- objective: the largest `{}` over the links (deg), over the runs that reach the horizon", spec.objective);
  std::string limits;
  if (spec.limit_u > 0) limits += fmt::format(" max |u| <= {} N m;", spec.limit_u);
  if (spec.limit_u_ss > 0) limits += fmt::format(" steady-state max |u| <= {} N m;", spec.limit_u_ss);
  if (spec.limit_deflection_deg > 0) limits += fmt::format(" max |deflection| <= {} deg;", spec.limit_deflection_deg);
  md += limits.empty() ? "\n" : " with" + limits.substr(0, limits.size() - 1) + "\n";
  md += fmt::format("- stage 0: a Latin hypercube of {} candidates; {} refinement round{} ({} parents x {} children, "
                    "step {} of the box shrinking x{} per round){}\n",
                    spec.candidates, spec.refine_rounds, spec.refine_rounds == 1 ? "" : "s", spec.parents,
                    spec.children, spec.step, spec.shrink,
                    spec.confirm_best > 0 ? fmt::format("; the best {} survivors rerun with the confirm settings",
                                                        spec.confirm_best)
                                          : "");
  md += "\n| gain | low | high | scale |\n|---|---:|---:|---|\n";
  for (const SearchGain& g : spec.gains)
    md += fmt::format("| `{}` | {} | {} | {} |\n", g.key, g.low, g.high, g.log_scale ? "log" : "linear");
  md += "\n## Stages\n\n| stage | candidates | within limits | over a limit | stopped early | refused |\n"
        "|---|---:|---:|---:|---:|---:|\n";
  for (const GainSearchStage& s : report.stages)
    md += fmt::format("| [`{}`]({}/summary.md) | {} | {} | {} | {} | {} |\n", s.name, s.name, s.tasks, s.counts[0],
                      s.counts[1], s.counts[2], s.counts[3]);
  if (report.confirm_skipped) md += "\nNo candidate survived the screen: the confirm stage did not run.\n";
  md += "\n## Result\n\n";
  if (report.found) {
    md += fmt::format("**Best: stage {} task {}**, objective {} deg, max |u| {} N m, max |deflection| {} deg "
                      "(`best.yaml`):\n\n",
                      report.best.stage, report.best.task, Num(report.best.objective), Num(report.best.max_u),
                      Num(report.best.max_deflection_deg));
  } else {
    md += fmt::format("**No candidate survived within the limits.** The best ranked: stage {} task {}, {} "
                      "(t reached {} s{}).\n\n",
                      report.best.stage, report.best.task, kClass[report.best.rank_class], Num(report.best.t_reached),
                      report.best.stopped_by.empty() ? "" : ", stopped by `" + report.best.stopped_by + "`");
  }
  md += "| gain | value |\n|---|---:|\n";
  for (size_t g = 0; g < spec.gains.size() && g < report.best.gains.size(); ++g)
    md += fmt::format("| `{}` | {} |\n", spec.gains[g].key, Exact(report.best.gains[g]));

  std::vector<SearchCandidate> ranked = report.candidates;
  std::stable_sort(ranked.begin(), ranked.end(), RanksBefore);
  md += "\n## The ten best ranked\n\n| stage | task | class | objective (deg) | t reached (s) | max abs u | max abs "
        "deflection (deg) |\n|---:|---:|---|---:|---:|---:|---:|\n";
  for (size_t i = 0; i < ranked.size() && i < 10; ++i)
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", ranked[i].stage, ranked[i].task,
                      kClass[ranked[i].rank_class], Num(ranked[i].objective), Num(ranked[i].t_reached),
                      Num(ranked[i].max_u), Num(ranked[i].max_deflection_deg));

  // The Latin hypercube is an unbiased sample of the box: where do its survivors lie, when do the others fail?
  std::vector<const SearchCandidate*> lhs;
  for (const SearchCandidate& c : report.candidates)
    if (c.stage == 0) lhs.push_back(&c);
  std::vector<double> fail;
  for (const SearchCandidate* c : lhs)
    if (c->rank_class == 2 && !std::isnan(c->t_reached)) fail.push_back(c->t_reached);
  std::sort(fail.begin(), fail.end());
  if (!fail.empty()) {
    auto q = [&](double p) { return fail[static_cast<size_t>(std::floor(p * static_cast<double>(fail.size() - 1) + 0.5))]; };
    md += fmt::format("\n## When the stage-0 candidates that stopped early stopped\n\n{} of {} stopped early; "
                      "time reached (s): min {}, 10 % {}, median {}, 90 % {}, max {}.\n",
                      fail.size(), lhs.size(), Num(fail.front()), Num(q(0.1)), Num(q(0.5)), Num(q(0.9)),
                      Num(fail.back()));
    md += "\n| time reached (s) | candidates |\n|---|---:|\n";
    const double hi = fail.back() > 0 ? fail.back() : 1;
    std::vector<long> bins(kBins, 0);
    for (double t : fail) ++bins[static_cast<size_t>(std::clamp(static_cast<int>(t / hi * kBins), 0, kBins - 1))];
    for (int b = 0; b < kBins; ++b)
      md += fmt::format("| {:.3g}..{:.3g} | {} |\n", hi * b / kBins, hi * (b + 1) / kBins, bins[static_cast<size_t>(b)]);
  }
  md += "\n## Where the stage-0 survivors lie\n\nPer gain, ten equal slices of the box (log where the scale is): "
        "candidates that reached the horizon (within and over the limits) of those in the slice, and the median "
        "time the slice's candidates reached (where they last longest when none survives).\n";
  for (size_t g = 0; g < spec.gains.size(); ++g) {
    md += "\n### `" + spec.gains[g].key +
          "`\n\n| slice | candidates | survived | within limits | median t reached (s) |\n|---|---:|---:|---:|---:|\n";
    std::vector<long> n(kBins, 0), survived(kBins, 0), within(kBins, 0);
    std::vector<std::vector<double>> reached(kBins);
    for (const SearchCandidate* c : lhs) {
      const size_t b = static_cast<size_t>(std::clamp(static_cast<int>(c->z[g] * kBins), 0, kBins - 1));
      ++n[b];
      if (!std::isnan(c->t_reached)) reached[b].push_back(c->t_reached);
      if (c->rank_class <= 1) ++survived[b];
      if (c->rank_class == 0) ++within[b];
    }
    for (int b = 0; b < kBins; ++b) {
      std::vector<double>& t = reached[static_cast<size_t>(b)];
      std::sort(t.begin(), t.end());
      md += fmt::format("| {}..{} | {} | {} | {} | {} |\n", Num(spec.gains[g].At(static_cast<double>(b) / kBins)),
                        Num(spec.gains[g].At(static_cast<double>(b + 1) / kBins)), n[static_cast<size_t>(b)],
                        survived[static_cast<size_t>(b)], within[static_cast<size_t>(b)],
                        t.empty() ? "-" : Num(t[(t.size() - 1) / 2]));
    }
  }
  if (with_plots)
    md += "\n## Plots\n\n![time reached per gain](plots/reached.png)\n\n"
          "![when the candidates stopped](plots/failure_times.png)\n";
  md += "\nEvery candidate: `candidates.csv`; each stage's sweep: `STAGE/results.csv`, `STAGE/summary.md` (histograms of "
        "the metrics and of the failure times, failure rate per gain slice).\n";
  return md;
}

}  // namespace rlfj
