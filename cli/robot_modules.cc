#include "cli/robot_modules.h"

#include <algorithm>
#include <filesystem>
#include <fmt/core.h>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "runtime/robot_module.h"
#include "runtime/robot_registry.h"

namespace rlfj::cli {

void BuildModuleAfterCodegen(const std::string& out_dir) {
  std::ifstream meta(std::filesystem::path(out_dir) / "meta.json");
  const std::string robot = nlohmann::json::parse(meta).value("robot", "");
  const auto& built_in = Robots();
  if (std::any_of(built_in.begin(), built_in.end(), [&](const RobotModel& r) { return r.name == robot; })) {
    fmt::print("rlfj codegen: '{}' is built into this rlfj; no module built (rebuild rlfj to use the new code)\n",
               robot);
    return;
  }
  const ModuleToolchain tc = DefaultModuleToolchain();
  const ModuleBuild b = BuildRobotModule(out_dir, tc);
  if (b.from_cache)
    fmt::print("rlfj codegen: module {} (unchanged sources: from the cache {})\n", b.module.string(),
               RobotModuleCacheDir().string());
  else
    fmt::print("rlfj codegen: module {} (compiled in {:.1f} s by {}, {} jobs)\n", b.module.string(), b.seconds,
               tc.compiler, tc.jobs);
}

void AnnounceLoadedRobots() {
  SetRobotLoadObserver([](const RobotModel& robot, const std::string& note) {
    std::cerr << "rlfj: robot '" << robot.name << "' (" << robot.origin << (note.empty() ? "" : "; " + note)
              << ")\n";
  });
}

}  // namespace rlfj::cli
