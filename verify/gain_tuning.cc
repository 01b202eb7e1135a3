#include "verify/gain_tuning.h"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>
#include <stdexcept>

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

}  // namespace rlfj
