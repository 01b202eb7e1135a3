#include "sweep/sweep_spec.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>
#include <stdexcept>

#include "core/fnv1a.h"
#include "core/input_error.h"
#include "core/number.h"
#include "core/yaml_field.h"
#include "core/yaml_load.h"
#include "runtime/scenario.h"
#include "sweep/key_path.h"
#include "sweep/sweep_task.h"

namespace rlfj {
namespace {

namespace fs = std::filesystem;

constexpr double kMaxTasks = 1e9;
constexpr std::size_t kMaxGridValues = 1000000;

// A grid value as it goes into the scenario and the CSV: a number in its
// shortest round-trip form, or a plain word (inter_sample_method: bdf).
std::string GridValue(const YamlField& f) {
  if (!f.node().IsScalar()) f.Fail("a grid value must be a single value (use key[i] for one entry of a list)");
  const std::string s = f.node().Scalar();
  if (const ParsedNumber p = ParseFiniteNumber(s); p.ok) return fmt::format("{}", p.value);
  if (s.empty() || s.size() > 64 || !std::all_of(s.begin(), s.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '+' || c == '.';
      }))
    f.Fail("a grid value must be a finite number or a plain word (letters, digits, _ . + -), got '" + s + "'");
  return s;
}

std::string CheckedPath(const YamlField& f) {
  const std::string path = f.AsString();
  try {
    ParseKeyPath(path);
  } catch (const std::invalid_argument& e) {
    f.Fail(e.what());
  }
  return path;
}

}  // namespace

// Parses the base scenario with `overrides` applied; an error becomes one at `where`.
void CheckScenarioOverrides(const SweepSpec& spec, const std::vector<std::pair<std::string, YAML::Node>>& overrides,
                   const YamlField& where, const std::string& what) {
  YAML::Node tree = LoadYamlStrict(spec.base_text, spec.base_file);
  try {
    spec.ApplySet(tree);
    for (const auto& [key, value] : overrides) SetAtKeyPath(tree, key, value);
  } catch (const std::invalid_argument& e) {
    where.Fail(what + ": " + e.what());
  }
  try {
    ParseScenarioNode(tree, spec.base_file, spec.base_text);
  } catch (const InputError& e) {
    where.Fail(what + " is refused by the scenario: " + e.what());
  }
}

