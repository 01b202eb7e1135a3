#include "codegen/link_design.h"

#include <cstdlib>
#include <cstring>
#include <map>
#include <stdexcept>

#include "codegen/zero_test.h"
#include "core/block_names.h"

namespace rlfj::codegen {

using GiNaC::ex;
using GiNaC::symbol;

LinkDesign DeriveLinkDesign(SymbolicModel& m) {
  Dag& dag = m.dag;
  LinkDesign L;
  const int n = m.n, p = static_cast<int>(m.num_base_params()), np = n * p;
  L.n = n;
  L.p = p;
  for (int k = 0; k <= 4; ++k) L.qdes.push_back(NumberedSymbols("qdes" + std::to_string(k) + "_", n));
  for (const auto& v : L.qdes) L.qd_jet.insert(L.qd_jet.end(), v.begin(), v.end());
  L.q = m.q;
  L.eta = NumberedSymbols("eta", n);
  L.qdes5 = NumberedSymbols("qdes5_", n);
  L.P = NumberedSymbols("p", n);
  L.W = NumberedSymbols("w", np);
  L.K = NumberedSymbols("k", n);
  L.Psi = NumberedSymbols("Psi", n);
  L.Gamma = NumberedSymbols("Gamma", np);
  L.Phi0 = NumberedSymbols("Phi0_", np);

  L.e.resize(n);
  L.th.resize(n);
  L.y.resize(n);
  L.cosh2.resize(n);
  for (int i = 0; i < n; ++i) {
    L.e[i] = dag.Add(L.qdes[0][i] - L.q[i]);                  // eq. (14)
    L.th[i] = dag.Add(GiNaC::tanh(L.e[i]));
    L.y[i] = dag.Add(L.P[i] - L.K[i] * L.e[i]);               // eq. (34): y = Tanh(e_f)
    L.cosh2[i] = dag.Add(1 / (1 - GiNaC::pow(L.y[i], 2)));    // Cosh²(e_f) = 1/(1 − y²)
  }
  // Y_d at the desired trajectory, and its time derivatives along the jet.
  std::map<size_t, ex> memo;
  GiNaC::exmap at_desired;
  for (int i = 0; i < n; ++i) {
    at_desired[m.q[i]] = L.qdes[0][i];
    at_desired[m.qd[i]] = L.qdes[1][i];
    at_desired[m.qdd[i]] = L.qdes[2][i];
  }
  L.Yd.resize(np);
  for (int k = 0; k < np; ++k) L.Yd[k] = dag.Substitute(m.Y[k], at_desired, memo);
  for (int k = 0; k <= 4; ++k)
    for (int i = 0; i < n; ++i) L.jet_seeds[L.qdes[k][i]] = k < 4 ? ex(L.qdes[k + 1][i]) : ex(L.qdes5[i]);
  Dag::Direction along_jet(L.jet_seeds);
  L.Yd_dot.resize(np);
  L.Yd_ddot.resize(np);
  for (int k = 0; k < np; ++k) L.Yd_dot[k] = dag.Derivative(L.Yd[k], along_jet);
  for (int k = 0; k < np; ++k) L.Yd_ddot[k] = dag.Derivative(L.Yd_dot[k], along_jet);

  // Φ̂_v = Φ̂_v(0) + Γ (Y_dxᵀ e + w): integration by parts of eq. (30), w(0) = −Y_dx(0)ᵀ e(0).
  L.Phi.resize(np);
  L.q_md.resize(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < p; ++j) {
      const int c = i * p + j;
      L.Phi[c] = dag.Add(L.Phi0[c] + L.Gamma[c] * (L.Yd[c] * L.e[i] + L.W[c]));
    }
  for (int i = 0; i < n; ++i) {  // eq. (28) with diagonal k, Ψ
    ex s = L.q[i] - L.K[i] * L.Psi[i] * L.cosh2[i] * L.y[i] + L.Psi[i] * L.th[i];
    for (int j = 0; j < p; ++j) s += L.Yd[i * p + j] * L.Phi[i * p + j];
    L.q_md[i] = dag.Add(s);
  }

  // Time derivatives of the link-side inputs, through the direction symbols η.
  L.seeds = L.jet_seeds;
  L.s_e.resize(n);
  L.p_dot.resize(n);
  L.w_dot.resize(np);
  for (int i = 0; i < n; ++i) {
    L.s_e[i] = L.alpha1 * L.th[i] + L.alpha2 * L.y[i];
    L.seeds[L.q[i]] = L.qdes[1][i] - L.eta[i] + L.s_e[i];  // q̇ = q̇_d − ė, ė = η − α1 Tanh(e) − α2 y
    L.p_dot[i] = dag.Add((1 - GiNaC::pow(L.y[i], 2)) * (L.alpha2 * L.th[i] - L.alpha3 * L.y[i]) -
                         L.K[i] * L.s_e[i]);  // eq. (34)
    L.seeds[L.P[i]] = L.p_dot[i];
    for (int j = 0; j < p; ++j) {
      const int c = i * p + j;
      L.w_dot[c] = dag.Add(-L.Yd_dot[c] * L.e[i] + L.Yd[c] * L.s_e[i]);
      L.seeds[L.W[c]] = L.w_dot[c];
    }
  }
  return L;
}

ControllerDerivation LinkDesign::NewDerivation() const {
  ControllerDerivation d;
  d.n = n;
  d.p = p;
  d.qd_jet = qd_jet;
  d.q = q;
  d.q_m = NumberedSymbols("qm", n);
  return d;
}

std::vector<ex> LinkDesign::Expanded(const std::vector<ex>& Y) const {
  const int np = n * p;
  std::vector<ex> Yx(n * np, ex(0));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < p; ++j) Yx[i * np + i * p + j] = Y[i * p + j];
  return Yx;
}

