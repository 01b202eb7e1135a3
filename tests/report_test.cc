// report.md / report.json (identify/report.h): contents, relative errors,
// adaptive columns, atomic writes and the non-empty-folder rule.
#include "identify/report.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "excitation_logs.h"
#include "runtime/psfb_gains.h"

namespace rlfj::identify {
namespace {

using testing::TempDir;

// A report of imi2 with made-up identified values (truth × 1.01) and an
// adaptive log whose θ̂_L is the truth × 0.9, θ̂_f the truth and Φ̂_v the
// truth × 1.1 (so K̂_mi Φ̂_v,i = 0.99 θ_b).
struct Fixture {
  Fixture() : robot(FindRobot("imi2")) {
    log.file = "run/log.csv";
    log.t = {0, 0.5, 1};
    log.sample_period = 0.5;
    log.time_column = "t";
    log.q = log.q_m = log.u = Eigen::MatrixXd::Zero(3, 2);
    log.q_columns = {"q1", "q2"}, log.q_m_columns = {"q_m1", "q_m2"}, log.u_columns = {"u1", "u2"};
    log.columns = {"t"};
    log.last_row = {1};
    const PsfbTruth truth = TruePsfbParameters(robot);
    for (int k = 0; k < 6; ++k) {
      log.columns.push_back("theta_L_hat[" + std::to_string(k) + "]");
      log.last_row.push_back(0.9 * truth.theta_L[static_cast<size_t>(k)]);
    }
    for (int k = 0; k < 6; ++k) {
      log.columns.push_back("theta_f_hat[" + std::to_string(k) + "]");
      log.last_row.push_back(truth.theta_f[static_cast<size_t>(k)]);
    }
    for (int k = 0; k < 10; ++k) {
      log.columns.push_back("Phi_v_hat[" + std::to_string(k) + "]");
      log.last_row.push_back(1.1 * truth.Phi_v[static_cast<size_t>(k)]);
    }
    signals.file = log.file;
    signals.sample_rate_hz = 2;
    signals.cutoff_hz = 0.5;
    signals.filter_order = 4;
    signals.decimation = 1;
    id.method = "idim-ls";
    id.layout = MakeLayout(robot);
    reference = DescriptionReference(robot);
    id.value = 1.01 * reference.x;
    id.std_dev = Eigen::VectorXd::Constant(11, 1e-3);
    id.at_bound.assign(11, false);
    id.at_bound[4] = true;
    id.condition_number = 12.5;
    id.residual_names = {"link 1", "link 2", "actuator 1", "actuator 2"};
    id.residual_rms = {0.1, 0.2, 0.3, 0.4};
    in.robot = &robot;
    in.log = &log;
    in.signals = &signals;
    in.result = &id;
    in.reference = reference;
    in.adaptive = ReadAdaptiveEstimates(log, robot.num_base_params);
    in.command = "rlfj identify run/log.csv --robot imi2";
  }
  const RobotModel& robot;
  ExperimentLog log;
  ProcessedSignals signals;
  Identification id;
  ReferenceValues reference;
  ReportInput in;
};

TEST(Report, JsonHasValuesReferencesRelativeErrorsAndAdaptiveEstimates) {
  Fixture f;
  const nlohmann::json j = ReportJson(f.in);
  EXPECT_EQ(j["robot"], "imi2");
  EXPECT_EQ(j["identification"]["condition_number"], 12.5);
  EXPECT_EQ(j["identification"]["residual_rms"]["actuator 2"], 0.4);
  ASSERT_EQ(j["parameters"].size(), 11u);
  const nlohmann::json& b1 = j["parameters"][0];
  EXPECT_EQ(b1["name"], "b1");
  EXPECT_EQ(b1["expression"], "t1");
  EXPECT_DOUBLE_EQ(b1["reference"].get<double>(), 5.68);
  EXPECT_NEAR(b1["relative_error"].get<double>(), 0.01, 1e-12);
  EXPECT_FALSE(b1.contains("adaptive_theta_L"));  // θ_b comes from Φ̂_v
  ASSERT_EQ(b1["adaptive_Phi_v"].size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(b1["adaptive_Phi_v"][i]["block"], i + 1);
    EXPECT_NEAR(b1["adaptive_Phi_v"][i]["value"].get<double>(), 0.99 * 5.68, 1e-12);
    EXPECT_NEAR(b1["adaptive_Phi_v"][i]["relative_error"].get<double>(), -0.01, 1e-12);
  }
  // Φ̂_v[7] is block 2's estimate of b3/K_m2 = 0.1/18.
  const nlohmann::json& phi7 = j["adaptive"]["Phi_v"][7];
  EXPECT_EQ(phi7["name"], "Phi_v_hat[7]");
  EXPECT_EQ(phi7["block"], 2);
  EXPECT_EQ(phi7["parameter"], "b3");
  EXPECT_NEAR(phi7["reference"].get<double>(), 0.1 / 18, 1e-15);
  EXPECT_NEAR(phi7["relative_error"].get<double>(), 0.1, 1e-12);
  EXPECT_FALSE(j["parameters"][5].contains("adaptive_Phi_v"));  // J1
  EXPECT_TRUE(j["parameters"][4]["at_bound"].get<bool>());
  const nlohmann::json& K_m2 = j["parameters"][10];
  EXPECT_EQ(K_m2["name"], "K_m2");
  EXPECT_DOUBLE_EQ(K_m2["adaptive_theta_L"].get<double>(), 0.9 * 18);
  EXPECT_NEAR(K_m2["adaptive_theta_L_relative_error"].get<double>(), -0.1, 1e-12);
  EXPECT_NEAR(K_m2["adaptive_theta_f"].get<double>(), 18, 1e-12);
  EXPECT_NEAR(K_m2["adaptive_theta_f_relative_error"].get<double>(), 0, 1e-12);
  EXPECT_FALSE(j.contains("idim_ls"));
}

TEST(Report, MarkdownTablesTheSame) {
  Fixture f;
  const std::string md = ReportMarkdown(f.in);
  EXPECT_NE(md.find("# Identification of imi2 (idim-ls)"), std::string::npos);
  EXPECT_NE(md.find("| b5 | t5 | 0.101 (at bound) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| K_m2 |  | 18.18 | 0.001 | 18 | +1 % | | | | | 16.2 | -10 % | 18 | +0 % |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| b1 | t1 | 5.7368 | 0.001 | 5.68 | +1 % | 5.6232 | -1 % | 5.6232 | -1 % | | | | |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| Phi_v_hat[7] | 2 | b3 | 0.00611111 | 0.00555556 | +10 % |"), std::string::npos) << md;
  EXPECT_NE(md.find("persistent excitation"), std::string::npos);
  f.in.adaptive.theta_b(0, 0) = -0.0;  // K̂_m1 < 0 times Φ̂_v = 0
  EXPECT_NE(ReportMarkdown(f.in).find("| b1 | t1 | 5.7368 | 0.001 | 5.68 | +1 % | 0 | -100 % |"), std::string::npos);
  f.in.adaptive = {};
  f.in.reference.reset();
  const std::string plain = ReportMarkdown(f.in);
  EXPECT_EQ(plain.find("adaptive θ̂_L"), std::string::npos);
  EXPECT_NE(plain.find("| b1 | t1 | 5.7368 | 0.001 | — | — |"), std::string::npos) << plain;
}

// The least-determined combinations are written in both files, in order.
TEST(Report, WeakestDirectionsAreListedByNameAndCoefficient) {
  Fixture f;
  f.id.weakest = {{2.5e-4, {"b5", "B2", "K_m2"}, {0.5, -0.5, 1}}, {0.02, {"b1"}, {-1}}};
  const nlohmann::json w = ReportJson(f.in)["identification"]["weakest_directions"];
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0]["relative_singular_value"], 2.5e-4);
  EXPECT_EQ(w[0]["parameters"], (std::vector<std::string>{"b5", "B2", "K_m2"}));
  EXPECT_EQ(w[0]["coefficients"], (std::vector<double>{0.5, -0.5, 1}));
  EXPECT_EQ(w[1]["parameters"], (std::vector<std::string>{"b1"}));
  const std::string md = ReportMarkdown(f.in);
  EXPECT_NE(md.find("0.00025: (+0.5 b5, -0.5 B2, +1 K_m2); 0.02: (-1 b1)"), std::string::npos) << md;
}

TEST(Report, WritesAtomicallyAndRefusesANonEmptyFolderWithoutForce) {
  Fixture f;
  const TempDir tmp("report_write");
  const std::string dir = tmp.path() + "/report";
  WriteReport(dir, f.in, false);
  EXPECT_TRUE(std::filesystem::exists(dir + "/report.md"));
  std::ifstream in(dir + "/report.json");
  EXPECT_EQ(nlohmann::json::parse(in)["robot"], "imi2");
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().extension() == ".tmp", false) << e.path();
  EXPECT_THROW(WriteReport(dir, f.in, false), std::runtime_error);
  std::ofstream(dir + "/notes.txt") << "mine";
  f.id.condition_number = 99;
  WriteReport(dir, f.in, true);
  std::ifstream again(dir + "/report.json");
  EXPECT_EQ(nlohmann::json::parse(again)["identification"]["condition_number"], 99);
  EXPECT_TRUE(std::filesystem::exists(dir + "/notes.txt"));
  std::ofstream(dir + "/file") << "x";
  EXPECT_THROW(WriteReport(dir + "/file", f.in, true), std::runtime_error);
}

}  // namespace
}  // namespace rlfj::identify
