#include "codegen/ofb.h"

#include "codegen/link_design.h"
#include "core/block_names.h"

namespace rlfj::codegen {

using GiNaC::ex;
using GiNaC::symbol;

ControllerDerivation DeriveOfb(SymbolicModel& m, const OfbOptions& opt) {
  Dag& dag = m.dag;
  LinkDesign L = DeriveLinkDesign(m);
  const int n = L.n, p = L.p;
  ControllerDerivation d = L.NewDerivation();
  const auto rho = NumberedSymbols("rho", n), x2_hat = NumberedSymbols("x2_hat", n);
  // The state layout, declared once: each block's derivative and initial
  // value are set below as they are derived.
  d.states = {L.InputBlockOf(block::p), L.InputBlockOf(block::w),
              InputBlock(block::rho, rho, "observer auxiliary state ϱ, eq. (86) corrected; x̂1 = ϱ − k_o e (88)"),
              InputBlock(block::x2_hat, x2_hat, "observer estimate x̂2 of the actuator velocity q̇_m, eq. (87)")};
  const symbol ks("ks"), kn7("kn7"), kn8("kn8");
  const auto J = NumberedSymbols("J", n), B = NumberedSymbols("B", n), Km = NumberedSymbols("Km", n),
             Ko = NumberedSymbols("ko", n);
  d.gains = {L.InputBlockOf(block::k),
             L.InputBlockOf(block::Psi),
             L.InputBlockOf(block::alpha1),
             L.InputBlockOf(block::alpha2),
             L.InputBlockOf(block::alpha3),
             InputBlock(block::k_s, {ks}, "control gain k_s, eqs. (89), (91)"),
             InputBlock(block::k_n7, {kn7}, "nonlinear damping gain of x_2d, eq. (91)"),
             InputBlock(block::k_n8, {kn8}, "nonlinear damping gain of u, eq. (89)"),
             InputBlock(block::k_o, Ko, "diagonal observer gain k_o of (86), (88); the paper has K_m"),
             InputBlock(block::J, J, "known actuator inertia J (exact model knowledge of the actuator, Section 5)"),
             InputBlock(block::B, B, "known actuator damping B"),
             InputBlock(block::K_m, Km, "known joint stiffness K_m"),
             L.InputBlockOf(block::Gamma),
             L.InputBlockOf(block::Phi_v_hat0)};
  Implementability proof(dag);
  proof.Allow(d.qd_jet);
  proof.Allow(d.q);
  proof.Allow(d.StateSymbols());
  proof.Allow(d.GainSymbols());
  L.Forbid(proof);
  proof.Forbid(d.q_m, "the actuator position q_m, which output feedback does not measure");
  const auto u_sym = NumberedSymbols("u_sym", n);
  proof.Forbid(u_sym, "the control input u itself (an algebraic loop)");

  const auto &e = L.e, &y = L.y, &q_md = L.q_md;
  const auto& eta = L.eta;
  d.y = y;
  // Observer (86)–(88) with its gain k_o (the paper's K_m). The paper's
  // injection K_m(Tanh(e) + Tanh(e_f)) gives x̂̇1 = x̂2 − K_m η only for
  // α1 = α2 = 1; k_o(α1 Tanh(e) + α2 Tanh(e_f)) gives x̂̇1 = x̂2 − k_o η for all
  // gains, whose x̃1ᵀK_m η in V5 (weight K_m k_o⁻¹ on x̃1) cancels the link's
  // −ηᵀK_m x̃1 (docs/ofb.md). k_o = K_m is the paper; stiff joints need less.
  std::vector<ex> x1_hat(n), rho_dot(n);
  GiNaC::exmap seed = L.seeds;
  for (int i = 0; i < n; ++i) {
    x1_hat[i] = dag.Add(rho[i] - Ko[i] * e[i]);                          // eq. (88)
    rho_dot[i] = dag.Add(x2_hat[i] - Ko[i] * L.s_e[i]);                  // eq. (86), corrected
    seed[rho[i]] = rho_dot[i];
    // eq. (87); its u makes x̂̇2 unusable inside u, which the proof checks.
    seed[x2_hat[i]] = (Km[i] * (d.q[i] - x1_hat[i]) - B[i] * x2_hat[i] + u_sym[i]) / J[i];
  }
  const std::vector<symbol> directions = eta;
  RequireAffine(seed, directions);
  Dag::Direction drift(DriftSeeds(seed, directions));
  std::vector<Dag::Direction> along_eta;
  for (int j = 0; j < n; ++j) along_eta.push_back(DirectionAlong(seed, eta[j]));
  L.CancelPhiDrift(dag, drift, proof);

  // (92): q̇_md = Ω1 + Ω2 η (Section 5's Ω1, Ω2 are Section 3's a, Ω1).
  std::vector<ex> Omega1(n), Omega2(n * n), eta_L(n);
  for (int i = 0; i < n; ++i) Omega1[i] = dag.Derivative(q_md[i], drift);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) Omega2[i * n + j] = dag.Derivative(q_md[i], along_eta[j]);
  for (int i = 0; i < n; ++i)  // (23) with the observer's x̂1 for q_m
    eta_L[i] = dag.Add(q_md[i] - (opt.eta_L_from_q_m ? ex(d.q_m[i]) : x1_hat[i]));

