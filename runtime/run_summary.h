#ifndef RLFJ_RUNTIME_RUN_SUMMARY_H_
#define RLFJ_RUNTIME_RUN_SUMMARY_H_

#include <vector>

#include "runtime/csv_log.h"
#include "runtime/plant.h"
#include "runtime/robot_model.h"
#include "runtime/trajectory.h"

namespace rlfj {

// The figures of the paper's Table I for one joint, from a log.
struct JointSummary {
  double max_abs_error_ss_deg = 0;   // max |q_d − q| over the steady-state window (deg)
  double rms_error_ss_deg = 0;       // RMS of q_d − q over that window (deg)
  double max_abs_u = 0;              // max |u| over the run (N m)
  double max_abs_u_ss = 0;           // max |u| over the steady-state window (N m)
  double max_abs_deflection_deg = 0; // max |q_m − q| over the run (deg)
};

struct RunSummary {
  double t_first = 0, t_last = 0;  // logged span
  double window_start = 0;         // max(t_first, t_last − window)
  std::vector<JointSummary> joints;
};

// Summarises columns e<i>, u<i>, deflection<i> of a log over its last
// `window` seconds (the whole log when it is shorter). Throws
// std::runtime_error when the log has no rows or lacks a column.
RunSummary SummariseLog(const LogTable& log, int n, double window);

// What the trajectory demands of the plant, whatever the controller: the
// exact inverse-dynamics feedforward u_ff and the joint deflection
// q_md − q_d = K_m⁻¹ τ_d along q_d (FlexibleJointFeedforward), sampled every
// dt on [t0, t1].
struct FeedforwardRequirement {
  std::vector<double> max_abs_u_ff;             // over [t0, t1] (N m)
  std::vector<double> t_max_abs_u_ff;           // where (s)
  std::vector<double> max_abs_u_ff_ss;          // over the steady-state window (N m)
  std::vector<double> max_abs_deflection_deg;   // max |q_md − q_d| over [t0, t1] (deg)
  std::vector<double> max_abs_deflection_ss_deg;
};

FeedforwardRequirement ComputeFeedforwardRequirement(const RobotModel& robot, const PlantParameters& plant,
                                                     const Trajectory& trajectory, double t0, double t1,
                                                     double window, double dt = 1e-3);

}  // namespace rlfj

#endif  // RLFJ_RUNTIME_RUN_SUMMARY_H_