namespace {

void CheckOverride(const SweepSpec& spec, const std::vector<std::pair<std::string, YAML::Node>>& overrides,
                   const YamlField& where, const std::string& what) {
  CheckScenarioOverrides(spec, overrides, where, what);
}

// Relative axes multiply the base scenario's value: the plant's J, B, K_m and
// theta come from the parsed base (the robot's truth with the base's
// overrides), anything else from the base YAML with `set` applied.
void ResolveRelativeBase(const YamlField& f, const SweepSpec& spec, const Scenario& base, RandomAxis* a) {
  const std::string& k = a->key;
  const std::vector<KeyPathStep> steps = ParseKeyPath(k);
  auto plant_block = [&](const std::string& name) -> const std::vector<double>* {
    if (name == "J") return &base.plant.J;
    if (name == "B") return &base.plant.B;
    if (name == "K_m") return &base.plant.K_m;
    return nullptr;
  };
  auto name_at = [&](size_t i) -> const std::string* {
    return i < steps.size() ? std::get_if<std::string>(&steps[i]) : nullptr;
  };
  if (name_at(0) && *name_at(0) == "plant" && steps.size() >= 2) {
    const std::string* block = name_at(1);
    if (block && plant_block(*block)) {
      const std::vector<double>& v = *plant_block(*block);
      if (steps.size() == 2) {
        for (size_t i = 0; i < v.size(); ++i) a->entry_keys.push_back(k + "[" + std::to_string(i) + "]");
        a->base_values = v;
        a->shape = RandomAxis::Shape::kList;
        return;
      }
      if (steps.size() == 3 && std::holds_alternative<std::size_t>(steps[2]) &&
          std::get<std::size_t>(steps[2]) < v.size()) {
        // plant.J[i]: the scenario reads J as a whole list, so the task writes all of it.
        a->entry_keys = {k};
        a->base_values = v;
        a->shape = RandomAxis::Shape::kOneOfList;
        a->only_entry = std::get<std::size_t>(steps[2]);
        a->target_key = "plant." + *block;
        return;
      }
      f["key"].Fail("'" + k + "': expected plant." + *block + " or plant." + *block + "[i] with i < " +
                    std::to_string(v.size()));
    }
    if (block && *block == "theta") {
      const std::vector<std::string>& names = base.robot->param_names;
      if (steps.size() == 2) {
        for (size_t i = 0; i < names.size(); ++i) a->entry_keys.push_back(k + "." + names[i]);
        a->base_values = base.plant.theta;
        a->shape = RandomAxis::Shape::kMap;
        return;
      }
      const std::string* p = name_at(2);
      const auto it = p ? std::find(names.begin(), names.end(), *p) : names.end();
      if (steps.size() != 3 || it == names.end())
        f["key"].Fail("'" + k + "': expected plant.theta or plant.theta.NAME with NAME a parameter of robot " +
                      base.robot->name);
      a->entry_keys = {k};
      a->base_values = {base.plant.theta[static_cast<size_t>(it - names.begin())]};
      return;
    }
  }
  YAML::Node tree = LoadYamlStrict(spec.base_text, spec.base_file);
  spec.ApplySet(tree);
  const YAML::Node v = FindAtKeyPath(tree, k);
  auto number = [&](const YAML::Node& n) {
    const ParsedNumber p = n.IsScalar() ? ParseFiniteNumber(n.Scalar()) : ParsedNumber{};
    if (!p.ok) f["key"].Fail("'" + k + "': relative: true needs numbers in the base scenario here");
    return p.value;
  };
  if (!v.IsDefined() || v.IsNull())
    f["key"].Fail("'" + k + "': relative: true needs a value in the base scenario (" + spec.base_file +
                  ") to multiply; give one there or in set:, or draw absolute values");
  if (v.IsScalar()) {
    a->entry_keys = {k};
    a->base_values = {number(v)};
  } else if (v.IsSequence()) {
    a->shape = RandomAxis::Shape::kList;
    for (size_t i = 0; i < v.size(); ++i) {
      a->entry_keys.push_back(k + "[" + std::to_string(i) + "]");
      a->base_values.push_back(number(v[i]));
    }
  } else {
    a->shape = RandomAxis::Shape::kMap;
    for (const auto& kv : v) {
      const std::string name = kv.first.Scalar();
      try {
        ParseKeyPath(name);
      } catch (const std::invalid_argument&) {
        f["key"].Fail("'" + k + "': entry '" + name + "' is not a plain name");
      }
      a->entry_keys.push_back(k + "." + name);
      a->base_values.push_back(number(kv.second));
    }
  }
  if (a->entry_keys.empty()) f["key"].Fail("'" + k + "': nothing to multiply in the base scenario");
}

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

RandomAxis ReadRandomAxis(const YamlField& f, const SweepSpec& spec, const Scenario& base) {
  f.CheckKeys({"key", "distribution", "low", "high", "mean", "std", "relative", "integer"});
  RandomAxis a;
  a.key = CheckedPath(f.Require("key"));
  a.target_key = a.key;
  a.line = f.line();
  const std::string d = f.Require("distribution").AsChoice({"uniform", "normal", "log_uniform"});
  a.distribution = d == "uniform"  ? Distribution::kUniform
                   : d == "normal" ? Distribution::kNormal
                                   : Distribution::kLogUniform;
  a.low = f.Require("low").AsDouble();
  a.high = f.Require("high").AsDouble();
  if (!(a.low < a.high)) f["high"].Fail(fmt::format("must be above low = {}", a.low));
  if (a.distribution == Distribution::kLogUniform && !(a.low > 0)) f["low"].Fail("log_uniform needs low > 0");
  if (a.distribution == Distribution::kNormal) {
    a.mean = f.Require("mean").AsDouble();
    a.std = f.Require("std").AsPositive();
    // Draws outside [low, high] are redrawn; refuse bounds that almost never hold a draw.
    const double mass = NormalCdf((a.high - a.mean) / a.std) - NormalCdf((a.low - a.mean) / a.std);
    if (!(mass >= 1e-3))
      f["low"].Fail(fmt::format("[low, high] holds only {:.2g} of the normal's mass (at least 1e-3 needed)", mass));
  } else {
    for (const char* k : {"mean", "std"})
      if (f[k].present()) f[k].Fail("only for distribution: normal");
  }
  a.relative = f["relative"].present() && f["relative"].AsBool();
  a.integer = f["integer"].present() && f["integer"].AsBool();
  if (a.integer && a.relative) f["integer"].Fail("integer draws are absolute values (not with relative: true)");
  if (a.integer && !(std::ceil(a.low) <= std::floor(a.high))) f["integer"].Fail("no integer in [low, high]");
  if (a.relative) {
    ResolveRelativeBase(f, spec, base, &a);
  } else {
    a.entry_keys = {a.key};
  }
  // Both ends of the range must be values the scenario accepts.
  for (const double end : {a.integer ? std::ceil(a.low) : a.low, a.integer ? std::floor(a.high) : a.high})
    CheckOverride(spec, {RandomAxisOverride(a, std::vector<double>(a.entry_keys.size(), end))}, f,
                  fmt::format("{} = {}{}", a.key, a.relative ? "base x " : "", end));
  return a;
}

// points: {keys, scale, values}. Every row must have one finite number per
// key; the scenario parser checks the corner of the smallest and the corner
// of the largest values (a box holding every row), like a random axis's ends.
template <typename Claim>
void ReadPoints(const YamlField& f, SweepSpec& spec, Claim claim) {
  f.CheckKeys({"keys", "scale", "values"});
  PointAxes& p = spec.points;
  p.line = f.line();
  const YamlField keys = f.Require("keys");
  if (!keys.node().IsSequence() || keys.node().size() == 0) keys.Fail("expected a non-empty list of key paths");
  for (size_t k = 0; k < keys.node().size(); ++k) {
    p.keys.push_back(CheckedPath(keys[k]));
    claim(keys[k], p.keys.back());
  }
  p.log_scale.assign(p.keys.size(), false);
  if (const YamlField scale = f["scale"]; scale.present()) {
    if (!scale.node().IsSequence() || scale.node().size() != p.keys.size())
      scale.Fail(fmt::format("expected a list of {} entries (log or linear), one per key", p.keys.size()));
    for (size_t k = 0; k < p.keys.size(); ++k) p.log_scale[k] = scale[k].AsChoice({"log", "linear"}) == "log";
  }
  const YamlField values = f.Require("values");
  if (!values.node().IsSequence() || values.node().size() == 0) values.Fail("expected a non-empty list of rows");
  if (values.node().size() > kMaxGridValues * 10) values.Fail("too many rows");
  std::vector<double> lo(p.keys.size(), 0), hi(p.keys.size(), 0);
  for (size_t r = 0; r < values.node().size(); ++r) {
    const YamlField row = values[r];
    if (!row.node().IsSequence() || row.node().size() != p.keys.size())
      row.Fail(fmt::format("expected a list of {} numbers, one per key", p.keys.size()));
    std::vector<double> v = row.AsVector(p.keys.size());
    for (size_t k = 0; k < v.size(); ++k) {
      if (p.log_scale[k] && !(v[k] > 0)) row[k].Fail("scale log needs values > 0");
      lo[k] = r == 0 ? v[k] : std::min(lo[k], v[k]);
      hi[k] = r == 0 ? v[k] : std::max(hi[k], v[k]);
    }
    p.values.push_back(std::move(v));
  }
  for (const auto* corner : {&lo, &hi}) {
    std::vector<std::pair<std::string, YAML::Node>> o;
    std::string what;
    for (size_t k = 0; k < p.keys.size(); ++k) {
      o.emplace_back(p.keys[k], YAML::Node(fmt::format("{}", (*corner)[k])));
      what += fmt::format("{}{} = {}", k ? ", " : "", p.keys[k], (*corner)[k]);
    }
    CheckOverride(spec, o, values, what);
  }
}

SweepSpec Parse(const YamlField& root, const std::string& text, bool allow_search) {
  std::set<std::string> allowed = {"name", "base", "set", "points", "grid", "random", "samples", "seed", "metrics"};
  if (allow_search) allowed.insert("search");
  root.CheckKeys(allowed);
  SweepSpec spec;
  spec.file = root.file();
  spec.text = text;
  spec.name = root["name"].present() ? root["name"].AsLabel() : fs::path(spec.file).stem().string();

  const YamlField base = root.Require("base");
  fs::path base_path = base.AsString();
  if (base_path.is_relative()) base_path = fs::path(spec.file).parent_path() / base_path;
  spec.base_file = base_path.lexically_normal().string();
  std::error_code ec;
  if (!fs::is_regular_file(spec.base_file, ec)) base.Fail("cannot open the base scenario " + spec.base_file);
  const YAML::Node base_tree = LoadYamlFileStrict(spec.base_file, &spec.base_text);
  (void)base_tree;
  const Scenario base_scenario = LoadScenario(spec.base_file);  // its own errors name its own file
  spec.dof = base_scenario.robot->dof;
  spec.sampled = base_scenario.options.mode == SimulationMode::kSampledData;

  std::set<std::string> keys;
  auto claim = [&](const YamlField& f, const std::string& key) {
    if (!keys.insert(key).second) f.Fail("'" + key + "' is set or swept twice");
    if (key == "measurement.seed") spec.grid_sets_noise_seed = true;
  };
  if (const YamlField set = root["set"]; set.present()) {
    if (!set.node().IsMap()) set.Fail("expected a mapping of key path: value");
    for (const std::string& k : set.Keys()) {
      YAML::Emitter out;
      out << YAML::Flow << set[k].node();
      spec.set.emplace_back(k, out.c_str());
      try {
        ParseKeyPath(k);
      } catch (const std::invalid_argument& e) {
        set[k].Fail(e.what());
      }
      claim(set[k], k);
    }
    CheckOverride(spec, {}, set, "the base scenario with these settings");
  }

  double tasks = 1;
  if (const YamlField points = root["points"]; points.present()) {
    ReadPoints(points, spec, claim);
    tasks *= static_cast<double>(spec.points.values.size());
  }
  if (const YamlField grid = root["grid"]; grid.present()) {
    if (!grid.node().IsSequence()) grid.Fail("expected a list of {key, values}");
    for (size_t g = 0; g < grid.node().size(); ++g) {
      const YamlField f = grid[g];
      f.CheckKeys({"key", "values"});
      GridAxis a;
      a.key = CheckedPath(f.Require("key"));
      a.line = f.line();
      claim(f["key"], a.key);
      const YamlField values = f.Require("values");
      if (!values.node().IsSequence() || values.node().size() == 0) values.Fail("expected a non-empty list");
      if (values.node().size() > kMaxGridValues) values.Fail("too many values");
      for (size_t j = 0; j < values.node().size(); ++j) {
        a.values.push_back(GridValue(values[j]));
        CheckOverride(spec, {{a.key, YAML::Node(a.values.back())}}, values[j], a.key + " = " + a.values.back());
      }
      tasks *= static_cast<double>(a.values.size());
      spec.grid.push_back(a);
    }
  }
  if (const YamlField random = root["random"]; random.present()) {
    if (!random.node().IsSequence()) random.Fail("expected a list of {key, distribution, low, high, ...}");
    for (size_t r = 0; r < random.node().size(); ++r) {
      claim(random[r]["key"], random[r].Require("key").AsString());
      spec.random.push_back(ReadRandomAxis(random[r], spec, base_scenario));
    }
  }
  if (root["samples"].present()) {
    spec.samples = root["samples"].AsInteger();
    if (spec.samples < 1 || spec.samples > static_cast<long>(kMaxTasks)) root["samples"].Fail("must be in [1, 1e9]");
  }
  tasks *= static_cast<double>(spec.samples);
  if (tasks > kMaxTasks)
    (root["samples"].present() ? root["samples"] : root["grid"])
        .Fail(fmt::format("{:.3g} tasks, more than 1e9", tasks));
  if (root["seed"].present()) {
    const long seed = root["seed"].AsInteger();
    if (seed < 0) root["seed"].Fail("must be non-negative");
    spec.seed = static_cast<std::uint64_t>(seed);
  }
  if (const YamlField m = root["metrics"]; m.present()) {
    if (!m.node().IsSequence() || m.node().size() == 0) m.Fail("expected a non-empty list of metric names");
    std::set<std::string> chosen;
    for (size_t i = 0; i < m.node().size(); ++i) {
      const std::set<std::string> names(SweepMetricNames().begin(), SweepMetricNames().end());
      chosen.insert(m[i].AsChoice(names));
    }
    for (const std::string& n : SweepMetricNames())
      if (chosen.count(n)) spec.metrics.push_back(n);
  } else {
    spec.metrics = SweepMetricNames();
  }
  return spec;
}

}  // namespace

