// Scenario files: the shipped scenario loads as described, and every kind of
// bad input is reported with the file, the line and the key.
#include "runtime/scenario.h"

#include <gtest/gtest.h>

#include <string>

#include "core/input_error.h"
#include "runtime/rigid_pd.h"

namespace rlfj {
namespace {

TEST(ScenarioTest, ShippedRigidPdImi2Loads) {
  const Scenario s = LoadScenario("scenarios/rigid_pd_imi2.yaml");
  EXPECT_EQ(s.name, "rigid_pd_imi2");
  EXPECT_EQ(s.robot->name, "imi2");
  EXPECT_EQ(s.controller_name, "rigid_pd");
  EXPECT_EQ(s.trajectory_type, "smooth_start_chirp");
  EXPECT_EQ(s.options.mode, SimulationMode::kContinuous);
  EXPECT_DOUBLE_EQ(s.options.t_final, 60.0);
  EXPECT_DOUBLE_EQ(s.options.rtol, 1e-10);
  EXPECT_DOUBLE_EQ(s.options.output_interval, 0.01);
  EXPECT_EQ(s.plant.K_m, (std::vector<double>{150, 18}));
  const auto* pd = dynamic_cast<const RigidPdController*>(s.controller.get());
  ASSERT_NE(pd, nullptr);
  EXPECT_EQ(pd->gains().K_p, (std::vector<double>{400, 40}));
  EXPECT_EQ(pd->gains().feedforward, RigidPdFeedforward::kRigid);
}

const char* kGood = R"(robot: imi2
controller:
  name: rigid_pd
  gains: {K_p: [400, 40], K_d: [60, 4]}
trajectory: {type: smooth_start_envelope}
duration: 5
)";

TEST(ScenarioTest, InterSampleMethodChoices) {
  const std::pair<const char*, InterSampleMethod> choices[] = {{"adams", InterSampleMethod::kAdamsFixedPoint},
                                                               {"bdf", InterSampleMethod::kBdfNewton},
                                                               {"erk", InterSampleMethod::kExplicitRungeKutta},
                                                               {"auto", InterSampleMethod::kAuto}};
  for (const auto& [word, method] : choices) {
    const Scenario s = ParseScenario(std::string(kGood) + "mode: sampled\ninter_sample_method: " + word + "\n", "m.yaml");
    EXPECT_EQ(s.options.inter_sample_method, method) << word;
  }
  EXPECT_TRUE(ParseScenario(std::string(kGood) + "tolerances: {stability_limit_detection: true}\n", "m.yaml")
                  .options.stability_limit_detection);
  EXPECT_FALSE(ParseScenario(kGood, "m.yaml").options.stability_limit_detection) << "off by default";
  EXPECT_EQ(ParseScenario(std::string(kGood) + "mode: sampled\n", "m.yaml").options.inter_sample_method,
            InterSampleMethod::kAdamsFixedPoint)
      << "the default";
}

TEST(ScenarioTest, DefaultsAndOverrides) {
  const Scenario s = ParseScenario(std::string(kGood) + R"(mode: sampled
sample_rate: 1000
controller_discretisation: exact
inter_sample_method: bdf
measurement: {link_counts_per_rev: 4000, motor_noise_std: 1e-4, seed: 3}
torque_limit: 30
plant: {theta: {t4: 0.9}, K_m: [160, 20]}
initial_state: {q: [0.1, -0.1]}
tolerances: {rtol: 1e-8, atol: 1e-9, max_steps: 1000}
outputs: {log_rate: 50, steady_state_window: 2, plots: false}
)",
                                   "mem.yaml");
  EXPECT_EQ(s.name, "mem");
  EXPECT_EQ(s.options.mode, SimulationMode::kSampledData);
  EXPECT_DOUBLE_EQ(s.options.sample_rate, 1000);
  EXPECT_EQ(s.options.discretisation, ControllerDiscretisation::kExact);
  EXPECT_EQ(s.options.inter_sample_method, InterSampleMethod::kBdfNewton);
  EXPECT_DOUBLE_EQ(s.options.measurement.link_counts_per_rev, 4000);
  EXPECT_DOUBLE_EQ(s.options.measurement.motor_counts_per_rev, 0);  // default: the paper gives no resolver resolution
  EXPECT_DOUBLE_EQ(s.options.measurement.motor_noise_std, 1e-4);
  EXPECT_EQ(s.options.measurement.noise_seed, 3u);
  EXPECT_EQ(s.options.torque_limit, (std::vector<double>{30, 30}));
  EXPECT_DOUBLE_EQ(s.plant.theta[3], 0.9);
  EXPECT_DOUBLE_EQ(s.plant.theta[0], 5.68);
  EXPECT_EQ(s.plant.K_m, (std::vector<double>{160, 20}));
  EXPECT_EQ(s.overridden, (std::vector<std::string>{"theta.t4", "K_m"}));
  EXPECT_EQ(s.initial.q, (std::vector<double>{0.1, -0.1}));
  EXPECT_TRUE(s.initial.q_m.empty());
  EXPECT_DOUBLE_EQ(s.options.rtol, 1e-8);
  EXPECT_EQ(s.options.max_steps, 1000);
  EXPECT_DOUBLE_EQ(s.options.output_interval, 0.02);
  EXPECT_DOUBLE_EQ(s.steady_state_window, 2);
  EXPECT_FALSE(s.plots);
}

