// Reference values for reports (identify/reference_values.h).
#include "identify/reference_values.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/input_error.h"
#include "excitation_logs.h"

namespace rlfj::identify {
namespace {

using testing::TempDir;

TEST(ReferenceValues, DescriptionValues) {
  const ReferenceValues r = DescriptionReference(FindRobot("imi2"));
  EXPECT_EQ(r.x.size(), 11);
  EXPECT_DOUBLE_EQ(r.x[0], 5.68);
  EXPECT_DOUBLE_EQ(r.x[5], 2.5);  // J1
  EXPECT_DOUBLE_EQ(r.x[8], 0.8);  // B2
  EXPECT_DOUBLE_EQ(r.x[10], 18);  // K_m2
  EXPECT_NE(r.source.find("robots/imi2.yaml"), std::string::npos);
}

TEST(ReferenceValues, ThePlantOfTheRunIncludingOverrides) {
  const TempDir tmp("reference_meta");
  const std::string dir = tmp.path();
  EXPECT_FALSE(RunFolderReference(FindRobot("imi2"), dir + "/log.csv").has_value());
  std::ofstream(dir + "/meta.json") << R"({"robot": {"name": "imi2"},
    "plant": {"theta": {"t1": 5.68, "t2": 0.43, "t3": 0.1, "t4": 0.8, "t5": 0.1},
              "J": [2.5, 0.2], "B": [1.3, 0.8], "K_m": [150, 20], "overridden": ["theta.t4", "K_m"]}})";
  const auto r = RunFolderReference(FindRobot("imi2"), dir + "/log.csv");
  ASSERT_TRUE(r.has_value());
  EXPECT_DOUBLE_EQ(r->x[3], 0.8);
  EXPECT_DOUBLE_EQ(r->x[10], 20);
  EXPECT_NE(r->source.find("meta.json"), std::string::npos);
}

TEST(ReferenceValues, MismatchedOrBrokenMetaJsonIsAnInputError) {
  const TempDir tmp("reference_bad");
  const std::string dir = tmp.path();
  auto key_of = [&](const std::string& text) {
    std::ofstream(dir + "/meta.json") << text;
    try {
      RunFolderReference(FindRobot("imi2"), dir + "/log.csv");
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), dir + "/meta.json");
      return e.key();
    }
    return std::string("no error");
  };
  EXPECT_EQ(key_of(R"({"robot": {"name": "spong1"}, "plant": {}})"), "robot.name");
  EXPECT_EQ(key_of(R"({"robot": {"name": "imi2"}, "plant": {"theta": {"t1": 1}}})"), "plant.theta.t2");
  EXPECT_EQ(key_of(R"({"robot": {"name": "imi2"}, "plant": {"theta": {"t1": 1, "t2": 1, "t3": 1, "t4": 1, "t5": 1},
      "J": [1], "B": [1, 1], "K_m": [1, 1]}})"),
            "plant.J");
  EXPECT_EQ(key_of("not json"), "");
}

}  // namespace
}  // namespace rlfj::identify
