#include "cli/scenario_gains.h"

#include <yaml-cpp/yaml.h>

#include "core/input_error.h"
#include "core/yaml_field.h"
#include "core/yaml_load.h"

namespace rlfj::cli {

ScenarioGains ReadScenarioGains(const std::string& path) {
  // The same strict reading as a scenario's (duplicate keys, UTF-8, bounds),
  // though only three keys are used here.
  const YamlField root = YamlField::Root(LoadYamlFileStrict(path), path);
  const YamlField robot_key = root.Require("robot");
  const RobotModel* robot = nullptr;
  try {
    robot = &FindRobot(robot_key.AsString());
  } catch (const std::invalid_argument& e) {
    robot_key.Fail(e.what());
  }
  const YamlField c = root.Require("controller");
  const YamlField g = c.Require("gains");
  const std::string name = c["name"].present() ? c["name"].AsString() : "psfb";
  if (name != "psfb" && name != "emk" && name != "ofb")
    c["name"].Fail("gains can be analysed for psfb, emk and ofb, not '" + name + "'");
  const std::string kind = name == "ofb" ? "ofb" : "psfb";
  if (!g.node().IsMap()) g.Fail("expected a mapping of gain blocks");
  PsfbGainMap gains;
  for (const std::string& key : g.Keys()) {
    const YamlField v = g[key];
    gains[key] = v.node().IsSequence() ? v.AsVector(v.node().size()) : std::vector<double>{v.AsDouble()};
  }
  std::vector<double> packed;
  try {
    packed = PackGains(*robot, kind, gains);
  } catch (const std::invalid_argument& e) {
    g.Fail(e.what());
  }
  return {robot, name, kind, gains, name == "emk" ? EmkGains(*robot, packed) : packed};
}

}  // namespace rlfj::cli
