#include "verify/ofb_lyapunov.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <fmt/core.h>
#include <limits>
#include <stdexcept>

#include "core/block_names.h"
#include "runtime/psfb_gains.h"
#include "verify/closed_loop.h"
#include "verify/flow_rates.h"

namespace rlfj::verify {
namespace {

using Cplx = std::complex<double>;

// Index helpers over the ofb layouts.
struct Layout {
  const GeneratedControllerInfo& info;
  const BlockInfo& I(const char* name) const { return GeneratedControllerInfo::Find(info.intermediate_blocks, name); }
  const BlockInfo& G(const char* name) const { return GeneratedControllerInfo::Find(info.gain_blocks, name); }
  const BlockInfo& S(const char* name) const { return GeneratedControllerInfo::Find(info.state_blocks, name); }
};

// V5 (94) from the (moved) closed-loop state and the controller's intermediates there.
template <typename S>
S V5(const RobotModel& r, const Layout& L, const std::vector<S>& q, const std::vector<S>& q_dot,
     const std::vector<S>& q_m, const std::vector<S>& q_m_dot, const std::vector<S>& x, const std::vector<S>& jet,
     const std::vector<S>& gains, const std::vector<S>& inter, const std::vector<double>& Phi_true) {
  using std::cosh, std::log, std::tanh;
  const int n = r.dof;
  auto g = [&](const char* name, int k = 0) { return gains[L.G(name).offset + k]; };
  auto at = [&](const char* name, int k) { return inter[L.I(name).offset + k]; };
  std::vector<S> eta(n), theta(r.theta_true.begin(), r.theta_true.end()), M(n * n);
  S V = 0;
  for (int i = 0; i < n; ++i) {
    const S e = jet[i] - q[i], y = at(block::y, i);
    eta[i] = jet[n + i] - q_dot[i] + g(block::alpha1) * tanh(e) + g(block::alpha2) * y;  // (21)
    // ln cosh(e_f) = −½ ln(1 − y²) with y = Tanh(e_f).
    V += g(block::Psi, i) * g(block::K_m, i) * (log(cosh(e)) - 0.5 * log(1.0 - y * y));
    const S x1t = q_m[i] - at(block::x1_hat, i), x2t = q_m_dot[i] - x[L.S(block::x2_hat).offset + i];
    // Observer error weighted K_m k_o⁻¹ and J k_o⁻¹ (the paper's 1 and J K_m⁻¹ at k_o = K_m).
    V += 0.5 * g(block::K_m, i) / g(block::k_o, i) * x1t * x1t + 0.5 * g(block::J, i) / g(block::k_o, i) * x2t * x2t;
    V += 0.5 * at(block::eta_a, i) * at(block::eta_a, i) + 0.5 * at(block::eta_L, i) * at(block::eta_L, i);
  }
  if constexpr (std::is_same_v<S, double>)
    r.f.mass_matrix(q.data(), theta.data(), M.data());
  else
    r.c.mass_matrix(q.data(), theta.data(), M.data());
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) V += 0.5 * eta[i] * M[i * n + j] * eta[j];
  const BlockInfo& Phi = L.I(block::Phi_v_hat);
  const int p = Phi.size() / n;
  for (int c = 0; c < Phi.size(); ++c) {
    const S gamma = g(block::Gamma, c);
    if (gamma == S(0)) continue;  // not adapted: Φ̃_c constant, no term (see the identity)
    const S tilde = Phi_true[c] - inter[Phi.offset + c];
    V += 0.5 * g(block::K_m, c / p) / gamma * tilde * tilde;
  }
  return V;
}

}  // namespace

ClosedLoopPoint WithGains(const RobotModel& robot, const ClosedLoopPoint& pt, const std::vector<double>& gains) {
  if (pt.kind != "ofb") throw std::invalid_argument("WithGains: an ofb point is needed, not " + pt.kind);
  const Layout L{robot.ofb};
  ClosedLoopPoint out = pt;
  out.gains = gains;
  const BlockInfo &k = L.G(block::k), &p = L.S(block::p);
  for (int i = 0; i < robot.dof; ++i) {
    const double e = pt.jet[i] - pt.q[i];
    out.x[p.offset + i] += (gains[k.offset + i] - pt.gains[k.offset + i]) * e;
  }
  return out;
}

