#ifndef RLFJ_SWEEP_SWEEP_SPEC_H_
#define RLFJ_SWEEP_SWEEP_SPEC_H_

#include <yaml-cpp/yaml.h>

#include "core/yaml_field.h"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace rlfj {

// A study over one base scenario (docs/sweep.md), read from SPEC.yaml:
//
//   name: ofb_mismatch              # optional label (default: the file's stem)
//   base: ../scenarios/ofb_imi2.yaml   # relative to the spec's folder
//   set: {duration: 1, outputs.steady_state_window: 0.5}  # every task
//   grid:                           # cartesian product, first axis slowest
//     - {key: controller.gains.k_s, values: [20, 32.5605]}
//   random:                         # drawn per task from its seed
//     - {key: plant.J, distribution: uniform, low: 0.8, high: 1.2, relative: true}
//     - {key: measurement.link_noise_std, distribution: log_uniform, low: 1e-6, high: 1e-4}
//     - {key: sample_rate, distribution: normal, mean: 2500, std: 200, low: 1000, high: 4000}
//   points:                         # listed points (a gain search's candidates), slowest of all
//     keys: [controller.gains.k[0], controller.gains.k_n2]
//     scale: [log, log]             # optional: how the summary bins each key (default linear)
//     values: [[3.05, 0.0015], [2.1, 0.004]]
//   samples: 6                      # tasks per grid point (default 1)
//   seed: 1                         # master seed (default 1)
//   metrics: [max_ss_error_deg, max_abs_u]   # optional subset of SweepMetricNames()
//
// A key is a path into the scenario ("controller.gains.K_p[1]", "plant.theta.t4");
// every value, and every random axis at both ends of its range, is checked
// at load by the scenario parser itself, so a path the scenario schema does
// not have or a value outside ScenarioLimits is an error at the axis's line.

enum class Distribution { kUniform, kNormal, kLogUniform };

struct GridAxis {
  std::string key;
  int line = 0;
  std::vector<std::string> values;  // scalars as written (numbers in shortest round-trip form)
};

struct RandomAxis {
  std::string key;
  int line = 0;
  Distribution distribution = Distribution::kUniform;
  double low = 0, high = 0;  // bounds of the draw (a truncated normal for kNormal)
  double mean = 0, std = 0;  // kNormal only
  bool relative = false;     // the value is base value x draw, per entry of a list or map
  bool integer = false;      // the draw is rounded to the nearest integer (encoder counts)
  // What one task draws for this axis: one entry for a scalar, else one per
  // entry of the base value, named like "plant.J[0]" or "plant.theta.t4".
  std::vector<std::string> entry_keys;
  std::vector<double> base_values;  // relative axes: the base scenario's values, per entry
  // How the draws go into the scenario at `key`: one number, a list (one
  // per entry), a mapping (one per entry), or (plant.J[i]) the whole list
  // base_values with only entry `only_entry` multiplied.
  enum class Shape { kScalar, kList, kMap, kOneOfList } shape = Shape::kScalar;
  std::size_t only_entry = 0;
  std::string target_key;  // where the override is written (key, or plant.J for plant.J[i])
};

// Listed points: task i takes row i / (grid points x samples) of `values`.
struct PointAxes {
  std::vector<std::string> keys;
  std::vector<bool> log_scale;  // per key: the summary bins it on a log scale
  std::vector<std::vector<double>> values;
  int line = 0;
  bool empty() const { return keys.empty(); }
};

struct SweepSpec {
  std::string file;  // as given, for messages
  std::string text;  // the spec's YAML
  std::string name;
  std::string base_file;  // resolved path of the base scenario
  std::string base_text;  // its YAML
  // Fixed overrides (key path, value as YAML text). Kept as text so that no
  // yaml-cpp node is shared between the threads that build tasks.
  std::vector<std::pair<std::string, std::string>> set;
  PointAxes points;
  std::vector<GridAxis> grid;
  std::vector<RandomAxis> random;
  long samples = 1;
  std::uint64_t seed = 1;
  std::vector<std::string> metrics;   // metric families written (SweepMetricNames order)
  int dof = 0;                        // the base robot's joints
  bool sampled = false;               // the base scenario is in sampled mode (noise seed per task)
  bool grid_sets_noise_seed = false;  // an axis names measurement.seed: the sweep leaves it alone

  long num_tasks() const;
  // Applies `set` to a scenario tree.
  void ApplySet(YAML::Node tree) const;
  // The digest of the spec and base texts: a results folder belongs to one.
  std::string Digest() const;
};

// The metric families a task reports (per link where it says so):
//   max_ss_error_deg_<i>, rms_ss_error_deg_<i>, max_abs_u_<i>, max_abs_u_ss_<i>,
//   max_abs_deflection_deg_<i>, divergence_time, t_reached, steps, rhs_evals,
//   err_test_fails, nonlin_conv_fails.
const std::vector<std::string>& SweepMetricNames();

// Reads and checks a sweep spec. Throws InputError naming the file, line and
// key: malformed YAML, unknown or missing keys, bad values, a base scenario
// that does not load (its own error), and an override that the scenario
// parser refuses (the axis's line, the parser's message).
SweepSpec LoadSweepSpec(const std::string& path);
SweepSpec ParseSweepSpec(const std::string& text, const std::string& file);
// The same from a loaded root; with `allow_search`, a top-level search: block
// is left to the caller (sweep/gain_search_spec.h).
SweepSpec ParseSweepSpecRoot(const YamlField& root, const std::string& text, bool allow_search);

// Parses the base scenario with spec.set and `overrides` applied (key path,
// value). Throws InputError at `where` ("WHAT is refused by the scenario: ...").
void CheckScenarioOverrides(const SweepSpec& spec, const std::vector<std::pair<std::string, YAML::Node>>& overrides,
                            const YamlField& where, const std::string& what);

}  // namespace rlfj

#endif  // RLFJ_SWEEP_SWEEP_SPEC_H_
