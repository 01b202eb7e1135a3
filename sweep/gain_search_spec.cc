#include "sweep/gain_search_spec.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <exception>

#include "core/yaml_field.h"
#include "core/yaml_load.h"
#include "sweep/key_path.h"

namespace rlfj {
namespace {

constexpr long kMaxCandidates = 10000000;

void CheckPath(const YamlField& f, const std::string& path) {
  try {
    ParseKeyPath(path);
  } catch (const std::invalid_argument& e) {
    f.Fail(e.what());
  }
}

GainSearchSpec Parse(const YamlField& root, const std::string& text) {
  GainSearchSpec s;
  s.base = ParseSweepSpecRoot(root, text, /*allow_search=*/true);
  for (const char* axis : {"points", "grid", "random", "samples"})
    if (root[axis].present()) root[axis].Fail("a gain search has no axes of its own (the candidates are its tasks)");
  const YamlField f = root.Require("search");
  f.CheckKeys({"gains", "candidates", "refine", "objective", "limits", "confirm"});
  if (!f.node().IsMap()) f.Fail("expected a mapping");

  const YamlField gains = f.Require("gains");
  if (!gains.node().IsSequence() || gains.node().size() == 0) gains.Fail("expected a non-empty list of {key, low, high}");
  for (size_t i = 0; i < gains.node().size(); ++i) {
    const YamlField g = gains[i];
    g.CheckKeys({"key", "low", "high", "scale"});
    SearchGain sg;
    sg.key = g.Require("key").AsString();
    CheckPath(g["key"], sg.key);
    sg.line = g.line();
    for (const auto& [k, v] : s.base.set)
      if (k == sg.key) g["key"].Fail("'" + sg.key + "' is also in set:");
    for (const SearchGain& other : s.gains)
      if (other.key == sg.key) g["key"].Fail("'" + sg.key + "' is searched twice");
    sg.low = g.Require("low").AsDouble();
    sg.high = g.Require("high").AsDouble();
    if (!(sg.low < sg.high)) g["high"].Fail(fmt::format("must be above low = {}", sg.low));
    sg.log_scale = !g["scale"].present() || g["scale"].AsChoice({"log", "linear"}) == "log";
    if (sg.log_scale && !(sg.low > 0)) g["low"].Fail("scale log needs low > 0");
    s.gains.push_back(sg);
  }
  // The box's two corners must be scenarios the parser accepts.
  for (const bool high : {false, true}) {
    std::vector<std::pair<std::string, YAML::Node>> o;
    for (const SearchGain& g : s.gains)
      o.emplace_back(g.key, YAML::Node(fmt::format("{}", high ? g.high : g.low)));
    CheckScenarioOverrides(s.base, o, gains, high ? "every gain at its high" : "every gain at its low");
  }

  const YamlField c = f.Require("candidates");
  s.candidates = c.AsInteger();
  if (s.candidates < 1 || s.candidates > kMaxCandidates) c.Fail("must be in [1, 1e7]");

  if (const YamlField r = f["refine"]; r.present()) {
    r.CheckKeys({"rounds", "parents", "children", "step", "shrink"});
    const long rounds = r.Require("rounds").AsInteger();
    if (rounds < 0 || rounds > 100) r["rounds"].Fail("must be in [0, 100]");
    s.refine_rounds = static_cast<int>(rounds);
    s.parents = r.Require("parents").AsInteger();
    if (s.parents < 1 || s.parents > kMaxCandidates) r["parents"].Fail("must be in [1, 1e7]");
    s.children = r.Require("children").AsInteger();
    if (s.children < 1 || s.children > kMaxCandidates / s.parents) r["children"].Fail("parents x children must be in [1, 1e7]");
    if (r["step"].present()) s.step = r["step"].AsDoubleIn(1e-6, 1);
    if (r["shrink"].present()) s.shrink = r["shrink"].AsDoubleIn(1e-3, 1);
  }
  if (f["objective"].present()) s.objective = f["objective"].AsChoice({"max_ss_error_deg", "rms_ss_error_deg"});
  if (const YamlField l = f["limits"]; l.present()) {
    l.CheckKeys({"max_abs_u", "max_abs_u_ss", "max_abs_deflection_deg"});
    if (l["max_abs_u"].present()) s.limit_u = l["max_abs_u"].AsPositive();
    if (l["max_abs_u_ss"].present()) s.limit_u_ss = l["max_abs_u_ss"].AsPositive();
    if (l["max_abs_deflection_deg"].present()) s.limit_deflection_deg = l["max_abs_deflection_deg"].AsPositive();
  }
  if (const YamlField cf = f["confirm"]; cf.present()) {
    cf.CheckKeys({"best", "set"});
    s.confirm_best = cf.Require("best").AsInteger();
    if (s.confirm_best < 1 || s.confirm_best > kMaxCandidates) cf["best"].Fail("must be in [1, 1e7]");
    if (const YamlField set = cf["set"]; set.present()) {
      if (!set.node().IsMap()) set.Fail("expected a mapping of key path: value");
      std::vector<std::pair<std::string, YAML::Node>> o;
      for (const std::string& k : set.Keys()) {
        CheckPath(set[k], k);
        for (const SearchGain& g : s.gains)
          if (g.key == k) set[k].Fail("'" + k + "' is a searched gain");
        YAML::Emitter out;
        out << YAML::Flow << set[k].node();
        s.confirm_set.emplace_back(k, out.c_str());
        o.emplace_back(k, YAML::Load(out.c_str()));
      }
      CheckScenarioOverrides(s.base, o, set, "the base scenario with the confirm settings");
    }
  }
  return s;
}

}  // namespace

double SearchGain::At(double u) const {
  const double x = log_scale ? low * std::exp(u * std::log(high / low)) : low + u * (high - low);
  return std::clamp(x, low, high);  // exp(log) may round outside by an ulp
}

bool IsGainSearchSpec(const std::string& path) {
  try {
    const YAML::Node root = LoadYamlFileStrict(path);
    return root.IsMap() && root["search"].IsDefined();
  } catch (const std::exception&) {
    return false;
  }
}

GainSearchSpec ParseGainSearchSpec(const std::string& text, const std::string& file) {
  return Parse(YamlField::Root(LoadYamlStrict(text, file), file), text);
}

GainSearchSpec LoadGainSearchSpec(const std::string& path) {
  std::string text;
  const YAML::Node root = LoadYamlFileStrict(path, &text);
  return Parse(YamlField::Root(root, path), text);
}

}  // namespace rlfj