namespace {

// The signals of the analysis at one point (docs/ofb.md), from the plant and
// the controller's intermediates I there.
struct AnalysisSignals {
  double a1 = 0, a2 = 0, a3 = 0, ks = 0, kn7 = 0, kn8 = 0;
  Eigen::VectorXd eta, th, y, etaL, etaa, x2t, x1t, Km, Ko, K, Psi, Bk, Jk;
  Eigen::MatrixXd M, Vm, Om2, Om4, Yx;
  Eigen::VectorXd Phit;  // Φ − Φ̂_v
  int p = 0;             // entries of Φ̂_v per joint
};

AnalysisSignals GatherSignals(const RobotModel& robot, const Layout& L, const ClosedLoopPoint& pt,
                              const std::vector<double>& I, const std::vector<double>& Phi_true) {
  const int n = robot.dof;
  auto g = [&](const char* name, int k = 0) { return pt.gains[L.G(name).offset + k]; };
  auto at = [&](const char* name, int r, int col = 0) {
    const BlockInfo& b = L.I(name);
    return I[b.offset + r * b.cols + col];
  };
  AnalysisSignals a;
  a.a1 = g(block::alpha1), a.a2 = g(block::alpha2), a.a3 = g(block::alpha3), a.ks = g(block::k_s);
  a.kn7 = g(block::k_n7), a.kn8 = g(block::k_n8);
  a.eta = TrueEta(L.info, pt, I);
  for (Eigen::VectorXd* v : {&a.th, &a.y, &a.etaL, &a.etaa, &a.x2t, &a.x1t, &a.Km, &a.Ko, &a.K, &a.Psi, &a.Bk, &a.Jk})
    v->resize(n);
  for (Eigen::MatrixXd* m : {&a.M, &a.Vm, &a.Om2, &a.Om4}) m->resize(n, n);
  a.Yx.resize(n, L.I(block::Y_dx).cols);
  std::vector<double> Mv(n * n), Vmv(n * n);
  robot.f.mass_matrix(pt.q.data(), robot.theta_true.data(), Mv.data());
  robot.f.coriolis_matrix(pt.q.data(), pt.q_dot.data(), robot.theta_true.data(), Vmv.data());
  for (int i = 0; i < n; ++i) {
    a.th[i] = std::tanh(pt.jet[i] - pt.q[i]);
    a.y[i] = at(block::y, i);
    a.etaL[i] = at(block::eta_L, i);
    a.etaa[i] = at(block::eta_a, i);
    a.x1t[i] = pt.q_m[i] - at(block::x1_hat, i);
    a.x2t[i] = pt.q_m_dot[i] - pt.x[L.S(block::x2_hat).offset + i];
    a.Km[i] = g(block::K_m, i);
    a.Ko[i] = g(block::k_o, i);
    a.K[i] = g(block::k, i);
    a.Psi[i] = g(block::Psi, i);
    a.Bk[i] = g(block::B, i);
    a.Jk[i] = g(block::J, i);
    for (int j = 0; j < n; ++j) {
      a.M(i, j) = Mv[i * n + j];
      a.Vm(i, j) = Vmv[i * n + j];
      a.Om2(i, j) = at(block::Omega_2, i, j);
      a.Om4(i, j) = at(block::Omega_4, i, j);
    }
    for (int col = 0; col < a.Yx.cols(); ++col) a.Yx(i, col) = at(block::Y_dx, i, col);
  }
  const BlockInfo& Phi = L.I(block::Phi_v_hat);
  a.p = Phi.size() / n;
  a.Phit.resize(Phi.size());
  for (int k = 0; k < Phi.size(); ++k) a.Phit[k] = Phi_true[k] - I[Phi.offset + k];
  return a;
}

// χ as the remainder of (31'), with η̇ from the plant's accelerations.
Eigen::VectorXd Chi(const AnalysisSignals& a, const ClosedLoopPoint& pt, const ClosedLoopEval<double>& ev) {
  const long n = a.eta.size();
  Eigen::VectorXd eta_dot(n), cosh2y(n);
  for (long i = 0; i < n; ++i) {
    const double y_dot = (1 - a.y[i] * a.y[i]) * (a.a2 * a.th[i] - a.a3 * a.y[i]) - a.K[i] * a.eta[i];  // (22) in y
    eta_dot[i] = pt.jet[2 * n + i] - ev.q_ddot[i] + a.a1 * (1 - a.th[i] * a.th[i]) * (pt.jet[n + i] - pt.q_dot[i]) +
                 a.a2 * y_dot;
    cosh2y[i] = 1 / (1 - a.y[i] * a.y[i]);
  }
  return a.M * eta_dot + a.Vm * a.eta + a.a2 * a.M * a.K.asDiagonal() * a.eta - a.Km.asDiagonal() * (a.Yx * a.Phit) -
         (a.K.array() * a.Psi.array() * a.Km.array() * cosh2y.array() * a.y.array()).matrix() +
         (a.Psi.array() * a.Km.array() * a.th.array()).matrix() - a.Km.asDiagonal() * a.etaL +
         a.Km.asDiagonal() * a.x1t;
}

// The terms of V̇5 after cancellation (docs/ofb.md), each from its own
// formula; entries with Γ_c = 0 are not adapted, so their ηᵀK_m Y_dx Φ̃ stays
// (and *gamma_positive becomes false).
std::vector<double> TermsOfV5Dot(const AnalysisSignals& a, const Eigen::VectorXd& chi, const ClosedLoopPoint& pt,
                                 const Layout& L, bool* gamma_positive) {
  const Eigen::VectorXd &eta = a.eta, &etaL = a.etaL, &etaa = a.etaa, &Km = a.Km;
  const Eigen::MatrixXd Om2K = a.Om2 + Eigen::MatrixXd((a.Ko + Km).asDiagonal());
  std::vector<double> terms = {
      -a.a1 * (a.Psi.array() * Km.array() * a.th.array().square()).sum(),
      -a.a3 * (a.Psi.array() * Km.array() * a.y.array().square()).sum(),
      -a.a2 * eta.dot(a.M * a.K.asDiagonal() * eta),
      eta.dot(chi),
      -a.ks * etaL.squaredNorm(),
      -a.kn7 * (Om2K.transpose() * etaL).squaredNorm(),
      etaL.dot(Om2K * eta),
      -a.ks * etaa.squaredNorm(),
      -a.kn8 * (a.Om4.transpose() * etaa).squaredNorm(),
      etaa.dot(a.Om4 * eta),
      -(a.Bk.array() / a.Ko.array() * a.x2t.array().square()).sum()};
  *gamma_positive = true;
  const BlockInfo& Gamma = L.G(block::Gamma);
  for (int k = 0; k < a.Phit.size(); ++k)
    if (pt.gains[Gamma.offset + k] == 0) {
      *gamma_positive = false;
      terms.push_back(eta[k / a.p] * Km[k / a.p] * a.Yx(k / a.p, k) * a.Phit[k]);
    }
  return terms;
}

// V5, its derivative along the flow (complex step) and the analysis' terms
// at one point; *identity is their relative difference.
LyapunovPoint EvaluatePoint(const RobotModel& robot, const Layout& L, const ClosedLoop<double>& loop,
                            const ClosedLoop<Cplx>& cloop, const ClosedLoopPoint& pt,
                            const std::vector<double>& Phi_true, bool* gamma_positive, double* identity) {
  const ClosedLoopEval<double> ev = EvaluateAt(loop, pt, "Lyapunov check");
  // The terms from the complex-arithmetic evaluation the complex step
  // differentiates: with stiff gains one ulp of difference between a real
  // and a complex tanh, times k_n7 (Ω2 + k_o + K_m)², is not negligible.
  std::vector<double> I;
  for (const Cplx& v : EvaluateAt(cloop, pt, "Lyapunov check").inter) I.push_back(v.real());
  const FlowSignals v5 = [&](const FlowState& s, const ClosedLoopEval<Cplx>& e) {
    return std::vector<Cplx>{V5<Cplx>(robot, L, s.q, s.q_dot, s.q_m, s.q_m_dot, s.x, s.jet, s.gains, e.inter, Phi_true)};
  };
  LyapunovPoint lp;
  lp.V = V5<double>(robot, L, pt.q, pt.q_dot, pt.q_m, pt.q_m_dot, pt.x, pt.jet, pt.gains, I, Phi_true);
  lp.V_dot = RatesAlongFlow(cloop, pt, ev, 0, v5).back();
  lp.flow_scale = RateScales(cloop, pt, ev, v5).back();

  const AnalysisSignals a = GatherSignals(robot, L, pt, I, Phi_true);
  const Eigen::VectorXd chi = Chi(a, pt, ev);
  lp.V_dot_terms = 0;
  for (double t : TermsOfV5Dot(a, chi, pt, L, gamma_positive)) {
    lp.V_dot_terms += t;
    lp.terms_scale = std::max(lp.terms_scale, std::abs(t));
  }
  lp.z2 = a.eta.squaredNorm() + a.th.squaredNorm() + a.y.squaredNorm() + a.etaL.squaredNorm() + a.etaa.squaredNorm();
  lp.chi = chi.norm();
  lp.x = std::sqrt(a.eta.squaredNorm() + a.th.squaredNorm() + a.y.squaredNorm());
  lp.m = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a.M).eigenvalues().minCoeff();
  // The error signals are differences of states of order max(1, |q|, |q_m|, |q_d|):
  // within kRestUlps of their rounding there is nothing left to compare.
  double scale = 1;
  for (const std::vector<double>* v : {&pt.q, &pt.q_m, &pt.jet})
    for (double s : *v) scale = std::max(scale, std::abs(s));
  double signal = 0;
  for (const Eigen::VectorXd* v : {&a.th, &a.y, &a.eta, &a.etaL, &a.etaa, &a.x1t, &a.x2t})
    signal = std::max(signal, v->lpNorm<Eigen::Infinity>());
  lp.at_rest = signal < kRestUlps * std::numeric_limits<double>::epsilon() * scale;
  *identity = std::abs(lp.V_dot - lp.V_dot_terms) / std::max({lp.terms_scale, lp.flow_scale, std::abs(lp.V_dot), 1e-300});
  return lp;
}

