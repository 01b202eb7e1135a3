// The stabilising Table II variant (scenarios/paper_imi2_variant_continuous.yaml)
// with its per-state atol (1e-9 on the velocities): over its first 0.2 s it
// stays within the integration error of a run at rtol = atol = 1e-12 on every
// state (docs/simulation.md, "Stiff continuous runs": 2.3e-10 rad in q, q_m
// and 1.3e-8 in the velocities over 0.5 s), and it takes far fewer steps than
// that tight run.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "runtime/plant.h"
#include "runtime/scenario.h"
#include "runtime/simulator.h"

namespace rlfj {
namespace {

struct Rows final : public SimulationObserver {
  void Begin(const std::vector<std::string>& c) override { columns = c; }
  void Row(const std::vector<double>& v) override { rows.push_back(v); }
  int Find(const std::string& name) const {
    for (size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

TEST(StiffVariant, VelocityAtolStaysWithinTheTightReference) {
  Scenario s = LoadScenario("scenarios/paper_imi2_variant_continuous.yaml");
  ASSERT_EQ(s.options.atol.size(), 48u) << "the scenario's per-state atol";
  EXPECT_EQ(s.options.atol[2], 1e-9);   // q̇1
  EXPECT_EQ(s.options.atol[0], 1e-10);  // q1
  s.options.t_final = 0.2;
  const Plant plant(*s.robot, s.plant);
  Rows run, tight;
  const SimulationResult r = Simulate(plant, *s.controller, *s.trajectory, s.initial, s.options, &run);
  ASSERT_TRUE(r.ok);
  SimulationOptions t = s.options;
  t.rtol = 1e-12;
  t.atol = {1e-12};
  const SimulationResult rt = Simulate(plant, *s.controller, *s.trajectory, s.initial, t, &tight);
  ASSERT_TRUE(rt.ok);
  ASSERT_EQ(run.rows.size(), tight.rows.size());
  auto worst = [&](const std::vector<std::string>& names) {
    double w = 0;
    for (const std::string& n : names) {
      const int c = run.Find(n);
      for (size_t k = 0; k < run.rows.size(); ++k) w = std::max(w, std::abs(run.rows[k][c] - tight.rows[k][c]));
    }
    return w;
  };
  // A tolerance of 1e-9 on states of size ~1 allows a drift of that order.
  EXPECT_LT(worst({"q1", "q2", "q_m1", "q_m2"}), 1e-9);
  EXPECT_LT(worst({"qdot1", "qdot2", "q_mdot1", "q_mdot2"}), 1e-7);
  EXPECT_LT(r.stats.steps, rt.stats.steps);
}

}  // namespace
}  // namespace rlfj
