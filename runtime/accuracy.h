#ifndef RLFJ_RUNTIME_ACCURACY_H_
#define RLFJ_RUNTIME_ACCURACY_H_

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "runtime/accuracy_options.h"
#include "runtime/controller.h"
#include "runtime/csv_log.h"
#include "runtime/plant.h"
#include "runtime/simulator.h"
#include "runtime/trajectory.h"

namespace rlfj {

// A run's own error estimate: the same closed loop run again with rtol and
// every atol divided by `tighten` (from the run's t0 to the window's end), and
// the run's log compared with it row by row over the window. The difference
// estimates the run's error on the assumption that the reference's error is
// much smaller (for CVODE, error scales roughly with the tolerance); it
// covers quantities that amplify state error, such as u and the controller's
// intermediates, as well as the states. Measurement quantisation is part of
// the loop: where a count flips between the two runs the difference is that
// count's effect, which is a real sensitivity of the result, not only
// integration error.
//
// The bound reported with each figure is kBoundFactor times the difference:
// it holds whenever tightening the tolerances by `tighten` at least halves
// the error (e_run ≤ d + e_ref ≤ d + e_run/2). On the linear flexible joint
// the reference's error is 1-2 % of the run's at tighten = 100, so the
// difference alone falls short of the true error by about that much
// (tests/accuracy_test).
inline constexpr double kBoundFactor = 2;

// Relative differences (for ranking quantities) are taken against
// max(|value|, this): quantities that stay at rounding level, such as
// adaptation states that never move, are not "the least accurate".
inline constexpr double kRelativeFloor = 1e-9;

struct QuantityAccuracy {
  std::string name;               // log column
  double max_abs_difference = 0;  // max over the window's rows of |run − reference|
  double bound() const { return kBoundFactor * max_abs_difference; }
  double t_max = 0;               // where it is largest
  double max_abs_value = 0;       // max |reference| over the window (the scale)
};

// One of the Table I figures (JointSummary) of the window's rows, per joint.
struct MetricAccuracy {
  std::string name;  // JointSummary field: max_abs_u, max_abs_error_ss_deg, ...
  std::vector<double> value, reference, difference;  // |value − reference|
  double bound(size_t joint) const { return kBoundFactor * difference[joint]; }
};

struct AccuracyReport {
  double t0 = 0, t1 = 0;  // the window compared
  double tighten = 0, rtol = 0, reference_rtol = 0;
  bool whole_run = false;   // the window is the whole logged run: the metrics are the summary's
  bool reference_ok = false;
  std::string message;      // why the reference run stopped early (then rows up to there are compared)
  long rows = 0;            // rows compared
  std::vector<QuantityAccuracy> quantities;  // every logged column but t, in log order
  std::vector<MetricAccuracy> metrics;
  SimulationResult reference;  // the reference run's status, CVODE statistics and wall time
};

// Compares `run_log` (the log of a run with `options`) with a run at
// tolerances divided by `accuracy.tighten`, over accuracy's window (default:
// the logged span); the Table I metrics use `steady_state_window` as
// SummariseLog does. Throws std::invalid_argument for a log without rows.
AccuracyReport CheckAccuracy(const Plant& plant, const Controller& controller, const Trajectory& trajectory,
                             const InitialState& initial, const SimulationOptions& options, const LogTable& run_log,
                             const AccuracyOptions& accuracy, double steady_state_window);

// The report as meta.json's "accuracy" object.
nlohmann::json AccuracyJson(const AccuracyReport& report);

// summary.md's section on accuracy from meta.json ("accuracy", "summary",
// "robot"): every Table I figure as value ± bound, and the largest
// differences of the logged quantities; empty when there is no check.
std::string AccuracyMarkdown(const nlohmann::json& meta);

}  // namespace rlfj

#endif  // RLFJ_RUNTIME_ACCURACY_H_
