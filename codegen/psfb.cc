#include "codegen/psfb.h"

#include <map>
#include <set>
#include <stdexcept>

namespace rlfj {
namespace {

using GiNaC::ex;
using GiNaC::symbol;

std::vector<symbol> Syms(const std::string& prefix, int count) {
  std::vector<symbol> v;
  for (int i = 1; i <= count; ++i) v.emplace_back(prefix + std::to_string(i));
  return v;
}

Block InputBlock(std::string name, std::vector<symbol> syms, std::string doc, int rows = -1) {
  Block b;
  b.name = std::move(name);
  b.rows = rows < 0 ? static_cast<int>(syms.size()) : rows;
  b.cols = static_cast<int>(syms.size()) / b.rows;
  b.symbols = std::move(syms);
  b.doc = std::move(doc);
  return b;
}

Block OutputBlock(std::string name, int rows, int cols, std::vector<ex> values, std::string doc) {
  Block b;
  b.name = std::move(name);
  b.rows = rows;
  b.cols = cols;
  b.values = std::move(values);
  b.doc = std::move(doc);
  return b;
}

// Why a symbol may not appear in an implementable controller term.
struct Forbidden {
  std::map<ex, std::string, GiNaC::ex_is_less> why;
  void Add(const std::vector<symbol>& syms, const std::string& reason) {
    for (const auto& s : syms) why[s] = reason;
  }
};

class Builder {
 public:
  Builder(SymbolicModel& m, const PsfbOptions& opt) : m_(m), dag_(m.dag), opt_(opt), n_(m.n) {
    p_ = static_cast<int>(m.num_base_params());
  }

  PsfbDerivation Build();

 private:
  // Inputs of `e` (non-node symbols reachable through the DAG).
  std::set<ex, GiNaC::ex_is_less> InputsOf(const ex& e) const {
    std::set<ex, GiNaC::ex_is_less> out;
    std::vector<ex> roots{e};
    for (size_t i : dag_.Reachable(roots))
      for (const auto& s : dag_.SymbolsOf(dag_.Definition(i)))
        if (!dag_.IsNode(s)) out.insert(s);
    for (const auto& s : dag_.SymbolsOf(e))
      if (!dag_.IsNode(s)) out.insert(s);
    return out;
  }

  // The implementability proof for one term: every input it depends on must
  // be a measurement, a controller state, a gain, or the desired jet.
  void RequireImplementable(const std::string& term, const std::vector<ex>& values) const {
    for (size_t k = 0; k < values.size(); ++k)
      for (const auto& s : InputsOf(values[k])) {
        if (allowed_.count(s)) continue;
        auto it = forbidden_.why.find(s);
        const std::string reason = it != forbidden_.why.end() ? it->second : "not a runtime input of the controller";
        throw std::runtime_error("controller term '" + term + "' (entry " + std::to_string(k) +
                                 ") is not implementable: it depends on '" + ToString(s) + "', " + reason);
      }
  }

