// `rlfj identify` end to end: rlfj simulate writes the excitation log of the
// shipped scenario, rlfj identify writes the report; exit codes for bad
// input and for a non-empty report folder.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "excitation_logs.h"

namespace rlfj {
namespace {

// Runs a shell command; returns its exit code and its stderr in *err.
int RunCommand(const std::string& command, std::string* err = nullptr) {
  const testing::TempDir tmp("identify_cmd_err");
  const std::string err_file = tmp.path() + "/stderr";
  const int status = std::system((command + " > /dev/null 2> " + err_file).c_str());
  if (err) {
    std::ifstream in(err_file);
    std::stringstream s;
    s << in.rdbuf();
    *err = s.str();
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(IdentifyCommand, IdentifiesTheShippedExcitationScenario) {
  const testing::TempDir tmp("identify_cmd");
  const std::string dir = tmp.path();
  ASSERT_EQ(
      RunCommand(std::string(RLFJ_EXE) + " simulate scenarios/excitation_imi2.yaml --no-plots -o " + dir + "/run"), 0);
  const std::string report = dir + "/run/identification";
  ASSERT_EQ(RunCommand(std::string(RLFJ_EXE) + " identify " + dir + "/run/log.csv --robot imi2 -o " + report), 0);
  std::ifstream in(report + "/report.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_NE(j["reference"].get<std::string>().find("meta.json"), std::string::npos);
  // The scenario's plant is the description's (no overrides): truth in robots/imi2.yaml.
  const std::map<std::string, double> truth = {{"b1", 5.68}, {"b2", 0.43},  {"b3", 0.1}, {"b4", 0.7},
                                               {"b5", 0.1},  {"J1", 2.5},   {"J2", 0.2}, {"B1", 1.3},
                                               {"B2", 0.8},  {"K_m1", 150}, {"K_m2", 18}};
  ASSERT_EQ(j["parameters"].size(), truth.size());
  for (const auto& p : j["parameters"]) {
    const double t = truth.at(p["name"].get<std::string>());
    EXPECT_NEAR(p["identified"].get<double>(), t, 0.01 * t) << p["name"];
  }
  std::string err;
  EXPECT_EQ(RunCommand(std::string(RLFJ_EXE) + " identify " + dir + "/run/log.csv --robot imi2 -o " + report, &err), 1);
  EXPECT_NE(err.find("not empty"), std::string::npos) << err;
  EXPECT_EQ(RunCommand(std::string(RLFJ_EXE) + " identify " + dir + "/run/log.csv --robot imi2 --force -o " + report),
            0);
}

TEST(IdentifyCommand, BadLogsExitWithTwoAndNameTheLine) {
  const testing::TempDir tmp("identify_cmd_bad");
  const std::string dir = tmp.path();
  {
    std::ofstream log(dir + "/log.csv");
    log << "t,q1,q2,q_m1,q_m2,u1,u2\n";
    for (int k = 0; k < 50; ++k) log << 0.01 * k << ",0,0,0," << (k == 30 ? "nan" : "0") << ",0,0\n";
  }
  std::string err;
  EXPECT_EQ(RunCommand(std::string(RLFJ_EXE) + " identify " + dir + "/log.csv --robot imi2 -o " + dir + "/out", &err),
            2);
  EXPECT_NE(err.find(dir + "/log.csv:32: 'q_m2'"), std::string::npos) << err;
  EXPECT_EQ(RunCommand(std::string(RLFJ_EXE) + " identify " + dir + "/log.csv --robot nosuch -o " + dir + "/out", &err),
            1);
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
}

}  // namespace
}  // namespace rlfj
