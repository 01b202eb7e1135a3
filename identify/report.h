#ifndef RLFJ_IDENTIFY_REPORT_H_
#define RLFJ_IDENTIFY_REPORT_H_

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "identify/adaptive_estimates.h"
#include "identify/identification.h"
#include "identify/log_reader.h"
#include "identify/reference_values.h"
#include "identify/signal_processing.h"
#include "runtime/robot_model.h"

namespace rlfj::identify {

// Everything a report shows. The pointers must be set (idim may be null).
struct ReportInput {
  const RobotModel* robot = nullptr;
  const ExperimentLog* log = nullptr;
  const ProcessedSignals* signals = nullptr;
  const Identification* result = nullptr;
  // For an output-error result: the IDIM-LS estimate it started from, shown
  // next to it.
  const Identification* idim = nullptr;
  std::optional<ReferenceValues> reference;
  AdaptiveEstimates adaptive;
  std::string command;  // the command line, echoed
};

// report.json: log and signal-processing summary, method and solver, the
// condition number, the M(q) > 0 check, residuals, and per parameter the
// identified value, its standard deviation, the reference value and the
// relative error (null when the reference is 0), and the adaptive
// controller's final estimates with their relative errors: for J, B, K_m from
// θ̂_L and from θ̂_f, for θ_b one per block of Φ̂_v (K̂_mi Φ̂_v,i); and Φ̂_v
// itself next to θ_b/K_mi.
nlohmann::json ReportJson(const ReportInput& in);

// report.md: the same as tables.
std::string ReportMarkdown(const ReportInput& in);

// Writes dir/report.md and dir/report.json through an OutputFolder (locked,
// built beside dir and swapped in whole: a reader or a crash never sees one
// new file beside an old one). Throws std::runtime_error when dir exists and
// is not an empty folder, unless force (then report.md and report.json are
// replaced and other files carried over), or is being written by another
// process; WriteError when a file cannot be written (dir is then untouched).
void WriteReport(const std::string& dir, const ReportInput& in, bool force);

}  // namespace rlfj::identify

#endif  // RLFJ_IDENTIFY_REPORT_H_
