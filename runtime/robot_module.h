#ifndef RLFJ_RUNTIME_ROBOT_MODULE_H_
#define RLFJ_RUNTIME_ROBOT_MODULE_H_

// Loadable robot modules: a generated robot (generated/<robot>/*.hpp)
// compiled into a shared object that rlfj loads with dlopen, so that a new
// robot needs no rebuild of rlfj. A module folder is codegen's output folder
// plus
//   module.so    the compiled robot
//   module.json  what it was built from: robot, sources hash, generator
//                version, ABI stamp, compiler and flags, and the cache key
// Builds are cached by key = hash(sources, generator version, ABI stamp,
// compiler, flags) in RobotModuleCacheDir(), so regenerating an unchanged
// robot does not recompile it.

#include <filesystem>
#include <string>
#include <vector>

#include "runtime/robot_model.h"

namespace rlfj {

// How modules are compiled: the C++ compiler rlfj itself was configured with
// (CMAKE_CXX_COMPILER) and fixed flags, both recorded in module.json.
struct ModuleToolchain {
  std::string compiler;
  std::vector<std::string> compile_flags;  // per translation unit
  std::vector<std::string> link_flags;
  std::filesystem::path include_dir;  // where runtime/robot_model.h is
  int jobs = 2;                       // translation units compiled at once
};

// The recorded toolchain; include_dir is $RLFJ_INCLUDE_DIR, else the
// installed include/rlfj next to the running program's bin/, else the source
// tree rlfj was built from. jobs is $RLFJ_MODULE_JOBS, else the number of
// hardware threads (at least 1, at most 8).
ModuleToolchain DefaultModuleToolchain();

// $RLFJ_MODULE_CACHE, else $XDG_CACHE_HOME/rlfj/modules, else
// ~/.cache/rlfj/modules.
std::filesystem::path RobotModuleCacheDir();

// Digest of the generated headers of `dir` (model.hpp, psfb.hpp, ofb.hpp,
// those that exist), names and contents.
std::string ModuleSourcesHash(const std::filesystem::path& dir);

// The ABI stamp of this program (runtime/robot_module_abi.h).
std::string HostModuleAbi();

struct ModuleBuild {
  std::filesystem::path module;  // dir/module.so
  bool from_cache = false;
  double seconds = 0;  // compiling and linking (0 from the cache)
};

// Compiles the generated robot in `dir` (codegen's output folder, holding
// model.hpp) into dir/module.so and writes dir/module.json. The robot's name
// is read from meta.json and must be a C++ identifier. Throws
// std::runtime_error naming the robot when the compiler fails, with its
// first diagnostics and the path of the full log.
ModuleBuild BuildRobotModule(const std::filesystem::path& dir, const ModuleToolchain& toolchain);

// Why the module in `dir` cannot be loaded as it is ("" when it can): no
// module, sources changed since it was built (stale), or built for another
// ABI or toolchain.
std::string ModuleProblem(const std::filesystem::path& dir, const ModuleToolchain& toolchain);

// Loads dir/module.so as robot `name`. When ModuleProblem reports something
// and the folder holds the generated sources, the module is rebuilt first
// and `*rebuilt_because` says why; without sources, or when the loaded
// module's own stamp disagrees with module.json or with this program, it is
// rejected with std::runtime_error saying why and how to fix it.
RobotModel LoadRobotModule(const std::filesystem::path& dir, const std::string& name,
                           const ModuleToolchain& toolchain, std::string* rebuilt_because);

// Whether `dir` looks like a module folder (module.json or model.hpp).
bool IsRobotModuleDir(const std::filesystem::path& dir);

}  // namespace rlfj

#endif  // RLFJ_RUNTIME_ROBOT_MODULE_H_