  SymbolicModel& m_;
  Dag& dag_;
  PsfbOptions opt_;
  int n_, p_;
  std::set<ex, GiNaC::ex_is_less> allowed_;
  Forbidden forbidden_;
};

PsfbDerivation Builder::Build() {
  const int n = n_, p = p_, np = n * p;
  PsfbDerivation d;
  d.n = n;
  d.p = p;
  // ---- runtime inputs
  std::vector<std::vector<symbol>> qdes;
  for (int k = 0; k <= 4; ++k) qdes.push_back(Syms("qdes" + std::to_string(k) + "_", n));
  for (const auto& v : qdes) d.qd_jet.insert(d.qd_jet.end(), v.begin(), v.end());
  d.q = m_.q;
  d.q_m = Syms("qm", n);
  const auto P = Syms("p", n), W = Syms("w", np);
  const auto e01 = Syms("eps01_", n), e02 = Syms("eps02_", n), e11 = Syms("eps11_", n), e12 = Syms("eps12_", n),
             e21 = Syms("eps21_", n), e22 = Syms("eps22_", n), v01 = Syms("v01_", n), v02 = Syms("v02_", n);
  const auto thL_hat = Syms("thL_hat", 3 * n), thf_hat = Syms("thf_hat", 3 * n);
  d.states = {InputBlock("p", P, "tanh-filter state, eq. (34); y = p − k e"),
              InputBlock("w", W, "integration-by-parts state of Φ̂_v (Remark 2)"),
              InputBlock("eps_01", e01, "filter ε0, eq. (43)"),
              InputBlock("eps_02", e02, "filter ε0, eq. (43)"),
              InputBlock("eps_11", e11, "filter ε1, eq. (43)"),
              InputBlock("eps_12", e12, "filter ε1, eq. (43)"),
              InputBlock("eps_21", e21, "filter ε2, eq. (43)"),
              InputBlock("eps_22", e22, "filter ε2, eq. (43)"),
              InputBlock("v_01", v01, "filter v0, eq. (43)"),
              InputBlock("v_02", v02, "filter v0, eq. (43)"),
              InputBlock("theta_L_hat", thL_hat, "estimate of θ_L = (J_i, B_i, K_mi) per joint, eq. (61)"),
              InputBlock("theta_f_hat", thf_hat, "estimate of θ_f = (B_i/J_i, K_mi/J_i, 1/J_i) per joint, eq. (73)")};
  const auto K = Syms("k", n), Psi = Syms("Psi", n), kL = Syms("kL", n), km = Syms("km", n);
  const symbol alpha1("alpha1"), alpha2("alpha2"), alpha3("alpha3"), kf1("kf1"), kf2("kf2"), kn2("kn2"), kn3("kn3"),
      kn4("kn4"), kn5("kn5"), kn6("kn6"), Jbar("J_bar"), Kmbar("K_m_bar");
  const auto Gamma = Syms("Gamma", np), GammaL = Syms("GammaL", 3 * n), Gammaf = Syms("Gammaf", 3 * n);
  const auto Phi0 = Syms("Phi0_", np), thL0 = Syms("thL0_", 3 * n), thf0 = Syms("thf0_", 3 * n);
  d.gains = {InputBlock("k", K, "diagonal control gain k, eqs. (22), (28)"),
             InputBlock("Psi", Psi, "diagonal control gain Ψ, eq. (28)"),
             InputBlock("k_L", kL, "diagonal control gain k_L, eq. (60)"),
             InputBlock("k_m", km, "diagonal control gain k_m, eq. (72)"),
             InputBlock("alpha1", {alpha1}, "filter gain α1, eq. (21)"),
             InputBlock("alpha2", {alpha2}, "filter gain α2, eq. (21)"),
             InputBlock("alpha3", {alpha3}, "filter gain α3, eq. (22)"),
             InputBlock("k_f1", {kf1}, "filter gain k_f1, eq. (42)"),
             InputBlock("k_f2", {kf2}, "filter gain k_f2, eq. (42)"),
             InputBlock("k_n2", {kn2}, "nonlinear damping gain, eq. (60)"),
             InputBlock("k_n3", {kn3}, "nonlinear damping gain, eq. (60)"),
             InputBlock("k_n4", {kn4}, "nonlinear damping gain, eq. (60)"),
             InputBlock("k_n5", {kn5}, "nonlinear damping gain, eq. (72)"),
             InputBlock("k_n6", {kn6}, "nonlinear damping gain, eq. (72)"),
             InputBlock("J_bar", {Jbar}, "bound J̄ of Assumption 2"),
             InputBlock("K_m_bar", {Kmbar}, "bound K̄_m of Assumption 2"),
             InputBlock("Gamma", Gamma, "diagonal adaptation gain Γ, eq. (30)"),
             InputBlock("Gamma_L", GammaL, "diagonal adaptation gain Γ_L, eq. (61)"),
             InputBlock("Gamma_f", Gammaf, "diagonal adaptation gain Γ_f, eq. (73)"),
             InputBlock("Phi_v_hat0", Phi0, "initial estimate Φ̂_v(0)"),
             InputBlock("theta_L_hat0", thL0, "initial estimate θ̂_L(0)"),
             InputBlock("theta_f_hat0", thf0, "initial estimate θ̂_f(0)")};
  for (const auto& s : d.qd_jet) allowed_.insert(s);
  for (const auto& s : d.q) allowed_.insert(s);
  for (const auto& s : d.q_m) allowed_.insert(s);
  for (const auto& s : d.StateSymbols()) allowed_.insert(s);
  for (const auto& s : d.GainSymbols()) allowed_.insert(s);

  // ---- symbols a controller must never see
  const auto eta = Syms("eta", n), rt2 = Syms("rt2_", n), thf_true = Syms("thf_true", 3 * n);
  const auto J_true = Syms("J_true", n), B_true = Syms("B_true", n), Km_true = Syms("Km_true", n);
  const auto qdot = Syms("qdot", n), u_sym = Syms("u_sym", n), thf_hat_dot = Syms("thf_hat_dot", 3 * n);
  const auto qdes5 = Syms("qdes5_", n);
  forbidden_.Add(eta, "the filtered tracking error η (eq. 21), which needs the link velocity");
  forbidden_.Add(rt2, "the actuator-velocity estimation error r̃2 (eq. 46)");
  forbidden_.Add(thf_true, "a true plant parameter θ_f = (B/J, K_m/J, 1/J)");
  forbidden_.Add(J_true, "a true plant parameter J");
  forbidden_.Add(B_true, "a true plant parameter B");
  forbidden_.Add(Km_true, "a true plant parameter K_m");
  forbidden_.Add(qdot, "the link velocity q̇, which is not measured");
  forbidden_.Add(u_sym, "the control input u itself (an algebraic loop)");
  forbidden_.Add(thf_hat_dot, "the update law of θ̂_f, which is defined only after u");
  forbidden_.Add(qdes5, "the fifth derivative of q_d, which the trajectory does not provide");
  std::vector<symbol> directions;
  directions.insert(directions.end(), eta.begin(), eta.end());
  directions.insert(directions.end(), rt2.begin(), rt2.end());
  directions.insert(directions.end(), thf_true.begin(), thf_true.end());

  // ---- link-side signals
  std::vector<ex> e(n), th(n), y(n), cosh2(n);
  for (int i = 0; i < n; ++i) {
    e[i] = dag_.Add(qdes[0][i] - d.q[i]);                  // eq. (14)
    th[i] = dag_.Add(GiNaC::tanh(e[i]));
    y[i] = dag_.Add(P[i] - K[i] * e[i]);                   // eq. (34): y = Tanh(e_f)
    cosh2[i] = dag_.Add(1 / (1 - GiNaC::pow(y[i], 2)));    // Cosh²(e_f) = 1/(1 − y²)
  }
  d.y = y;
  // Y_d at the desired trajectory, and its time derivatives along the jet.
  std::map<size_t, ex> memo;
  GiNaC::exmap at_desired;
  for (int i = 0; i < n; ++i) {
    at_desired[m_.q[i]] = qdes[0][i];
    at_desired[m_.qd[i]] = qdes[1][i];
    at_desired[m_.qdd[i]] = qdes[2][i];
  }
  std::vector<ex> Yd(n * p);
  for (int k = 0; k < n * p; ++k) Yd[k] = dag_.Substitute(m_.Y[k], at_desired, memo);
  GiNaC::exmap jet_seeds;
  for (int k = 0; k <= 4; ++k)
    for (int i = 0; i < n; ++i) jet_seeds[qdes[k][i]] = k < 4 ? ex(qdes[k + 1][i]) : ex(qdes5[i]);
  Dag::Direction along_jet(jet_seeds);
  std::vector<ex> Yd_dot(n * p), Yd_ddot(n * p);
  for (int k = 0; k < n * p; ++k) Yd_dot[k] = dag_.Derivative(Yd[k], along_jet);
  for (int k = 0; k < n * p; ++k) Yd_ddot[k] = dag_.Derivative(Yd_dot[k], along_jet);
  auto expanded = [&](const std::vector<ex>& Y) {  // eq. (16): Y_dx = blockdiag of the rows of Y_d
    std::vector<ex> Yx(n * np, ex(0));
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < p; ++j) Yx[i * np + i * p + j] = Y[i * p + j];
    return Yx;
  };

