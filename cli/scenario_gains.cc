#include "cli/scenario_gains.h"

#include <yaml-cpp/yaml.h>

#include "core/input_error.h"

namespace rlfj::cli {

ScenarioGains ReadScenarioGains(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path, 0, "", "cannot open file");
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, "", "malformed YAML: " + e.msg);
  }
  auto line = [](const YAML::Node& n) { return n.Mark().line + 1; };
  if (!root["robot"]) throw InputError(path, 0, "robot", "missing required key");
  const RobotModel* robot = nullptr;
  try {
    robot = &FindRobot(root["robot"].as<std::string>());
  } catch (const std::invalid_argument& e) {
    throw InputError(path, line(root["robot"]), "robot", e.what());
  }
  const YAML::Node c = root["controller"];
  if (!c || !c["gains"]) throw InputError(path, 0, "controller.gains", "missing required key");
  const std::string name = c["name"] ? c["name"].as<std::string>() : "psfb";
  if (name != "psfb" && name != "emk" && name != "ofb")
    throw InputError(path, line(c["name"]), "controller.name",
                     "gains can be analysed for psfb, emk and ofb, not '" + name + "'");
  const std::string kind = name == "ofb" ? "ofb" : "psfb";
  PsfbGainMap gains;
  for (const auto& kv : c["gains"]) {
    const std::string key = kv.first.as<std::string>();
    try {
      gains[key] = kv.second.IsSequence() ? kv.second.as<std::vector<double>>() : std::vector<double>{kv.second.as<double>()};
    } catch (const YAML::Exception&) {
      throw InputError(path, line(kv.second), "controller.gains." + key, "expected a number or a list of numbers");
    }
  }
  std::vector<double> packed;
  try {
    packed = PackGains(*robot, kind, gains);
  } catch (const std::invalid_argument& e) {
    throw InputError(path, line(c["gains"]), "controller.gains", e.what());
  }
  return {robot, name, kind, gains, name == "emk" ? EmkGains(*robot, packed) : packed};
}


}  // namespace rlfj::cli