// (97) with the estimates ζ1, m1 already in *c; gains from `pt`.
void EvaluateCondition97(const Layout& L, int n, const ClosedLoopPoint& pt, Condition97* c) {
  auto g = [&](const char* name, int k = 0) { return pt.gains[L.G(name).offset + k]; };
  double psi_km = INFINITY;
  for (int i = 0; i < n; ++i) psi_km = std::min(psi_km, g(block::Psi, i) * g(block::K_m, i));
  c->k_n1 = c->zeta1 > 0 ? (g(block::k) * c->m1 - 1) / (c->zeta1 * c->zeta1) : INFINITY;
  c->lhs = std::min({g(block::alpha1) * psi_km, g(block::alpha3) * psi_km, g(block::alpha2), g(block::k_s)});
  c->rhs = 1 / (g(block::alpha2) * c->k_n1) + 1 / g(block::k_n7) + 1 / g(block::k_n8);
  c->beta = c->lhs - c->rhs;
  c->holds = c->scalar_k && c->gamma_positive && c->k_n1 > 0 && c->beta > 0;
}

// The report: the identity, and where (97) holds V̇5 <= −β|z|² and (for an
// ordered run) V5 non-increasing.
VerifyReport LyapunovReport(const RobotModel& robot, const LyapunovCheck& check, const std::vector<double>& identity,
                            bool ordered, bool identity_check) {
  const Condition97& c = check.condition;
  VerifyReport rep;
  rep.subject = "Lyapunov function V5 (94) of ofb, " + robot.name;
  const auto at_rest =
      std::count_if(check.points.begin(), check.points.end(), [](const LyapunovPoint& lp) { return lp.at_rest; });
  if (identity_check)
    rep.checks.push_back(Summarise(
        "dV5/dt = terms of the analysis (docs/ofb.md)", "complex-step", identity, 1e-9,
        "relative to the largest term or flow component" +
            (at_rest ? fmt::format("; {} point(s) at rest to rounding not judged", at_rest) : std::string())));
  if (c.holds) {
    std::vector<double> excess, increase;
    for (const LyapunovPoint& lp : check.points)
      excess.push_back(std::max(0.0, lp.V_dot_terms + c.beta * lp.z2) / std::max(lp.terms_scale, 1e-300));
    rep.checks.push_back(Summarise("dV5/dt <= -beta |z|^2 (97 holds)", "terms", excess, 1e-12,
                                   "excess relative to the largest term"));
    if (ordered)
      for (size_t k = 1; k < check.points.size(); ++k)
        increase.push_back(std::max(0.0, check.points[k].V - check.points[k - 1].V) /
                           std::max(std::abs(check.points[k - 1].V), 1e-300));
    if (ordered && !increase.empty())
      rep.checks.push_back(Summarise("V5 non-increasing along the run", "direct", increase, 1e-9));
  }
  return rep;
}

}  // namespace

