#include "runtime/robot_module.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <dlfcn.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <unistd.h>

#include "core/fnv1a.h"
#include "runtime/module_toolchain.h"
#include "runtime/robot_module_abi.h"
#include "runtime/run_process.h"

namespace rlfj {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr const char* kHeaders[] = {"model.hpp", "psfb.hpp", "ofb.hpp"};

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Writes via a sibling temporary and a rename, so that a reader never sees
// half a file.
void WriteAtomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

Json ReadJson(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return Json();
  try {
    return Json::parse(in);
  } catch (const Json::exception&) {
    return Json();
  }
}

std::string JsonString(const Json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : "";
}

bool IsIdentifier(const std::string& s) {
  static const std::regex re("[A-Za-z_][A-Za-z0-9_]*");
  return std::regex_match(s, re);
}

std::string JoinFlags(const std::vector<std::string>& flags) {
  std::string s;
  for (const auto& f : flags) s += (s.empty() ? "" : " ") + f;
  return s;
}

std::string ModuleKey(const std::string& sources, const std::string& generator, const ModuleToolchain& tc) {
  return Fnv1a64Hex(sources + "\n" + generator + "\n" + HostModuleAbi() + "\n" + tc.compiler + "\n" +
                    JoinFlags(tc.compile_flags) + "\n" + JoinFlags(tc.link_flags));
}

// One translation unit per (header, scalar) and one that exports the module's
// symbols: the double and complex instantiations are the expensive part and
// compile in parallel.
struct Unit {
  std::string file, text;
};

std::vector<Unit> ModuleUnits(const std::string& robot, const std::vector<std::string>& controllers,
                              const std::string& sources_hash) {
  const std::string banner = "// rlfj robot module for '" + robot + "', written by rlfj codegen — do not edit\n";
  const char* scalars[][2] = {{"d", "double"}, {"c", "std::complex<double>"}};
  std::vector<Unit> units;
  std::string decls, make;
  for (const auto& s : scalars) {
    const std::string fn = std::string("Model_") + s[0];
    units.push_back({fn + ".cc", banner + "#include \"model.hpp\"\n#include \"runtime/robot_model.h\"\n"
                                          "namespace rlfj_module {\n::rlfj::ModelFunctions<" +
                                              s[1] + "> " + fn + "() {\n  namespace g = ::rlfj::generated::" +
                                              robot + ";\n  return RLFJ_MODEL_FUNCTIONS(g, " + s[1] +
                                              ");\n}\n}  // namespace rlfj_module\n"});
    decls += "::rlfj::ModelFunctions<" + std::string(s[1]) + "> " + fn + "();\n";
  }
  make += "  m.f = rlfj_module::Model_d();\n  m.c = rlfj_module::Model_c();\n";
  std::string includes = "#include \"model.hpp\"\n";
  for (const auto& k : controllers) {
    includes += "#include \"" + k + ".hpp\"\n";
    make += "  m." + k + " = RLFJ_CONTROLLER_INFO_DATA(" + robot + ", " + k + ");\n";
    for (const auto& s : scalars) {
      const std::string fn = k + "_" + s[0];
      units.push_back({fn + ".cc", banner + "#include \"model.hpp\"\n#include \"" + k +
                                       ".hpp\"\n#include \"runtime/robot_model.h\"\n"
                                       "namespace rlfj_module {\n::rlfj::GeneratedControllerFunctions<" +
                                       s[1] + "> " + fn + "() {\n  namespace g = ::rlfj::generated::" + robot +
                                       "::" + k + ";\n  return RLFJ_CONTROLLER_FUNCTIONS(g, " + s[1] +
                                       ");\n}\n}  // namespace rlfj_module\n"});
      decls += "::rlfj::GeneratedControllerFunctions<" + std::string(s[1]) + "> " + fn + "();\n";
      make += "  m." + k + "." + (s[0][0] == 'd' ? "f" : "c") + " = rlfj_module::" + fn + "();\n";
    }
  }
  // Longest first (the complex controller instantiations take most of the
  // time), so that parallel jobs finish together.
  std::stable_sort(units.begin(), units.end(), [](const Unit& a, const Unit& b) {
    const auto rank = [](const Unit& u) { return (u.file.find("_c.cc") != std::string::npos ? 0 : 2) +
                                                 (u.file.rfind("Model", 0) == 0 ? 1 : 0); };
    return rank(a) < rank(b);
  });
  units.push_back({"module.cc", banner + includes +
                                    "#include \"runtime/robot_model.h\"\n#include \"runtime/robot_module_abi.h\"\n"
                                    "namespace rlfj_module {\n" +
                                    decls +
                                    "}  // namespace rlfj_module\n"
                                    "#define RLFJ_EXPORT extern \"C\" __attribute__((visibility(\"default\")))\n"
                                    "RLFJ_EXPORT const char* rlfj_robot_module_abi() { return RLFJ_ROBOT_MODULE_ABI_STAMP; }\n"
                                    "RLFJ_EXPORT unsigned long rlfj_robot_module_sizes() { return RLFJ_ROBOT_MODULE_SIZES; }\n"
                                    "RLFJ_EXPORT const char* rlfj_robot_module_sources() { return \"" +
                                    sources_hash +
                                    "\"; }\n"
                                    "RLFJ_EXPORT void rlfj_robot_module_make(::rlfj::RobotModel* out) {\n"
                                    "  ::rlfj::RobotModel m = RLFJ_ROBOT_MODEL_DATA(" +
                                    robot + ");\n" + make + "  *out = std::move(m);\n}\n"});
  return units;
}

// The first `lines` lines of `text`.
std::string Head(const std::string& text, int lines) {
  size_t pos = 0;
  for (int i = 0; i < lines && pos != std::string::npos; ++i) pos = text.find('\n', pos + 1);
  return pos == std::string::npos ? text : text.substr(0, pos) + "\n...";
}

// Compiles `units` (including headers from `dir`) and links them into
// cache/KEY/module.so: built in a private sibling folder that is renamed into
// place, so that concurrent builds of the same key never see half a module.
// On failure only the log is kept (cache/KEY-failed.log) and the error names
// the robot.
void CompileIntoCache(const fs::path& dir, const std::string& robot, const std::vector<Unit>& units,
                      const fs::path& cache, const std::string& key, const ModuleToolchain& tc) {
  fs::create_directories(cache);
  const fs::path tmp = cache / (key + ".tmp-" + std::to_string(::getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  std::vector<std::vector<std::string>> compiles;
  std::vector<std::string> link = {tc.compiler};
  link.insert(link.end(), tc.link_flags.begin(), tc.link_flags.end());
  for (const Unit& u : units) {
    WriteAtomically(tmp / u.file, u.text);
    std::vector<std::string> argv = {tc.compiler};
    argv.insert(argv.end(), tc.compile_flags.begin(), tc.compile_flags.end());
    const std::string obj = (tmp / u.file).replace_extension(".o").string();
    for (const std::string& a : {std::string("-I"), fs::absolute(dir).string(), std::string("-I"),
                                 tc.include_dir.string(), std::string("-c"), (tmp / u.file).string(),
                                 std::string("-o"), obj})
      argv.push_back(a);
    compiles.push_back(argv);
    link.push_back(obj);
  }
  link.push_back("-o");
  link.push_back((tmp / "module.so").string());
  std::vector<ProcessResult> results = RunProcesses(compiles, tc.jobs);
  std::string log;
  int failed = 0;
  for (size_t i = 0; i < results.size(); ++i) {
    log += "$ " + JoinFlags(compiles[i]) + "\n" + results[i].output;
    if (results[i].exit_code != 0 && !failed) failed = static_cast<int>(i) + 1;
  }
  if (!failed) {
    results.push_back(RunProcess(link));
    log += "$ " + JoinFlags(link) + "\n" + results.back().output;
    if (results.back().exit_code != 0) failed = static_cast<int>(results.size());
  }
  if (failed) {
    const fs::path failed_log = cache / (key + "-failed.log");
    WriteAtomically(failed_log, log);
    fs::remove_all(tmp);
    const ProcessResult& r = results[static_cast<size_t>(failed - 1)];
    throw std::runtime_error("robot '" + robot + "': compiling its generated code into a module failed (" +
                             tc.compiler + " exited with " + std::to_string(r.exit_code) + "):\n" +
                             Head(r.output, 20) + "\nfull log: " + failed_log.string());
  }
  WriteAtomically(tmp / "build.log", log);
  std::error_code ec;
  fs::rename(tmp, cache / key, ec);
  if (ec) fs::remove_all(tmp);  // another process cached the same key first
}

[[noreturn]] void Reject(const std::string& robot, const fs::path& module, const std::string& why) {
  throw std::runtime_error("robot '" + robot + "': module " + module.string() + " rejected: " + why +
                           "; rebuild it with 'rlfj codegen' from the robot's description");
}

fs::path ExecutableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

}  // namespace

std::string HostModuleAbi() { return RLFJ_ROBOT_MODULE_ABI_STAMP; }

ModuleToolchain DefaultModuleToolchain() {
  ModuleToolchain tc;
  tc.compiler = module_toolchain::kCompiler;
  // -O2 as for the built-in robots (runtime/CMakeLists.txt): large
  // straight-line code compiles several times faster than at -O3; -g0 since
  // its debug information costs minutes and shows nothing useful.
  tc.compile_flags = {"-std=c++20", "-O2", "-g0", "-fPIC", "-fvisibility=hidden", "-DNDEBUG"};
  tc.link_flags = {"-shared", "-fPIC"};
  const auto has_header = [](const fs::path& d) { return fs::exists(d / "runtime" / "robot_model.h"); };
  if (const char* env = std::getenv("RLFJ_INCLUDE_DIR"); env && *env) {
    tc.include_dir = env;
  } else if (const fs::path installed = ExecutableDir() / ".." / "include" / "rlfj";
             !ExecutableDir().empty() && has_header(installed)) {
    tc.include_dir = installed.lexically_normal();
  } else {
    tc.include_dir = module_toolchain::kSourceIncludeDir;
  }
  int jobs = static_cast<int>(std::thread::hardware_concurrency());
  if (const char* env = std::getenv("RLFJ_MODULE_JOBS"); env && *env) jobs = std::atoi(env);
  tc.jobs = std::clamp(jobs, 1, 8);
  return tc;
}

fs::path RobotModuleCacheDir() {
  if (const char* env = std::getenv("RLFJ_MODULE_CACHE"); env && *env) return env;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return fs::path(xdg) / "rlfj" / "modules";
  if (const char* home = std::getenv("HOME"); home && *home) return fs::path(home) / ".cache" / "rlfj" / "modules";
  return fs::temp_directory_path() / ("rlfj-modules-" + std::to_string(::getuid()));
}

std::string ModuleSourcesHash(const fs::path& dir) {
  std::string all;
  for (const char* h : kHeaders)
    if (fs::exists(dir / h)) all += std::string(h) + "\n" + Slurp(dir / h) + "\n";
  return Fnv1a64Hex(all);
}

bool IsRobotModuleDir(const fs::path& dir) {
  return fs::exists(dir / "module.json") || fs::exists(dir / "model.hpp");
}

ModuleBuild BuildRobotModule(const fs::path& dir, const ModuleToolchain& tc) {
  const auto t0 = std::chrono::steady_clock::now();
  const Json meta = ReadJson(dir / "meta.json");
  const std::string robot = JsonString(meta, "robot");
  if (!IsIdentifier(robot))
    throw std::runtime_error((dir / "meta.json").string() + ": no robot name that is a C++ identifier ('" + robot +
                             "'); rerun rlfj codegen");
  if (!fs::exists(dir / "model.hpp"))
    throw std::runtime_error("robot '" + robot + "': " + (dir / "model.hpp").string() + " is missing");
  std::vector<std::string> controllers;
  for (const char* k : {"psfb", "ofb"})
    if (fs::exists(dir / (std::string(k) + ".hpp"))) controllers.push_back(k);
  const std::string sources = ModuleSourcesHash(dir);
  const std::string generator = JsonString(meta, "generator_version");
  const std::string key = ModuleKey(sources, generator, tc);

  ModuleBuild build;
  build.module = dir / "module.so";
  const fs::path cache = RobotModuleCacheDir();
  const fs::path entry = cache / key;
  if (fs::exists(entry / "module.so")) {
    build.from_cache = true;
  } else {
    CompileIntoCache(dir, robot, ModuleUnits(robot, controllers, sources), cache, key, tc);
  }
  const fs::path part = dir / (".module.so.tmp-" + std::to_string(::getpid()));
  fs::copy_file(entry / "module.so", part, fs::copy_options::overwrite_existing);
  fs::rename(part, build.module);
  Json record = {{"robot", robot},
                 {"sources_fnv1a64", sources},
                 {"generator_version", generator},
                 {"abi", HostModuleAbi()},
                 {"abi_sizes", static_cast<unsigned long>(RLFJ_ROBOT_MODULE_SIZES)},
                 {"compiler", tc.compiler},
                 {"compile_flags", tc.compile_flags},
                 {"link_flags", tc.link_flags},
                 {"key", key}};
  WriteAtomically(dir / "module.json", record.dump(2) + "\n");
  if (!build.from_cache)
    build.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return build;
}

std::string ModuleProblem(const fs::path& dir, const ModuleToolchain& tc) {
  const Json record = ReadJson(dir / "module.json");
  if (!fs::exists(dir / "module.so") || !record.is_object()) return "no module built yet";
  const bool has_sources = fs::exists(dir / "model.hpp");
  const std::string built_from = JsonString(record, "sources_fnv1a64");
  if (has_sources) {
    const std::string now = ModuleSourcesHash(dir);
    if (now != built_from)
      return "stale: the generated sources changed since it was built (sources " + now + ", module built from " +
             built_from + ")";
  }
  if (JsonString(record, "abi") != HostModuleAbi())
    return "ABI mismatch: built for '" + JsonString(record, "abi") + "', this program is '" + HostModuleAbi() + "'";
  const bool sizes_match = record.contains("abi_sizes") && record["abi_sizes"].is_number_unsigned() &&
                           record["abi_sizes"].get<unsigned long>() == RLFJ_ROBOT_MODULE_SIZES;
  if (!sizes_match) return "ABI mismatch: RobotModel layout differs from this program's";
  // Only sources can be rebuilt with another toolchain; a prebuilt module
  // whose ABI matches is usable as it is.
  if (has_sources && JsonString(record, "key") != ModuleKey(built_from, JsonString(record, "generator_version"), tc))
    return "built with another compiler or flags than " + tc.compiler + " " + JoinFlags(tc.compile_flags);
  return "";
}

RobotModel LoadRobotModule(const fs::path& dir, const std::string& name, const ModuleToolchain& tc,
                           std::string* rebuilt_because) {
  const fs::path so = fs::absolute(dir / "module.so").lexically_normal();
  if (const std::string problem = ModuleProblem(dir, tc); !problem.empty()) {
    if (!fs::exists(dir / "model.hpp")) Reject(name, so, problem);
    BuildRobotModule(dir, tc);
    if (rebuilt_because) *rebuilt_because = problem;
  }
  // Never closed: the RobotModel's function pointers point into it.
  void* handle = ::dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) Reject(name, so, std::string("dlopen failed: ") + ::dlerror());
  using Text = const char* (*)();
  using Sizes = unsigned long (*)();
  using Make = void (*)(RobotModel*);
  const auto abi = reinterpret_cast<Text>(::dlsym(handle, RLFJ_MODULE_SYMBOL_ABI));
  const auto sizes = reinterpret_cast<Sizes>(::dlsym(handle, RLFJ_MODULE_SYMBOL_SIZES));
  const auto sources = reinterpret_cast<Text>(::dlsym(handle, RLFJ_MODULE_SYMBOL_SOURCES));
  const auto make = reinterpret_cast<Make>(::dlsym(handle, RLFJ_MODULE_SYMBOL_MAKE));
  if (!abi || !sizes || !sources || !make) Reject(name, so, "not an rlfj robot module (symbols missing)");
  if (abi() != HostModuleAbi())
    Reject(name, so, std::string("ABI mismatch: the module says '") + abi() + "', this program is '" + HostModuleAbi() + "'");
  if (sizes() != RLFJ_ROBOT_MODULE_SIZES) Reject(name, so, "ABI mismatch: RobotModel layout differs from this program's");
  const std::string recorded = JsonString(ReadJson(dir / "module.json"), "sources_fnv1a64");
  if (sources() != recorded)
    Reject(name, so, std::string("stale: built from sources ") + sources() + ", module.json says " + recorded);
  RobotModel m;
  make(&m);
  if (m.name != name) Reject(name, so, "it holds robot '" + m.name + "'");
  m.origin = "module " + so.string();
  return m;
}

}  // namespace rlfj
