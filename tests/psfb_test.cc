// The generated PSFB controller: identities along the closed loop, the
// paper's closed forms (56), (58), the implementability proof, the
// tanh-filter domain guard, and the gain packing.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "codegen/description.h"
#include "codegen/model.h"
#include "codegen/psfb.h"
#include "core/block_names.h"
#include "runtime/generated_controller.h"
#include "runtime/psfb_gains.h"
#include "runtime/robot_model.h"
#include "verify/controller_checks.h"

namespace rlfj {
using namespace rlfj::verify;  // verify/
using namespace rlfj::codegen;  // codegen/
namespace {

class PsfbIdentities : public ::testing::TestWithParam<const char*> {};

TEST_P(PsfbIdentities, EveryDerivedIdentityHoldsAlongTheClosedLoop) {
  ControllerCheckOptions options;
  options.points = 100;
  const VerifyReport report = VerifyController(FindRobot(GetParam()), options);
  EXPECT_TRUE(report.passed()) << FormatReport(report);
  EXPECT_GE(report.checks.size(), 19u);
  double worst_cs = 0;
  for (const auto& c : report.checks)
    if (c.method == "complex-step") worst_cs = std::max(worst_cs, c.worst);
  std::printf("%s: worst complex-step residual %.3e\n", GetParam(), worst_cs);
}

INSTANTIATE_TEST_SUITE_P(Robots, PsfbIdentities,
                         ::testing::Values("imi2", "spong1", "planar3", "puma560", "ur5e", "panda"),
                         [](const auto& info) { return std::string(info.param); });

// Ω1 (58) and the drift a implied by (56), written out from the paper with
// diagonal gains, against the generated intermediates.
TEST(Imi2Controller, MatchesThePapersClosedFormsForOmega1AndA) {
  const RobotModel& r = FindRobot("imi2");
  const int n = 2;
  for (const ClosedLoopPoint& pt : RandomClosedLoopPoints(r, 50, 3)) {
    std::vector<double> I(r.psfb.num_intermediates);
    ASSERT_EQ(r.psfb.f.intermediates(pt.jet.data(), pt.q.data(), pt.q_m.data(), pt.x.data(), pt.gains.data(),
                                     I.data()),
              0);
    auto blk = [&](const char* name) { return GeneratedControllerInfo::Find(r.psfb.intermediate_blocks, name); };
    auto gain = [&](const char* name, int k = 0) { return pt.gains[GeneratedControllerInfo::Find(r.psfb.gain_blocks, name).offset + k]; };
    const BlockInfo Yx = blk("Y_dx"), Yxd = blk("Y_dx_dot"), Phi = blk("Phi_v_hat"), O1 = blk("Omega_1"), a = blk("a"),
                    e = blk("e"), y = blk("y");
    const int np = Phi.size();
    for (int i = 0; i < n; ++i) {
      const double ei = I[e.offset + i], yi = I[y.offset + i], k = gain("k", i), Psi = gain("Psi", i);
      const double cosh2_ef = 1 / (1 - yi * yi), sinh2_ef = yi * yi * cosh2_ef, sech2_e = 1 - std::pow(std::tanh(ei), 2);
      for (int j = 0; j < n; ++j) {
        double YGY = 0;  // (Y_dx Γ Y_dxᵀ)_ij
        for (int c = 0; c < np; ++c) YGY += I[Yx.offset + i * np + c] * gain("Gamma", c) * I[Yx.offset + j * np + c];
        const double diag = i == j ? Psi * sech2_e - 1 + k * k * Psi * cosh2_ef * (2 * sinh2_ef + 1) : 0;
        EXPECT_NEAR(I[O1.offset + i * n + j], YGY + diag, 1e-12 * (1 + std::abs(YGY + diag))) << "Omega_1 " << i << j;
      }
      double YdPhi = 0;
      for (int c = 0; c < np; ++c) YdPhi += I[Yxd.offset + i * np + c] * I[Phi.offset + c];
      const double th = std::tanh(ei), a1 = gain("alpha1"), a2 = gain("alpha2"), a3 = gain("alpha3");
      const double expected = YdPhi + pt.jet[n + i] - (Psi * sech2_e - 1) * (a1 * th + a2 * yi) -
                              k * Psi * (2 * sinh2_ef + 1) * (a2 * th - a3 * yi);
      EXPECT_NEAR(I[a.offset + i], expected, 1e-12 * (1 + std::abs(expected))) << "a " << i;
    }
  }
}

TEST(PsfbDerivation, RejectsAControllerThatUsesTheLinkVelocity) {
  const PlantDescription d = LoadDescription(std::string(RLFJ_SOURCE_DIR) + "/robots/imi2.yaml");
  SymbolicModel m = BuildModel(d);
  try {
    DerivePsfb(m, {.keep_link_velocity_in_a = true});
    FAIL() << "a derivation that keeps q̇ was accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("controller term 'a'"), std::string::npos) << what;
    EXPECT_NE(what.find("'qdot1'"), std::string::npos) << what;
    EXPECT_NE(what.find("link velocity"), std::string::npos) << what;
  }
  SymbolicModel ok = BuildModel(d);
  EXPECT_NO_THROW(DerivePsfb(ok));
}

// The state layout is declared once: x_dot and x(0) are the state blocks'
// derivatives and initial values in block order, and a block left without
// either (or with the wrong size) is a derivation error naming the block.
TEST(PsfbDerivation, StateDerivativeAndInitialStateFollowTheDeclaredBlocks) {
  const PlantDescription d = LoadDescription(std::string(RLFJ_SOURCE_DIR) + "/robots/imi2.yaml");
  SymbolicModel m = BuildModel(d);
  ControllerDerivation c = DerivePsfb(m);
  size_t offset = 0;
  const std::vector<GiNaC::ex> x_dot = c.StateDerivative(), x0 = c.InitialState();
  for (const Block& b : c.states) {
    ASSERT_EQ(b.derivative.size(), b.symbols.size()) << b.name;
    for (size_t k = 0; k < b.symbols.size(); ++k) {
      EXPECT_TRUE(x_dot[offset + k].is_equal(b.derivative[k])) << b.name << k;
      EXPECT_TRUE(x0[offset + k].is_equal(b.initial[k])) << b.name << k;
    }
    offset += b.symbols.size();
  }
  EXPECT_EQ(offset, x_dot.size());
  EXPECT_EQ(offset, 40u);  // 15n + np states for imi2 (n = 2, p = 5)
  c.State(block::v_02).derivative.pop_back();
  try {
    c.StateDerivative();
    FAIL() << "a state block with a missing derivative was accepted";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("'v_02'"), std::string::npos) << e.what();
  }
  c.State(block::w).initial.clear();
  EXPECT_THROW(c.InitialState(), std::logic_error);
}

TEST(GeneratedPsfb, ReportsTheTanhFilterLeavingItsDomainInsteadOfNaN) {
  const RobotModel& r = FindRobot("imi2");
  ClosedLoopPoint pt = RandomClosedLoopPoints(r, 1, 9)[0];
  const BlockInfo p = GeneratedControllerInfo::Find(r.psfb.state_blocks, "p");
  const double k2 = pt.gains[GeneratedControllerInfo::Find(r.psfb.gain_blocks, "k").offset + 1];
  std::vector<double> u(2), xd(r.psfb.num_states), I(r.psfb.num_intermediates);
  auto call = [&] { return r.psfb.f.derivative(pt.jet.data(), pt.q.data(), pt.q_m.data(), pt.x.data(), pt.gains.data(), u.data(), xd.data()); };
  EXPECT_EQ(call(), 0);
  pt.x[p.offset + 1] = k2 * (pt.jet[1] - pt.q[1]) + 1.0;  // y_2 = 1 exactly
  EXPECT_EQ(call(), 2);
  pt.x[p.offset + 1] = NAN;
  EXPECT_EQ(call(), 2);
  EXPECT_EQ(r.psfb.f.intermediates(pt.jet.data(), pt.q.data(), pt.q_m.data(), pt.x.data(), pt.gains.data(), I.data()), 2);
  const ControllerStatus s = GeneratedControllerStatus(2, "psfb");
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.message.find("y_2"), std::string::npos);
}

