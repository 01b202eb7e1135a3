#include "verify/gain_analysis.h"

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <algorithm>
#include <cmath>
#include <fmt/core.h>
#include <stdexcept>

#include "core/block_names.h"
#include "core/complex_step.h"
#include "runtime/plant.h"
#include "runtime/psfb_gains.h"
#include "verify/closed_loop.h"
#include "verify/eigenvalues.h"
#include "verify/stability_margin.h"

namespace rlfj::verify {
namespace {

using Cplx = std::complex<double>;

double Gain(const RobotModel& r, const std::vector<double>& g, const char* name, int k = 0) {
  return g[GeneratedControllerInfo::Find(r.psfb.gain_blocks, name).offset + k];
}

double MinGain(const RobotModel& r, const std::vector<double>& g, const char* name) {
  const BlockInfo& b = GeneratedControllerInfo::Find(r.psfb.gain_blocks, name);
  return *std::min_element(g.begin() + b.offset, g.begin() + b.offset + b.size());
}

// Ẋ = (q̇, q̈, q̇_m, q̈_m, ẋ) for X = (q, q̇, q_m, q̇_m, x).
template <typename S>
std::vector<S> Flow(const RobotModel& r, const std::string& kind, const std::vector<S>& X, const std::vector<S>& jet,
                    const std::vector<S>& gains, int* status) {
  const int n = r.dof;
  auto part = [&](int from, int size) { return std::vector<S>(X.begin() + from, X.begin() + from + size); };
  const ClosedLoopEval<S> ev = ClosedLoop<S>(r, kind)(part(0, n), part(n, n), part(2 * n, n), part(3 * n, n),
                                                      part(4 * n, r.Controller(kind).num_states), jet, gains);
  *status = ev.status;
  std::vector<S> Xdot;
  if (ev.status) return Xdot;
  Xdot.insert(Xdot.end(), X.begin() + n, X.begin() + 2 * n);
  Xdot.insert(Xdot.end(), ev.q_ddot.begin(), ev.q_ddot.end());
  Xdot.insert(Xdot.end(), X.begin() + 3 * n, X.begin() + 4 * n);
  Xdot.insert(Xdot.end(), ev.q_m_ddot.begin(), ev.q_m_ddot.end());
  Xdot.insert(Xdot.end(), ev.x_dot.begin(), ev.x_dot.end());
  return Xdot;
}

void Split(const std::vector<Eigenvalue>& ev, std::vector<Cplx>* values, std::vector<double>* condition,
           std::vector<double>* error_bound) {
  for (const Eigenvalue& e : ev) {
    values->push_back(e.value);
    condition->push_back(e.condition);
    error_bound->push_back(e.error_bound);
  }
}

// Ẋ at `pt` and its complex-step columns with respect to the entries `cols`
// of X = (q, q̇, q_m, q̇_m, x).
Eigen::VectorXd FlowAt(const RobotModel& r, const ClosedLoopPoint& pt, const std::vector<int>& cols,
                       Eigen::MatrixXd* J) {
  const int n = r.dof;
  std::vector<double> X;
  for (const auto* v : {&pt.q, &pt.q_dot, &pt.q_m, &pt.q_m_dot, &pt.x}) X.insert(X.end(), v->begin(), v->end());
  const std::vector<double> jet(pt.jet.begin(), pt.jet.begin() + 5 * n);
  int status = 0;
  const std::vector<double> f0 = Flow<double>(r, pt.kind, X, jet, pt.gains, &status);
  if (status) throw std::runtime_error("linearisation point: tanh filter out of its domain");
  const std::vector<Cplx> cjet(jet.begin(), jet.end()), cg(pt.gains.begin(), pt.gains.end());
  J->resize(static_cast<int>(f0.size()), static_cast<int>(cols.size()));
  for (size_t j = 0; j < cols.size(); ++j) {
    std::vector<Cplx> Xc(X.begin(), X.end());
    Xc[cols[j]] += Cplx(0, kComplexStep);
    const std::vector<Cplx> f = Flow<Cplx>(r, pt.kind, Xc, cjet, cg, &status);
    for (size_t i = 0; i < f.size(); ++i) (*J)(static_cast<int>(i), static_cast<int>(j)) = f[i].imag() / kComplexStep;
  }
  return Eigen::Map<const Eigen::VectorXd>(f0.data(), static_cast<int>(f0.size()));
}

// Steady state of the PSFB's filters (43) at rest with r1 = q_m: every row of
// A0 ε + b = 0, joint by joint (the filters are diagonal, so coupling between
// the joints does not enter). v0 is set from `u_rest`, the torque held there.
void SetPsfbFilters(const RobotModel& r, ClosedLoopPoint* pt, const std::vector<double>& u_rest) {
  const GeneratedControllerInfo& info = r.Controller(pt->kind);
  const double kf1 = Gain(r, pt->gains, block::k_f1), kf2 = Gain(r, pt->gains, block::k_f2);
  auto set = [&](const char* block, int i, double v) {
    pt->x[GeneratedControllerInfo::Find(info.state_blocks, block).offset + i] = v;
  };
  for (int i = 0; i < r.dof; ++i) {
    const double eps21 = kf2 > 0 ? (pt->q_m[i] - pt->q[i]) / kf2 : 0;
    set(block::eps_01, i, pt->q_m[i]);
    set(block::eps_02, i, 0);
    set(block::eps_11, i, 0);
    set(block::eps_12, i, -pt->q_m[i]);
    set(block::eps_21, i, eps21);
    set(block::eps_22, i, kf1 * eps21);
    set(block::v_01, i, kf2 > 0 ? u_rest[i] / kf2 : 0);
    set(block::v_02, i, kf2 > 0 ? kf1 * u_rest[i] / kf2 : 0);
  }
}

std::vector<double> Intermediate(const RobotModel& r, const ClosedLoopPoint& pt, const char* name) {
  const GeneratedControllerInfo& info = r.Controller(pt.kind);
  std::vector<double> all(info.num_intermediates);
  if (info.f.intermediates(pt.jet.data(), pt.q.data(), pt.q_m.data(), pt.x.data(), pt.gains.data(), all.data()))
    throw std::runtime_error("rest point: tanh filter out of its domain");
  const BlockInfo& b = GeneratedControllerInfo::Find(info.intermediate_blocks, name);
  return std::vector<double>(all.begin() + b.offset, all.begin() + b.offset + b.size());
}

// Sets the state block `state` (entry i per joint) so that the computed
// signal `signal` = (something that does not depend on `state`) − state is as
// close to zero as the arithmetic allows: Newton steps, then a walk of up to
// ±16 ulps per joint, keeping the smallest |signal| (exactly 0 where the
// generated expression can produce it).
void NullSignal(const RobotModel& r, ClosedLoopPoint* pt, const char* state, const char* signal) {
  const GeneratedControllerInfo& info = r.Controller(pt->kind);
  const BlockInfo& b = GeneratedControllerInfo::Find(info.state_blocks, state);
  const int n = b.size();
  double* x = pt->x.data() + b.offset;
  for (int iteration = 0; iteration < 3; ++iteration) {
    const std::vector<double> s = Intermediate(r, *pt, signal);
    for (int i = 0; i < n; ++i) x[i] += s[i];
  }
  const std::vector<double> base(x, x + n);
  std::vector<double> best(base), best_abs(n, INFINITY);
  for (int k = -16; k <= 16; ++k) {
    for (int i = 0; i < n; ++i) {
      double v = base[i];
      for (int j = 0; j < std::abs(k); ++j) v = std::nextafter(v, k > 0 ? INFINITY : -INFINITY);
      x[i] = v;
    }
    const std::vector<double> s = Intermediate(r, *pt, signal);
    for (int i = 0; i < n; ++i)
      if (std::abs(s[i]) < best_abs[i]) {
        best_abs[i] = std::abs(s[i]);
        best[i] = x[i];
      }
  }
  std::copy(best.begin(), best.end(), x);
}

// With the true estimates the rest point is an equilibrium in exact
// arithmetic, for coupled joints too: e = y = 0, the filters (43) are per joint,
// Y_dx Φ_v = K_m⁻¹ G(q), so η_L = q_md − q_m = 0 and η_m = u_m − v02 = 0 (psfb),
// η_L = q_md − x̂1 = 0 and η_a = x_2d − x̂2 = 0 (ofb), and u = G(q). In floating
// point those differences come out at the rounding of their operands, and u
// multiplies them by the nonlinear damping terms (k_n5 Ω3 Ω3ᵀ on η_m, k_n7,
// k_n8 on η_L and η_a), which reach 1e11..1e18 on the 6-DOF arms; one ulp of a
// state then moves f by more than the residual (docs/arms.md). So the states
// are set, in the order the controller computes the signals, to make those
// differences as small as the arithmetic allows: q_m (psfb) or ϱ = x̂1 (ofb,
// e = 0) against q_md, the filters from that q_m, then v02 against u_m
// (v01 = v02/k_f1) or x̂2 against x_2d. The plant's deflection stays
// q_md − q = Y_dx Φ_v = K_m⁻¹ G(q) to rounding.
void ZeroErrorSignals(const RobotModel& r, ClosedLoopPoint* pt) {
  const GeneratedControllerInfo& info = r.Controller(pt->kind);
  const int n = r.dof;
  auto state = [&](const char* block, int i) -> double& {
    return pt->x[GeneratedControllerInfo::Find(info.state_blocks, block).offset + i];
  };
  pt->q_m = Intermediate(r, *pt, block::q_md);
  if (pt->kind == "ofb") {
    for (int i = 0; i < n; ++i) state(block::rho, i) = pt->q_m[i];
    NullSignal(r, pt, block::rho, block::eta_L);
    for (int i = 0; i < n; ++i) pt->q_m[i] = state(block::rho, i);  // the plant where the observer is
    NullSignal(r, pt, block::x2_hat, block::eta_a);
    return;
  }
  const double kf1 = Gain(r, pt->gains, block::k_f1), kf2 = Gain(r, pt->gains, block::k_f2);
  if (!(kf1 > 0 && kf2 > 0)) return;  // no filter steady state to hold a torque
  // η_L = q_md − q_m through q_m, with the filters following q_m.
  for (int iteration = 0; iteration < 3; ++iteration) {
    const std::vector<double> eta_L = Intermediate(r, *pt, block::eta_L);
    for (int i = 0; i < n; ++i) pt->q_m[i] += eta_L[i];
  }
  std::vector<double> u_rest(n);
  for (int i = 0; i < n; ++i) u_rest[i] = r.K_m[i] * (pt->q_m[i] - pt->q[i]);
  SetPsfbFilters(r, pt, u_rest);
  NullSignal(r, pt, block::v_02, block::eta_m);
  for (int i = 0; i < n; ++i) state(block::v_01, i) = state(block::v_02, i) / kf1;
}

// Moves a rest point built from the formulas above onto an equilibrium when it
// is not one. Under gravity the scenario's initial estimates do not give
// u = G(q) (with zero estimates nothing compensates it), so the point would
// not be an equilibrium and a linearisation there would describe a transient.
// The estimates are then set to the true values, the steady state of an
// adaptation that has converged (Φ̂_v = Φ̂_v(0) + Γ w at rest, so
// w = Γ⁻¹(Φ_v − Φ̂_v(0)) where Γ > 0; an estimate with zero gain cannot move
// and keeps its initial value), and the error signals are zeroed as far as
// the arithmetic allows (ZeroErrorSignals). A point that already is an
// equilibrium (no gravity at q_d0, or estimates that balance it) is left as it
// is. (Gauss–Newton steps on the controller states, used before, lowered
// ‖Ẋ‖ on the PUMA's PSFB only by moving states that are exactly 0 at the
// equilibrium.)
void SettleRestPoint(const RobotModel& r, ClosedLoopPoint* pt) {
  const GeneratedControllerInfo& info = r.Controller(pt->kind);
  Eigen::MatrixXd unused;
  if (FlowAt(r, *pt, {}, &unused).lpNorm<Eigen::Infinity>() == 0) return;
  const PsfbTruth truth = TruePsfbParameters(r);
  const auto settle = [&](const char* state, const char* gain, const char* initial, const std::vector<double>& value,
                          bool through_gain) {
    const BlockInfo& b = GeneratedControllerInfo::Find(info.state_blocks, state);
    const BlockInfo& g = GeneratedControllerInfo::Find(info.gain_blocks, gain);
    const BlockInfo& x0 = GeneratedControllerInfo::Find(info.gain_blocks, initial);
    for (int k = 0; k < b.size(); ++k) {
      const double gamma = pt->gains[g.offset + k];
      if (!(gamma > 0)) continue;
      pt->x[b.offset + k] = through_gain ? (value[k] - pt->gains[x0.offset + k]) / gamma : value[k];
    }
  };
  settle(block::w, block::Gamma, block::Phi_v_hat0, truth.Phi_v, true);
  if (pt->kind == "psfb") {
    settle(block::theta_L_hat, block::Gamma_L, block::theta_L_hat0, truth.theta_L, false);
    settle(block::theta_f_hat, block::Gamma_f, block::theta_f_hat0, truth.theta_f, false);
  }
  // Only with estimates that hold the deflection: where they cannot reach the
  // truth (zero adaptation gain) q_md is not q + K_m⁻¹ G, there is no
  // equilibrium with e = 0, and the plant keeps its deflection.
  const std::vector<double> q_md = Intermediate(r, *pt, block::q_md);
  for (int i = 0; i < r.dof; ++i)
    if (!(std::abs(q_md[i] - pt->q_m[i]) <= 1e-12 * std::max(1.0, std::abs(pt->q_m[i])))) return;
  ZeroErrorSignals(r, pt);
}

}  // namespace

GainCondition EvaluateCondition79(const RobotModel& r, const std::vector<double>& g) {
  GainCondition c;
  const double km_min = *std::min_element(r.K_m.begin(), r.K_m.end());
  const double a1 = Gain(r, g, block::alpha1), a2 = Gain(r, g, block::alpha2), a3 = Gain(r, g, block::alpha3);
  const double psi = MinGain(r, g, block::Psi);
  c.lhs_terms = {{"lambda_min(K_m) alpha1 Psi", km_min * a1 * psi},
                 {"lambda_min(K_m) alpha3 Psi", km_min * a3 * psi},
                 {block::alpha2, a2},
                 {"1", 1.0},
                 {block::k_L, MinGain(r, g, block::k_L)},
                 {block::k_m, MinGain(r, g, block::k_m)}};
  c.lhs = INFINITY;
  for (const auto& [name, v] : c.lhs_terms) c.lhs = std::min(c.lhs, v);
  for (const char* kn : {block::k_n2, block::k_n3, block::k_n4, block::k_n5, block::k_n6}) {
    const double v = Gain(r, g, kn);
    c.rhs_terms.push_back({std::string("1/") + kn, v > 0 ? 1 / v : INFINITY});
    c.rhs_lower_bound += c.rhs_terms.back().second;
  }
  c.violated = !(c.lhs > c.rhs_lower_bound);
  return c;
}

ClosedLoopPoint RestPoint(const RobotModel& r, const std::vector<double>& gains, const std::vector<double>& q_d0,
                          const std::string& kind) {
  const GeneratedControllerInfo& info = r.Controller(kind);
  const int n = r.dof;
  if (static_cast<int>(q_d0.size()) != n) throw std::invalid_argument("RestPoint: q_d0 must have one entry per joint");
  if (static_cast<int>(gains.size()) != info.num_gains)
    throw std::invalid_argument("RestPoint: " + std::to_string(gains.size()) + " gains given, the " + kind + " of " +
                                r.name + " has " + std::to_string(info.num_gains));
  ClosedLoopPoint pt;
  pt.kind = kind;
  pt.gains = gains;
  pt.q = q_d0;
  pt.q_dot.assign(n, 0.0);
  pt.q_m_dot.assign(n, 0.0);
  pt.jet.assign(6 * n, 0.0);
  std::copy(q_d0.begin(), q_d0.end(), pt.jet.begin());
  std::vector<double> G(n);
  r.f.gravity(pt.q.data(), r.theta_true.data(), G.data());
  pt.q_m.resize(n);
  for (int i = 0; i < n; ++i) pt.q_m[i] = pt.q[i] + G[i] / r.K_m[i];
  pt.x.resize(info.num_states);
  info.f.initial_state(pt.jet.data(), pt.q.data(), pt.q_m.data(), gains.data(), pt.x.data());
  auto set = [&](const char* block, int i, double v) {
    pt.x[GeneratedControllerInfo::Find(info.state_blocks, block).offset + i] = v;
  };
  if (kind == "ofb") {
    // The observer at the plant's rest state: x̂1 = ϱ − k_o e = q_m (e = 0), x̂2 = 0.
    for (int i = 0; i < n; ++i) set(block::rho, i, pt.q_m[i]);
    SettleRestPoint(r, &pt);
    return pt;
  }
  // Steady state of the filters (43) with r1 = q_m and u = G(q).
  SetPsfbFilters(r, &pt, G);
  SettleRestPoint(r, &pt);
  return pt;
}

Linearisation LineariseClosedLoop(const RobotModel& r, const ClosedLoopPoint& at) {
  const int N = 4 * r.dof + r.Controller(at.kind).num_states;
  std::vector<int> all(N);
  for (int j = 0; j < N; ++j) all[j] = j;
  Eigen::MatrixXd A;
  const Eigen::VectorXd f0 = FlowAt(r, at, all, &A);
  Linearisation lin;
  lin.size = N;
  lin.equilibrium_residual = f0.lpNorm<Eigen::Infinity>();
  // One ulp of the largest entry of each state's block (q, q̇, q_m, q̇_m and
  // each controller block): the rounding a state carries when it was computed
  // from its block's neighbours (an entry that is 0 only by cancellation is not
  // exact to its own ulp).
  std::vector<double> ulp;
  const auto add_block = [&](std::vector<double>::const_iterator from, int size) {
    double m = 0;
    for (int k = 0; k < size; ++k) m = std::max(m, std::abs(from[k]));
    ulp.insert(ulp.end(), size, std::nextafter(m, INFINITY) - m);
  };
  for (const auto* v : {&at.q, &at.q_dot, &at.q_m, &at.q_m_dot}) add_block(v->begin(), static_cast<int>(v->size()));
  for (const BlockInfo& b : r.Controller(at.kind).state_blocks) add_block(at.x.begin() + b.offset, b.size());
  // A state whose own row fixes it (A_jj ≠ 0) is known at the equilibrium only
  // to what the rounding of the others moves it by in that row, as when x̂2 is
  // set to the computed x_2d (ZeroErrorSignals).
  std::vector<double> own(ulp);
  for (int j = 0; j < N; ++j) {
    if (A(j, j) == 0) continue;
    double moved = 0;
    for (int k = 0; k < N; ++k)
      if (k != j) moved += std::abs(A(j, k)) * ulp[k];
    own[j] = std::max(ulp[j], moved / std::abs(A(j, j)));
  }
  for (int i = 0; i < N; ++i) {
    if (f0(i) == 0) continue;
    double grain = 0;
    for (int j = 0; j < N; ++j) grain += std::abs(A(i, j)) * (j == i ? ulp[j] : own[j]);
    lin.residual_in_ulps = std::max(lin.residual_in_ulps, grain > 0 ? std::abs(f0(i)) / grain : INFINITY);
  }
  std::vector<Eigenvalue> ev = BalancedEigenvalues(A);
  std::sort(ev.begin(), ev.end(), [](const Eigenvalue& a, const Eigenvalue& b) {
    return a.value.real() != b.value.real() ? a.value.real() > b.value.real() : a.value.imag() > b.value.imag();
  });
  Split(ev, &lin.eigenvalues, &lin.condition, &lin.error_bound);
  const ContinuousMargin m = ContinuousMarginOf(ev, 1e-9);
  lin.rightmost = m.rightmost;
  lin.rightmost_error = m.rightmost_error;
  lin.fastest = m.fastest;
  lin.neutral = m.neutral;
  lin.verdict_uncertain = m.uncertain;
  return lin;
}

const char* DiscretisationName(Discretisation d) {
  switch (d) {
    case Discretisation::kForwardEuler:
      return "forward Euler";
    case Discretisation::kExact:
      return "exact (y held)";
    case Discretisation::kBackwardEuler:
      return "backward Euler";
  }
  return "?";
}

SampledLinearisation LineariseSampledData(const RobotModel& r, const ClosedLoopPoint& at, double sample_rate,
                                          Discretisation scheme) {
  const GeneratedControllerInfo& info = r.Controller(at.kind);
  const int n = r.dof, ns = info.num_states, np = 4 * n;
  const double T = 1.0 / sample_rate, h = kComplexStep;
  const std::vector<Cplx> jet(at.jet.begin(), at.jet.begin() + 5 * n), g(at.gains.begin(), at.gains.end());
  std::vector<double> Xp;
  for (const auto* v : {&at.q, &at.q_dot, &at.q_m, &at.q_m_dot}) Xp.insert(Xp.end(), v->begin(), v->end());
  // Controller Jacobians with respect to y = (q, q_m) and x.
  auto controller = [&](const std::vector<Cplx>& q, const std::vector<Cplx>& qm, const std::vector<Cplx>& x,
                        std::vector<Cplx>& u, std::vector<Cplx>& xd) {
    u.assign(n, 0.0);
    xd.assign(ns, 0.0);
    if (info.c.derivative(jet.data(), q.data(), qm.data(), x.data(), g.data(), u.data(), xd.data()))
      throw std::runtime_error("sampled-data linearisation: tanh filter out of its domain");
  };
  Eigen::MatrixXd Uy(n, 2 * n), Ux(n, ns), Fy(ns, 2 * n), Fx(ns, ns);
  for (int j = 0; j < 2 * n + ns; ++j) {
    std::vector<Cplx> q(at.q.begin(), at.q.end()), qm(at.q_m.begin(), at.q_m.end()), x(at.x.begin(), at.x.end()), u, xd;
    if (j < n) q[j] += Cplx(0, h);
    else if (j < 2 * n) qm[j - n] += Cplx(0, h);
    else x[j - 2 * n] += Cplx(0, h);
    controller(q, qm, x, u, xd);
    for (int i = 0; i < n; ++i) (j < 2 * n ? Uy(i, j) : Ux(i, j - 2 * n)) = u[i].imag() / h;
    for (int i = 0; i < ns; ++i) (j < 2 * n ? Fy(i, j) : Fx(i, j - 2 * n)) = xd[i].imag() / h;
  }
  // Plant Jacobians A_p = ∂f/∂X_p, B_p = ∂f/∂u of eq. (1).
  std::vector<Cplx> u0(n), xd0;
  {
    std::vector<Cplx> q(at.q.begin(), at.q.end()), qm(at.q_m.begin(), at.q_m.end()), x(at.x.begin(), at.x.end());
    controller(q, qm, x, u0, xd0);
  }
  const Plant plant(r, TrueParameters(r));
  Eigen::MatrixXd Ap(np, np), Bp(np, n);
  for (int j = 0; j < np + n; ++j) {
    std::vector<Cplx> X(Xp.begin(), Xp.end()), u = u0;
    if (j < np) X[j] += Cplx(0, h);
    else u[j - np] += Cplx(0, h);
    std::vector<Cplx> f(np);
    plant.Derivative(X.data(), u.data(), f.data());
    for (int i = 0; i < np; ++i) (j < np ? Ap(i, j) : Bp(i, j - np)) = f[i].imag() / h;
  }
  // Zero-order hold: [Φ Γ] = top rows of exp([[A, B], [0, 0]] T).
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(np + n, np + n);
  aug.topLeftCorner(np, np) = Ap * T;
  aug.topRightCorner(np, n) = Bp * T;
  const Eigen::MatrixXd E = aug.exp();
  const Eigen::MatrixXd Phi = E.topLeftCorner(np, np), Gam = E.topRightCorner(np, n);
  // Controller step: x+ = Mx x + My y.
  Eigen::MatrixXd Mx, My;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(ns, ns);
  switch (scheme) {
    case Discretisation::kForwardEuler:
      Mx = I + T * Fx;
      My = T * Fy;
      break;
    case Discretisation::kBackwardEuler: {
      const Eigen::PartialPivLU<Eigen::MatrixXd> lu(I - T * Fx);
      Mx = lu.solve(I);
      My = lu.solve(T * Fy);
      break;
    }
    case Discretisation::kExact: {
      Eigen::MatrixXd c = Eigen::MatrixXd::Zero(ns + 2 * n, ns + 2 * n);
      c.topLeftCorner(ns, ns) = Fx * T;
      c.topRightCorner(ns, 2 * n) = Fy * T;
      const Eigen::MatrixXd Ec = c.exp();
      Mx = Ec.topLeftCorner(ns, ns);
      My = Ec.topRightCorner(ns, 2 * n);
      break;
    }
  }
  // y = C X_p picks q and q_m.
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2 * n, np);
  for (int i = 0; i < n; ++i) {
    C(i, i) = 1;
    C(n + i, 2 * n + i) = 1;
  }
  Eigen::MatrixXd A(np + ns, np + ns);
  A.topLeftCorner(np, np) = Phi + Gam * Uy * C;
  A.topRightCorner(np, ns) = Gam * Ux;
  A.bottomLeftCorner(ns, np) = My * C;
  A.bottomRightCorner(ns, ns) = Mx;
  SampledLinearisation s;
  s.sample_rate = sample_rate;
  s.scheme = scheme;
  std::vector<Eigenvalue> ev = BalancedEigenvalues(A);
  std::sort(ev.begin(), ev.end(), [](const Eigenvalue& a, const Eigenvalue& b) {
    const double ma = std::abs(a.value), mb = std::abs(b.value);
    return ma != mb ? ma > mb : a.value.imag() > b.value.imag();
  });
  Split(ev, &s.eigenvalues, &s.condition, &s.error_bound);
  const SpectralRadius rho = SpectralRadiusOf(ev, 1e-8);
  s.spectral_radius = rho.value;
  s.spectral_radius_error = rho.error;
  s.neutral = rho.neutral;
  s.verdict_uncertain = rho.uncertain;
  return s;
}