  // (91): η̇_L = Ω1 + (Ω2 + k_o) η − x̂2, and the link error system adds ηᵀK_m η_L,
  // so the η–η_L cross term is η_Lᵀ(Ω2 + k_o + K_m)η ("2K_f" in the paper):
  // x_2d = Ω1 + k_s η_L + k_n7 (Ω2 + k_o + K_m)(Ω2 + k_o + K_m)ᵀ η_L, damping on η_L.
  std::vector<ex> Omega2K(Omega2);
  for (int i = 0; i < n; ++i) Omega2K[i * n + i] = dag.Add(Omega2[i * n + i] + Ko[i] + Km[i]);
  const std::vector<ex> damp_L = OuterTimes(dag, n, Omega2K, eta_L);
  std::vector<ex> x_2d(n), eta_a(n);
  for (int i = 0; i < n; ++i) {
    x_2d[i] = dag.Add(Omega1[i] + ks * eta_L[i] + kn7 * damp_L[i]);
    eta_a[i] = dag.Add(x_2d[i] - x2_hat[i]);  // eq. (90)
  }

  // (93): ẋ_2d = Ω3 + Ω4 η.
  std::vector<ex> Omega3(n), Omega4(n * n);
  for (int i = 0; i < n; ++i) Omega3[i] = dag.Derivative(x_2d[i], drift);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) Omega4[i * n + j] = dag.Derivative(x_2d[i], along_eta[j]);

  // (89): u = J(k_s η_a + Ω3 + η_L + k_n8 Ω4 Ω4ᵀ η_a) − K_m(q − x̂1) + B x̂2.
  const std::vector<ex> damp_a = OuterTimes(dag, n, Omega4, eta_a);
  std::vector<ex> u(n), x2_hat_dot(n);
  for (int i = 0; i < n; ++i) {
    u[i] = dag.Add(J[i] * (ks * eta_a[i] + Omega3[i] + eta_L[i] + kn8 * damp_a[i]) - Km[i] * (d.q[i] - x1_hat[i]) +
                   B[i] * x2_hat[i]);
    x2_hat_dot[i] = dag.Add((Km[i] * (d.q[i] - x1_hat[i]) - B[i] * x2_hat[i] + u[i]) / J[i]);  // eq. (87)
  }

  d.u = u;
  d.State(block::p).derivative = L.p_dot;
  d.State(block::w).derivative = L.w_dot;
  d.State(block::rho).derivative = rho_dot;
  d.State(block::x2_hat).derivative = x2_hat_dot;
  // x(0): p = k e (e_f(0) = 0), w = −Y_dxᵀ e (Φ̂_v(0) = Phi_v_hat0), x̂1(0) = q(0)
  // (ϱ = q + k_o e), x̂2(0) = 0: the actuator assumed at rest at the link position.
  for (int i = 0; i < n; ++i) d.State(block::p).initial.push_back(dag.Add(L.K[i] * e[i]));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < p; ++j) d.State(block::w).initial.push_back(dag.Add(-L.Yd[i * p + j] * e[i]));
  for (int i = 0; i < n; ++i) d.State(block::rho).initial.push_back(dag.Add(d.q[i] + Ko[i] * e[i]));
  d.State(block::x2_hat).initial.assign(n, ex(0));

  d.intermediates = L.Intermediates();
  d.intermediates.insert(
      d.intermediates.end(),
      {OutputBlock(block::Omega_1, n, 1, Omega1, "drift of q̇_md: q̇_md = Ω1 + Ω2 η, eq. (92)"),
       OutputBlock(block::Omega_2, n, n, Omega2, "η coefficient of q̇_md, eq. (92)"),
       OutputBlock(block::x1_hat, n, 1, x1_hat, "observer estimate x̂1 of q_m, eq. (88)"),
       OutputBlock(block::eta_L, n, 1, eta_L, "η_L = q_md − x̂1"),
       OutputBlock(block::x_2d, n, 1, x_2d, "desired observer velocity, eq. (91) corrected"),
       OutputBlock(block::eta_a, n, 1, eta_a, "η_a = x_2d − x̂2, eq. (90)"),
       OutputBlock(block::Omega_3, n, 1, Omega3, "drift of ẋ_2d: ẋ_2d = Ω3 + Ω4 η, eq. (93)"),
       OutputBlock(block::Omega_4, n, n, Omega4, "η coefficient of ẋ_2d, eq. (93)"),
       OutputBlock(block::u, n, 1, u, "control torque, eq. (89)")});

  proof.Require(block::Omega_1, Omega1);
  for (const auto& b : d.intermediates) proof.Require(b.name, b.values);
  proof.Require("state derivative", d.StateDerivative());
  proof.Require("initial state", d.InitialState());
  return d;
}

}  // namespace rlfj::codegen
