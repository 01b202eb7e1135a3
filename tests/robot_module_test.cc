// Loadable robot modules (runtime/robot_module.h, runtime/robot_registry.h):
// a robot unknown to this build is generated and compiled into a module by
// `rlfj codegen`, found through RLFJ_ROBOT_PATH and checked against the
// built-in robot generated from the same description; stale and
// ABI-mismatched modules are rebuilt when their sources are there and
// rejected otherwise; compile errors name the robot.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/uniform.h"
#include "runtime/robot_model.h"
#include "runtime/robot_module.h"
#include "runtime/robot_registry.h"

namespace rlfj {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void Spit(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "rlfj-module-test-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// spong1's description under another name, so that the module is not a
// built-in robot and the built-in spong1 is an independent reference (the
// same description compiled into this test by rlfj's own build).
constexpr const char* kModuleRobot = "spong1_module";

class RobotModule : public ::testing::Test {
 protected:
  void SetUp() override {
    // One cache for all test processes of this build (ctest runs each test
    // in its own process); builds of the same key are shared through it.
    setenv("RLFJ_MODULE_CACHE", RLFJ_TEST_MODULE_CACHE, 1);
    setenv("RLFJ_MODULE_JOBS", "2", 1);
    std::string yaml = Slurp(fs::path(RLFJ_SOURCE_DIR) / "robots/spong1.yaml");
    const auto pos = yaml.find("\nname: spong1\n");
    ASSERT_NE(pos, std::string::npos);
    yaml.replace(pos, 14, std::string("\nname: ") + kModuleRobot + "\n");
    // Under robots/, so that the generated header records the same source
    // label in every test (and the module cache is shared between them).
    const fs::path yaml_path = tmp.path() / "robots" / (std::string(kModuleRobot) + ".yaml");
    fs::create_directories(yaml_path.parent_path());
    Spit(yaml_path, yaml);
    gen = tmp.path() / "gen";
    dir = gen / kModuleRobot;
    const std::string cmd = std::string(RLFJ_EXE) + " codegen " + yaml_path.string() + " -o " +
                            dir.string() + " > " + (tmp.path() / "codegen.out").string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << Slurp(tmp.path() / "codegen.out");
  }

  // A copy of the module folder without the generated sources (a prebuilt
  // module as it could be shipped on RLFJ_ROBOT_PATH).
  fs::path PrebuiltCopy(const std::string& tag) {
    const fs::path copy = tmp.path() / tag / kModuleRobot;
    fs::create_directories(copy);
    fs::copy_file(dir / "module.so", copy / "module.so");
    fs::copy_file(dir / "module.json", copy / "module.json");
    return copy;
  }

  fs::path SourceCopy(const std::string& tag) {
    const fs::path copy = tmp.path() / tag / kModuleRobot;
    fs::create_directories(copy.parent_path());
    fs::copy(dir, copy, fs::copy_options::recursive);
    return copy;
  }

  static void EditModuleJson(const fs::path& d, const std::string& key, const std::string& value) {
    nlohmann::json j = nlohmann::json::parse(Slurp(d / "module.json"));
    j[key] = value;
    Spit(d / "module.json", j.dump(2));
  }

  TempDir tmp;
  fs::path gen, dir;
};

TEST_F(RobotModule, CodegenBuildsAModuleThatFindRobotLoadsFromTheSearchPath) {
  EXPECT_TRUE(fs::exists(dir / "module.so")) << Slurp(tmp.path() / "codegen.out");
  EXPECT_NE(Slurp(tmp.path() / "codegen.out").find("module " + (dir / "module.so").string()), std::string::npos);
  EXPECT_EQ(ModuleProblem(dir, DefaultModuleToolchain()), "");

  setenv("RLFJ_ROBOT_PATH", ((tmp.path() / "elsewhere").string() + ":" + gen.string()).c_str(), 1);
  const RobotModel& m = FindRobot(kModuleRobot);
  unsetenv("RLFJ_ROBOT_PATH");
  EXPECT_EQ(m.origin, "module " + fs::absolute(dir / "module.so").lexically_normal().string());
  EXPECT_EQ(&FindRobot(kModuleRobot), &m) << "loaded once, then found in the registry";

  // Same description as the built-in spong1, so the same model.
  const RobotModel& ref = FindRobot("spong1");
  ASSERT_EQ(m.dof, ref.dof);
  ASSERT_EQ(m.num_base_params, ref.num_base_params);
  EXPECT_EQ(m.theta_true, ref.theta_true);
  EXPECT_EQ(m.psfb.available, ref.psfb.available);
  EXPECT_EQ(m.psfb.num_states, ref.psfb.num_states);
  const int n = m.dof, pb = m.num_base_params;
  Uniform rnd(3);
  for (int k = 0; k < 10; ++k) {
    std::vector<double> q(n), qd(n), qdd(n);
    for (int i = 0; i < n; ++i) q[i] = rnd(-3, 3), qd[i] = rnd(-3, 3), qdd[i] = rnd(-3, 3);
    std::vector<double> M1(n * n), M2(n * n), Y1(n * pb), Y2(n * pb), t1(n), t2(n);
    m.f.mass_matrix(q.data(), m.theta_true.data(), M1.data());
    ref.f.mass_matrix(q.data(), ref.theta_true.data(), M2.data());
    m.f.regressor(q.data(), qd.data(), qdd.data(), Y1.data());
    ref.f.regressor(q.data(), qd.data(), qdd.data(), Y2.data());
    m.f.inverse_dynamics(q.data(), qd.data(), qdd.data(), m.theta_true.data(), t1.data());
    ref.f.inverse_dynamics(q.data(), qd.data(), qdd.data(), ref.theta_true.data(), t2.data());
    for (int i = 0; i < n * n; ++i) EXPECT_NEAR(M1[i], M2[i], 1e-12 * (1 + std::abs(M2[i])));
    for (int i = 0; i < n * pb; ++i) EXPECT_NEAR(Y1[i], Y2[i], 1e-12 * (1 + std::abs(Y2[i])));
    for (int i = 0; i < n; ++i) EXPECT_NEAR(t1[i], t2[i], 1e-12 * (1 + std::abs(t2[i])));
    // The complex instantiation (complex-step derivatives) is there too.
    std::vector<std::complex<double>> qc(q.begin(), q.end()), th(m.theta_true.begin(), m.theta_true.end()),
        Mc(n * n);
    m.c.mass_matrix(qc.data(), th.data(), Mc.data());
    for (int i = 0; i < n * n; ++i) EXPECT_NEAR(Mc[i].real(), M2[i], 1e-12 * (1 + std::abs(M2[i])));
  }
}

TEST_F(RobotModule, RebuildOfUnchangedSourcesComesFromTheCache) {
  const ModuleBuild again = BuildRobotModule(dir, DefaultModuleToolchain());
  EXPECT_TRUE(again.from_cache);
  EXPECT_EQ(ModuleProblem(dir, DefaultModuleToolchain()), "");
}

TEST_F(RobotModule, StaleModuleIsRebuiltFromItsSources) {
  const fs::path d = SourceCopy("stale");
  std::ofstream(d / "model.hpp", std::ios::app) << "// changed after the module was built\n";
  const ModuleToolchain tc = DefaultModuleToolchain();
  EXPECT_NE(ModuleProblem(d, tc).find("stale"), std::string::npos) << ModuleProblem(d, tc);
  std::string why;
  const RobotModel m = LoadRobotModule(d, kModuleRobot, tc, &why);
  EXPECT_NE(why.find("stale"), std::string::npos) << why;
  EXPECT_EQ(m.name, kModuleRobot);
  EXPECT_EQ(nlohmann::json::parse(Slurp(d / "module.json"))["sources_fnv1a64"], ModuleSourcesHash(d));
  EXPECT_EQ(ModuleProblem(d, tc), "");
}

TEST_F(RobotModule, PrebuiltModuleWhoseSourcesHashDisagreesIsRejected) {
  const fs::path d = PrebuiltCopy("prebuilt_stale");
  EditModuleJson(d, "sources_fnv1a64", "0123456789abcdef");
  try {
    LoadRobotModule(d, kModuleRobot, DefaultModuleToolchain(), nullptr);
    FAIL() << "a module that is not what module.json says was loaded";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(std::string("robot '") + kModuleRobot + "'"), std::string::npos) << what;
    EXPECT_NE(what.find("stale"), std::string::npos) << what;
    EXPECT_NE(what.find("rlfj codegen"), std::string::npos) << what;
  }
}

TEST_F(RobotModule, AbiMismatchIsRejectedWithoutSourcesAndRebuiltWithThem) {
  const fs::path prebuilt = PrebuiltCopy("prebuilt_abi");
  EditModuleJson(prebuilt, "abi", "rlfj-robot-module 0; some other compiler");
  try {
    LoadRobotModule(prebuilt, kModuleRobot, DefaultModuleToolchain(), nullptr);
    FAIL() << "a module built for another ABI was loaded";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("ABI mismatch"), std::string::npos) << what;
    EXPECT_NE(what.find(HostModuleAbi()), std::string::npos) << what;
  }