LyapunovCheck CheckOfbLyapunov(const RobotModel& robot, const std::vector<ClosedLoopPoint>& points, bool ordered,
                               bool identity_check) {
  const GeneratedControllerInfo& info = robot.Controller("ofb");
  const Layout L{info};
  const std::vector<double> Phi_true = TruePsfbParameters(robot).Phi_v;
  ClosedLoop<double> loop(robot, "ofb");
  ClosedLoop<Cplx> cloop(robot, "ofb");
  LyapunovCheck out;
  std::vector<double> identity;
  Condition97& c = out.condition;
  c.zeta1 = 0;
  c.m1 = INFINITY;
  const BlockInfo& kb = L.G(block::k);
  for (const ClosedLoopPoint& pt : points) {
    if (pt.kind != "ofb") throw std::invalid_argument("CheckOfbLyapunov: points of controller '" + pt.kind + "'");
    const BlockInfo& ko = L.G(block::k_o);
    for (int i = 0; i < ko.size(); ++i)
      if (!(pt.gains[ko.offset + i] > 0))
        throw std::invalid_argument(fmt::format(
            "CheckOfbLyapunov: V5 weights the observer error by 1/k_o; k_o[{}] = {}", i, pt.gains[ko.offset + i]));
    bool gamma_positive = true;
    double relative = 0;
    const LyapunovPoint lp = EvaluatePoint(robot, L, loop, cloop, pt, Phi_true, &gamma_positive, &relative);
    if (!lp.at_rest) identity.push_back(relative);
    if (lp.x > 0) c.zeta1 = std::max(c.zeta1, lp.chi / lp.x);
    c.m1 = std::min(c.m1, lp.m);
    c.gamma_positive = c.gamma_positive && gamma_positive;
    for (int i = 1; i < kb.size(); ++i) c.scalar_k = c.scalar_k && pt.gains[kb.offset + i] == pt.gains[kb.offset];
    out.points.push_back(lp);
  }
  // A run has one set of gains: those of the first point.
  if (!points.empty()) EvaluateCondition97(L, robot.dof, points.front(), &c);
  out.report = LyapunovReport(robot, out, identity, ordered, identity_check);
  return out;
}