  // Φ̂_v = Φ̂_v(0) + Γ (Y_dxᵀ e + w): integration by parts of eq. (30), w(0) = −Y_dx(0)ᵀ e(0).
  std::vector<ex> Phi(np), q_md(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < p; ++j) {
      const int c = i * p + j;
      Phi[c] = dag_.Add(Phi0[c] + Gamma[c] * (Yd[c] * e[i] + W[c]));
    }
  for (int i = 0; i < n; ++i) {  // eq. (28) with diagonal k, Ψ
    ex s = d.q[i] - K[i] * Psi[i] * cosh2[i] * y[i] + Psi[i] * th[i];
    for (int j = 0; j < p; ++j) s += Yd[i * p + j] * Phi[i * p + j];
    q_md[i] = dag_.Add(s);
  }

  // ---- the derivative of every input: physical time derivatives expressed
  // through measurable signals and the direction symbols η, r̃2, θ_f.
  GiNaC::exmap seed = jet_seeds;
  std::vector<ex> p_dot(n), w_dot(np);
  for (int i = 0; i < n; ++i) {
    const ex s_e = alpha1 * th[i] + alpha2 * y[i];
    seed[d.q[i]] = qdes[1][i] - eta[i] + s_e;  // q̇ = q̇_d − ė, ė = η − α1 Tanh(e) − α2 y
    seed[d.q_m[i]] = rt2[i] + e02[i] - thf_true[3 * i] * (d.q_m[i] + e12[i]) - thf_true[3 * i + 1] * e22[i] +
                     thf_true[3 * i + 2] * v02[i];  // eq. (47)
    p_dot[i] = dag_.Add((1 - GiNaC::pow(y[i], 2)) * (alpha2 * th[i] - alpha3 * y[i]) - K[i] * s_e);  // eq. (34)
    seed[P[i]] = p_dot[i];
    for (int j = 0; j < p; ++j) {
      const int c = i * p + j;
      w_dot[c] = dag_.Add(-Yd_dot[c] * e[i] + Yd[c] * s_e);
      seed[W[c]] = w_dot[c];
    }
  }
  std::vector<ex> x_dot_filters;  // eq. (43): ε0, ε1, ε2, v0 with A0 = [[−k_f1, 1], [−k_f2, 0]]
  std::vector<std::vector<ex>> fdot(8, std::vector<ex>(n));
  for (int i = 0; i < n; ++i) {
    const ex qm = d.q_m[i];
    fdot[0][i] = dag_.Add(-kf1 * e01[i] + e02[i] + kf1 * qm);
    fdot[1][i] = dag_.Add(-kf2 * e01[i] + kf2 * qm);
    fdot[2][i] = dag_.Add(-kf1 * e11[i] + e12[i] + qm);
    fdot[3][i] = dag_.Add(-kf2 * e11[i]);
    fdot[4][i] = dag_.Add(-kf1 * e21[i] + e22[i]);
    fdot[5][i] = dag_.Add(-kf2 * e21[i] + qm - d.q[i]);
    fdot[6][i] = dag_.Add(-kf1 * v01[i] + v02[i]);
    seed[e01[i]] = fdot[0][i];
    seed[e02[i]] = fdot[1][i];
    seed[e11[i]] = fdot[2][i];
    seed[e12[i]] = fdot[3][i];
    seed[e21[i]] = fdot[4][i];
    seed[e22[i]] = fdot[5][i];
    seed[v01[i]] = fdot[6][i];
    seed[v02[i]] = -kf2 * v01[i] + u_sym[i];
  }
  for (int c = 0; c < 3 * n; ++c) seed[thf_hat[c]] = thf_hat_dot[c];

