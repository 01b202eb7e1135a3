#ifndef RLFJ_RUNTIME_ROBOT_REGISTRY_H_
#define RLFJ_RUNTIME_ROBOT_REGISTRY_H_

// Where FindRobot (runtime/robot_model.h) looks for a robot, in this order:
//   1. the built-in robots (generated/ when rlfj was configured),
//   2. robots registered by the program (RegisterRobot; rlfj_add_robot in a
//      downstream CMake project generates that call),
//   3. a module folder generated/NAME/ under the working directory,
//   4. a module folder DIR/NAME/ for each DIR of $RLFJ_ROBOT_PATH
//      (colon-separated), in order.
// Module folders are codegen's output plus module.so (runtime/robot_module.h).

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "runtime/robot_model.h"

namespace rlfj {

// Makes `robot` known to FindRobot and returns the registry's copy (whose
// address stays valid). Throws std::invalid_argument when a robot of that
// name is already known or the name is empty.
const RobotModel& RegisterRobot(RobotModel robot);

// Called once for each robot when FindRobot first resolves it (with its
// origin set), e.g. so that the CLI says which robot it loaded.
using RobotLoadObserver = std::function<void(const RobotModel& robot, const std::string& note)>;
void SetRobotLoadObserver(RobotLoadObserver observer);

// The module folders searched for a robot not built in or registered:
// generated/ (relative to the working directory), then $RLFJ_ROBOT_PATH.
std::vector<std::filesystem::path> RobotSearchPath();

// Names of the built-in and registered robots and of those loaded so far.
std::vector<std::string> KnownRobotNames();

}  // namespace rlfj

#endif  // RLFJ_RUNTIME_ROBOT_REGISTRY_H_