std::string FormatGainReport(const RobotModel& r, const GainCondition* condition, const Linearisation& lin,
                             const std::vector<SampledLinearisation>& sampled, double damping_threshold) {
  std::string s = fmt::format("rlfj verify gains ({})\n", r.name);
  if (condition) {
    const GainCondition& c = *condition;
    s += "\nSufficient condition (79), minima over the joints:\n";
    s += "  left side  min{...}           = " + fmt::format("{:.6g}\n", c.lhs);
    for (const auto& [name, v] : c.lhs_terms) s += fmt::format("      {:<28} {:.6g}\n", name, v);
    s += "  right side >= sum 1/k_ni, i=2..6 = " +
         fmt::format("{:.6g}   (+ 1/(alpha2 k_n1), not known)\n", c.rhs_lower_bound);
    for (const auto& [name, v] : c.rhs_terms) s += fmt::format("      {:<28} {:.6g}\n", name, v);
    if (c.violated)
      s += fmt::format("  VIOLATED: the right side exceeds the left by a factor of at least {:.3g}; Theorem 1 gives no "
                       "guarantee for these gains.\n",
                       c.rhs_lower_bound / c.lhs);
    else
      s += "  satisfied by the terms known (the 1/(alpha2 k_n1) term still has to fit).\n";
  } else {
    s += "\nSufficient condition (97) of the output-feedback controller needs zeta_1 of (26): see rlfj verify "
         "lyapunov.\n";
  }
  const std::string verdict =
      lin.equilibrium_residual == 0 ? " (an equilibrium)"
      : lin.at_rounding()
          ? fmt::format(" (an equilibrium to rounding: {:.2g} times what one ulp of every state changes in f, "
                        "which the gains amplify)",
                        lin.residual_in_ulps)
          : fmt::format(" (NOT an equilibrium: {:.3g} times what one ulp of every state changes in f; modes describe "
                        "the local vector field only)",
                        lin.residual_in_ulps);
  s += fmt::format("\nLinearised closed loop ({} states, Jacobian by complex step) at rest; |f(X0)| = {:.3g}{}\n",
                   lin.size, lin.equilibrium_residual, verdict);
  int unstable = 0, poorly = 0;
  for (const auto& l : lin.eigenvalues) {
    if (std::abs(l) < 1e-9) continue;  // neutral adaptation states
    const double zeta = -l.real() / std::abs(l);
    const bool bad = l.real() >= 0;
    const bool weak = !bad && std::abs(l.imag()) > 0 && zeta < damping_threshold;
    if (bad) ++unstable;
    if (weak) ++poorly;
    if (bad || weak)
      s += fmt::format("  {} mode {:+.6g} {:+.6g}j rad/s (damping ratio {:.3g})\n", bad ? "UNSTABLE" : "poorly damped",
                       l.real(), l.imag(), zeta);
  }
  s += fmt::format("  {} unstable, {} poorly damped (zeta < {}) of {} eigenvalues ({} neutral: the adaptation states "
                   "at rest); rightmost {:.4g}{:+.4g}j; fastest |lambda| = {:.4g} 1/s\n",
                   unstable, poorly, damping_threshold, lin.eigenvalues.size(), lin.neutral, lin.rightmost.real(),
                   lin.rightmost.imag(), lin.fastest);
  if (lin.verdict_uncertain)
    s += "  UNCERTAIN: a mode's real part is within its error bound of 0; the stability verdict is not "
         "decided by this computation.\n";
  s += "  rightmost non-neutral eigenvalues (LAPACK dgeevx, balanced; condition number, error bound):\n";
  int shown = 0;
  for (size_t i = 0; i < lin.eigenvalues.size(); ++i) {
    const Cplx l = lin.eigenvalues[i];
    if (std::abs(l) < 1e-9 || l.imag() < 0 || shown++ >= 6) continue;  // a conjugate pair is printed once
    s += fmt::format("    {:+.10g} {} {:.10g}j   cond {:.3g}   +- {:.2g}\n", l.real(), l.imag() > 0 ? "+-" : "  ",
                     std::abs(l.imag()), lin.condition[i], lin.error_bound[i]);
  }
  if (!sampled.empty()) s += "\nSampled-data loop linearised at the same point (plant over one period with u held):\n";
  for (const auto& sd : sampled) {
    s += fmt::format("  {:>8.0f} Hz, {:<15} spectral radius {:.9f} +- {:.2g}  {}  ({} neutral)\n", sd.sample_rate,
                     DiscretisationName(sd.scheme), sd.spectral_radius, sd.spectral_radius_error,
                     sd.verdict_uncertain ? "UNCERTAIN (1 is within the bound)" : sd.stable() ? "stable" : "UNSTABLE",
                     sd.neutral);
  }
  return s;
}

GainAnalysis AnalyseGains(const RobotModel& robot, const std::string& kind, const std::vector<double>& packed,
                          const std::vector<double>& q_d0, const std::vector<double>& rates) {
  GainAnalysis a;
  a.has_condition = kind == "psfb";
  if (a.has_condition) a.condition = EvaluateCondition79(robot, packed);
  const ClosedLoopPoint rest = RestPoint(robot, packed, q_d0, kind);
  a.continuous = LineariseClosedLoop(robot, rest);
  for (double rate : rates)
    for (Discretisation d : {Discretisation::kForwardEuler, Discretisation::kExact, Discretisation::kBackwardEuler})
      a.sampled.push_back(LineariseSampledData(robot, rest, rate, d));
  return a;
}

}  // namespace rlfj::verify
