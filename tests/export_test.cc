// rlfj export controller: the text re-targeting of generated functions, the
// export's files and the command's errors. (That the export computes what the
// simulator computes is export_equivalence_test; that it compiles on its own
// is export_compile_check.)
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

#include "deploy/scenario_export.h"
#include "core/input_error.h"
#include "deploy/controller_export.h"
#include "deploy/generated_function.h"
#include "runtime/psfb_gains.h"

namespace rlfj {
namespace {

namespace fs = std::filesystem;
using deploy::FunctionRetarget;
using deploy::RetargetGeneratedFunction;

// What the emitter writes (codegen/emitter.cc), for a two-joint controller.
constexpr const char* kHeader = R"(// a header
template <typename Scalar>
RLFJ_GENERATED_NOINLINE int derivative(const Scalar* qd_jet, const Scalar* q, const Scalar* gains, Scalar* u) {
  using std::sin;
  (void)qd_jet;
  (void)q;
  (void)gains;
  const Scalar t0 = q[1] - qd_jet[3];
  if (!detail::InOpenUnitInterval(t0)) return 2;
  const Scalar t1 = Scalar(2.5e-07)*sin(t0);
  u[0] = gains[0]*t1 - 1.0;
  u[1] = -t1;
  return 0;
}

template <typename Scalar>
RLFJ_GENERATED_NOINLINE void other(const Scalar* q, Scalar* u) {
  u[0] = q[0];
}
)";

FunctionRetarget TwoJoint() {
  FunctionRetarget r{"derivative", {}, {}};
  auto indexed = [](std::string name, int size) {
    return [name, size](int j) {
      if (j >= size) throw std::out_of_range(name + " index " + std::to_string(j));
      return name + "(" + std::to_string(j) + ")";
    };
  };
  r.inputs = {{"qd_jet", indexed("J", 10)}, {"q", indexed("Q", 2)}, {"gains", indexed("G", 1)}};
  r.outputs = {{"u", indexed("U", 2)}};
  return r;
}

TEST(RetargetGeneratedFunction, SameStatementsAtDoubleWithTheGivenAccesses) {
  EXPECT_EQ(RetargetGeneratedFunction(kHeader, TwoJoint()),
            "  using std::sin;\n"
            "  const double t0 = Q(1) - J(3);\n"
            "  if (!InOpenUnitInterval(t0)) return 2;\n"
            "  const double t1 = double(2.5e-07)*sin(t0);\n"
            "  U(0) = G(0)*t1 - 1.0;\n"
            "  U(1) = -t1;\n"
            "  return 0;\n");
}

TEST(RetargetGeneratedFunction, RefusesWhatTheEmitterDoesNotWrite) {
  auto fails = [](std::string header, const std::string& why) {
    try {
      RetargetGeneratedFunction(header, TwoJoint());
      ADD_FAILURE() << "accepted: " << header;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  const std::string h = kHeader;
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = h;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  fails(with("sin(t0)", "cos(t0)"), "unknown identifier 'cos'");      // a function not declared
  fails(with("q[1] - qd_jet[3]", "q[2]"), "Q index 2");               // outside the access's range
  fails(with("gains[0]*t1", "gains[0]*t7"), "unknown identifier 't7'");  // an undeclared temporary
  fails(with("  u[1] = -t1;", "  for (;;) {}"), "unrecognised statement");
  fails(with("  u[1] = -t1;", "  u[1] = \"-t1\";"), "unexpected character");
  fails(with("  u[1] = -t1;", "  x[1] = -t1;"), "unrecognised statement");  // not an output
  fails(with("derivative(", "derivative2("), "no generated function 'derivative'");
}

TEST(IsPortableIdentifier, CAndCxxIdentifiersThatAreNotKeywordsOrReserved) {
  for (const char* ok : {"imi2", "planar3", "theta_L_hat", "K_m_bar", "x2_hat"})
    EXPECT_TRUE(deploy::IsPortableIdentifier(ok)) << ok;
  for (const char* bad : {"", "2link", "a-b", "a b", "_x", "a__b", "int", "class", "restrict", "new", "é"})
    EXPECT_FALSE(deploy::IsPortableIdentifier(bad)) << bad;
}

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int RunRlfj(const std::string& args, std::string* err) {
  const fs::path log = fs::temp_directory_path() / ("rlfj_export_test_" + std::to_string(::getpid()) + ".err");
  const int rc = std::system((std::string(RLFJ_EXE) + " " + args + " >/dev/null 2>" + log.string()).c_str());
  *err = ReadFile(log);
  fs::remove(log);
  return WEXITSTATUS(rc);
}

TEST(RenderExport, FilesAreDeterministicAndTheCommandWritesThem) {
  const auto a = deploy::RenderExport("imi2", "ofb", "scenarios/ofb_imi2.yaml");
  const auto b = deploy::RenderExport("imi2", "ofb", "scenarios/ofb_imi2.yaml");
  EXPECT_EQ(a, b);
  std::vector<std::string> names;
  for (const auto& [name, text] : a) names.push_back(name);
  EXPECT_EQ(names, (std::vector<std::string>{"export.json", "imi2_ofb.cpp", "imi2_ofb.h", "imi2_ofb.hpp"}));

  const fs::path dir = fs::temp_directory_path() / ("rlfj_export_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::string err;
  ASSERT_EQ(RunRlfj("export controller imi2 --controller ofb --scenario scenarios/ofb_imi2.yaml -o " + dir.string(), &err),
            0)
      << err;
  for (const auto& [name, text] : a) EXPECT_EQ(ReadFile(dir / name), text) << name;
  // An export replaces an export; anything else only with --force.
  EXPECT_EQ(RunRlfj("export controller imi2 --controller psfb -o " + dir.string(), &err), 0) << err;
  EXPECT_TRUE(fs::exists(dir / "imi2_psfb.h"));
  EXPECT_FALSE(fs::exists(dir / "imi2_ofb.h"));
  const fs::path other = dir / "not_an_export";
  fs::create_directories(other);
  EXPECT_EQ(RunRlfj("export controller imi2 --controller psfb -o " + other.string(), &err), 1);
  EXPECT_NE(err.find("not written by rlfj export"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(other / "imi2_psfb.h"));
  fs::remove_all(dir);
}

TEST(RenderExport, EveryGeneratedControllerOfThisBuildExports) {
  int exported = 0;
  for (const RobotModel& r : Robots())
    for (const char* controller : {"psfb", "emk", "ofb"}) {
      if (!(std::string(controller) == "ofb" ? r.ofb : r.psfb).available) continue;
      const auto files = deploy::RenderExport(r.name, controller, "");
      EXPECT_EQ(files.size(), 4u) << r.name << " " << controller;
      ++exported;
    }
  EXPECT_GE(exported, 12);  // imi2, imi2_printed, planar3, spong1: psfb, emk, ofb
}

TEST(RenderExport, IncludesNothingButItsOwnHeaderAndCmath) {
  for (const char* controller : {"psfb", "emk", "ofb"}) {
    const auto files = deploy::RenderExport("imi2", controller, "");
    const std::string base = std::string("imi2_") + controller;
    const std::regex include(R"(#\s*include\s*(\S+))");
    auto includes = [&](const std::string& text) {
      std::vector<std::string> v;
      for (auto it = std::sregex_iterator(text.begin(), text.end(), include); it != std::sregex_iterator(); ++it)
        v.push_back((*it)[1]);
      return v;
    };
    EXPECT_EQ(includes(files.at(base + ".cpp")), (std::vector<std::string>{"\"" + base + ".h\"", "<cmath>"}));
    EXPECT_EQ(includes(files.at(base + ".hpp")), (std::vector<std::string>{"\"" + base + ".h\""}));
    EXPECT_TRUE(includes(files.at(base + ".h")).empty());
    for (const char* word : {"new ", "malloc", "throw", "printf", "std::vector", "static_cast<void*>"})
      EXPECT_EQ(files.at(base + ".cpp").find(word), std::string::npos) << word;
  }
}

TEST(RenderExport, DefaultGainsWithoutAScenario) {
  const RobotModel& robot = FindRobot("imi2");
  const std::vector<double> emk = deploy::DescriptionGains(robot, "emk");
  const GeneratedControllerInfo& info = robot.Controller("psfb");
  const PsfbTruth truth = TruePsfbParameters(robot);
  auto block = [&](const std::vector<double>& g, const char* name) {
    const BlockInfo& b = GeneratedControllerInfo::Find(info.gain_blocks, name);
    return std::vector<double>(g.begin() + b.offset, g.begin() + b.offset + b.size());
  };
  EXPECT_EQ(block(emk, "Phi_v_hat0"), truth.Phi_v);
  EXPECT_EQ(block(emk, "theta_L_hat0"), truth.theta_L);
  EXPECT_EQ(block(emk, "Gamma_L"), std::vector<double>(6, 0.0));
  EXPECT_EQ(block(emk, "J_bar"), std::vector<double>{robot.J_bar});
  EXPECT_EQ(block(emk, "k"), std::vector<double>(2, 0.0));
  const std::vector<double> ofb = deploy::DescriptionGains(robot, "ofb");
  const BlockInfo& K_m = GeneratedControllerInfo::Find(robot.Controller("ofb").gain_blocks, "K_m");
  EXPECT_EQ(std::vector<double>(ofb.begin() + K_m.offset, ofb.begin() + K_m.offset + 2), robot.K_m);
}

TEST(RenderExport, UserTextInCommentsCannotEndThem) {
  // A scenario path with "*/" and "??/" in it reaches only a comment, defused.
  const fs::path top = fs::temp_directory_path() / ("rlfj_export_test_" + std::to_string(::getpid()) + "*");
  const fs::path dir = top / "??";  // the path holds "*/" and the trigraph "??/"
  fs::create_directories(dir);
  const fs::path scenario = dir / "s.yaml";
  fs::copy_file("scenarios/ofb_imi2.yaml", scenario, fs::copy_options::overwrite_existing);
  const auto files = deploy::RenderExport("imi2", "ofb", scenario.string());
  for (const char* name : {"imi2_ofb.h", "imi2_ofb.cpp"}) {
    const std::string& text = files.at(name);
    size_t opens = 0, closes = 0;
    for (size_t p = text.find("/*"); p != std::string::npos; p = text.find("/*", p + 2)) ++opens;
    for (size_t p = text.find("*/"); p != std::string::npos; p = text.find("*/", p + 2)) ++closes;
    EXPECT_EQ(opens, closes) << name;
    EXPECT_EQ(text.find("??"), std::string::npos) << name;
  }
  fs::remove_all(top);
}

TEST(RenderExport, BadInputNamesFileLineAndKey) {
  auto input_error = [](const std::string& robot, const std::string& controller, const std::string& scenario,
                        const std::string& want) {
    try {
      deploy::RenderExport(robot, controller, scenario);
      ADD_FAILURE() << "accepted " << robot << " " << controller << " " << scenario;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
    }
  };
  input_error("planar3", "psfb", "scenarios/paper_imi2.yaml", "scenarios/paper_imi2.yaml:23: 'robot'");
  input_error("imi2", "ofb", "scenarios/paper_imi2.yaml", "scenarios/paper_imi2.yaml:25: 'controller.name'");
  input_error("imi2", "", "scenarios/rigid_pd_imi2.yaml", "controller.name");
  // (Every built-in robot ships PSFB and OFB since the 6/7-DOF arms got theirs,
  // so a model-only robot is only reachable as a loadable module.)
  input_error("nosuchrobot", "psfb", "", "unknown robot");
  input_error("imi2", "", "", "--controller");
  std::string err;
  EXPECT_EQ(RunRlfj("export controller planar3 --controller psfb --scenario scenarios/paper_imi2.yaml -o /tmp/x", &err), 2);
  EXPECT_NE(err.find("scenarios/paper_imi2.yaml:23: 'robot'"), std::string::npos) << err;
}

}  // namespace
}  // namespace rlfj
