#include "verify/gain_tuning.h"

#include <algorithm>
#include <cmath>
#include <fmt/core.h>
#include <stdexcept>

#include "runtime/generated_controller.h"
#include "runtime/scenario.h"
#include "runtime/simulator.h"

namespace rlfj::verify {

namespace {

// Deterministic compass search on z = log(g / g0) over the positive entries of
// the chosen gain blocks (the method shared by TuneGains and TuneGainsAlong).
class CompassSearch {
 public:
  CompassSearch(const PsfbGainMap& start, const TuningOptions& o) : start_(start), o_(o) {
    for (const auto& b : o.blocks) {
      auto it = start.find(b);
      if (it == start.end()) throw std::invalid_argument("tuning: gain '" + b + "' is not in the starting set");
      for (size_t i = 0; i < it->second.size(); ++i)
        if (it->second[i] > 0) coords_.push_back({b, i, it->second[i]});
    }
  }

  PsfbGainMap Gains(const std::vector<double>& z) const {
    PsfbGainMap g = start_;
    for (size_t c = 0; c < coords_.size(); ++c) g[coords_[c].block][coords_[c].index] = coords_[c].g0 * std::exp(z[c]);
    return g;
  }

  // Minimises `objective(gains)`; `done(best)` may stop early. Coordinates in
  // a fixed order, both directions, the first improvement taken; steps of ×2
  // halved down to ×1.01 after a sweep without improvement.
  template <typename Objective, typename Done>
  std::vector<double> Run(Objective objective, Done done, int* evaluations, double* start_value) const {
    std::vector<double> z(coords_.size(), 0.0);
    auto eval = [&](const std::vector<double>& at) {
      ++*evaluations;
      return objective(Gains(at));
    };
    double best = eval(z);
    *start_value = best;
    const double bound = std::log(o_.max_factor);
    for (double step = std::log(2.0); step > std::log(1.01) && *evaluations < o_.max_evaluations;) {
      bool improved = false;
      for (size_t c = 0; c < coords_.size() && *evaluations < o_.max_evaluations; ++c)
        for (double dir : {-1.0, 1.0}) {
          std::vector<double> trial = z;
          trial[c] = std::clamp(trial[c] + dir * step, -bound, bound);
          if (trial[c] == z[c]) continue;
          const double v = eval(trial);
          if (v < best) {
            best = v;
            z = trial;
            improved = true;
            break;
          }
        }
      if (done(best)) break;
      if (!improved) step /= 2;
    }
    return z;
  }

  // The tuned blocks to six significant digits, as written to a scenario; the
  // search resolves ×1.01. The others keep their values: an initial estimate
  // `nominal` rounded would no longer be the truth, and under gravity with
  // Γ = 0 the rest point would then not be an equilibrium.
  PsfbGainMap Rounded(PsfbGainMap g) const {
    for (const std::string& b : o_.blocks)
      if (auto it = g.find(b); it != g.end())
        for (double& v : it->second) v = std::stod(fmt::format("{:.6g}", v));
    return g;
  }

  std::vector<std::string> Changes(const std::vector<double>& z, const PsfbGainMap& gains) const {
    std::vector<std::string> out;
    for (size_t c = 0; c < coords_.size(); ++c)
      if (z[c] != 0)
        out.push_back(fmt::format("{}[{}]: {:.6g} -> {:.6g} (x{:.4g})", coords_[c].block, coords_[c].index,
                                  coords_[c].g0, gains.at(coords_[c].block)[coords_[c].index], std::exp(z[c])));
    return out;
  }

 private:
  struct Coordinate {
    std::string block;
    size_t index;
    double g0;
  };
  PsfbGainMap start_;
  TuningOptions o_;
  std::vector<Coordinate> coords_;
};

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

// The objective of TuneGains at `rest` (gain_tuning.h), with the
// linearisations it was computed from (`continuous` only with continuous_too).
double RestObjective(const RobotModel& robot, const ClosedLoopPoint& rest, const TuningOptions& o,
                     SampledLinearisation* sampled, Linearisation* continuous) {
  *sampled = LineariseSampledData(robot, rest, o.sample_rate, o.scheme);
  if (!o.continuous_too) return sampled->spectral_radius;
  *continuous = LineariseClosedLoop(robot, rest);
  return std::max(sampled->spectral_radius, std::exp(continuous->rightmost.real() / o.sample_rate));
}

}  // namespace

TuningResult TuneGains(const RobotModel& robot, const PsfbGainMap& start, const std::vector<double>& q_d0,
                       const TuningOptions& o) {
  const CompassSearch search(start, o);
  TuningResult r;
  auto radius = [&](const PsfbGainMap& g) -> double {
    try {
      SampledLinearisation sampled;
      Linearisation continuous;
      return RestObjective(robot, RestPoint(robot, PackGains(robot, o.kind, g), q_d0, o.kind), o, &sampled,
                           &continuous);
    } catch (const std::runtime_error&) {
      return INFINITY;  // the filter left its domain: not a candidate
    }
  };
  const std::vector<double> z = search.Run(
      radius, [&](double best) { return o.target_radius > 0 && best < o.target_radius; }, &r.evaluations,
      &r.start_radius);
  r.gains = search.Rounded(search.Gains(z));
  const ClosedLoopPoint rest = RestPoint(robot, PackGains(robot, o.kind, r.gains), q_d0, o.kind);
  r.radius = RestObjective(robot, rest, o, &r.sampled, &r.continuous);
  if (!o.continuous_too) r.continuous = LineariseClosedLoop(robot, rest);  // reported either way
  r.changes = search.Changes(z, r.gains);
  return r;
}

AlongResult TuneGainsAlong(const std::string& path, const PsfbGainMap& start, double horizon,
                           const std::vector<double>& q_d0, const TuningOptions& o) {
  const Scenario s = LoadScenario(path);
  const RobotModel& robot = *s.robot;
  SimulationOptions sim = s.options;
  sim.t_final = sim.t0 + horizon;
  const double rate = sim.mode == SimulationMode::kSampledData ? sim.sample_rate : o.sample_rate;
  auto score = [&](const PsfbGainMap& g) -> double {
    const std::vector<double> packed = PackPsfbGains(robot, g);
    const ClosedLoopPoint rest = RestPoint(robot, packed, q_d0);
    if (!LineariseSampledData(robot, rest, rate, o.scheme).stable()) return INFINITY;
    const GeneratedController controller(robot, "psfb", s.controller_name == "emk" ? EmkGains(robot, packed) : packed,
                                         s.controller_name);
    ErrorObserver obs(robot.dof, sim.t0 + 0.75 * horizon);
    const SimulationResult res = Simulate(Plant(robot, s.plant), controller, *s.trajectory, s.initial, sim, &obs);
    return res.ok ? obs.max_e() : 1000 + (sim.t_final - res.t_reached);
  };
  const CompassSearch search(start, o);
  AlongResult r;
  const std::vector<double> z = search.Run(score, [](double) { return false; }, &r.evaluations, &r.start_score);
  r.gains = search.Rounded(search.Gains(z));
  r.score = score(r.gains);
  r.survived = r.score < 1000;
  r.changes = search.Changes(z, r.gains);
  return r;
}

}  // namespace rlfj::verify