struct BadCase {
  const char* what;
  std::string text;
  int line;
  std::string key;
  std::string message_part;
};

TEST(ScenarioTest, BadInputNamesFileLineAndKey) {
  const std::string g = kGood;
  const BadCase cases[] = {
      {"unknown top-level key", g + "durration: 5\n", 7, "durration", "unknown key"},
      {"unknown gain", "robot: imi2\ncontroller:\n  name: rigid_pd\n  gains: {K_p: 1, K_d: 1, K_i: 3}\n"
                       "trajectory: {type: fourier}\nduration: 1\n",
       4, "controller.gains.K_i", "unknown key"},
      {"gain vector of the wrong length", "robot: imi2\ncontroller:\n  name: rigid_pd\n  gains:\n    K_p: [1, 2, 3]\n"
                                          "    K_d: 1\ntrajectory: {type: fourier}\nduration: 1\n",
       5, "controller.gains.K_p", "expected 2 numbers"},
      {"negative gain", "robot: imi2\ncontroller:\n  name: rigid_pd\n  gains:\n    K_p: [1, -2]\n    K_d: 1\n",
       5, "controller.gains.K_p[1]", "positive"},
      {"bad feedforward", "robot: imi2\ncontroller:\n  name: rigid_pd\n  gains:\n    K_p: 1\n    K_d: 1\n"
                          "    feedforward: perfect\n",
       7, "controller.gains.feedforward", "expected one of"},
      {"negative duration", "robot: imi2\ncontroller: {name: rigid_pd, gains: {K_p: 1, K_d: 1}}\n"
                            "trajectory: {type: smooth_start_chirp}\nduration: -5\n",
       4, "duration", "positive"},
      {"not a number", "robot: imi2\ncontroller: {name: rigid_pd, gains: {K_p: 1, K_d: 1}}\n"
                       "trajectory: {type: smooth_start_chirp}\nduration: 6O\n",
       4, "duration", "expected a finite number"},
      {"unknown mode", g + "mode: hybrid\n", 7, "mode", "expected one of"},
      {"sampled-only key in continuous mode", g + "sample_rate: 2500\n", 7, "sample_rate", "only allowed"},
      {"unknown robot", "robot: imi3\ncontroller: {name: rigid_pd}\n", 1, "robot", "unknown robot 'imi3'"},
      {"unknown controller", "robot: imi2\ncontroller:\n  name: psfb_v9\n  gains: {}\n", 3, "controller.name",
       "unknown controller 'psfb_v9'"},
      {"missing required key", "robot: imi2\ncontroller: {name: rigid_pd, gains: {K_p: 1, K_d: 1}}\nduration: 5\n", 1,
       "trajectory", "missing required key"},
      {"unknown trajectory type", "robot: imi2\ncontroller: {name: rigid_pd, gains: {K_p: 1, K_d: 1}}\n"
                                  "trajectory:\n  type: spline\nduration: 1\n",
       4, "trajectory.type", "expected one of"},
      {"bad expression", "robot: imi2\ncontroller: {name: rigid_pd, gains: {K_p: 1, K_d: 1}}\ntrajectory:\n"
                         "  type: expression\n  q_d:\n    - sin(t)\n    - cos(omega*t)\nduration: 1\n",
       7, "trajectory.q_d[1]", "undefined symbol 'omega'"},
      {"unknown parameter override", g + "plant:\n  theta: {t9: 1}\n", 8, "plant.theta.t9", "unknown key"},
      {"non-positive override", g + "plant:\n  J: [2.5, 0]\n", 8, "plant.J[1]", "positive"},
      {"atol of the wrong length", g + "tolerances:\n  atol: [1e-10, 1e-10]\n", 8, "tolerances.atol",
       "one per integrated state"},
      {"bad measurement key", g + "mode: sampled\nmeasurement:\n  link_counts: 20000\n", 9, "measurement.link_counts",
       "unknown key"},
      {"bad discretisation", g + "mode: sampled\ncontroller_discretisation: tustin\n", 8, "controller_discretisation",
       "expected one of"},
      {"bad inter-sample method", g + "mode: sampled\ninter_sample_method: rk4\n", 8, "inter_sample_method",
       "expected one of"},
      {"stability-limit detection not a bool", g + "tolerances:\n  stability_limit_detection: maybe\n", 8,
       "tolerances.stability_limit_detection", "expected true or false"},
      {"inter-sample method in continuous mode", g + "inter_sample_method: adams\n", 7, "inter_sample_method",
       "only allowed"},
      {"malformed YAML", "robot: imi2\ncontroller: {name: [\n", 3, "", "malformed YAML"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.what);
    try {
      ParseScenario(c.text, "bad.yaml");
      ADD_FAILURE() << "no InputError for: " << c.what;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "bad.yaml");
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_EQ(e.key(), c.key) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.message_part), std::string::npos) << e.what();
    }
  }
}

TEST(ScenarioTest, MissingFileIsAnInputError) {
  EXPECT_THROW(LoadScenario("scenarios/does_not_exist.yaml"), InputError);
}

}  // namespace
}  // namespace rlfj
