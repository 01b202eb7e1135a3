#include "verify/gain_tuning.h"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>
#include <stdexcept>

#include "runtime/psfb_controller.h"
#include "runtime/scenario.h"
#include "runtime/simulator.h"

namespace rlfj {

TuningResult TuneGains(const RobotModel& robot, const PsfbGainMap& start, const std::vector<double>& q_d0,
                       const TuningOptions& o) {
  struct Coordinate {
    std::string block;
    size_t index;
    double g0;
  };
  std::vector<Coordinate> coords;
  for (const auto& b : o.blocks) {
    auto it = start.find(b);
    if (it == start.end()) throw std::invalid_argument("tuning: gain '" + b + "' is not in the starting set");
    for (size_t i = 0; i < it->second.size(); ++i)
      if (it->second[i] > 0) coords.push_back({b, i, it->second[i]});
  }
  auto gains_at = [&](const std::vector<double>& z) {
    PsfbGainMap g = start;
    for (size_t c = 0; c < coords.size(); ++c) g[coords[c].block][coords[c].index] = coords[c].g0 * std::exp(z[c]);
    return g;
  };
  TuningResult r;
  auto radius = [&](const std::vector<double>& z) -> double {
    ++r.evaluations;
    const std::vector<double> packed = PackPsfbGains(robot, gains_at(z));
    try {
      return LineariseSampledData(robot, RestPoint(robot, packed, q_d0), o.sample_rate, o.scheme).spectral_radius;
    } catch (const std::runtime_error&) {
      return INFINITY;  // the filter left its domain: not a candidate
    }
  };
  std::vector<double> z(coords.size(), 0.0);
  double best = radius(z);
  r.start_radius = best;
  const double bound = std::log(o.max_factor);
  for (double step = std::log(2.0); step > std::log(1.01) && r.evaluations < o.max_evaluations;) {
    bool improved = false;
    for (size_t c = 0; c < coords.size() && r.evaluations < o.max_evaluations; ++c)
      for (double dir : {-1.0, 1.0}) {
        std::vector<double> trial = z;
        trial[c] = std::clamp(trial[c] + dir * step, -bound, bound);
        if (trial[c] == z[c]) continue;
        const double v = radius(trial);
        if (v < best) {
          best = v;
          z = trial;
          improved = true;
          break;
        }
      }
    if (o.target_radius > 0 && best < o.target_radius) break;
    if (!improved) step /= 2;
  }
  // Six significant digits, as written to a scenario; the search resolves ×1.01.
  r.gains = gains_at(z);
  for (auto& [name, values] : r.gains)
    for (double& v : values) v = std::stod(fmt::format("{:.6g}", v));
  const std::vector<double> packed = PackPsfbGains(robot, r.gains);
  const ClosedLoopPoint rest = RestPoint(robot, packed, q_d0);
  r.continuous = LineariseClosedLoop(robot, rest);
  r.sampled = LineariseSampledData(robot, rest, o.sample_rate, o.scheme);
  r.radius = r.sampled.spectral_radius;
  for (size_t c = 0; c < coords.size(); ++c)
    if (z[c] != 0)
      r.changes.push_back(fmt::format("{}[{}]: {:.6g} -> {:.6g} (x{:.4g})", coords[c].block, coords[c].index,
                                      coords[c].g0, r.gains[coords[c].block][coords[c].index], std::exp(z[c])));
  return r;
}

namespace {

// Tracks max |e_i| over rows with t >= from.
class ErrorObserver : public SimulationObserver {
 public:
  ErrorObserver(int n, double from) : n_(n), from_(from) {}
  void Begin(const std::vector<std::string>& columns) override {
    for (size_t c = 0; c < columns.size(); ++c)
      if (columns[c] == "e1") e_ = static_cast<int>(c);
  }
  void Row(const std::vector<double>& v) override {
    if (v[0] < from_) return;
    for (int i = 0; i < n_; ++i) max_e_ = std::max(max_e_, std::abs(v[e_ + i]));
  }
  double max_e() const { return max_e_; }

 private:
  int n_, e_ = 0;
  double from_, max_e_ = 0;
};

}  // namespace

AlongResult TuneGainsAlong(const std::string& path, const PsfbGainMap& start, double horizon,
                           const TuningOptions& o) {
  const Scenario s = LoadScenario(path);
  const RobotModel& robot = *s.robot;
  SimulationOptions sim = s.options;
  sim.t_final = sim.t0 + horizon;
  const double rate = sim.mode == SimulationMode::kSampledData ? sim.sample_rate : o.sample_rate;
  struct Coordinate {
    std::string block;
    size_t index;
    double g0;
  };
  std::vector<Coordinate> coords;
  for (const auto& b : o.blocks)
    for (size_t i = 0; i < start.at(b).size(); ++i)
      if (start.at(b)[i] > 0) coords.push_back({b, i, start.at(b)[i]});
  auto gains_at = [&](const std::vector<double>& z) {
    PsfbGainMap g = start;
    for (size_t c = 0; c < coords.size(); ++c)
      g[coords[c].block][coords[c].index] = std::stod(fmt::format("{:.6g}", coords[c].g0 * std::exp(z[c])));
    return g;
  };
  AlongResult r;
  auto score = [&](const std::vector<double>& z) -> double {
    ++r.evaluations;
    const std::vector<double> packed = PackPsfbGains(robot, gains_at(z));
    const ClosedLoopPoint rest = RestPoint(robot, packed, std::vector<double>(robot.dof, 0.0));
    if (!LineariseSampledData(robot, rest, rate, o.scheme).stable()) return INFINITY;
    const PsfbController controller(robot, s.controller_name == "emk" ? EmkGains(robot, packed) : packed);
    ErrorObserver obs(robot.dof, sim.t0 + 0.75 * horizon);
    const SimulationResult res = Simulate(Plant(robot, s.plant), controller, *s.trajectory, s.initial, sim, &obs);
    return res.ok ? obs.max_e() : 1000 + (sim.t_final - res.t_reached);
  };
  std::vector<double> z(coords.size(), 0.0);
  double best = score(z);
  r.start_score = best;
  const double bound = std::log(o.max_factor);
  for (double step = std::log(2.0); step > std::log(1.01) && r.evaluations < o.max_evaluations;) {
    bool improved = false;
    for (size_t c = 0; c < coords.size() && r.evaluations < o.max_evaluations && !improved; ++c)
      for (double dir : {-1.0, 1.0}) {
        std::vector<double> trial = z;
        trial[c] = std::clamp(trial[c] + dir * step, -bound, bound);
        if (trial[c] == z[c]) continue;
        const double v = score(trial);
        if (v < best) {
          best = v;
          z = trial;
          improved = true;
          break;
        }
      }
    if (!improved) step /= 2;
  }
  r.gains = gains_at(z);
  r.score = best;
  r.survived = best < 1000;
  for (size_t c = 0; c < coords.size(); ++c)
    if (z[c] != 0)
      r.changes.push_back(fmt::format("{}[{}]: {:.6g} -> {:.6g} (x{:.4g})", coords[c].block, coords[c].index,
                                      coords[c].g0, r.gains[coords[c].block][coords[c].index], std::exp(z[c])));
  return r;
}

}  // namespace rlfj