TEST(PsfbGains, PacksBroadcastsAndNamesBadEntries) {
  const RobotModel& r = FindRobot("imi2");
  PsfbGainMap g = {{"k", {3.05, 1.625}}, {"Psi", {1.3, 1.85}}, {"k_L", {40, 7}}, {"k_m", {67, 40}},
                   {"alpha1", {1.7}},     {"alpha2", {0.6}},     {"alpha3", {1.25}},  {"k_f1", {1}},
                   {"k_f2", {5}},         {"k_n2", {0.0015}},    {"k_n3", {1e-6}},    {"k_n4", {5e-6}},
                   {"k_n5", {7.5e-5}},    {"k_n6", {1e-4}},      {"Gamma", {0.1}},    {"Gamma_L", {1.0}},
                   {"Gamma_f", {0.0}}};
  const std::vector<double> packed = PackPsfbGains(r, g);
  ASSERT_EQ(static_cast<int>(packed.size()), r.psfb.num_gains);
  const BlockInfo gamma = GeneratedControllerInfo::Find(r.psfb.gain_blocks, "Gamma");
  EXPECT_EQ(gamma.size(), 10);  // n p = 2 × 5
  for (int c = 0; c < gamma.size(); ++c) EXPECT_EQ(packed[gamma.offset + c], 0.1);
  EXPECT_EQ(packed[GeneratedControllerInfo::Find(r.psfb.gain_blocks, "J_bar").offset], 3.0);  // from robots/imi2.yaml
  auto error = [&](PsfbGainMap bad) {
    try {
      PackPsfbGains(r, bad);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  PsfbGainMap missing = g;
  missing.erase("k_m");
  EXPECT_NE(error(missing).find("'k_m' is missing"), std::string::npos);
  PsfbGainMap wrong = g;
  wrong["k"] = {1, 2, 3};
  EXPECT_NE(error(wrong).find("'k' needs 2 values, got 3"), std::string::npos);
  PsfbGainMap unknown = g;
  unknown["kappa"] = {1};
  EXPECT_NE(error(unknown).find("unknown gain 'kappa'"), std::string::npos);
  PsfbGainMap negative = g;
  negative["alpha2"] = {-0.6};
  EXPECT_NE(error(negative).find("'alpha2'"), std::string::npos);

  // emk: estimates at the truth (eq. 20 and the definitions of θ_L, θ_f), no adaptation.
  const std::vector<double> emk = EmkGains(r, packed);
  const BlockInfo phi0 = GeneratedControllerInfo::Find(r.psfb.gain_blocks, "Phi_v_hat0"), thf0 = GeneratedControllerInfo::Find(r.psfb.gain_blocks, "theta_f_hat0");
  EXPECT_NEAR(emk[phi0.offset + 0], 5.68 / 150, 1e-15);  // θ_1 / K_m1
  EXPECT_NEAR(emk[phi0.offset + 5 + 2], 0.10 / 18, 1e-15);  // θ_3 / K_m2
  EXPECT_NEAR(emk[thf0.offset + 3 + 1], 18 / 0.2, 1e-12);   // K_m2 / J_2
  for (int c = 0; c < gamma.size(); ++c) EXPECT_EQ(emk[gamma.offset + c], 0.0);
}

}  // namespace
}  // namespace rlfj

