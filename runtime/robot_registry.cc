#include "runtime/robot_registry.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <deque>
#include <mutex>
#include <stdexcept>

#include "runtime/robot_model.h"
#include "runtime/robot_module.h"
#include "runtime/robot_registry_list.h"

namespace rlfj {
namespace {

namespace fs = std::filesystem;

// Registered and loaded robots; a deque so that references stay valid.
struct Registry {
  std::mutex mutex;
  std::deque<RobotModel> robots;
  std::vector<std::string> announced;
  RobotLoadObserver observer;
};

Registry& TheRegistry() {
  static Registry r;
  return r;
}

const RobotModel* FindIn(const std::deque<RobotModel>& robots, std::string_view name) {
  for (const auto& r : robots)
    if (r.name == name) return &r;
  return nullptr;
}

const RobotModel* FindBuiltIn(std::string_view name) {
  for (const auto& r : Robots())
    if (r.name == name) return &r;
  return nullptr;
}

// Tells the observer about `robot` the first time it is resolved.
void Announce(Registry& reg, const RobotModel& robot, const std::string& note) {
  if (!reg.observer) return;
  if (std::find(reg.announced.begin(), reg.announced.end(), robot.name) != reg.announced.end()) return;
  reg.announced.push_back(robot.name);
  reg.observer(robot, note);
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::string SearchPathText() {
  std::string s;
  for (const auto& d : RobotSearchPath()) s += (s.empty() ? "" : ", ") + d.string();
  return s;
}

// A robot name is a C++ identifier (codegen checks the same); anything else
// never becomes a path.
bool IsRobotName(std::string_view name) {
  if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

}  // namespace

const std::vector<RobotModel>& Robots() {
  static const std::vector<RobotModel> robots = [] {
    std::vector<RobotModel> v = registry::MakeAllRobots();
    for (auto& r : v) r.origin = "built-in";
    std::sort(v.begin(), v.end(), [](const RobotModel& a, const RobotModel& b) { return a.name < b.name; });
    return v;
  }();
  return robots;
}

const RobotModel& RegisterRobot(RobotModel robot) {
  Registry& reg = TheRegistry();
  std::lock_guard<std::mutex> lock(reg.mutex);
  if (robot.name.empty()) throw std::invalid_argument("RegisterRobot: the robot has no name");
  if (FindBuiltIn(robot.name) || FindIn(reg.robots, robot.name))
    throw std::invalid_argument("RegisterRobot: a robot called '" + robot.name + "' is already known");
  robot.origin = "registered";
  return reg.robots.emplace_back(std::move(robot));
}

void SetRobotLoadObserver(RobotLoadObserver observer) {
  Registry& reg = TheRegistry();
  std::lock_guard<std::mutex> lock(reg.mutex);
  reg.observer = std::move(observer);
}

std::vector<fs::path> RobotSearchPath() {
  std::vector<fs::path> dirs = {"generated"};
  if (const char* env = std::getenv("RLFJ_ROBOT_PATH"); env && *env) {
    const std::string path = env;
    for (size_t start = 0; start <= path.size();) {
      const size_t end = std::min(path.find(':', start), path.size());
      if (end > start) dirs.emplace_back(path.substr(start, end - start));
      start = end + 1;
    }
  }
  return dirs;
}

std::vector<std::string> KnownRobotNames() {
  Registry& reg = TheRegistry();
  std::lock_guard<std::mutex> lock(reg.mutex);
  std::vector<std::string> names;
  for (const auto& r : Robots()) names.push_back(r.name);
  for (const auto& r : reg.robots) names.push_back(r.name);
  std::sort(names.begin(), names.end());
  return names;
}

const RobotModel& FindRobot(std::string_view name) {
  Registry& reg = TheRegistry();
  {
    std::lock_guard<std::mutex> lock(reg.mutex);
    const RobotModel* found = FindBuiltIn(name);
    if (!found) found = FindIn(reg.robots, name);
    if (found) {
      Announce(reg, *found, "");
      return *found;
    }
  }
  if (IsRobotName(name)) {
    for (const fs::path& dir : RobotSearchPath()) {
      const fs::path candidate = dir / std::string(name);
      if (!IsRobotModuleDir(candidate)) continue;
      std::lock_guard<std::mutex> lock(reg.mutex);
      if (const RobotModel* loaded = FindIn(reg.robots, name)) return *loaded;  // another thread was first
      std::string rebuilt;
      RobotModel m = LoadRobotModule(candidate, std::string(name), DefaultModuleToolchain(), &rebuilt);
      const RobotModel& stored = reg.robots.emplace_back(std::move(m));
      Announce(reg, stored, rebuilt.empty() ? "" : "rebuilt: " + rebuilt);
      return stored;
    }
  }
  throw std::invalid_argument("unknown robot '" + std::string(name) + "' (built-in and registered: " +
                              JoinNames(KnownRobotNames()) + "; module folders searched: " + SearchPathText() +
                              "; run 'rlfj codegen robots/" + std::string(name) +
                              ".yaml', which also builds its module, or set RLFJ_ROBOT_PATH)");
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
