#include "verify/controller_checks.h"

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <functional>
#include <stdexcept>

#include "core/block_names.h"
#include "core/uniform.h"
#include "runtime/psfb_gains.h"
#include "verify/closed_loop.h"
#include "verify/flow_rates.h"

namespace rlfj::verify {
namespace {

using Cplx = std::complex<double>;

// What an identity sees at one closed-loop point: the point, the generated
// controller's outputs there (intermediates, u, x_dot) and the true signals the
// controller cannot see (η of (21); for the PSFB r̃ of (46) and θ_f, θ_L).
struct CheckPoint {
  const RobotModel& robot;
  const GeneratedControllerInfo& info;
  const ClosedLoopPoint& pt;
  const ClosedLoopEval<double>& ev;
  Eigen::VectorXd eta, rt1, rt2;

  int n() const { return robot.dof; }
  BlockInfo Inter(const char* name) const { return GeneratedControllerInfo::Find(info.intermediate_blocks, name); }
  BlockInfo StateBlock(const char* name) const { return GeneratedControllerInfo::Find(info.state_blocks, name); }
  // Entry (r, c) of intermediate block `b`, and of its rate along the flow.
  double At(const BlockInfo& b, int r, int c = 0) const { return ev.inter[b.offset + r * b.cols + c]; }
  static double Rate(const std::vector<double>& rates, const BlockInfo& b, int r, int c = 0) {
    return rates[b.offset + r * b.cols + c];
  }
  double Gain(const char* name, int k = 0) const {
    return pt.gains[GeneratedControllerInfo::Find(info.gain_blocks, name).offset + k];
  }
  double State(const char* name, int k) const { return pt.x[StateBlock(name).offset + k]; }
  double StateDot(const char* name, int k) const { return ev.x_dot[StateBlock(name).offset + k]; }
};

// One identity lhs = rhs of a controller check. Along-flow identities are built
// from the rates of the intermediates (and of the extra flow signals, appended
// after them) along the closed-loop vector field and are checked by complex
// step and by 4th-order FD; direct ones need no derivative and are checked once.
struct IdentityRow {
  const char* name;  // as reported, with its equation
  enum Kind { kAlongFlow, kDirect } kind;
  std::function<IdentityResidual(const CheckPoint&, const std::vector<double>& rates)> residual;
};

IdentityResidual Sized(int size) {
  IdentityResidual r;
  r.lhs.resize(size);
  r.rhs.resize(size);
  return r;
}

// ---- the link-side identities of Section 3.2, shared by psfb and ofb

IdentityResidual RegressorRate(const CheckPoint& c, const std::vector<double>& rates, const char* of,
                               const char* is) {
  const BlockInfo Y = c.Inter(of), Y_rate = c.Inter(is);
  IdentityResidual r = Sized(Y.size());
  for (int k = 0; k < Y.size(); ++k) {
    r.lhs[k] = rates[Y.offset + k];
    r.rhs[k] = c.ev.inter[Y_rate.offset + k];
  }
  return r;
}

const IdentityRow kYdxDot{"Y_dx_dot = d/dt Y_dx", IdentityRow::kAlongFlow,
                          [](const CheckPoint& c, const std::vector<double>& rates) {
                            return RegressorRate(c, rates, block::Y_dx, block::Y_dx_dot);
                          }};
const IdentityRow kYdxDdot{"Y_dx_ddot = d/dt Y_dx_dot", IdentityRow::kAlongFlow,
                           [](const CheckPoint& c, const std::vector<double>& rates) {
                             return RegressorRate(c, rates, block::Y_dx_dot, block::Y_dx_ddot);
                           }};
// ẏ = (1 − y²)(α2 Tanh(e) − α3 y) − k η (22).
const IdentityRow kYDot{"y_dot of eq. (22)", IdentityRow::kAlongFlow,
                        [](const CheckPoint& c, const std::vector<double>& rates) {
                          const BlockInfo y = c.Inter(block::y), e = c.Inter(block::e);
                          IdentityResidual r = Sized(c.n());
                          for (int i = 0; i < c.n(); ++i) {
                            const double yi = c.At(y, i);
                            r.lhs[i] = CheckPoint::Rate(rates, y, i);
                            r.rhs[i] = (1 - yi * yi) * (c.Gain(block::alpha2) * std::tanh(c.At(e, i)) -
                                                        c.Gain(block::alpha3) * yi) -
                                       c.Gain(block::k, i) * c.eta[i];
                          }
                          return r;
                        }};
// Φ̂̇_v = Γ Y_dxᵀ η (30).
const IdentityRow kPhiDot{"Phi_v_hat_dot = Gamma Y_dx' eta (30)", IdentityRow::kAlongFlow,
                          [](const CheckPoint& c, const std::vector<double>& rates) {
                            const BlockInfo Phi = c.Inter(block::Phi_v_hat), Yx = c.Inter(block::Y_dx);
                            const int np = Phi.size();
                            IdentityResidual r = Sized(np);
                            for (int k = 0; k < np; ++k) {
                              const int i = k / (np / c.n());
                              r.lhs[k] = rates[Phi.offset + k];
                              r.rhs[k] = c.Gain(block::Gamma, k) * c.ev.inter[Yx.offset + i * np + k] * c.eta[i];
                            }
                            return r;
                          }};

// ---- PSFB (Sections 3–4)

// Σ_j Ω_ij v_j for an n×n intermediate block Ω.
double RowTimes(const CheckPoint& c, const BlockInfo& Omega, int i, const Eigen::VectorXd& v) {
  double s = 0;
  for (int j = 0; j < c.n(); ++j) s += c.At(Omega, i, j) * v[j];
  return s;
}
// Σ_c Y_ic θ_c for an n×3n intermediate block Y.
double RowTimes(const CheckPoint& c, const BlockInfo& Y, int i, const std::vector<double>& theta) {
  double s = 0;
  for (int k = 0; k < 3 * c.n(); ++k) s += c.At(Y, i, k) * theta[k];
  return s;
}

std::vector<IdentityRow> PsfbIdentities(const PsfbTruth& truth) {
  const IdentityRow q_md_dot{"q_md_dot = a + Omega_1 eta (28)", IdentityRow::kAlongFlow,
                             [](const CheckPoint& c, const std::vector<double>& rates) {
                               const BlockInfo q_md = c.Inter(block::q_md), a = c.Inter(block::a),
                                               O1 = c.Inter(block::Omega_1);
                               IdentityResidual r = Sized(c.n());
                               for (int i = 0; i < c.n(); ++i) {
                                 r.lhs[i] = CheckPoint::Rate(rates, q_md, i);
                                 r.rhs[i] = c.At(a, i) + RowTimes(c, O1, i, c.eta);
                               }
                               return r;
                             }};
  // η̇_L = J⁻¹ Y_L θ_L + Ω1 η − r̃2 − J⁻¹ v02 (68).
  const IdentityRow eta_L_dot{
      "eta_L_dot of eq. (68)", IdentityRow::kAlongFlow, [truth](const CheckPoint& c, const std::vector<double>& rates) {
        const BlockInfo eta_L = c.Inter(block::eta_L), O1 = c.Inter(block::Omega_1), Y_L = c.Inter(block::Y_L);
        IdentityResidual r = Sized(c.n());
        for (int i = 0; i < c.n(); ++i) {
          const double Ji = c.robot.J[i], ylth = RowTimes(c, Y_L, i, truth.theta_L), o1 = RowTimes(c, O1, i, c.eta),
                       v02 = c.State(block::v_02, i);
          r.lhs[i] = CheckPoint::Rate(rates, eta_L, i);
          r.rhs[i] = ylth / Ji + o1 - c.rt2[i] - v02 / Ji;
          r.terms = std::max({r.terms, std::abs(ylth / Ji), std::abs(o1), std::abs(c.rt2[i]), std::abs(v02 / Ji)});
        }
        return r;
      }};
  // η̇_m + u = u̇_m + k_f2 v01 (eq. 59 with v̇02 = −k_f2 v01 + u), checked on
  // u̇_m so that the large u does not hide a wrong term (70).
  const IdentityRow u_m_dot{
      "u_m_dot: eta_m_dot of (70) + u", IdentityRow::kAlongFlow,
      [truth](const CheckPoint& c, const std::vector<double>& rates) {
        const BlockInfo u_m = c.Inter(block::u_m), O2 = c.Inter(block::Omega_2), O3 = c.Inter(block::Omega_3),
                        O4 = c.Inter(block::Omega_4), Y_f = c.Inter(block::Y_f);
        IdentityResidual r = Sized(c.n());
        for (int i = 0; i < c.n(); ++i) {
          const double yf = RowTimes(c, Y_f, i, truth.theta_f), o3 = RowTimes(c, O3, i, c.eta),
                       o4 = RowTimes(c, O4, i, c.rt2);
          r.lhs[i] = CheckPoint::Rate(rates, u_m, i);
          r.rhs[i] = c.At(O2, i) - c.Gain(block::k_f2) * c.State(block::v_01, i) + yf + o3 + o4;
          r.terms = std::max({r.terms, std::abs(c.At(O2, i)), std::abs(yf), std::abs(o3), std::abs(o4)});
        }
        return r;
      }};
  // r̃̇ = A0 r̃ (49); r̃ is the flow signal after the intermediates.
  const IdentityRow rtilde_dot{
      "rtilde_dot = A0 rtilde (49)", IdentityRow::kAlongFlow, [](const CheckPoint& c, const std::vector<double>& rates) {
        const int n = c.n(), ni = c.info.num_intermediates;
        const double kf1 = c.Gain(block::k_f1), kf2 = c.Gain(block::k_f2);
        IdentityResidual r = Sized(2 * n);
        for (int i = 0; i < n; ++i) {
          r.lhs[i] = rates[ni + i];
          r.rhs[i] = -kf1 * c.rt1[i] + c.rt2[i];
          r.lhs[n + i] = rates[ni + n + i];
          r.rhs[n + i] = -kf2 * c.rt1[i];
          // d/dt r̃2 contains q̈_m = J⁻¹u − ... and −J⁻¹v̇02 = −J⁻¹u + ..., which cancel.
          r.terms = std::max(r.terms, std::abs(c.ev.u[i]) / c.robot.J[i]);
        }
        return r;
      }};
  // Y_L θ_L = J(a − ε02) + B(q_m + ε12) + K_m ε22 with the true θ_L (56).
  const IdentityRow Y_L_theta_L{
      "Y_L theta_L (56), true theta_L", IdentityRow::kDirect, [truth](const CheckPoint& c, const std::vector<double>&) {
        const BlockInfo a = c.Inter(block::a), Y_L = c.Inter(block::Y_L);
        IdentityResidual r = Sized(c.n());
        for (int i = 0; i < c.n(); ++i) {
          r.lhs[i] = RowTimes(c, Y_L, i, truth.theta_L);
          r.rhs[i] = c.robot.J[i] * (c.At(a, i) - c.State(block::eps_02, i)) +
                     c.robot.B[i] * (c.pt.q_m[i] + c.State(block::eps_12, i)) +
                     c.robot.K_m[i] * c.State(block::eps_22, i);
        }
        return r;
      }};
  const IdentityRow v_02_dot{"v_02_dot = -k_f2 v_01 + u (43)", IdentityRow::kDirect,
                             [](const CheckPoint& c, const std::vector<double>&) {
                               IdentityResidual r = Sized(c.n());
                               for (int i = 0; i < c.n(); ++i) {
                                 r.lhs[i] = c.StateDot(block::v_02, i);
                                 r.rhs[i] = -c.Gain(block::k_f2) * c.State(block::v_01, i) + c.ev.u[i];
                               }
                               return r;
                             }};
  // θ̂̇ = Γ Yᵀ η for the update laws (61) and (73), as emitted in x_dot.
  auto update_law = [](const char* name, const char* estimate, const char* Gamma, const char* Y, const char* error) {
    return IdentityRow{name, IdentityRow::kDirect,
                       [=](const CheckPoint& c, const std::vector<double>&) {
                         const BlockInfo Yb = c.Inter(Y), err = c.Inter(error);
                         IdentityResidual r = Sized(3 * c.n());
                         for (int k = 0; k < 3 * c.n(); ++k) {
                           double s = 0;
                           for (int i = 0; i < c.n(); ++i) s += c.At(Yb, i, k) * c.At(err, i);
                           r.lhs[k] = c.StateDot(estimate, k);
                           r.rhs[k] = c.Gain(Gamma, k) * s;
                         }
                         return r;
                       }};
  };
  return {kYdxDot,
          kYdxDdot,
          q_md_dot,
          kYDot,
          kPhiDot,
          eta_L_dot,
          u_m_dot,
          rtilde_dot,
          Y_L_theta_L,
          v_02_dot,
          update_law("theta_L_hat_dot = Gamma_L Y_L' eta_L", block::theta_L_hat, block::Gamma_L, block::Y_L,
                     block::eta_L),
          update_law("theta_f_hat_dot = Gamma_f Y_f' eta_m", block::theta_f_hat, block::Gamma_f, block::Y_f,
                     block::eta_m)};
}

// r̃ of eq. (46) with the true actuator parameters, from plant and filter states.
FlowSignals PsfbRtilde(const RobotModel& robot) {
  const GeneratedControllerInfo& info = robot.psfb;
  auto s = [&](const char* name) { return GeneratedControllerInfo::Find(info.state_blocks, name); };
  const BlockInfo s01 = s(block::eps_01), s02 = s(block::eps_02), s11 = s(block::eps_11), s12 = s(block::eps_12),
                  s21 = s(block::eps_21), s22 = s(block::eps_22), sv1 = s(block::v_01), sv2 = s(block::v_02);
  const int n = robot.dof;
  return [=, &robot](const FlowState& st, const ClosedLoopEval<Cplx>&) {
    std::vector<Cplx> r(2 * n);
    for (int i = 0; i < n; ++i) {
      const double Ji = robot.J[i], Bi = robot.B[i], Ki = robot.K_m[i];
      const auto x = [&](const BlockInfo& b) { return st.x[b.offset + i]; };
      r[i] = st.q_m[i] - x(s01) + (Bi * x(s11) + Ki * x(s21) - x(sv1)) / Ji;
      r[n + i] = st.q_m_dot[i] + Bi / Ji * st.q_m[i] - x(s02) + (Bi * x(s12) + Ki * x(s22) - x(sv2)) / Ji;
    }
    return r;
  };
}

// ---- OFB (Section 5, docs/ofb.md)

std::vector<IdentityRow> OfbIdentities() {
  // The OFB's known actuator parameters and observer signals at a point.
  struct Ofb {
    Eigen::VectorXd Km, Ko, J, B, eta_L, eta_a, x1_tilde, x2_tilde, damp_L, damp_a, cross_L, cross_a, o2, o4;
    explicit Ofb(const CheckPoint& c) {
      const int n = c.n();
      const BlockInfo O2 = c.Inter(block::Omega_2), O4 = c.Inter(block::Omega_4), x1 = c.Inter(block::x1_hat),
                      x2 = c.StateBlock(block::x2_hat);
      for (Eigen::VectorXd* v : {&Km, &Ko, &J, &B, &eta_L, &eta_a, &x1_tilde, &x2_tilde}) v->resize(n);
      Eigen::MatrixXd Om2(n, n), Om4(n, n);
      for (int i = 0; i < n; ++i) {
        Km[i] = c.Gain(block::K_m, i);
        Ko[i] = c.Gain(block::k_o, i);
        J[i] = c.Gain(block::J, i);
        B[i] = c.Gain(block::B, i);
        eta_L[i] = c.At(c.Inter(block::eta_L), i);
        eta_a[i] = c.At(c.Inter(block::eta_a), i);
        x1_tilde[i] = c.pt.q_m[i] - c.At(x1, i);
        x2_tilde[i] = c.pt.q_m_dot[i] - c.pt.x[x2.offset + i];
        for (int j = 0; j < n; ++j) {
          Om2(i, j) = c.At(O2, i, j);
          Om4(i, j) = c.At(O4, i, j);
        }
      }
      const Eigen::MatrixXd Om2K = Om2 + Eigen::MatrixXd((Ko + Km).asDiagonal());
      damp_L = c.Gain(block::k_n7) * Om2K * (Om2K.transpose() * eta_L);
      damp_a = c.Gain(block::k_n8) * Om4 * (Om4.transpose() * eta_a);
      cross_L = (Om2 + Eigen::MatrixXd(Ko.asDiagonal())) * c.eta;
      cross_a = Om4 * c.eta;
      o2 = Om2 * c.eta;
      o4 = Om4 * c.eta;
    }
  };
  using Rates = const std::vector<double>&;
  const IdentityRow q_md_dot{"q_md_dot = Omega_1 + Omega_2 eta (92)", IdentityRow::kAlongFlow,
                             [](const CheckPoint& c, Rates rates) {
                               const Ofb o(c);
                               const BlockInfo q_md = c.Inter(block::q_md), O1 = c.Inter(block::Omega_1);
                               IdentityResidual r = Sized(c.n());
                               for (int i = 0; i < c.n(); ++i) {
                                 r.lhs[i] = CheckPoint::Rate(rates, q_md, i);
                                 r.rhs[i] = c.At(O1, i) + o.o2[i];
                               }
                               return r;
                             }};
  const IdentityRow x1_hat_dot{"x1_hat_dot = x2_hat - k_o eta (86)-(88)", IdentityRow::kAlongFlow,
                               [](const CheckPoint& c, Rates rates) {
                                 const BlockInfo x1 = c.Inter(block::x1_hat);
                                 IdentityResidual r = Sized(c.n());
                                 for (int i = 0; i < c.n(); ++i) {
                                   r.lhs[i] = CheckPoint::Rate(rates, x1, i);
                                   r.rhs[i] = c.State(block::x2_hat, i) - c.Gain(block::k_o, i) * c.eta[i];
                                 }
                                 return r;
                               }};
  const IdentityRow x_2d_dot{"x_2d_dot = Omega_3 + Omega_4 eta (93)", IdentityRow::kAlongFlow,
                             [](const CheckPoint& c, Rates rates) {
                               const Ofb o(c);
                               const BlockInfo x2d = c.Inter(block::x_2d), O3 = c.Inter(block::Omega_3);
                               IdentityResidual r = Sized(c.n());
                               for (int i = 0; i < c.n(); ++i) {
                                 r.lhs[i] = CheckPoint::Rate(rates, x2d, i);
                                 r.rhs[i] = c.At(O3, i) + o.o4[i];
                               }
                               return r;
                             }};
  // η̇_L = −k_s η_L − k_n7 (Ω2 + k_o + K_m)(Ω2 + k_o + K_m)ᵀ η_L + η_a + (Ω2 + k_o) η.
  const IdentityRow eta_L_dot{"eta_L_dot: closed loop (91)", IdentityRow::kAlongFlow, [](const CheckPoint& c, Rates rates) {
                                const Ofb o(c);
                                const BlockInfo eta_L = c.Inter(block::eta_L), O1 = c.Inter(block::Omega_1);
                                IdentityResidual r = Sized(c.n());
                                for (int i = 0; i < c.n(); ++i) {
                                  r.lhs[i] = CheckPoint::Rate(rates, eta_L, i);
                                  r.rhs[i] = -c.Gain(block::k_s) * o.eta_L[i] - o.damp_L[i] + o.eta_a[i] + o.cross_L[i];
                                  r.terms = std::max({r.terms, std::abs(c.At(O1, i)), std::abs(o.o2[i]),
                                                      std::abs(o.damp_L[i])});
                                }
                                return r;
                              }};
  // η̇_a = −k_s η_a − η_L + Ω4 η − k_n8 Ω4 Ω4ᵀ η_a.
  const IdentityRow eta_a_dot{"eta_a_dot: closed loop (89)", IdentityRow::kAlongFlow, [](const CheckPoint& c, Rates rates) {
                                const Ofb o(c);
                                const BlockInfo eta_a = c.Inter(block::eta_a), O3 = c.Inter(block::Omega_3);
                                IdentityResidual r = Sized(c.n());
                                for (int i = 0; i < c.n(); ++i) {
                                  r.lhs[i] = CheckPoint::Rate(rates, eta_a, i);
                                  r.rhs[i] = -c.Gain(block::k_s) * o.eta_a[i] - o.eta_L[i] + o.cross_a[i] - o.damp_a[i];
                                  r.terms = std::max({r.terms, std::abs(c.At(O3, i)), std::abs(c.ev.u[i] / o.J[i])});
                                }
                                return r;
                              }};
  // Observer error with the true plant (known J, B, K_m equal to the truth here).
  const IdentityRow x1_tilde_dot{"x1_tilde_dot = x2_tilde + k_o eta", IdentityRow::kAlongFlow,
                                 [](const CheckPoint& c, Rates rates) {
                                   const Ofb o(c);
                                   const BlockInfo x1 = c.Inter(block::x1_hat);
                                   IdentityResidual r = Sized(c.n());
                                   for (int i = 0; i < c.n(); ++i) {
                                     r.lhs[i] = c.pt.q_m_dot[i] - CheckPoint::Rate(rates, x1, i);
                                     r.rhs[i] = o.x2_tilde[i] + o.Ko[i] * c.eta[i];
                                   }
                                   return r;
                                 }};
  const IdentityRow x2_tilde_dot{"J x2_tilde_dot = -K_m x1_tilde - B x2_tilde", IdentityRow::kDirect,
                                 [](const CheckPoint& c, Rates) {
                                   const Ofb o(c);
                                   IdentityResidual r = Sized(c.n());
                                   for (int i = 0; i < c.n(); ++i) {
                                     r.lhs[i] = o.J[i] * (c.ev.q_m_ddot[i] - c.StateDot(block::x2_hat, i));
                                     r.rhs[i] = -o.Km[i] * o.x1_tilde[i] - o.B[i] * o.x2_tilde[i];
                                     r.terms = std::max(r.terms, std::abs(c.ev.u[i]));
                                   }
                                   return r;
                                 }};
  return {kYdxDot, kYdxDdot, q_md_dot, kYDot, kPhiDot, x1_hat_dot, x_2d_dot, eta_L_dot, eta_a_dot, x1_tilde_dot,
          x2_tilde_dot};
}

// Checks the identity table `rows` at every point: along-flow rows by complex
// step (≤ 1e-12) and 4th-order FD (≤ 1e-6), direct rows once (≤ 1e-12), each
// residual relative to the largest term of its identity (Rel).
VerifyReport CheckIdentityTable(const RobotModel& robot, std::string_view kind, const std::vector<IdentityRow>& rows,
                                const std::vector<ClosedLoopPoint>& pts, const FlowSignals& signals) {
  const GeneratedControllerInfo& info = robot.Controller(kind);
  const ClosedLoop<double> loop(robot, kind);
  const ClosedLoop<Cplx> cloop(robot, kind);
  std::vector<const IdentityRow*> along, direct;
  for (const IdentityRow& row : rows) (row.kind == IdentityRow::kAlongFlow ? along : direct).push_back(&row);
  std::vector<std::vector<double>> cs, fd, once(direct.size());
  const int n = robot.dof;
  for (const ClosedLoopPoint& pt : pts) {
    const ClosedLoopEval<double> ev = EvaluateAt(loop, pt, "controller check");
    CheckPoint c{robot, info, pt, ev, TrueEta(info, pt, ev.inter), {}, {}};
    if (signals) {  // PSFB: the true r̃ at the point itself
      FlowState here;
      here.q_m.assign(pt.q_m.begin(), pt.q_m.end());
      here.q_m_dot.assign(pt.q_m_dot.begin(), pt.q_m_dot.end());
      here.x.assign(pt.x.begin(), pt.x.end());
      const std::vector<Cplx> r = signals(here, {});
      c.rt1.resize(n);
      c.rt2.resize(n);
      for (int i = 0; i < n; ++i) {
        c.rt1[i] = r[i].real();
        c.rt2[i] = r[n + i].real();
      }
    }
    CheckIdentitiesAtPoint(
        cloop, pt, ev, signals, static_cast<int>(along.size()),
        [&](const std::vector<double>& rates, bool) {
          std::vector<IdentityResidual> ids;
          for (const IdentityRow* row : along) ids.push_back(row->residual(c, rates));
          return ids;
        },
        cs, fd);
    for (size_t k = 0; k < direct.size(); ++k) {
      const IdentityResidual r = direct[k]->residual(c, {});
      once[k].push_back(Rel(r.lhs, r.rhs, r.terms));
    }
  }
  VerifyReport report;
  report.subject = "controller " + robot.name + " (" + std::string(kind) + ")";
  for (size_t k = 0; k < along.size(); ++k) {
    report.checks.push_back(Summarise(along[k]->name, "complex-step", cs[k], 1e-12));
    report.checks.push_back(Summarise(along[k]->name, "4th-order FD", fd[k], 1e-6,
                                      k == 0 ? "FD: best of time steps 1e-2 ... 1e-5 s per point" : ""));
  }
  for (size_t k = 0; k < direct.size(); ++k) report.checks.push_back(Summarise(direct[k]->name, "direct", once[k], 1e-12));
  return report;
}

}  // namespace

std::vector<ClosedLoopPoint> RandomClosedLoopPoints(const RobotModel& robot, int count, uint64_t seed,
                                                    std::string_view kind) {
  const GeneratedControllerInfo& info = robot.Controller(kind);
  const int n = robot.dof;
  Uniform rnd(seed);
  auto draw = [&](int size, double lo, double hi) {
    std::vector<double> v(size);
    for (auto& x : v) x = rnd(lo, hi);
    return v;
  };
  std::vector<ClosedLoopPoint> pts(count);
  for (auto& pt : pts) {
    PsfbGainMap g;
    for (const BlockInfo& b : info.gain_blocks) {
      // Bounds and ofb's known actuator parameters keep the description's
      // values, so that the observer-error identities hold with the true plant.
      if (b.name == block::J_bar || b.name == block::K_m_bar || b.name == block::J || b.name == block::B || b.name == block::K_m) continue;
      const bool estimate = b.name.back() == '0';
      if (b.name.rfind("k_n", 0) == 0) {
        // Nonlinear damping gains multiply squares of large terms (Ω3 Ω3ᵀ, ...);
        // values near Table II's keep u moderate, so that the identities are
        // not lost in the cancellation of huge terms.
        g[b.name] = {std::pow(10.0, rnd(-5, -3))};
        continue;
      }
      g[b.name] = estimate ? draw(b.size(), -1, 1) : draw(b.size(), 0.2, 2.0);
    }
    pt.kind = std::string(kind);
    pt.gains = PackGains(robot, kind, g);
    pt.q = draw(n, -M_PI, M_PI);
    pt.q_dot = draw(n, -1, 1);
    pt.q_m = draw(n, -M_PI, M_PI);
    pt.q_m_dot = draw(n, -1, 1);
    pt.jet = draw(6 * n, -1, 1);
    pt.x = draw(info.num_states, -1, 1);
    // p = k e + y with |y| <= 0.8 keeps the tanh filter inside its domain.
    const BlockInfo& p = GeneratedControllerInfo::Find(info.state_blocks, block::p);
    const BlockInfo& k = GeneratedControllerInfo::Find(info.gain_blocks, block::k);
    for (int i = 0; i < n; ++i)
      pt.x[p.offset + i] = pt.gains[k.offset + i] * (pt.jet[i] - pt.q[i]) + rnd(-0.8, 0.8);
  }
  return pts;
}

VerifyReport VerifyController(const RobotModel& robot, const ControllerCheckOptions& options) {
  robot.Controller(options.kind);  // throws when the robot has no such controller
  const std::vector<ClosedLoopPoint> pts =
      options.at.empty() ? RandomClosedLoopPoints(robot, options.points, options.seed, options.kind) : options.at;
  for (const ClosedLoopPoint& pt : pts)
    if (pt.kind != options.kind)
      throw std::invalid_argument("controller check: a point of controller '" + pt.kind + "' given for '" +
                                  options.kind + "'");
  if (options.kind == "ofb") return CheckIdentityTable(robot, options.kind, OfbIdentities(), pts, {});
  return CheckIdentityTable(robot, options.kind, PsfbIdentities(TruePsfbParameters(robot)), pts, PsfbRtilde(robot));
}

}  // namespace rlfj::verify