void SweepSpec::ApplySet(YAML::Node tree) const {
  for (const auto& [key, value] : set) SetAtKeyPath(tree, key, YAML::Load(value));
}

long SweepSpec::num_tasks() const {
  long n = samples * (points.empty() ? 1 : static_cast<long>(points.values.size()));
  for (const GridAxis& g : grid) n *= static_cast<long>(g.values.size());
  return n;
}

std::string SweepSpec::Digest() const { return Fnv1a64Hex(text + '\0' + base_text); }

const std::vector<std::string>& SweepMetricNames() {
  static const std::vector<std::string> names = {
      "max_ss_error_deg", "rms_ss_error_deg", "max_abs_u", "max_abs_u_ss", "max_abs_deflection_deg",
      "divergence_time",  "t_reached",        "steps",     "rhs_evals",    "err_test_fails",
      "nonlin_conv_fails"};
  return names;
}

SweepSpec ParseSweepSpec(const std::string& text, const std::string& file) {
  return Parse(YamlField::Root(LoadYamlStrict(text, file), file), text, false);
}

SweepSpec LoadSweepSpec(const std::string& path) {
  std::string text;
  const YAML::Node root = LoadYamlFileStrict(path, &text);
  return Parse(YamlField::Root(root, path), text, false);
}

SweepSpec ParseSweepSpecRoot(const YamlField& root, const std::string& text, bool allow_search) {
  return Parse(root, text, allow_search);
}

}  // namespace rlfj
