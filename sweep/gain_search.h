#ifndef RLFJ_SWEEP_GAIN_SEARCH_H_
#define RLFJ_SWEEP_GAIN_SEARCH_H_

#include <functional>
#include <string>
#include <vector>

#include "sweep/gain_search_spec.h"
#include "sweep/sweep_run.h"
#include "sweep/sweep_summary.h"

namespace rlfj {

// One scored candidate of a gain search.
struct SearchCandidate {
  int stage = 0;  // 0: Latin hypercube, 1..rounds: refinement, rounds + 1: confirm
  long task = 0;  // its task index in the stage's sweep
  std::vector<double> z;      // unit-cube coordinates
  std::vector<double> gains;  // SearchGain::At(z)
  std::string status, stopped_by;
  double t_reached = 0;
  // Over the links (NaN when the run logged nothing):
  double objective = 0, max_u = 0, max_u_ss = 0, max_deflection_deg = 0;
  // 0: survived within every limit (score = objective), 1: survived over a
  // limit (score = the largest value / limit ratio), 2: stopped early
  // (score = -t_reached: a later failure ranks higher), 3: refused.
  int rank_class = 3;
  double score = 0;
};

// The search's order: class, then score, then stage and task (a total order,
// so the best candidate does not depend on the order the tasks finished).
bool RanksBefore(const SearchCandidate& a, const SearchCandidate& b);

// Fills status, metrics, class and score from row `row` of a stage's results.
void ScoreCandidate(const GainSearchSpec& spec, const SweepTable& table, size_t row, SearchCandidate* c);

// The sweep spec of one stage: the search's base and set (with the confirm
// settings for the confirm stage, and a fixed measurement.seed in sampled
// mode so that every candidate sees the same noise) and the candidates as
// points: {keys, scale, values}.
std::string StageSpecYaml(const GainSearchSpec& spec, const std::string& stage_name,
                          const std::vector<std::vector<double>>& gains, bool confirm);

struct GainSearchStage {
  std::string name;  // stage-0, stage-1, ..., confirm
  long tasks = 0, ran = 0, skipped = 0;
  long counts[4] = {0, 0, 0, 0};  // per rank_class
};

struct GainSearchOptions {
  SweepRunOptions sweep;
  // Called (on rank 0) before each stage runs: its name and number of candidates.
  std::function<void(const std::string&, long)> stage_started;
};

struct GainSearchReport {
  std::vector<GainSearchStage> stages;
  std::vector<SearchCandidate> candidates;  // every stage's, in stage and task order
  bool complete = false;  // every stage ran; false: a shard waits for the others (`waiting`)
  std::string waiting;
  bool found = false;  // a candidate of class 0 (in the confirm stage when there is one)
  SearchCandidate best;
  bool confirm_skipped = false;  // confirm: was asked for but no candidate survived the screen
  bool wrote_report = false;     // search.md, candidates.csv (and best.yaml when found) were written
  std::string plot_warning;      // non-empty when gnuplot could not make plots/
  int rank = 0;
  double wall_seconds = 0;
};

// Runs the search into `dir`: DIR/stage-K.yaml (each stage's sweep spec) and
// DIR/stage-K/ (its sweep folder: shards, results.csv, summary.md, plots/),
// then DIR/search.md, DIR/candidates.csv and, when a candidate survived
// within the limits, DIR/best.yaml (the base scenario with its gains).
// Stage 0 is a Latin hypercube of `candidates` points of the box (log scale
// where asked); each refinement round draws `children` Gaussian points
// around each of the `parents` best so far, the step shrinking by `shrink`
// per round; confirm reruns the `best` that survived with confirm.set (the
// full horizon after a short screen). Each stage is a sweep (sweep_run.h):
// threads, MPI ranks and resumption work as for any sweep. With --shard,
// the process runs its share of the first unfinished stage and returns
// (`waiting`); rerun it once every shard is done; the report is written by a
// run without --shard. Everything is a function of the spec.
GainSearchReport RunGainSearch(const GainSearchSpec& spec, const std::string& dir, const GainSearchOptions& options);

// search.md for a finished search (with links to plots/ when `with_plots`).
std::string GainSearchMarkdown(const GainSearchSpec& spec, const GainSearchReport& report, bool with_plots);

// Writes folder/plots.gp, its data and runs gnuplot there: reached.png (the
// time each candidate reached against each gain, the Latin hypercube, the
// refinement and the survivors marked) and failure_times.png (their distribution). Returns a warning, or
// empty when gnuplot ran. Titles go through GnuplotQuote.
std::string WriteGainSearchPlots(const GainSearchSpec& spec, const GainSearchReport& report,
                                 const std::string& folder);

// candidates.csv: stage, task, the gains, class, score, status, stopped_by,
// t_reached, objective, max_abs_u, max_abs_u_ss, max_abs_deflection_deg.
std::string CandidatesCsv(const GainSearchSpec& spec, const std::vector<SearchCandidate>& candidates);

}  // namespace rlfj

#endif  // RLFJ_SWEEP_GAIN_SEARCH_H_