Block LinkDesign::InputBlockOf(const std::string& name) const {
  if (name == block::p) return InputBlock(block::p, P, "tanh-filter state, eq. (34); y = p − k e");
  if (name == block::w) return InputBlock(block::w, W, "integration-by-parts state of Φ̂_v (Remark 2)");
  if (name == block::k) return InputBlock(block::k, K, "diagonal control gain k, eqs. (22), (28)");
  if (name == block::Psi) return InputBlock(block::Psi, Psi, "diagonal control gain Ψ, eq. (28)");
  if (name == block::alpha1) return InputBlock(block::alpha1, {alpha1}, "filter gain α1, eq. (21)");
  if (name == block::alpha2) return InputBlock(block::alpha2, {alpha2}, "filter gain α2, eq. (21)");
  if (name == block::alpha3) return InputBlock(block::alpha3, {alpha3}, "filter gain α3, eq. (22)");
  if (name == block::Gamma) return InputBlock(block::Gamma, Gamma, "diagonal adaptation gain Γ, eq. (30)");
  if (name == block::Phi_v_hat0) return InputBlock(block::Phi_v_hat0, Phi0, "initial estimate Φ̂_v(0)");
  throw std::logic_error("no link-side block '" + name + "'");
}

std::vector<Block> LinkDesign::Intermediates() const {
  const int np = n * p;
  return {OutputBlock(block::e, n, 1, e, "tracking error q_d − q, eq. (14)"),
          OutputBlock(block::y, n, 1, y, "y = Tanh(e_f) = p − k e, eq. (33)"),
          OutputBlock(block::Y_dx, n, np, Expanded(Yd), "expanded desired regressor, eq. (16)"),
          OutputBlock(block::Y_dx_dot, n, np, Expanded(Yd_dot), "d/dt Y_dx"),
          OutputBlock(block::Y_dx_ddot, n, np, Expanded(Yd_ddot), "d²/dt² Y_dx"),
          OutputBlock(block::Phi_v_hat, np, 1, Phi, "estimate Φ̂_v, eq. (30) integrated by parts"),
          OutputBlock(block::q_md, n, 1, q_md, "desired actuator position, eq. (28)")};
}

void LinkDesign::Forbid(Implementability& proof) const {
  proof.Forbid(eta, "the filtered tracking error η (eq. 21), which needs the link velocity");
  proof.Forbid(qdes5, "the fifth derivative of q_d, which the trajectory does not provide");
}

void LinkDesign::CancelPhiDrift(Dag& dag, Dag::Direction& drift, const Implementability& proof) const {
  // The zero proof: the randomised test (codegen/zero_test.h) proves each
  // entry up to a failure probability ≤ 2^-128 without the full expansion,
  // which on a 6-DOF arm was most of the derivation. Its "nonzero" can also
  // mean an identity the test does not model (e.g. an angle sum), so that is
  // settled by the exact expansion. RLFJ_ZERO_PROOF=exact always expands (the
  // old proof); =random never does (tests use it to show that the randomised
  // test alone accepts every shipped design).
  const char* mode = std::getenv("RLFJ_ZERO_PROOF");
  const bool exact = mode && std::strcmp(mode, "exact") == 0, random_only = mode && std::strcmp(mode, "random") == 0;
  std::vector<ex> dphi;
  for (const auto& phi : Phi) dphi.push_back(dag.Derivative(phi, drift));
  std::vector<ZeroTestResult> random(dphi.size());
  if (!exact) random = RandomZeroTest(dag, dphi);
  for (size_t c = 0; c < Phi.size(); ++c) {
    proof.Require(block::a, {dphi[c]});  // the drift of Φ̂_v enters q̇_md's drift
    const bool zero = random[c].verdict == ZeroVerdict::kZero ||
                      (!random_only && dag.Expand(dphi[c]).expand().is_zero());
    if (!zero)
      throw std::runtime_error("integration by parts of eq. (30) does not cancel in entry " + std::to_string(c));
    if (dag.IsNode(Phi[c])) dag.SetDerivative(drift, Phi[c], 0);
  }
}

void LinkDesign::SetPhiDriftZero(Dag& dag, Dag::Direction& drift) const {
  for (const auto& phi : Phi)
    if (dag.IsNode(phi)) dag.SetDerivative(drift, phi, 0);
}

}  // namespace rlfj::codegen