  // Affinity of every seed in (η, r̃2, θ_f): with q_md and u_m free of them,
  // q̇_md and u̇_m are then affine in them by the chain rule.
  for (const auto& [sym, value] : seed)
    for (const auto& a : directions) {
      if (!value.has(a)) continue;
      for (const auto& b : directions)
        if (!value.diff(a).diff(b).expand().is_zero())
          throw std::runtime_error("the derivative of '" + ToString(sym) + "' is not affine in '" + ToString(a) +
                                   "', '" + ToString(b) + "'");
    }

  // Directions: the drift (all direction symbols zero) and one per symbol.
  GiNaC::exmap zero;
  for (const auto& a : directions) zero[a] = 0;
  GiNaC::exmap drift_seed;
  for (const auto& [sym, value] : seed) drift_seed[sym] = value.subs(zero);
  if (opt_.keep_link_velocity_in_a)
    for (int i = 0; i < n; ++i) drift_seed[d.q[i]] = qdot[i];
  auto direction = [&](const symbol& a) {
    GiNaC::exmap s;
    for (const auto& [sym, value] : seed)
      if (value.has(a)) s[sym] = value.diff(a);
    return Dag::Direction(s);
  };
  Dag::Direction drift(drift_seed);
  std::vector<Dag::Direction> along_eta, along_rt2, along_thf;
  for (int i = 0; i < n; ++i) along_eta.push_back(direction(eta[i]));
  for (int i = 0; i < n; ++i) along_rt2.push_back(direction(rt2[i]));
  for (int c = 0; c < 3 * n; ++c) along_thf.push_back(direction(thf_true[c]));

