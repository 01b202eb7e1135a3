// The CSV log reader (identify/log_reader.h): column styles, measured-column
// preference, hold detection, and every bad-input error with file, line and
// column.
#include "identify/log_reader.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/input_error.h"
#include "excitation_logs.h"

namespace rlfj::identify {
namespace {

using testing::TempDir;

// A two-joint log with `rows` rows at 100 Hz: q = t, q_m = 2t, u = 3t.
std::string Rows(int rows, int first = 0) {
  std::string s;
  for (int k = first; k < first + rows; ++k) {
    const double t = 0.01 * k;
    s += fmt::format("{},{},{},{},{},{},{}\n", t, t, -t, 2 * t, -2 * t, 3 * t, -3 * t);
  }
  return s;
}
const char* kHeader = "t,q1,q2,q_m1,q_m2,u1,u2\n";

std::string Write(const std::string& dir, const std::string& text, const std::string& name = "log.csv") {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

// The InputError of reading `text`, or a failure.
InputError ErrorOf(const std::string& text, const LogColumnSpec& spec = {}) {
  const TempDir tmp("log_reader_bad");
  const std::string path = Write(tmp.path(), text);
  try {
    ReadExperimentLog(path, 2, spec);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text.substr(0, 200);
  return InputError("", 0, "", "");
}

TEST(LogReader, ReadsTheSimulatorStyle) {
  const TempDir tmp("log_reader_ok");
  const std::string path = Write(tmp.path(), std::string(kHeader) + Rows(50));
  const ExperimentLog log = ReadExperimentLog(path, 2);
  EXPECT_EQ(log.samples(), 50);
  EXPECT_EQ(log.dof(), 2);
  EXPECT_NEAR(log.sample_period, 0.01, 1e-15);
  EXPECT_EQ(log.q_columns, (std::vector<std::string>{"q1", "q2"}));
  EXPECT_EQ(log.q_m_columns, (std::vector<std::string>{"q_m1", "q_m2"}));
  EXPECT_DOUBLE_EQ(log.q(10, 1), -0.1);
  EXPECT_DOUBLE_EQ(log.q_m(10, 0), 0.2);
  EXPECT_DOUBLE_EQ(log.u(49, 1), -3 * 0.49);
  EXPECT_EQ(log.zoh_period, 0.0);  // no u_cmd columns: not a sampled-data log
  EXPECT_EQ(log.last_row.size(), 7u);
  EXPECT_DOUBLE_EQ(log.last_row[0], 0.49);
}

TEST(LogReader, ReadsBracketStyleAndExplicitListsAndIgnoresOtherColumns) {
  std::string text = "time,pos[0],pos[1],mot_a,mot_b,tau[0],tau[1],note\n";
  for (int k = 0; k < 30; ++k) text += fmt::format("{},{},{},{},{},{},{},x\n", 0.5 * k, k, -k, 2 * k, -2 * k, 3, 4);
  const TempDir tmp("log_reader_styles");
  const std::string path = Write(tmp.path(), text);
  LogColumnSpec spec;
  spec.time = "time";
  spec.q = "pos";
  spec.q_m = "mot_a, mot_b";
  spec.u = "tau";
  const ExperimentLog log = ReadExperimentLog(path, 2, spec);
  EXPECT_EQ(log.q_columns, (std::vector<std::string>{"pos[0]", "pos[1]"}));
  EXPECT_EQ(log.q_m_columns, (std::vector<std::string>{"mot_a", "mot_b"}));
  EXPECT_DOUBLE_EQ(log.q(3, 1), -3);
  EXPECT_DOUBLE_EQ(log.q_m(3, 1), -6);
  EXPECT_DOUBLE_EQ(log.u(3, 1), 4);
  EXPECT_DOUBLE_EQ(log.sample_period, 0.5);
  EXPECT_TRUE(std::isnan(log.last_row.back()));  // "x": unused, not parsed
}

TEST(LogReader, PrefersTheMeasuredColumnsAndDetectsTheHoldFromMetaJson) {
  const TempDir tmp("log_reader_sampled");
  const std::string dir = tmp.path();
  std::string text = "t,q1,q2,q_m1,q_m2,u1,u2,q_meas1,q_meas2,q_m_meas1,q_m_meas2,u_cmd1,u_cmd2\n";
  for (int k = 0; k < 30; ++k) text += fmt::format("{},1,1,2,2,3,3,10,10,20,20,30,30\n", 0.01 * k);
  const std::string path = Write(dir, text);
  Write(dir, R"({"options": {"mode": "sampled", "sample_rate": 2500}})", "meta.json");
  const ExperimentLog log = ReadExperimentLog(path, 2);
  EXPECT_EQ(log.q_columns, (std::vector<std::string>{"q_meas1", "q_meas2"}));
  EXPECT_DOUBLE_EQ(log.q(0, 0), 10);
  EXPECT_DOUBLE_EQ(log.q_m(0, 1), 20);
  EXPECT_DOUBLE_EQ(log.u(0, 0), 3);  // applied, not commanded
  EXPECT_DOUBLE_EQ(log.zoh_period, 1.0 / 2500);
  LogColumnSpec exact;
  exact.q = "q";
  exact.zoh_period = 0;
  const ExperimentLog log2 = ReadExperimentLog(path, 2, exact);
  EXPECT_DOUBLE_EQ(log2.q(0, 0), 1);
  EXPECT_EQ(log2.zoh_period, 0.0);
}

TEST(LogReader, DropsAnIncompleteLastLineAndAShortFinalInterval) {
  std::string text = std::string(kHeader) + Rows(40) + "0.395,1,1,1,1,1,1\n" + "0.41,1,1";
  const TempDir tmp("log_reader_tail");
  const std::string path = Write(tmp.path(), text);
  const ExperimentLog log = ReadExperimentLog(path, 2);
  EXPECT_EQ(log.samples(), 40);
  EXPECT_EQ(log.dropped_trailing_rows, 2);
}

TEST(LogReader, MissingColumnsNameTheColumn) {
  const InputError e = ErrorOf("t,q1,q2,q_m1,u1,u2\n0,0,0,0,0,0\n");
  EXPECT_EQ(e.line(), 1);
  EXPECT_EQ(e.key(), "q_m2");
  EXPECT_NE(std::string(e.what()).find("motor position"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("t, q1, q2, q_m1, u1, u2"), std::string::npos) << e.what();
  EXPECT_EQ(ErrorOf("time,q1,q2,q_m1,q_m2,u1,u2\n").key(), "t");
  LogColumnSpec twice;
  twice.q_m = "q";
  EXPECT_NE(std::string(ErrorOf(std::string(kHeader) + Rows(30), twice).what()).find("two signals"), std::string::npos);
  LogColumnSpec list;
  list.u = "tau_a,tau_b";
  EXPECT_EQ(ErrorOf(std::string(kHeader) + Rows(30), list).key(), "tau_a,tau_b");
}

TEST(LogReader, TimeThatDoesNotIncreaseNamesTheLine) {
  const InputError e = ErrorOf(std::string(kHeader) + Rows(10) + Rows(10, 9) + Rows(10, 19));
  EXPECT_EQ(e.line(), 12);  // header, 10 rows, then t = 0.09 again
  EXPECT_EQ(e.key(), "t");
  EXPECT_NE(std::string(e.what()).find("does not increase"), std::string::npos) << e.what();
}

TEST(LogReader, NonUniformSamplingNamesTheLine) {
  const InputError e = ErrorOf(std::string(kHeader) + Rows(10) + Rows(20, 11));
  EXPECT_EQ(e.line(), 12);
  EXPECT_NE(std::string(e.what()).find("non-uniform"), std::string::npos) << e.what();
}

TEST(LogReader, NanRowsNameTheLineAndColumn) {
  const InputError e = ErrorOf(std::string(kHeader) + Rows(10) + "0.1,0.1,nan,0.2,0.2,0.3,0.3\n" + Rows(20, 11));
  EXPECT_EQ(e.line(), 12);
  EXPECT_EQ(e.key(), "q2");
  EXPECT_NE(std::string(e.what()).find("column 3"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("finite"), std::string::npos) << e.what();
  EXPECT_EQ(ErrorOf(std::string(kHeader) + Rows(3) + "0.03,0,0,0,0,inf,0\n" + Rows(30, 4)).key(), "u1");
}

TEST(LogReader, MalformedLinesNameTheLine) {
  const InputError number = ErrorOf(std::string(kHeader) + Rows(5) + "0.05,0.05,abc,0,0,0,0\n" + Rows(30, 6));
  EXPECT_EQ(number.line(), 7);
  EXPECT_EQ(number.key(), "q2");
  const InputError fields = ErrorOf(std::string(kHeader) + Rows(5) + "0.05,0.05\n" + Rows(30, 6));
  EXPECT_EQ(fields.line(), 7);
  EXPECT_NE(std::string(fields.what()).find("2 fields"), std::string::npos) << fields.what();
}

TEST(LogReader, TooFewSamplesAndEmptyFilesAreErrors) {
  const InputError few = ErrorOf(std::string(kHeader) + Rows(kMinLogSamples - 1));
  EXPECT_NE(std::string(few.what()).find("too few samples"), std::string::npos) << few.what();
  EXPECT_EQ(ErrorOf("").line(), 1);
  const TempDir tmp("log_reader_none");
  EXPECT_THROW(ReadExperimentLog(tmp.path() + "/missing.csv", 2), InputError);
}

}  // namespace
}  // namespace rlfj::identify
