// The generated output-feedback controller (Section 5, docs/ofb.md): its
// identities, that it never reads q_m, its Lyapunov function V5 (94) and
// condition (97), and that it tracks the paper's trajectory on imi2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "codegen/description.h"
#include "codegen/model.h"
#include "codegen/ofb.h"
#include "runtime/generated_controller.h"
#include "runtime/psfb_gains.h"
#include "runtime/robot_model.h"
#include "runtime/scenario.h"
#include "runtime/scenario_gains.h"
#include "runtime/simulator.h"
#include "tests/tracking_tail.h"
#include "verify/controller_checks.h"
#include "verify/gain_analysis.h"
#include "verify/ofb_lyapunov.h"

namespace rlfj {
using namespace rlfj::verify;  // verify/
using namespace rlfj::codegen;  // codegen/
namespace {

class OfbIdentities : public ::testing::TestWithParam<const char*> {};

TEST_P(OfbIdentities, EveryDerivedIdentityHoldsAlongTheClosedLoop) {
  ControllerCheckOptions options;
  options.kind = "ofb";
  options.points = 100;
  const VerifyReport report = VerifyController(FindRobot(GetParam()), options);
  EXPECT_TRUE(report.passed()) << FormatReport(report);
  EXPECT_EQ(report.checks.size(), 21u);  // 10 identities by complex step and FD, the observer's J x̃̇2 directly
}

INSTANTIATE_TEST_SUITE_P(Robots, OfbIdentities,
                         ::testing::Values("imi2", "spong1", "planar3", "puma560", "ur5e", "panda"),
                         [](const auto& info) { return std::string(info.param); });

TEST(OfbDerivation, RejectsAControllerThatUsesTheActuatorPosition) {
  const PlantDescription d = LoadDescription(std::string(RLFJ_SOURCE_DIR) + "/robots/imi2.yaml");
  SymbolicModel m = BuildModel(d);
  try {
    DeriveOfb(m, {.eta_L_from_q_m = true});
    FAIL() << "the implementability proof accepted eta_L = q_md - q_m";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'qm1', the actuator position q_m, which output feedback does not measure"),
              std::string::npos)
        << e.what();
  }
  SymbolicModel ok = BuildModel(d);
  EXPECT_NO_THROW(DeriveOfb(ok));
}

// Output feedback: the q_m argument of the generated functions is never read.
TEST(GeneratedOfb, DoesNotReadTheActuatorPosition) {
  const RobotModel& r = FindRobot("imi2");
  const GeneratedControllerInfo& c = r.ofb;
  for (const ClosedLoopPoint& pt : RandomClosedLoopPoints(r, 20, 5, "ofb")) {
    const std::vector<double> other_q_m = {pt.q_m[0] + 0.7, pt.q_m[1] - 1.3}, nan_q_m(2, std::nan(""));
    std::vector<double> u(2), xd(c.num_states), I(c.num_intermediates);
    ASSERT_EQ(c.f.derivative(pt.jet.data(), pt.q.data(), pt.q_m.data(), pt.x.data(), pt.gains.data(), u.data(),
                             xd.data()),
              0);
    ASSERT_EQ(c.f.intermediates(pt.jet.data(), pt.q.data(), pt.q_m.data(), pt.x.data(), pt.gains.data(), I.data()), 0);
    for (const auto* qm : {&other_q_m, &nan_q_m}) {
      std::vector<double> u2(2), xd2(c.num_states), I2(c.num_intermediates);
      c.f.derivative(pt.jet.data(), pt.q.data(), qm->data(), pt.x.data(), pt.gains.data(), u2.data(), xd2.data());
      c.f.intermediates(pt.jet.data(), pt.q.data(), qm->data(), pt.x.data(), pt.gains.data(), I2.data());
      EXPECT_EQ(u, u2);
      EXPECT_EQ(xd, xd2);
      EXPECT_EQ(I, I2);
    }
  }
}

TEST(OfbGains, KnownActuatorParametersDefaultToTheDescription) {
  const RobotModel& r = FindRobot("imi2");
  const std::vector<double> packed = PackGains(
      r, "ofb",
      {{"k", {30}}, {"Psi", {0.1}}, {"alpha1", {1}}, {"alpha2", {3}}, {"alpha3", {1}}, {"k_s", {20}}, {"k_n7", {1e-3}},
       {"k_n8", {1e-7}}, {"Gamma", {0.1}}});
  const BlockInfo& J = GeneratedControllerInfo::Find(r.ofb.gain_blocks, "J");
  const BlockInfo& K = GeneratedControllerInfo::Find(r.ofb.gain_blocks, "K_m");
  const BlockInfo& ko = GeneratedControllerInfo::Find(r.ofb.gain_blocks, "k_o");
  EXPECT_EQ(packed[J.offset + 0], 2.5);  // robots/imi2.yaml
  EXPECT_EQ(packed[K.offset + 1], 18.0);
  EXPECT_EQ(packed[ko.offset + 0], 150.0);  // unset: the paper's observer gain K_m
  EXPECT_EQ(packed[ko.offset + 1], 18.0);
  EXPECT_THROW(PackGains(r, "ofb", {{"k_L", {1}}}), std::invalid_argument);
}

// The observer gain enters x̂1 = ϱ − k_o e (88) and nothing else at a fixed
// state: changing k_o from K_m moves x̂1 by Δk_o e.
TEST(OfbGains, ObserverGainScalesTheErrorInTheEstimate) {
  const RobotModel& r = FindRobot("imi2");
  const GeneratedControllerInfo& c = r.ofb;
  const ClosedLoopPoint pt = RandomClosedLoopPoints(r, 1, 3, "ofb").front();
  const BlockInfo& ko = GeneratedControllerInfo::Find(c.gain_blocks, "k_o");
  const BlockInfo& x1 = GeneratedControllerInfo::Find(c.intermediate_blocks, "x1_hat");
  const BlockInfo& rho = GeneratedControllerInfo::Find(c.state_blocks, "rho");
  std::vector<double> gains = pt.gains, I(c.num_intermediates);
  for (int i = 0; i < 2; ++i) gains[ko.offset + i] = 0.5 + i;
  c.f.intermediates(pt.jet.data(), pt.q.data(), pt.q_m.data(), pt.x.data(), gains.data(), I.data());
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(I[x1.offset + i], pt.x[rho.offset + i] - (0.5 + i) * (pt.jet[i] - pt.q[i]), 1e-12) << i;
}

// Sets ϱ and x̂2 so that η_L = q_md − x̂1 = 0 and η_a = x_2d − x̂2 = 0, and the
// actuator at the observer's estimate (x̃ = 0; the controller does not read
// q_m): the states where the damping and observer terms of V̇5 vanish and the
// link-side bound — k against ζ1 — is what decides.
ClosedLoopPoint OnTheObserverTarget(const RobotModel& r, ClosedLoopPoint pt) {
  const GeneratedControllerInfo& c = r.ofb;
  auto I = [&](const char* name) { return GeneratedControllerInfo::Find(c.intermediate_blocks, name); };
  auto S = [&](const char* name) { return GeneratedControllerInfo::Find(c.state_blocks, name); };
  std::vector<double> inter(c.num_intermediates);
  c.f.intermediates(pt.jet.data(), pt.q.data(), pt.q_m.data(), pt.x.data(), pt.gains.data(), inter.data());
  for (int i = 0; i < r.dof; ++i) pt.x[S("rho").offset + i] += inter[I("eta_L").offset + i];  // x̂1 = ϱ − k_o e
  c.f.intermediates(pt.jet.data(), pt.q.data(), pt.q_m.data(), pt.x.data(), pt.gains.data(), inter.data());
  for (int i = 0; i < r.dof; ++i) {
    pt.x[S("x2_hat").offset + i] = inter[I("x_2d").offset + i];
    pt.q_m[i] = inter[I("x1_hat").offset + i];
    pt.q_m_dot[i] = pt.x[S("x2_hat").offset + i];
  }
  return pt;
}

TEST(OfbLyapunov, TheDerivativeOfV5IsTheSumOfTheAnalysisTerms) {
  for (const char* robot : {"imi2", "spong1", "planar3"}) {
    const LyapunovCheck check = CheckOfbLyapunov(FindRobot(robot), RandomClosedLoopPoints(FindRobot(robot), 50, 8, "ofb"));
    EXPECT_TRUE(check.report.passed()) << robot << "\n" << FormatLyapunovCheck(check);
    EXPECT_LT(check.report.checks.at(0).worst, 1e-9);
    std::printf("%s: dV5/dt identity worst %.3e\n", robot, check.report.checks.at(0).worst);
  }
}

// At the held equilibrium every error signal is rounding (V5 ~ 1e-28 on the
// ur5e at its scenario's start), and so are V̇5 and its terms, which then agree
// to a few digits only: such points are counted as at rest and not judged;
// a point 1e-6 rad away is judged, and holds.
TEST(OfbLyapunov, PointsAtRestToRoundingAreNotJudged) {
  const std::string path = "scenarios/ofb_ur5e_gravity_1khz.yaml";
  const ScenarioGains sg = ReadScenarioGains(path);
  const ClosedLoopPoint rest = RestPoint(*sg.robot, sg.packed, ScenarioRestConfiguration(path), "ofb");
  ClosedLoopPoint moved = rest;
  for (double& q : moved.q) q += 1e-6;
  const LyapunovCheck check = CheckOfbLyapunov(*sg.robot, {rest, moved});
  ASSERT_EQ(check.points.size(), 2u);
  EXPECT_TRUE(check.points[0].at_rest);
  EXPECT_FALSE(check.points[1].at_rest);
  const CheckResult& identity = check.report.checks.at(0);
  EXPECT_EQ(identity.points, 1);
  EXPECT_TRUE(identity.passed) << FormatLyapunovCheck(check);
  EXPECT_NE(identity.detail.find("1 point(s) at rest"), std::string::npos) << identity.detail;
}

// Gains that satisfy (97) with ζ1 and m1 measured at the points: there
// V̇5 ≤ −β‖z‖² must hold at every point (docs/ofb.md, section 5).
TEST(OfbLyapunov, DecreasesWhereTheGainConditionHolds) {
  const RobotModel& r = FindRobot("imi2");
  const auto gains = [&](double k, double psi = 1) {
    return PackGains(r, "ofb",
                     {{"k", {k}}, {"Psi", {psi}}, {"alpha1", {1}}, {"alpha2", {1}}, {"alpha3", {1}}, {"k_s", {1}},
                      {"k_n7", {4}}, {"k_n8", {4}}, {"Gamma", {0.5}}});
  };
  std::vector<ClosedLoopPoint> pts = RandomClosedLoopPoints(r, 40, 11, "ofb");
  // ζ1 of (26) is measured at the points; on the observer target it depends on
  // k through q_m = x̂1, so k of (29) is refined until the measured ζ1 fits.
  double k = 1;
  LyapunovCheck check;
  for (int iteration = 0; iteration < 4; ++iteration) {
    std::vector<ClosedLoopPoint> at_k;
    for (const ClosedLoopPoint& pt : pts) at_k.push_back(OnTheObserverTarget(r, WithGains(r, pt, gains(k))));
    check = CheckOfbLyapunov(r, at_k, false, /*identity=*/false);  // see TheDerivativeOfV5Is...
    if (check.condition.holds) break;
    k = 1.01 * (1 + 4 * check.condition.zeta1 * check.condition.zeta1) / check.condition.m1;  // k_n1 = 4
  }
  ASSERT_TRUE(check.condition.holds) << FormatLyapunovCheck(check);
  EXPECT_GT(check.condition.beta, 0.2);  // 1 − 1/4 − 1/4 − 1/(α2 k_n1) with k_n1 ≥ 4
  EXPECT_TRUE(check.report.passed()) << FormatLyapunovCheck(check);
  ASSERT_EQ(check.report.checks.size(), 1u);
  double slowest = INFINITY;
  for (const LyapunovPoint& lp : check.points) {
    EXPECT_LT(lp.V_dot_terms, 0);
    slowest = std::min(slowest, -lp.V_dot_terms / lp.z2);
  }
  std::printf("beta %.4f, slowest decay -dV5/dt / |z|^2 = %.4f\n", check.condition.beta, slowest);
  EXPECT_GE(slowest, check.condition.beta);
  // With k and Ψ far from (97) the same kind of states are not all
  // decreasing: the condition is what makes the difference here.
  std::vector<ClosedLoopPoint> low_k;
  for (const ClosedLoopPoint& pt : pts) low_k.push_back(OnTheObserverTarget(r, WithGains(r, pt, gains(0.05, 0.01))));
  std::printf("k = %.4g: zeta1 %.4g, beta %.4f\n", k, check.condition.zeta1, check.condition.beta);
  const LyapunovCheck low = CheckOfbLyapunov(r, low_k);
  EXPECT_FALSE(low.condition.holds);
  int increasing = 0;
  for (const LyapunovPoint& lp : low.points) increasing += lp.V_dot_terms > 0;
  std::printf("k = 0.05: dV5/dt > 0 at %d of %zu points\n", increasing, low.points.size());
  EXPECT_GT(increasing, 0);
}

// Tracking: within Table I's errors (0.09° / 0.25°) and at the torque the
// trajectory itself requires (exact inverse dynamics, runtime/feedforward.h),
// in continuous time and sampled at 2.5 kHz (unquantised: with the 20000-count
// encoders the OFB's torque chatters, see README).
TEST(OfbImi2, TracksThePapersTrajectoryContinuousAndSampled) {
  for (const bool sampled : {false, true}) {
    Scenario s = LoadScenario("scenarios/ofb_imi2.yaml");
    s.options.mode = sampled ? SimulationMode::kSampledData : SimulationMode::kContinuous;
    s.options.measurement.link_counts_per_rev = 0;
    s.options.t_final = sampled ? 30 : 60;
    const Tail tail = RunTail(s, 5);
    ASSERT_TRUE(tail.ok) << tail.message;
    EXPECT_LT(tail.e[0], 0.09) << "sampled " << sampled;
    EXPECT_LT(tail.e[1], 0.25) << "sampled " << sampled;
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(tail.u[i], tail.u_ff[i], 0.02 * tail.u_ff[i]) << "link " << i + 1;
  }
}

}  // namespace
}  // namespace rlfj