  // Φ̂̇_v has no drift: the integration-by-parts terms cancel exactly (shown
  // after expansion), so the cancelled node is not emitted.
  for (int c = 0; c < np; ++c) {
    const ex dphi = dag_.Derivative(Phi[c], drift);
    RequireImplementable("a", {dphi});  // the drift of Φ̂_v enters a
    if (!dag_.Expand(dphi).expand().is_zero())
      throw std::runtime_error("integration by parts of eq. (30) does not cancel in entry " + std::to_string(c));
    if (dag_.IsNode(Phi[c])) dag_.SetDerivative(drift, Phi[c], 0);
  }

  // Step 1: q̇_md = a + Ω1 η.
  std::vector<ex> a(n), Omega1(n * n);
  for (int i = 0; i < n; ++i) a[i] = dag_.Derivative(q_md[i], drift);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) Omega1[i * n + j] = dag_.Derivative(q_md[i], along_eta[j]);

  // Step 2: Y_L θ_L := J(a − ε02) + B(q_m + ε12) + K_m ε22, coefficients by differentiation (eq. 56).
  std::vector<ex> Y_L(n * 3 * n, ex(0)), eta_L(n);
  for (int i = 0; i < n; ++i) {
    const ex YLthL = J_true[i] * (a[i] - e02[i]) + B_true[i] * (d.q_m[i] + e12[i]) + Km_true[i] * e22[i];
    const symbol* th_L[3] = {&J_true[i], &B_true[i], &Km_true[i]};
    for (int c = 0; c < 3; ++c) Y_L[i * 3 * n + 3 * i + c] = dag_.Add(YLthL.diff(*th_L[c]));
    eta_L[i] = dag_.Add(q_md[i] - d.q_m[i]);  // eq. (23)
  }

