// rlfj verify gains: condition (79) and the linearised closed loop, on the
// paper's Table II gains (scenarios/paper_imi2.yaml).
#include "verify/gain_analysis.h"
#include "verify/gain_tuning.h"
#include "verify/closed_loop.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include "runtime/scenario_gains.h"
#include "runtime/psfb_gains.h"
#include "runtime/scenario.h"
#include "tests/tracking_tail.h"

namespace rlfj {
using namespace rlfj::verify;  // verify/
namespace {

PsfbGainMap TableII() {
  return {{"k", {3.05, 1.625}}, {"Psi", {1.3, 1.85}}, {"k_L", {40, 7}},       {"k_m", {67, 40}},
          {"alpha1", {1.7}},     {"alpha2", {0.6}},     {"alpha3", {1.25}},    {"k_f1", {1}},
          {"k_f2", {5}},         {"k_n2", {0.0015}},    {"k_n3", {1e-6}},      {"k_n4", {5e-6}},
          {"k_n5", {7.5e-5}},    {"k_n6", {1e-4}},      {"Gamma", {0.19, 0.04, 0.001, 0.31, 0, 0.10, 0, 0, 0, 0}},
          {"Gamma_L", {3.1, 6.4, 6.4, 0, 55, 25}},     {"Gamma_f", {0.0005, 1e-5, 0.06, 1e-6, 5e-5, 1e-6}}};
}

TEST(Condition79, TableIIViolatesItByOrdersOfMagnitude) {
  const RobotModel& r = FindRobot("imi2");
  const GainCondition c = EvaluateCondition79(r, PackPsfbGains(r, TableII()));
  // By hand: min{18·1.7·1.3, 18·1.25·1.3, 0.6, 1, 7, 40} = 0.6 and
  // 1/0.0015 + 1e6 + 2e5 + 1/7.5e-5 + 1e4 = 1 224 000.
  EXPECT_DOUBLE_EQ(c.lhs, 0.6);
  EXPECT_NEAR(c.rhs_lower_bound, 1224000.0, 1e-6);
  EXPECT_TRUE(c.violated);
}

TEST(Condition79, GenerousDampingGainsSatisfyTheKnownTerms) {
  const RobotModel& r = FindRobot("imi2");
  PsfbGainMap g = TableII();
  for (const char* kn : {"k_n2", "k_n3", "k_n4", "k_n5", "k_n6"}) g[kn] = {100.0};  // Σ 1/k_ni = 0.05 < 0.6
  EXPECT_FALSE(EvaluateCondition79(r, PackPsfbGains(r, g)).violated);
}

TEST(Linearisation, ContainsTheFilterModesAndTheUnstableModeOfTheIndependentStudy) {
  const RobotModel& r = FindRobot("imi2");
  const std::vector<double> gains = PackPsfbGains(r, TableII());
  const Linearisation lin = LineariseClosedLoop(r, RestPoint(r, gains, {0.0, 0.0}));
  EXPECT_EQ(lin.size, 4 * 2 + r.psfb.num_states);
  EXPECT_LT(lin.equilibrium_residual, 1e-12);  // G = 0: the rest point is an equilibrium
  // r̃̇ = A0 r̃ (49) is an autonomous subsystem: the roots of s² + k_f1 s + k_f2,
  // −1/2 ± j√19/2, are eigenvalues of the closed loop, at least once per joint
  // (other filter combinations the controller does not feed back add copies).
  const std::complex<double> filter(-0.5, std::sqrt(19.0) / 2);
  int found = 0;
  for (const auto& l : lin.eigenvalues) found += std::abs(l - filter) < 1e-6;
  EXPECT_GE(found, 2);
  // docs/design.md: an independent implementation found a mode near 1.8 ± 20.3j rad/s.
  bool unstable_near = false;
  for (const auto& l : lin.eigenvalues) unstable_near |= std::abs(l - std::complex<double>(1.8, 20.3)) < 0.1;
  EXPECT_TRUE(unstable_near);
  EXPECT_GT(lin.eigenvalues.front().real(), 0);
}

TEST(Linearisation, RestPointWithGravityIsAtTheStaticDeflection) {
  const RobotModel& r = FindRobot("spong1");
  PsfbGainMap g = {{"k", {2}},      {"Psi", {1}},   {"k_L", {10}},  {"k_m", {10}},  {"alpha1", {1}},
                   {"alpha2", {1}}, {"alpha3", {1}}, {"k_f1", {2}}, {"k_f2", {4}},  {"k_n2", {1e-3}},
                   {"k_n3", {1e-3}}, {"k_n4", {1e-3}}, {"k_n5", {1e-3}}, {"k_n6", {1e-3}}, {"Gamma", {0}},
                   {"Gamma_L", {0}}, {"Gamma_f", {0}}};
  const ClosedLoopPoint pt = RestPoint(r, PackPsfbGains(r, g), {0.5});
  EXPECT_NEAR(pt.q_m[0] - pt.q[0], 10.0 * std::sin(0.5) / 100.0, 1e-15);  // K_m (q_m − q) = m g l sin q
}

// Under gravity the held configuration is an equilibrium only once the
// adaptation has settled (zero initial estimates do not compensate G): the
// rest point moves the estimates to the truth. Physics at an equilibrium:
// the spring holds the link, K_m (q_m − q) = G(q), and the torque is u = G(q).
// On one joint Ẋ = 0 to rounding. On the PUMA the exact equilibrium's
// residual in doubles is the rounding of η_m (psfb) or η_L (ofb) times the
// nonlinear damping gains (docs/arms.md): bounded here 2-4x above what was
// measured on the three arms, against the 1e14 of the unsettled PUMA point
// and the 1.7e-3 / 0.27 of the earlier Gauss–Newton settling, and required to
// be an equilibrium to the rounding of the states (Linearisation::at_rounding).
TEST(Linearisation, RestPointUnderGravityIsAnEquilibrium) {
  struct Case {
    const char* robot;
    const char* kind;
    std::vector<double> q_d0;
    double bound;  // on the residual and on |u − G|, relative to max |G|
  };
  const Case cases[] = {{"spong1", "psfb", {0.5}, 1e-9},
                        {"spong1", "ofb", {0.5}, 1e-9},
                        {"puma560", "psfb", {0.1, -0.6, 0.9, 0.2, 0.6, 0.1}, 2e-5},
                        {"puma560", "ofb", {0.1, -0.6, 0.9, 0.2, 0.6, 0.1}, 1e-6},
                        {"ur5e", "psfb", {0, -1.2, 1.3, -1.6, -1.57, 0}, 1e-4},
                        {"ur5e", "ofb", {0, -1.2, 1.3, -1.6, -1.57, 0}, 2e-6},
                        {"panda", "psfb", {0, -0.5, 0, -2.0, 0, 1.6, 0.8}, 1e-5},
                        {"panda", "ofb", {0, -0.5, 0, -2.0, 0, 1.6, 0.8}, 1e-6}};
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(c.robot) + " " + c.kind);
    const RobotModel& r = FindRobot(c.robot);
    PsfbGainMap g = std::string(c.kind) == "psfb"
                        ? PsfbGainMap{{"k", {2}},       {"Psi", {1}},     {"k_L", {10}},    {"k_m", {10}},
                                      {"alpha1", {1}},  {"alpha2", {1}},  {"alpha3", {1}},  {"k_f1", {2}},
                                      {"k_f2", {4}},    {"k_n2", {1e-3}}, {"k_n3", {1e-3}}, {"k_n4", {1e-3}},
                                      {"k_n5", {1e-3}}, {"k_n6", {1e-3}}, {"Gamma", {0.5}}, {"Gamma_L", {0.1}},
                                      {"Gamma_f", {0.1}}}
                        : PsfbGainMap{{"k", {2}},      {"Psi", {1}},   {"alpha1", {1}}, {"alpha2", {1}}, {"alpha3", {1}},
                                      {"k_s", {10}},   {"k_n7", {1e-3}}, {"k_n8", {1e-6}}, {"Gamma", {0.5}}};
    const std::vector<double> packed = PackGains(r, c.kind, g);
    const ClosedLoopPoint pt = RestPoint(r, packed, c.q_d0, c.kind);
    std::vector<double> G(r.dof);
    r.f.gravity(c.q_d0.data(), r.theta_true.data(), G.data());
    double g_max = 0;
    for (double v : G) g_max = std::max(g_max, std::abs(v));
    ASSERT_GT(g_max, 1.0);  // the configuration is gravity-loaded
    const Linearisation lin = LineariseClosedLoop(r, pt);
    // Scale: the accelerations gravity would cause, G/J.
    EXPECT_LT(lin.equilibrium_residual, c.bound * g_max);
    EXPECT_TRUE(lin.at_rounding()) << lin.residual_in_ulps;
    const verify::ClosedLoopEval<double> ev = verify::ClosedLoop<double>(r, c.kind)(
        pt.q, pt.q_dot, pt.q_m, pt.q_m_dot, pt.x, std::vector<double>(pt.jet.begin(), pt.jet.begin() + 5 * r.dof),
        pt.gains);
    ASSERT_EQ(ev.status, 0);
    for (int i = 0; i < r.dof; ++i) {
      EXPECT_NEAR(r.K_m[i] * (pt.q_m[i] - pt.q[i]), G[i], 1e-12 * g_max) << "joint " << i + 1;
      EXPECT_NEAR(ev.u[i], G[i], c.bound * g_max) << "joint " << i + 1;
    }
    // The verdict can fail: v01 (psfb) or x̂2 (ofb) off its steady state by
    // 1e-6 (relative) is not an equilibrium to rounding (36..1.6e8 "ulps").
    ClosedLoopPoint off = pt;
    const GeneratedControllerInfo& info = r.Controller(c.kind);
    const BlockInfo& b = GeneratedControllerInfo::Find(info.state_blocks, std::string(c.kind) == "psfb" ? "v_01" : "x2_hat");
    for (int i = 0; i < r.dof; ++i) off.x[b.offset + i] += 1e-6 * (1 + std::abs(off.x[b.offset + i]));
    EXPECT_FALSE(LineariseClosedLoop(r, off).at_rounding());
  }
}

}  // namespace
}  // namespace rlfj

