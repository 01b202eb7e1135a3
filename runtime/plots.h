#ifndef RLFJ_RUNTIME_PLOTS_H_
#define RLFJ_RUNTIME_PLOTS_H_

#include <cstddef>
#include <string>

#include "runtime/csv_log.h"

namespace rlfj {

// Writes run_dir/plots/plots.gp and runs gnuplot (pngcairo terminal) on
// run_dir/log.csv to make, per joint, the tracking error q_d − q (deg,
// Fig. 1 of the paper), the deflection q_m − q (deg, Fig. 2) and the applied
// torque u (N m, Fig. 3): tracking_error.png, deflection.png, torque.png;
// and when the log has them, the adaptive estimates (actuator_estimates.png,
// filter_estimates.png, link_estimates.png: Figs. 4-5) and the OFB observer's
// error q_m − x̂1 (observer_error.png).
// Returns an empty string on success, otherwise a warning (gnuplot missing
// or failing); plots are never a reason to fail a run, but a failed write of
// plots.gp throws WriteError like any other output. plots.gp names its files
// relative to plots/, so the folder can be swapped in or moved.
std::string WritePlots(const std::string& run_dir, const LogTable& log, int n, const std::string& title);
// An estimate block with more entries than this is plotted untitled from
// plots/<block>.dat, one data block per entry, read by gnuplot once.
inline constexpr size_t kTitledEstimateSeries = 12;

// Runs `gnuplot script` in folder `dir` with stdin and stdout on /dev/null
// and stderr into the file `err`. Returns gnuplot's exit status, or 127 when
// it cannot be started.
int RunGnuplot(const std::string& dir, const std::string& script, const std::string& err);

// Writes `script` (every user string in it quoted by GnuplotQuote) as
// dir/plots.gp and runs it there. Returns "" on success, else the reason
// (gnuplot's exit status and the first line of its stderr, kept in
// dir/gnuplot.err). For every module's plots (runs, sweep summaries).
std::string RunPlotScript(const std::string& dir, const std::string& script);

}  // namespace rlfj

#endif  // RLFJ_RUNTIME_PLOTS_H_