#include <filesystem>
#include <fstream>

#include "verify/trajectory_points.h"

namespace rlfj {
namespace {

TEST(VerifyControllerAlong, ChecksTheIdentitiesAtStatesOfASimulatedRun) {
  const std::string path = (std::filesystem::temp_directory_path() / "rlfj_along_test.yaml").string();
  std::ofstream(path) << R"(name: along
robot: imi2
controller:
  name: psfb
  gains: {k: [0.83, 3.5], Psi: [1.2, 0.19], k_L: [43, 30], k_m: [8.7, 5.3], alpha1: 1.8, alpha2: 0.61,
          alpha3: 0.64, k_f1: 2.2, k_f2: 11, k_n2: 0.0016, k_n3: 3.8e-6, k_n4: 2.1e-5, k_n5: 1e-5, k_n6: 1.3e-5,
          Gamma: 0.1, Gamma_L: 1, Gamma_f: 1e-4}
trajectory: {type: smooth_start_envelope, amplitude: 0.5, omega: 1.0, c: 0.01}
duration: 1.5
mode: continuous
)";
  const std::vector<ClosedLoopPoint> pts = PointsAlongScenario(path, 30);
  ASSERT_EQ(pts.size(), 30u);
  // The first point is the start of the run: at rest on q_d(0) = 0 with the initial state.
  EXPECT_NEAR(pts.front().q[0], 0.0, 1e-12);
  EXPECT_NEAR(pts.front().jet[0], 0.0, 1e-12);
  ControllerCheckOptions options;
  options.at = pts;
  const VerifyReport report = VerifyController(FindRobot("imi2"), options);
  EXPECT_TRUE(report.passed()) << FormatReport(report);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace rlfj