namespace rlfj {
namespace {

// The sampled map of a fast sampler tends to exp(λ T) of the continuous modes.
TEST(SampledData, ApproachesTheContinuousLoopAtHighRates) {
  const RobotModel& r = FindRobot("imi2");
  const ClosedLoopPoint rest = RestPoint(r, PackPsfbGains(r, TableII()), {0.0, 0.0});
  const Linearisation lin = LineariseClosedLoop(r, rest);
  const double rate = 1e6;
  const SampledLinearisation sd = LineariseSampledData(r, rest, rate, Discretisation::kExact);
  EXPECT_EQ(sd.neutral, lin.neutral);
  EXPECT_EQ(lin.neutral, 2 * 5 + 6 * 2);  // w (n·p), θ̂_L and θ̂_f (3n each)
  EXPECT_NEAR(std::log(sd.spectral_radius) * rate, lin.rightmost.real(), 1e-3 * std::abs(lin.rightmost.real()));
  EXPECT_FALSE(sd.stable());  // Table II is unstable at every rate (its continuous loop is)
}

TEST(GainTuning, FindsAStableSampledLoopWithinTheBoundsDeterministically) {
  const RobotModel& r = FindRobot("imi2");
  TuningOptions o;
  o.sample_rate = 2500;
  const TuningResult a = TuneGains(r, TableII(), {0.0, 0.0}, o), b = TuneGains(r, TableII(), {0.0, 0.0}, o);
  EXPECT_GT(a.start_radius, 1.0);
  EXPECT_LT(a.radius, 1.0);
  EXPECT_TRUE(a.sampled.stable());
  EXPECT_TRUE(a.continuous.stable());
  EXPECT_EQ(a.gains, b.gains);
  const PsfbGainMap start = TableII();
  for (const auto& block : o.blocks)
    for (size_t i = 0; i < start.at(block).size(); ++i) {
      const double ratio = a.gains.at(block)[i] / start.at(block)[i];
      EXPECT_LE(ratio, o.max_factor * (1 + 1e-5)) << block;
      EXPECT_GE(ratio, 1 / o.max_factor * (1 - 1e-5)) << block;
    }
  EXPECT_EQ(a.gains.at("Gamma_L"), start.at("Gamma_L"));  // adaptation gains are not tuned
}

// scenarios/psfb_imi2_30khz.yaml: what its header claims. Stable at rest in
// continuous time and sampled from 5 kHz (not at 2.5 kHz); along the chirp in
// continuous time it completes, and with the estimates at the truth (emk) it
// tracks to Table I's errors at the torque the trajectory requires.
TEST(PsfbImi2LinkGains, StableFrom5kHzAndTracksTheChirp) {
  const ScenarioGains sg = ReadScenarioGains("scenarios/psfb_imi2_30khz.yaml");
  const ClosedLoopPoint rest = RestPoint(*sg.robot, sg.packed, {0.0, 0.0});
  EXPECT_TRUE(LineariseClosedLoop(*sg.robot, rest).stable());
  EXPECT_FALSE(LineariseSampledData(*sg.robot, rest, 2500, Discretisation::kForwardEuler).stable());
  EXPECT_TRUE(LineariseSampledData(*sg.robot, rest, 5000, Discretisation::kForwardEuler).stable());
  EXPECT_TRUE(LineariseSampledData(*sg.robot, rest, 30000, Discretisation::kForwardEuler).stable());
  for (const char* controller : {"psfb", "emk"}) {
    Scenario s = LoadScenario("scenarios/psfb_imi2_30khz.yaml");
    if (std::string(controller) == "emk") {
      std::string text = s.source_text;
      text.replace(text.find("  name: psfb"), 12, "  name: emk");
      s = ParseScenario(text, "psfb_imi2_30khz.yaml (emk)");
    }
    s.options.mode = SimulationMode::kContinuous;
    s.options.t_final = 60;
    const Tail tail = RunTail(s, 10);
    ASSERT_TRUE(tail.ok) << controller << ": " << tail.message;
    if (std::string(controller) == "emk") {
      EXPECT_LT(tail.e[0], 0.09);
      EXPECT_LT(tail.e[1], 0.25);
      for (int i = 0; i < 2; ++i) EXPECT_NEAR(tail.u[i], tail.u_ff[i], 0.02 * tail.u_ff[i]) << "link " << i + 1;
    }
  }
}

// Issue 16: the stiff, high-gain variant of Table II
// (scenarios/paper_imi2_stiff.yaml; Jacobian entries up to ~6e12). The rest
// mode's exact value, −0.714358568 ± 18.1786944j, is the eigenvalue of rlfj's
// complex-step Jacobian computed in 50-digit arithmetic (and the independent
// linearisation's): the balanced solver must give it to 7 digits and its
// error bound must cover the remaining difference.
TEST(Linearisation, StiffVariantRestModeToSevenDigitsWithItsCondition) {
  const ScenarioGains sg = ReadScenarioGains("scenarios/paper_imi2_stiff.yaml");
  const Linearisation lin = LineariseClosedLoop(*sg.robot, RestPoint(*sg.robot, sg.packed, {0.0, 0.0}));
  ASSERT_EQ(lin.condition.size(), lin.eigenvalues.size());
  const std::complex<double> exact(-0.714358568, 18.1786944);  // 9 digits as given
  size_t best = 0;
  for (size_t i = 0; i < lin.eigenvalues.size(); ++i)
    if (std::abs(lin.eigenvalues[i] - exact) < std::abs(lin.eigenvalues[best] - exact)) best = i;
  const std::complex<double> l = lin.eigenvalues[best];
  RecordProperty("rest_mode", ::testing::PrintToString(l));
  RecordProperty("rest_mode_condition", ::testing::PrintToString(lin.condition[best]));
  RecordProperty("rest_mode_error_bound", ::testing::PrintToString(lin.error_bound[best]));
  // 7 significant digits of each part; the reference itself is given to 9.
  EXPECT_NEAR(l.real(), exact.real(), 5e-8);
  EXPECT_NEAR(l.imag(), exact.imag(), 1e-6);
  EXPECT_NEAR(std::abs(l - exact), 0, lin.error_bound[best] + 1e-9);  // + the reference's own rounding
  EXPECT_GT(lin.condition[best], 1.0);
  EXPECT_GT(lin.fastest, 1e6);  // it is stiff
}

// The PUMA's shipped gravity scenario (docs/arms.md): its gains are stable at
// the held equilibrium of q_d(0) in continuous time and sampled at 1 kHz, and
// the 1 kHz loop tracks with the torque the trajectory requires (the exact
// feedforward, computed from the model and independent of the controller).
// The run starts held (no start transient); the last 5 s are the window
// docs/arms.md reports. With exact encoders the torque is the feedforward's;
// the shipped 2^19-count link encoder adds quantisation noise through the
// gains, which shows in the maximum of |u| (link 3: +0.45 to +0.49 N m over
// 3.49, and which side of that range depends on the controller's rounding,
// so it is bounded, not pinned).
TEST(PsfbPuma560Gravity, StableBothWaysAndTracksAtTheFeedforwardTorque) {
  const std::string path = "scenarios/psfb_puma560_gravity_1khz.yaml";
  const ScenarioGains sg = ReadScenarioGains(path);
  const ClosedLoopPoint rest = RestPoint(*sg.robot, sg.packed, ScenarioRestConfiguration(path));
  EXPECT_TRUE(LineariseClosedLoop(*sg.robot, rest).stable());
  EXPECT_TRUE(LineariseSampledData(*sg.robot, rest, 1000, Discretisation::kForwardEuler).stable());
  Scenario s = LoadScenario(path);
  const Tail tail = RunTail(s, 5);
  ASSERT_TRUE(tail.ok) << tail.message;
  s.options.measurement.link_counts_per_rev = 0;
  const Tail exact = RunTail(s, 5);
  ASSERT_TRUE(exact.ok) << exact.message;
  for (int i = 0; i < 6; ++i) {
    EXPECT_LT(tail.e[i], 0.02) << "link " << i + 1;  // deg
    EXPECT_NEAR(tail.u[i], tail.u_ff[i], 0.2 * tail.u_ff[i] + 0.1) << "link " << i + 1;
    EXPECT_LT(exact.e[i], 0.02) << "link " << i + 1;
    EXPECT_NEAR(exact.u[i], exact.u_ff[i], 0.01 * exact.u_ff[i] + 1e-3) << "link " << i + 1;
  }
}

// One run of a shipped gravity scenario, started held (initial_state:
// held_equilibrium) on a desired motion that starts at rest (fourier c):
// max |e| over the whole run (no start transient to exclude) and, over its
// last 5 s, max |u| next to the torque the trajectory requires (the exact
// feedforward: inverse dynamics of q_d through eq. 1, independent of the
// controller).
struct HeldStartRun {
  Tail whole, last;
};

HeldStartRun RunFromTheHeldStart(const std::string& path) {
  const Scenario s = LoadScenario(path);
  EXPECT_TRUE(s.initial.held_equilibrium);
  const int n = s.robot->dof;
  struct Both final : SimulationObserver {
    TailObserver whole, last;
    Both(double t0, double t1, int n) : whole(t0, n), last(t1 - 5, n) {}
    void Begin(const std::vector<std::string>& c) override { whole.Begin(c), last.Begin(c); }
    void Row(const std::vector<double>& v) override { whole.Row(v), last.Row(v); }
  } obs(s.options.t0, s.options.t_final, n);
  const SimulationResult res =
      Simulate(Plant(*s.robot, s.plant), *s.controller, *s.trajectory, s.initial, s.options, &obs);
  EXPECT_TRUE(res.ok) << res.message;
  HeldStartRun run{obs.whole.tail, obs.last.tail};
  run.last.u_ff.assign(n, 0.0);
  const FlexibleJointFeedforward ff(*s.robot, s.plant);
  for (double t = s.options.t_final - 5; t <= s.options.t_final; t += 1e-3) {
    MotorFeedforward<double> m;
    ff.Evaluate(s.trajectory->At(t), &m);
    for (int i = 0; i < n; ++i) run.last.u_ff[i] = std::max(run.last.u_ff[i], std::abs(m.u_ff[i]));
  }
  return run;
}

// Stable at the held equilibrium of q_d(0) in continuous time and sampled at
// 1 kHz (the scenarios' forward-Euler step); then one held-start run that
// tracks from its first sample at the feedforward torque. The torque margin
// is the 19-bit encoder's quantisation noise that the 1 kHz controller
// passes on (the continuous runs of docs/arms.md are within 1 %).
void ExpectStableAndTrackingAtTheFeedforwardTorque(const std::string& path) {
  SCOPED_TRACE(path);
  const ScenarioGains sg = ReadScenarioGains(path);
  const ClosedLoopPoint rest = RestPoint(*sg.robot, sg.packed, ScenarioRestConfiguration(path), sg.kind);
  EXPECT_TRUE(LineariseClosedLoop(*sg.robot, rest).stable());
  EXPECT_TRUE(LineariseSampledData(*sg.robot, rest, 1000, Discretisation::kForwardEuler).stable());
  const HeldStartRun run = RunFromTheHeldStart(path);
  for (size_t i = 0; i < run.whole.e.size(); ++i) {
    EXPECT_LT(run.whole.e[i], 0.03) << "link " << i + 1;  // deg
    EXPECT_NEAR(run.last.u[i], run.last.u_ff[i], 0.1 * run.last.u_ff[i] + 0.1) << "link " << i + 1;
  }
}

// The ur5e's and the panda's shipped PSFB gravity scenarios (docs/arms.md).
TEST(PsfbArmsGravity, StableBothWaysAndTrackFromTheHeldStartAtTheFeedforwardTorque) {
  for (const char* path : {"scenarios/psfb_ur5e_gravity_1khz.yaml", "scenarios/psfb_panda_gravity_1khz.yaml"})
    ExpectStableAndTrackingAtTheFeedforwardTorque(path);
}

// The OFB on the three arms (docs/arms.md, "OFB with gravity"): link
// positions only. With the paper's observer gain k_o = K_m (8000 on the
// PUMA's first joints) no stable set was found; these use k_o of order 1.
TEST(OfbArmsGravity, StableBothWaysAndTrackFromTheHeldStartAtTheFeedforwardTorque) {
  for (const char* path : {"scenarios/ofb_puma560_gravity_1khz.yaml", "scenarios/ofb_ur5e_gravity_1khz.yaml",
                           "scenarios/ofb_panda_gravity_1khz.yaml"})
    ExpectStableAndTrackingAtTheFeedforwardTorque(path);
}

// The adaptive OFB on the arms with a 1 kg payload that its nominal
// estimates do not contain (scenarios/ofb_*_payload_1khz.yaml): the same run
// without adaptation (Γ = 0) is left with a steady error of the order of a
// degree; the adaptation must cut the worst steady error by 5× or more.
TEST(OfbArmsAdaptation, AnUnknownPayloadsSteadyErrorShrinksWithAdaptation) {
  for (const char* path : {"scenarios/ofb_puma560_payload_1khz.yaml", "scenarios/ofb_ur5e_payload_1khz.yaml",
                           "scenarios/ofb_panda_payload_1khz.yaml"}) {
    SCOPED_TRACE(path);
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    const std::string adaptive = text.str();
    const std::regex gamma("\n    Gamma: [^\n]*\n");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(adaptive, m, gamma));
    ASSERT_NE(m.str(), "\n    Gamma: 0\n");
    const std::string fixed = std::regex_replace(adaptive, gamma, "\n    Gamma: 0\n");
    const Tail with = RunTail(ParseScenario(adaptive, path), 5), without = RunTail(ParseScenario(fixed, path), 5);
    ASSERT_TRUE(with.ok) << with.message;
    ASSERT_TRUE(without.ok) << without.message;
    const double worst_with = *std::max_element(with.e.begin(), with.e.end()),
                 worst_without = *std::max_element(without.e.begin(), without.e.end());
    std::printf("%s: worst steady |e| %.3g deg without adaptation, %.3g deg with\n", path, worst_without, worst_with);
    EXPECT_GT(worst_without, 0.3);  // deg: the payload matters
    EXPECT_LT(5 * worst_with, worst_without);
  }
}

}  // namespace
}  // namespace rlfj