  // Step 3: u_m (60) with Ω1² read as Ω1 Ω1ᵀ; η_m = u_m − v02 (59).
  auto outer_times = [&](const std::vector<ex>& Om, const std::vector<ex>& v) {  // Ω Ωᵀ v
    std::vector<ex> t(n), r(n);
    for (int j = 0; j < n; ++j) {
      ex s = 0;
      for (int i = 0; i < n; ++i) s += Om[i * n + j] * v[i];
      t[j] = dag_.Add(s);
    }
    for (int i = 0; i < n; ++i) {
      ex s = 0;
      for (int j = 0; j < n; ++j) s += Om[i * n + j] * t[j];
      r[i] = dag_.Add(s);
    }
    return r;
  };
  const std::vector<ex> O1O1eL = outer_times(Omega1, eta_L);
  std::vector<ex> u_m(n), eta_m(n), thL_dot(3 * n);
  for (int i = 0; i < n; ++i) {
    ex s = (kL[i] + kn2 * Kmbar * Kmbar + kn4 * Jbar * Jbar) * eta_L[i] + kn3 * Jbar * Jbar * O1O1eL[i];
    for (int c = 0; c < 3 * n; ++c) s += Y_L[i * 3 * n + c] * thL_hat[c];
    u_m[i] = dag_.Add(s);
    eta_m[i] = dag_.Add(u_m[i] - v02[i]);
  }
  for (int c = 0; c < 3 * n; ++c) {  // eq. (61)
    ex s = 0;
    for (int i = 0; i < n; ++i) s += Y_L[i * 3 * n + c] * eta_L[i];
    thL_dot[c] = dag_.Add(GammaL[c] * s);
    seed[thL_hat[c]] = thL_dot[c];
  }
  // θ̂̇_L is known only now; rebuild the drift with it (the seeds of the other
  // directions do not involve θ̂_L).
  for (int c = 0; c < 3 * n; ++c) drift_seed[thL_hat[c]] = thL_dot[c];
  Dag::Direction drift2(drift_seed);
  for (int c = 0; c < np; ++c)
    if (dag_.IsNode(Phi[c])) dag_.SetDerivative(drift2, Phi[c], 0);

