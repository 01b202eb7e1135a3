#ifndef RLFJ_CLI_ROBOT_MODULES_H_
#define RLFJ_CLI_ROBOT_MODULES_H_

#include <string>

namespace rlfj::cli {

// What `rlfj codegen` does after writing a robot's folder: compiles its
// loadable module (runtime/robot_module.h) and says where it is and how long
// it took, unless the robot is built into this rlfj (then a module would
// never be loaded).
void BuildModuleAfterCodegen(const std::string& out_dir);

// Makes every later FindRobot say on stderr which robot it resolved and from
// where (built-in, registered, or a module's path).
void AnnounceLoadedRobots();

}  // namespace rlfj::cli

#endif  // RLFJ_CLI_ROBOT_MODULES_H_
