#include <algorithm>
#include <stdexcept>

#include "runtime/robot_model.h"
#include "runtime/robot_registry_list.h"

namespace rlfj {

const std::vector<RobotModel>& Robots() {
  static const std::vector<RobotModel> robots = [] {
    std::vector<RobotModel> v = registry::MakeAllRobots();
    std::sort(v.begin(), v.end(), [](const RobotModel& a, const RobotModel& b) { return a.name < b.name; });
    return v;
  }();
  return robots;
}

const RobotModel& FindRobot(std::string_view name) {
  for (const auto& r : Robots())
    if (r.name == name) return r;
  std::string known;
  for (const auto& r : Robots()) known += (known.empty() ? "" : ", ") + r.name;
  throw std::invalid_argument("unknown robot '" + std::string(name) + "' (generated robots: " + known +
                              "; run 'rlfj codegen robots/" + std::string(name) + ".yaml' and rebuild)");
}

const BlockInfo& GeneratedControllerInfo::Find(const std::vector<BlockInfo>& blocks, std::string_view name) {
  for (const auto& b : blocks)
    if (b.name == name) return b;
  std::string known;
  for (const auto& b : blocks) known += (known.empty() ? "" : ", ") + b.name;
  throw std::invalid_argument("no block '" + std::string(name) + "' (known: " + known + ")");
}

const GeneratedControllerInfo& RobotModel::Controller(std::string_view kind) const {
  const GeneratedControllerInfo* info = kind == "psfb" ? &psfb : kind == "ofb" ? &ofb : nullptr;
  if (!info) throw std::invalid_argument("unknown generated controller '" + std::string(kind) + "' (known: psfb, ofb)");
  if (!info->available)
    throw std::invalid_argument("robot '" + name + "' has no generated " + std::string(kind) + " controller (add '" +
                                std::string(kind) + "' to 'controllers:' in its description and rerun rlfj codegen)");
  return *info;
}

}  // namespace rlfj
