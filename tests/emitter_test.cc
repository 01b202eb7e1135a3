// The emitter: canonical text independent of how GiNaC ordered an
// expression, generated code equal to GiNaC's own evaluation of the same DAG,
// and templates that compile and differentiate for std::complex and ceres::Jet.
#include "codegen/emitter.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "codegen/description.h"
#include "codegen/model.h"
#include "core/complex_step.h"
#include "core/uniform.h"
#include "generated/imi2/model.hpp"
#include "runtime/robot_model.h"

namespace rlfj {
using namespace rlfj::codegen;  // codegen/
namespace {

using GiNaC::ex;
using GiNaC::symbol;

// f(x) -> out[k] = outputs[k], the k-th symbol read as x[k].
EmitStats EmitOutputs(const std::vector<ex>& outputs, const std::vector<symbol>& syms, std::string* text) {
  Dag dag;
  EmitFunction f{"f", "test", {"x", "out"}, {}, {{"out", {}}}, {}};
  for (const ex& e : outputs) f.outputs[0].values.push_back(dag.Add(e));
  for (size_t i = 0; i < syms.size(); ++i) f.inputs.emplace_back(syms[i], "x[" + std::to_string(i) + "]");
  EmitStats st;
  *text = EmitCpp(dag, f, &st);
  return st;
}

std::string Emit(const ex& e, const std::vector<symbol>& syms) {
  std::string text;
  EmitOutputs({e}, syms, &text);
  return text;
}

TEST(Emitter, TextDoesNotDependOnOperandOrderOrSignOfSums) {
  // Symbols created in a different order get different GiNaC serials, hence
  // a different internal operand order.
  symbol a1("a"), b1("b"), c1("c");
  symbol c2("c"), b2("b"), a2("a");
  const std::string s1 = Emit((a1 - b1) * c1 + GiNaC::sin(b1 - a1) + GiNaC::pow(b1 - a1, 2) * GiNaC::cos(a1 - b1),
                              {a1, b1, c1});
  const std::string s2 = Emit(-(b2 - a2) * c2 - GiNaC::sin(a2 - b2) + GiNaC::pow(a2 - b2, 2) * GiNaC::cos(b2 - a2),
                              {a2, b2, c2});
  EXPECT_EQ(s1, s2);
}

TEST(Emitter, SharesCommonSubexpressions) {
  symbol a("a"), b("b");
  const std::string s = Emit(GiNaC::sin(a + b) * GiNaC::sin(a + b) + GiNaC::cos(a + b) * GiNaC::sin(a + b), {a, b});
  // sin(a + b) is computed once.
  size_t count = 0;
  for (size_t pos = s.find("sin("); pos != std::string::npos; pos = s.find("sin(", pos + 1)) ++count;
  EXPECT_EQ(count, 1u) << s;
}

TEST(Emitter, FactorsCoefficientsThatAgreeUpToSign) {
  // 0.4318·a − 0.4318·b + 0.4318·c + 2·d: one product by 0.4318, not three.
  symbol a("a"), b("b"), c("c"), d("d");
  const ex k = GiNaC::numeric(2159, 5000);
  Dag dag;
  EmitFunction f{"f", "test", {"x", "out"}, {}, {{"out", {dag.Add(k * a - k * b + k * c + 2 * d)}}}, {}};
  for (const auto& [i, sym] : {std::pair{0, a}, std::pair{1, b}, std::pair{2, c}, std::pair{3, d}})
    f.inputs.emplace_back(sym, "x[" + std::to_string(i) + "]");
  EmitStats st;
  const std::string s = EmitCpp(dag, f, &st);
  size_t count = 0;
  for (size_t pos = s.find("0.4318"); pos != std::string::npos; pos = s.find("0.4318", pos + 1)) ++count;
  EXPECT_EQ(count, 1u) << s;
  EXPECT_EQ(st.flops, 5u) << s;  // 2 sums inside, 1 product, 1 product by 2, 1 sum outside
}

TEST(Emitter, TakesFactorsCommonToEveryTermOutOfASum) {
  // x·s1·c2 + x·c1·s2 = x·(s1·c2 + c1·s2): the inner sum (sin(q1 + q2), as
  // for two parallel joints) is then the very node of the second output.
  symbol x("x"), q1("q1"), q2("q2");
  Dag dag;
  const ex s1 = dag.Add(GiNaC::sin(q1)), c1 = dag.Add(GiNaC::cos(q1));
  const ex s2 = dag.Add(GiNaC::sin(q2)), c2 = dag.Add(GiNaC::cos(q2));
  EmitFunction f{"f", "test", {"x", "out"}, {}, {{"out", {dag.Add(x * s1 * c2 + x * c1 * s2), dag.Add(s1 * c2 + c1 * s2)}}}, {}};
  for (const auto& [i, sym] : {std::pair{0, x}, std::pair{1, q1}, std::pair{2, q2}})
    f.inputs.emplace_back(sym, "x[" + std::to_string(i) + "]");
  EmitStats st;
  const std::string s = EmitCpp(dag, f, &st);
  // 4 sin/cos, the shared sum 3, one product by x (each term by itself: 12).
  EXPECT_EQ(st.flops, 8u) << s;
}

TEST(Emitter, SharesPartialProductsAcrossOutputs) {
  // a·b·c, a·b·d, a·b·e: a·b once (1) and one product per output (3), not 2 each.
  symbol a("a"), b("b"), c("c"), d("d"), e("e");
  std::string s;
  EXPECT_EQ(EmitOutputs({a * b * c, a * b * d, a * b * e}, {a, b, c, d, e}, &s).flops, 4u) << s;
  // a²·c and a²·d share a·a.
  EXPECT_EQ(EmitOutputs({a * a * c, a * a * d}, {a, c, d}, &s).flops, 3u) << s;
  // One occurrence gives nothing to share: a·b·c alone is 2 products.
  EXPECT_EQ(EmitOutputs({a * b * c}, {a, b, c}, &s).flops, 2u) << s;
}

TEST(Emitter, SharesPartialSumsAcrossOutputs) {
  // a − b + c, a − b + d, and −a + b + e = e − (a − b): a − b once (1), one
  // sum per output (3).
  symbol a("a"), b("b"), c("c"), d("d"), e("e");
  std::string s;
  EXPECT_EQ(EmitOutputs({a - b + c, a - b + d, -a + b + e}, {a, b, c, d, e}, &s).flops, 4u) << s;
  // a + 3b appears twice, once scaled by 2: a + 3b costs 2, 2a + 6b + c is
  // then 2·(a + 3b) + c (2), a + 3b + d one sum (1).
  EXPECT_EQ(EmitOutputs({2 * a + 6 * b + c, a + 3 * b + d}, {a, b, c, d}, &s).flops, 5u) << s;
}

TEST(Emitter, DoubleLiteralsRoundTrip) {
  for (double v : {0.1, 1.0 / 3.0, -2.5, 150.0, 1e-300, 6.02214076e23}) {
    const std::string s = DoubleLiteral(v);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
    EXPECT_NE(s.find_first_of(".e"), std::string::npos) << s;
  }
}

// Generated code against GiNaC's own evaluation (30 digits) of the very DAG it
// was emitted from: checks canonicalisation, CSE and printing.
class GeneratedVsGinac : public ::testing::TestWithParam<std::pair<const char*, int>> {};

TEST_P(GeneratedVsGinac, AgreeTo1e13Relative) {
  const auto [robot, points] = GetParam();
  const PlantDescription d = LoadDescription(std::string(RLFJ_SOURCE_DIR) + "/robots/" + robot + ".yaml");
  SymbolicModel m = BuildModel(d);
  const RobotModel& r = FindRobot(robot);
  const int n = m.n, pb = static_cast<int>(m.num_base_params());
  const std::vector<double>& theta = r.theta_true;
  Uniform rnd(99);
  GiNaC::Digits = 30;
  double worst = 0;
  for (int k = 0; k < points; ++k) {
    std::vector<double> q(n), qd(n), qdd(n), q3(n), q4(n);
    GiNaC::exmap values;
    for (int i = 0; i < n; ++i) {
      values[m.q[i]] = q[i] = rnd(-3, 3);
      values[m.qd[i]] = qd[i] = rnd(-2, 2);
      values[m.qdd[i]] = qdd[i] = rnd(-2, 2);
      values[m.q3[i]] = q3[i] = rnd(-2, 2);
      values[m.q4[i]] = q4[i] = rnd(-2, 2);
    }
    for (size_t j = 0; j < theta.size(); ++j) values[m.theta[j]] = theta[j];
    std::map<size_t, ex> cache;
    auto compare = [&](const std::vector<ex>& exprs, const std::vector<double>& gen, const char* what) {
      ASSERT_EQ(exprs.size(), gen.size()) << what;
      double scale = 0, diff = 0;
      for (size_t i = 0; i < exprs.size(); ++i) {
        const double ref = GiNaC::ex_to<GiNaC::numeric>(m.dag.Evaluate(exprs[i], values, cache)).to_double();
        scale = std::max(scale, std::abs(ref));
        diff = std::max(diff, std::abs(ref - gen[i]));
      }
      const double rel = scale > 0 ? diff / scale : diff;
      worst = std::max(worst, rel);
      EXPECT_LE(rel, 1e-13) << robot << " " << what << " at point " << k;
    };
    std::vector<double> M(n * n), V(n * n), G(n), h(n), f(n), tau(n), Y(n * pb), Yd(n * pb), Ydd(n * pb), tb(pb);
    r.f.mass_matrix(q.data(), theta.data(), M.data());
    r.f.coriolis_matrix(q.data(), qd.data(), theta.data(), V.data());
    r.f.gravity(q.data(), theta.data(), G.data());
    r.f.coriolis_gravity(q.data(), qd.data(), theta.data(), h.data());
    r.f.friction(qd.data(), theta.data(), f.data());
    r.f.inverse_dynamics(q.data(), qd.data(), qdd.data(), theta.data(), tau.data());
    r.f.regressor(q.data(), qd.data(), qdd.data(), Y.data());
    r.f.regressor_dot(q.data(), qd.data(), qdd.data(), q3.data(), Yd.data());
    r.f.regressor_ddot(q.data(), qd.data(), qdd.data(), q3.data(), q4.data(), Ydd.data());
    r.f.base_parameters(theta.data(), tb.data());
    compare(m.M, M, "M");
    compare(m.V_m, V, "V_m");
    compare(m.G, G, "G");
    compare(m.h, h, "V_m qd + G");
    compare(m.F_d_qd, f, "F_d qd");
    compare(m.tau, tau, "inverse dynamics");
    compare(m.Y, Y, "Y");
    compare(m.Y_dot, Yd, "Y_dot");
    compare(m.Y_ddot, Ydd, "Y_ddot");
    std::vector<ex> combos;
    for (int b = 0; b < pb; ++b) combos.push_back(m.base.Combination(b, m.theta));
    compare(combos, tb, "base parameters");
  }
  GiNaC::Digits = 17;
  RecordProperty("worst_relative_difference", std::to_string(worst));
  std::printf("%s: worst relative difference generated vs GiNaC over %d points: %.3e\n", robot, points, worst);
}

INSTANTIATE_TEST_SUITE_P(Robots, GeneratedVsGinac,
                         ::testing::Values(std::pair{"imi2", 100}, std::pair{"imi2_printed", 100},
                                           std::pair{"spong1", 100}, std::pair{"puma560", 100},
                                           std::pair{"planar3", 100}),
                         [](const auto& info) { return std::string(info.param.first); });

// The same template instantiated for ceres::Jet: its derivative of M along a
// direction equals the complex-step derivative.
TEST(Emitter, GeneratedCodeCompilesForJetAndComplex) {
  using Jet = ceres::Jet<double, 2>;
  namespace g = generated::imi2;
  const double q0[2] = {0.3, -1.1};
  Jet q[2] = {Jet(q0[0], 0), Jet(q0[1], 1)};
  Jet theta[g::kNumParams];
  std::complex<double> cq[2] = {{q0[0], 0}, {q0[1], kComplexStep}}, ctheta[g::kNumParams];
  for (int j = 0; j < g::kNumParams; ++j) {
    theta[j] = Jet(g::kThetaTrue[j]);
    ctheta[j] = g::kThetaTrue[j];
  }
  Jet M[4];
  std::complex<double> cM[4];
  g::mass_matrix(q, theta, M);
  g::mass_matrix(cq, ctheta, cM);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(M[i].v[1], cM[i].imag() / kComplexStep, 1e-15);
  EXPECT_NEAR(M[0].v[1], -0.2 * std::sin(q0[1]), 1e-15);  // ∂M11/∂q2 from the paper's M
}

}  // namespace
}  // namespace rlfj
