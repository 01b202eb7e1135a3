#include "runtime/run_summary.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "runtime/feedforward.h"

namespace rlfj {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

}  // namespace

RunSummary SummariseLog(const LogTable& log, int n, double window) {
  if (log.rows.empty()) throw std::runtime_error("log has no rows");
  const std::vector<double> t = log.Column("t");
  RunSummary s;
  s.t_first = t.front();
  s.t_last = t.back();
  s.window_start = std::max(s.t_first, s.t_last - window);
  for (int i = 1; i <= n; ++i) {
    const std::string k = std::to_string(i);
    const std::vector<double> e = log.Column("e" + k), u = log.Column("u" + k), d = log.Column("deflection" + k);
    JointSummary j;
    double sum_sq = 0;
    long count = 0;
    for (size_t r = 0; r < t.size(); ++r) {
      j.max_abs_u = std::max(j.max_abs_u, std::abs(u[r]));
      j.max_abs_deflection_deg = std::max(j.max_abs_deflection_deg, std::abs(d[r]) * kDeg);
      if (t[r] < s.window_start) continue;
      j.max_abs_error_ss_deg = std::max(j.max_abs_error_ss_deg, std::abs(e[r]) * kDeg);
      j.max_abs_u_ss = std::max(j.max_abs_u_ss, std::abs(u[r]));
      sum_sq += e[r] * e[r];
      ++count;
    }
    j.rms_error_ss_deg = std::sqrt(sum_sq / static_cast<double>(count)) * kDeg;
    s.joints.push_back(j);
  }
  return s;
}

FeedforwardRequirement ComputeFeedforwardRequirement(const RobotModel& robot, const PlantParameters& plant,
                                                     const Trajectory& trajectory, double t0, double t1,
                                                     double window, double dt) {
  const size_t n = static_cast<size_t>(robot.dof);
  const FlexibleJointFeedforward ff(robot, plant);
  FeedforwardRequirement r;
  for (auto* v : {&r.max_abs_u_ff, &r.t_max_abs_u_ff, &r.max_abs_u_ff_ss, &r.max_abs_deflection_deg,
                  &r.max_abs_deflection_ss_deg})
    v->assign(n, 0.0);
  const double window_start = std::max(t0, t1 - window);
  const long steps = static_cast<long>(std::ceil((t1 - t0) / dt));
  TrajectoryJet<double> jet;
  MotorFeedforward<double> m;
  for (long k = 0; k <= steps; ++k) {
    const double t = std::min(t1, t0 + static_cast<double>(k) * dt);
    trajectory.Evaluate(t, &jet);
    ff.Evaluate(jet, &m);
    for (size_t i = 0; i < n; ++i) {
      const double u = std::abs(m.u_ff[i]), d = std::abs(m.q_md[i] - jet[0][i]) * kDeg;
      if (u > r.max_abs_u_ff[i]) {
        r.max_abs_u_ff[i] = u;
        r.t_max_abs_u_ff[i] = t;
      }
      r.max_abs_deflection_deg[i] = std::max(r.max_abs_deflection_deg[i], d);
      if (t >= window_start) {
        r.max_abs_u_ff_ss[i] = std::max(r.max_abs_u_ff_ss[i], u);
        r.max_abs_deflection_ss_deg[i] = std::max(r.max_abs_deflection_ss_deg[i], d);
      }
    }
  }
  return r;
}

}  // namespace rlfj