std::string FormatLyapunovCheck(const LyapunovCheck& check) {
  const Condition97& c = check.condition;
  std::string s = FormatReport(check.report);
  double max_vdot = -INFINITY;
  int positive = 0;
  for (const LyapunovPoint& lp : check.points) {
    max_vdot = std::max(max_vdot, lp.V_dot_terms);
    positive += lp.V_dot_terms > 1e-9 * std::max(lp.terms_scale, 1e-300);
  }
  s += fmt::format(
      "  condition (97) on these {} points: zeta1 = max |chi|/|x| = {:.6g}, m1 = min lambda_min(M) = {:.6g},\n"
      "    k_n1 = (k m1 - 1)/zeta1^2 = {:.6g}; left side {:.6g}, right side {:.6g}: beta = {:.6g}{}{}{}\n"
      "  dV5/dt > 0 at {} of {} points (largest {:.6g})\n",
      check.points.size(), c.zeta1, c.m1, c.k_n1, c.lhs, c.rhs, c.beta, c.holds ? " (holds)" : " (does NOT hold)",
      c.scalar_k ? "" : "; k is not one scalar", c.gamma_positive ? "" : "; Gamma is not positive definite",
      positive, check.points.size(), max_vdot);
  return s;
}

}  // namespace rlfj::verify