  // Step 4: η̇_m = u̇_m + k_f2 v01 − u = Ω2 + Y_f θ_f + Ω3 η + Ω4 r̃2 − u (70).
  std::vector<ex> Omega2(n), Omega3(n * n), Omega4(n * n), Y_f(n * 3 * n);
  for (int i = 0; i < n; ++i) Omega2[i] = dag_.Add(dag_.Derivative(u_m[i], drift2) + kf2 * v01[i]);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      Omega3[i * n + j] = dag_.Derivative(u_m[i], along_eta[j]);
      Omega4[i * n + j] = dag_.Derivative(u_m[i], along_rt2[j]);
    }
  for (int c = 0; c < 3 * n; ++c)
    for (int i = 0; i < n; ++i) Y_f[i * 3 * n + c] = dag_.Derivative(u_m[i], along_thf[c]);

  // Step 5: u (72) with Ω3², Ω4² read as Ω3 Ω3ᵀ, Ω4 Ω4ᵀ; update law (73).
  const std::vector<ex> O3O3em = outer_times(Omega3, eta_m), O4O4em = outer_times(Omega4, eta_m);
  std::vector<ex> u(n), thf_dot(3 * n);
  for (int i = 0; i < n; ++i) {
    ex s = km[i] * eta_m[i] + Omega2[i] + kn5 * O3O3em[i] + kn6 * O4O4em[i] + eta_L[i];
    for (int c = 0; c < 3 * n; ++c) s += Y_f[i * 3 * n + c] * thf_hat[c];
    u[i] = dag_.Add(s);
  }
  for (int c = 0; c < 3 * n; ++c) {
    ex s = 0;
    for (int i = 0; i < n; ++i) s += Y_f[i * 3 * n + c] * eta_m[i];
    thf_dot[c] = dag_.Add(Gammaf[c] * s);
  }

  // ---- outputs
  d.u = u;
  d.x_dot.insert(d.x_dot.end(), p_dot.begin(), p_dot.end());
  d.x_dot.insert(d.x_dot.end(), w_dot.begin(), w_dot.end());
  for (int f = 0; f < 7; ++f) d.x_dot.insert(d.x_dot.end(), fdot[f].begin(), fdot[f].end());
  for (int i = 0; i < n; ++i) d.x_dot.push_back(dag_.Add(-kf2 * v01[i] + u[i]));  // v̇02 = −k_f2 v01 + u
  d.x_dot.insert(d.x_dot.end(), thL_dot.begin(), thL_dot.end());
  d.x_dot.insert(d.x_dot.end(), thf_dot.begin(), thf_dot.end());
  // x(0): p(0) = k e(0) (so e_f(0) = 0), w(0) = −Y_dx(0)ᵀ e(0) (so Φ̂_v(0) = Φ̂_v0), filters at rest.
  for (int i = 0; i < n; ++i) d.x0.push_back(dag_.Add(K[i] * e[i]));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < p; ++j) d.x0.push_back(dag_.Add(-Yd[i * p + j] * e[i]));
  for (int f = 0; f < 8 * n; ++f) d.x0.push_back(0);
  d.x0.insert(d.x0.end(), thL0.begin(), thL0.end());
  d.x0.insert(d.x0.end(), thf0.begin(), thf0.end());

  d.intermediates = {
      OutputBlock("e", n, 1, e, "tracking error q_d − q, eq. (14)"),
      OutputBlock("y", n, 1, y, "y = Tanh(e_f) = p − k e, eq. (33)"),
      OutputBlock("Y_dx", n, np, expanded(Yd), "expanded desired regressor, eq. (16)"),
      OutputBlock("Y_dx_dot", n, np, expanded(Yd_dot), "d/dt Y_dx"),
      OutputBlock("Y_dx_ddot", n, np, expanded(Yd_ddot), "d²/dt² Y_dx"),
      OutputBlock("Phi_v_hat", np, 1, Phi, "estimate Φ̂_v, eq. (30) integrated by parts"),
      OutputBlock("q_md", n, 1, q_md, "desired actuator position, eq. (28)"),
      OutputBlock("a", n, 1, a, "η-free part of q̇_md: q̇_md = a + Ω1 η"),
      OutputBlock("Omega_1", n, n, Omega1, "η coefficient of q̇_md, eq. (58)"),
      OutputBlock("Y_L", n, 3 * n, Y_L, "regressor of Y_L θ_L, eq. (56)"),
      OutputBlock("eta_L", n, 1, eta_L, "η_L = q_md − q_m, eq. (23)"),
      OutputBlock("u_m", n, 1, u_m, "embedded control, eq. (60)"),
      OutputBlock("eta_m", n, 1, eta_m, "η_m = u_m − v02, eq. (59)"),
      OutputBlock("Omega_2", n, 1, Omega2, "drift of η̇_m + u, eq. (70)"),
      OutputBlock("Omega_3", n, n, Omega3, "η coefficient of η̇_m, eq. (70)"),
      OutputBlock("Omega_4", n, n, Omega4, "r̃2 coefficient of η̇_m, eq. (70)"),
      OutputBlock("Y_f", n, 3 * n, Y_f, "θ_f coefficient of η̇_m, eq. (70)"),
      OutputBlock("u", n, 1, u, "control torque, eq. (72)")};

  // ---- implementability proof
  RequireImplementable("a", a);  // first, so that a broken drift is named as such
  for (const auto& b : d.intermediates) RequireImplementable(b.name, b.values);
  RequireImplementable("state derivative", d.x_dot);
  RequireImplementable("initial state", d.x0);
  return d;
}

}  // namespace

std::vector<GiNaC::symbol> PsfbDerivation::StateSymbols() const {
  std::vector<GiNaC::symbol> v;
  for (const auto& b : states) v.insert(v.end(), b.symbols.begin(), b.symbols.end());
  return v;
}

std::vector<GiNaC::symbol> PsfbDerivation::GainSymbols() const {
  std::vector<GiNaC::symbol> v;
  for (const auto& b : gains) v.insert(v.end(), b.symbols.begin(), b.symbols.end());
  return v;
}

PsfbDerivation DerivePsfb(SymbolicModel& model, const PsfbOptions& options) {
  return Builder(model, options).Build();
}

}  // namespace rlfj