  const fs::path with_sources = SourceCopy("sources_abi");
  EditModuleJson(with_sources, "abi", "rlfj-robot-module 0; some other compiler");
  std::string why;
  LoadRobotModule(with_sources, kModuleRobot, DefaultModuleToolchain(), &why);
  EXPECT_NE(why.find("ABI mismatch"), std::string::npos) << why;
}

TEST_F(RobotModule, ModuleWhoseOwnStampDisagreesIsRejected) {
  // module.json and the folder agree, but the shared object is another
  // robot's: the loader trusts only what the loaded module says.
  const fs::path d = PrebuiltCopy("wrong_robot");
  const std::string other = "spong1_other";
  const fs::path renamed = d.parent_path() / other;
  fs::rename(d, renamed);
  try {
    LoadRobotModule(renamed, other, DefaultModuleToolchain(), nullptr);
    FAIL() << "loaded robot '" << kModuleRobot << "' as '" << other << "'";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(std::string("holds robot '") + kModuleRobot + "'"), std::string::npos)
        << e.what();
  }
}

TEST_F(RobotModule, CompileErrorNamesTheRobot) {
  const fs::path d = tmp.path() / "broken" / "broken_arm";
  fs::create_directories(d);
  Spit(d / "meta.json", R"({"robot": "broken_arm", "generator_version": "0.1.0"})");
  Spit(d / "model.hpp", "#pragma once\nthis is not C++;\n");
  try {
    BuildRobotModule(d, DefaultModuleToolchain());
    FAIL() << "a module was built from code that does not compile";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("robot 'broken_arm'"), std::string::npos) << what;
    EXPECT_NE(what.find("model.hpp"), std::string::npos) << what;  // the compiler's diagnostic
    EXPECT_NE(what.find("-failed.log"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(d / "module.so"));
}

TEST_F(RobotModule, UnknownRobotNamesTheSearchPath) {
  setenv("RLFJ_ROBOT_PATH", gen.c_str(), 1);
  try {
    FindRobot("no_such_robot");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no_such_robot"), std::string::npos) << what;
    EXPECT_NE(what.find(gen.string()), std::string::npos) << what;
    EXPECT_NE(what.find("spong1"), std::string::npos) << what;  // a built-in one
  }
  // A name that is not an identifier is never turned into a path.
  EXPECT_THROW(FindRobot("../gen/" + std::string(kModuleRobot)), std::invalid_argument);
  unsetenv("RLFJ_ROBOT_PATH");
}

TEST_F(RobotModule, CliSaysWhichRobotItLoaded) {
  const std::string cmd = "RLFJ_ROBOT_PATH=" + gen.string() + " " + RLFJ_EXE + " verify model " + kModuleRobot +
                          " > " + (tmp.path() / "out.txt").string() + " 2> " + (tmp.path() / "err.txt").string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << Slurp(tmp.path() / "out.txt") << Slurp(tmp.path() / "err.txt");
  EXPECT_NE(Slurp(tmp.path() / "err.txt")
                .find(std::string("rlfj: robot '") + kModuleRobot + "' (module " +
                      fs::absolute(dir / "module.so").lexically_normal().string() + ")"),
            std::string::npos)
      << Slurp(tmp.path() / "err.txt");
}

}  // namespace
}  // namespace rlfj
