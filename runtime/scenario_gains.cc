#include "runtime/scenario_gains.h"

#include <fmt/core.h>
#include <yaml-cpp/yaml.h>

#include "core/yaml_field.h"
#include "core/yaml_load.h"
#include "runtime/controller_registry.h"
#include "runtime/scenario.h"

namespace rlfj {

ScenarioGains ReadScenarioGains(const std::string& path) {
  // The same strict reading as a scenario's (duplicate keys, UTF-8, bounds),
  // though only three keys are used here.
  const YamlField root = YamlField::Root(LoadYamlFileStrict(path), path);
  ScenarioGains sg;
  sg.robot = &ReadScenarioRobot(root);
  const YamlField c = root.Require("controller");
  const YamlField g = c.Require("gains");
  sg.controller = c["name"].present() ? c["name"].AsString() : "psfb";
  if (sg.controller != "psfb" && sg.controller != "emk" && sg.controller != "ofb")
    c["name"].Fail("gains can be analysed for psfb, emk and ofb, not '" + sg.controller + "'");
  sg.kind = sg.controller == "ofb" ? "ofb" : "psfb";
  if (!g.node().IsMap()) g.Fail("expected a mapping of gain blocks");
  const std::vector<double> packed = PackedGains(*sg.robot, sg.kind.c_str(), g, &sg.gains);
  sg.packed = sg.controller == "emk" ? EmkGains(*sg.robot, packed) : packed;
  return sg;
}

std::string TunedScenarioYaml(const std::string& path, const PsfbGainMap& gains, double rate) {
  YAML::Node root = YAML::LoadFile(path);
  YAML::Node block = root["controller"]["gains"];
  for (const auto& [name, values] : gains) {
    if (block[name] && block[name].IsScalar() && block[name].Scalar() == "nominal") continue;  // kept as written
    const auto text = [](double v) { return fmt::format("{:.6g}", v); };
    if (values.size() == 1) {
      block[name] = text(values[0]);
    } else {
      YAML::Node seq(YAML::NodeType::Sequence);
      for (double v : values) seq.push_back(text(v));
      seq.SetStyle(YAML::EmitterStyle::Flow);
      block[name] = seq;
    }
  }
  if (root["name"]) root["name"] = root["name"].as<std::string>() + "_tuned";
  root["description"] = fmt::format("{} - gains tuned by rlfj tune for {} Hz (see header)",
                                    root["description"] ? root["description"].as<std::string>() : "", rate);
  YAML::Emitter em;
  em << root;
  return std::string(em.c_str()) + "\n";
}

std::vector<double> ScenarioRestConfiguration(const std::string& path) {
  const Scenario s = LoadScenario(path);
  TrajectoryJet<double> jet;
  s.trajectory->Evaluate(s.options.t0, &jet);
  return jet[0];
}

}  // namespace rlfj
