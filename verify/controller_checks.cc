#include "verify/controller_checks.h"

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <stdexcept>

#include "codegen/uniform.h"
#include "runtime/psfb_gains.h"
#include "verify/closed_loop.h"
#include "verify/flow_rates.h"

namespace rlfj {
namespace {

using Cplx = std::complex<double>;

// The link-side identities of Section 3.2, shared by psfb and ofb: Ẏ_dx, Ÿ_dx,
// ẏ of (22) and Φ̂̇_v = Γ Y_dxᵀ η (30), from the intermediates I and their rates.
void LinkIdentities(const GeneratedControllerInfo& info, const ClosedLoopPoint& pt, const std::vector<double>& I,
                    const std::vector<double>& rates, const Eigen::VectorXd& eta, IdentityResidual* Y_dot,
                    IdentityResidual* Y_ddot, IdentityResidual* y_dot, IdentityResidual* Phi_dot) {
  auto blk = [&](const char* name) { return GeneratedControllerInfo::Find(info.intermediate_blocks, name); };
  auto gain = [&](const char* name, int k = 0) {
    return pt.gains[GeneratedControllerInfo::Find(info.gain_blocks, name).offset + k];
  };
  const BlockInfo Yx = blk("Y_dx"), Yxd = blk("Y_dx_dot"), Yxdd = blk("Y_dx_ddot"), Phi = blk("Phi_v_hat"),
                  y = blk("y"), e = blk("e");
  const int n = static_cast<int>(eta.size()), np = Phi.size();
  Y_dot->lhs.resize(Yx.size());
  Y_dot->rhs.resize(Yx.size());
  Y_ddot->lhs.resize(Yx.size());
  Y_ddot->rhs.resize(Yx.size());
  for (int k = 0; k < Yx.size(); ++k) {
    Y_dot->lhs[k] = rates[Yx.offset + k];
    Y_dot->rhs[k] = I[Yxd.offset + k];
    Y_ddot->lhs[k] = rates[Yxd.offset + k];
    Y_ddot->rhs[k] = I[Yxdd.offset + k];
  }
  y_dot->lhs.resize(n);
  y_dot->rhs.resize(n);
  for (int i = 0; i < n; ++i) {
    const double yi = I[y.offset + i];
    y_dot->lhs[i] = rates[y.offset + i];
    y_dot->rhs[i] = (1 - yi * yi) * (gain("alpha2") * std::tanh(I[e.offset + i]) - gain("alpha3") * yi) -
                    gain("k", i) * eta[i];
  }
  Phi_dot->lhs.resize(np);
  Phi_dot->rhs.resize(np);
  for (int k = 0; k < np; ++k) {
    const int i = k / (np / n);
    Phi_dot->lhs[k] = rates[Phi.offset + k];
    Phi_dot->rhs[k] = gain("Gamma", k) * I[Yx.offset + i * np + k] * eta[i];
  }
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
      if (b.name == "J_bar" || b.name == "K_m_bar" || b.name == "J" || b.name == "B" || b.name == "K_m") continue;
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
    const BlockInfo& p = GeneratedControllerInfo::Find(info.state_blocks, "p");
    const BlockInfo& k = GeneratedControllerInfo::Find(info.gain_blocks, "k");
    for (int i = 0; i < n; ++i)
      pt.x[p.offset + i] = pt.gains[k.offset + i] * (pt.jet[i] - pt.q[i]) + rnd(-0.8, 0.8);
  }
  return pts;
}

namespace {

VerifyReport VerifyPsfb(const RobotModel& robot, const std::vector<ClosedLoopPoint>& pts) {
  const int n = robot.dof;
  const GeneratedControllerInfo& info = robot.psfb;
  ClosedLoop<double> loop(robot, "psfb");
  ClosedLoop<Cplx> cloop(robot, "psfb");
  auto blk = [&](const char* name) { return GeneratedControllerInfo::Find(info.intermediate_blocks, name); };
  auto gblk = [&](const char* name) { return GeneratedControllerInfo::Find(info.gain_blocks, name); };
  auto sblk = [&](const char* name) { return GeneratedControllerInfo::Find(info.state_blocks, name); };
  const BlockInfo qmd = blk("q_md"), a = blk("a"), O1 = blk("Omega_1"), YL = blk("Y_L"), etaL = blk("eta_L"),
                  etam = blk("eta_m"), O2 = blk("Omega_2"), O3 = blk("Omega_3"), O4 = blk("Omega_4"),
                  Yf = blk("Y_f"), um = blk("u_m");
  const PsfbTruth truth = TruePsfbParameters(robot);

  enum Id { kYdot, kYddot, kQmd, kY, kPhi, kEtaL, kEtaM, kRt, kCount };
  const char* names[kCount] = {"Y_dx_dot = d/dt Y_dx",
                               "Y_dx_ddot = d/dt Y_dx_dot",
                               "q_md_dot = a + Omega_1 eta (28)",
                               "y_dot of eq. (22)",
                               "Phi_v_hat_dot = Gamma Y_dx' eta (30)",
                               "eta_L_dot of eq. (68)",
                               "u_m_dot: eta_m_dot of (70) + u",
                               "rtilde_dot = A0 rtilde (49)"};
  std::vector<std::vector<double>> cs, fd;
  std::vector<double> ylth, upd_L, upd_f, v02;
  // r̃ of eq. (46) with the true actuator parameters, from plant and filter states.
  const int ni = info.num_intermediates;
  const BlockInfo s01 = sblk("eps_01"), s02 = sblk("eps_02"), s11 = sblk("eps_11"), s12 = sblk("eps_12"),
                  s21 = sblk("eps_21"), s22 = sblk("eps_22"), sv1 = sblk("v_01"), sv2 = sblk("v_02");
  const FlowSignals rtilde = [&](const FlowState& st, const ClosedLoopEval<Cplx>&) {
    std::vector<Cplx> r(2 * n);
    for (int i = 0; i < n; ++i) {
      const double Ji = robot.J[i], Bi = robot.B[i], Ki = robot.K_m[i];
      const auto x = [&](const BlockInfo& b) { return st.x[b.offset + i]; };
      r[i] = st.q_m[i] - x(s01) + (Bi * x(s11) + Ki * x(s21) - x(sv1)) / Ji;
      r[n + i] = st.q_m_dot[i] + Bi / Ji * st.q_m[i] - x(s02) + (Bi * x(s12) + Ki * x(s22) - x(sv2)) / Ji;
    }
    return r;
  };

  for (const ClosedLoopPoint& pt : pts) {
    const ClosedLoopEval<double> ev = EvaluateAt(loop, pt, "controller check");
    const auto& g = pt.gains;
    const auto& I = ev.inter;
    auto at = [&](const BlockInfo& b, int r, int c = 0) { return I[b.offset + r * b.cols + c]; };
    auto gain = [&](const char* name, int k = 0) { return g[gblk(name).offset + k]; };
    auto state = [&](const char* name, int k) { return pt.x[sblk(name).offset + k]; };
    const double kf1 = gain("k_f1"), kf2 = gain("k_f2");
    // True signals the controller cannot see.
    Eigen::VectorXd eta(n), rt1(n), rt2(n);
    {
      FlowState here;
      for (double v : pt.q_m) here.q_m.push_back(v);
      for (double v : pt.q_m_dot) here.q_m_dot.push_back(v);
      for (double v : pt.x) here.x.push_back(v);
      const std::vector<Cplx> r = rtilde(here, {});
      eta = TrueEta(info, pt, I);
      for (int i = 0; i < n; ++i) {
        rt1[i] = r[i].real();
        rt2[i] = r[n + i].real();
      }
    }
    auto identities = [&](const std::vector<double>& rates, bool complex_step) {
      auto d = [&](const BlockInfo& b, int r, int c = 0) { return rates[b.offset + r * b.cols + c]; };
      std::vector<IdentityResidual> id(kCount);
      LinkIdentities(info, pt, I, rates, eta, &id[kYdot], &id[kYddot], &id[kY], &id[kPhi]);
      for (Id k : {kQmd, kEtaL, kEtaM}) {
        id[k].lhs.resize(n);
        id[k].rhs.resize(n);
      }
      id[kRt].lhs.resize(2 * n);
      id[kRt].rhs.resize(2 * n);
      for (int i = 0; i < n; ++i) {
        const double Ji = robot.J[i];
        double o1 = 0, o3 = 0, o4 = 0, yf = 0, ylth_i = 0;
        for (int j = 0; j < n; ++j) {
          o1 += at(O1, i, j) * eta[j];
          o3 += at(O3, i, j) * eta[j];
          o4 += at(O4, i, j) * rt2[j];
        }
        for (int c = 0; c < 3 * n; ++c) {
          yf += at(Yf, i, c) * truth.theta_f[c];
          ylth_i += at(YL, i, c) * truth.theta_L[c];
        }
        id[kQmd].lhs[i] = d(qmd, i);
        id[kQmd].rhs[i] = at(a, i) + o1;
        id[kEtaL].lhs[i] = d(etaL, i);
        id[kEtaL].rhs[i] = ylth_i / Ji + o1 - rt2[i] - state("v_02", i) / Ji;
        // η̇_m + u = u̇_m + k_f2 v01 (eq. 59 with v̇02 = −k_f2 v01 + u), checked
        // on u̇_m so that the large u does not hide a wrong term.
        id[kEtaM].lhs[i] = d(um, i);
        id[kEtaM].rhs[i] = at(O2, i) - kf2 * state("v_01", i) + yf + o3 + o4;
        id[kRt].lhs[i] = rates[ni + i];
        id[kRt].rhs[i] = -kf1 * rt1[i] + rt2[i];
        id[kRt].lhs[n + i] = rates[ni + n + i];
        id[kRt].rhs[n + i] = -kf2 * rt1[i];
        // d/dt r̃2 contains q̈_m = J⁻¹u − ... and −J⁻¹v̇02 = −J⁻¹u + ..., which cancel.
        id[kRt].terms = std::max(id[kRt].terms, std::abs(ev.u[i]) / Ji);
        id[kEtaL].terms = std::max({id[kEtaL].terms, std::abs(ylth_i / Ji), std::abs(o1), std::abs(rt2[i]),
                                    std::abs(state("v_02", i) / Ji)});
        id[kEtaM].terms = std::max({id[kEtaM].terms, std::abs(at(O2, i)), std::abs(yf), std::abs(o3), std::abs(o4)});
        if (complex_step) {
          const double def = robot.J[i] * (at(a, i) - state("eps_02", i)) +
                             robot.B[i] * (pt.q_m[i] + state("eps_12", i)) + robot.K_m[i] * state("eps_22", i);
          ylth.push_back(std::abs(ylth_i - def) / std::max({std::abs(def), std::abs(ylth_i), 1e-300}));
        }
      }
      return id;
    };
    CheckIdentitiesAtPoint(cloop, pt, ev, rtilde, kCount, identities, cs, fd);
    // Update laws (61), (73) as emitted in x_dot.
    const BlockInfo thL = sblk("theta_L_hat"), thf = sblk("theta_f_hat");
    Eigen::VectorXd lawL(3 * n), dotL(3 * n), lawf(3 * n), dotf(3 * n);
    for (int c = 0; c < 3 * n; ++c) {
      double sL = 0, sf = 0;
      for (int i = 0; i < n; ++i) {
        sL += at(YL, i, c) * at(etaL, i);
        sf += at(Yf, i, c) * at(etam, i);
      }
      lawL[c] = g[gblk("Gamma_L").offset + c] * sL;
      lawf[c] = g[gblk("Gamma_f").offset + c] * sf;
      dotL[c] = ev.x_dot[thL.offset + c];
      dotf[c] = ev.x_dot[thf.offset + c];
    }
    Eigen::VectorXd v02_dot(n), v02_law(n);
    for (int i = 0; i < n; ++i) {
      v02_dot[i] = ev.x_dot[sblk("v_02").offset + i];
      v02_law[i] = -kf2 * state("v_01", i) + ev.u[i];
    }
    v02.push_back(Rel(v02_dot, v02_law));
    upd_L.push_back(Rel(dotL, lawL));
    upd_f.push_back(Rel(dotf, lawf));
  }
  VerifyReport report;
  report.subject = "controller " + robot.name + " (psfb)";
  for (int id = 0; id < kCount; ++id) {
    report.checks.push_back(Summarise(names[id], "complex-step", cs[id], 1e-12));
    report.checks.push_back(Summarise(names[id], "4th-order FD", fd[id], 1e-6,
                                      id == 0 ? "FD: best of time steps 1e-2 ... 1e-5 s per point" : ""));
  }
  report.checks.push_back(Summarise("Y_L theta_L (56), true theta_L", "direct", ylth, 1e-12));
  report.checks.push_back(Summarise("v_02_dot = -k_f2 v_01 + u (43)", "direct", v02, 1e-12));
  report.checks.push_back(Summarise("theta_L_hat_dot = Gamma_L Y_L' eta_L", "direct", upd_L, 1e-12));
  report.checks.push_back(Summarise("theta_f_hat_dot = Gamma_f Y_f' eta_m", "direct", upd_f, 1e-12));
  return report;
}

VerifyReport VerifyOfb(const RobotModel& robot, const std::vector<ClosedLoopPoint>& pts) {
  const int n = robot.dof;
  const GeneratedControllerInfo& info = robot.ofb;
  ClosedLoop<double> loop(robot, "ofb");
  ClosedLoop<Cplx> cloop(robot, "ofb");
  auto blk = [&](const char* name) { return GeneratedControllerInfo::Find(info.intermediate_blocks, name); };
  auto gblk = [&](const char* name) { return GeneratedControllerInfo::Find(info.gain_blocks, name); };
  const BlockInfo qmd = blk("q_md"), O1 = blk("Omega_1"), O2 = blk("Omega_2"), x1 = blk("x1_hat"),
                  etaL = blk("eta_L"), x2d = blk("x_2d"), etaa = blk("eta_a"), O3 = blk("Omega_3"),
                  O4 = blk("Omega_4");
  const BlockInfo x2 = GeneratedControllerInfo::Find(info.state_blocks, "x2_hat");

  enum Id { kYdot, kYddot, kQmd, kY, kPhi, kX1, kX2d, kEtaL, kEtaA, kObs1, kObs2, kCount };
  const char* names[kCount] = {"Y_dx_dot = d/dt Y_dx",
                               "Y_dx_ddot = d/dt Y_dx_dot",
                               "q_md_dot = Omega_1 + Omega_2 eta (92)",
                               "y_dot of eq. (22)",
                               "Phi_v_hat_dot = Gamma Y_dx' eta (30)",
                               "x1_hat_dot = x2_hat - K_m eta (86)-(88)",
                               "x_2d_dot = Omega_3 + Omega_4 eta (93)",
                               "eta_L_dot: closed loop (91)",
                               "eta_a_dot: closed loop (89)",
                               "x1_tilde_dot = x2_tilde + K_m eta",
                               "J x2_tilde_dot = -K_m x1_tilde - B x2_tilde"};
  std::vector<std::vector<double>> cs, fd;
  for (const ClosedLoopPoint& pt : pts) {
    const ClosedLoopEval<double> ev = EvaluateAt(loop, pt, "controller check");
    const auto& g = pt.gains;
    const auto& I = ev.inter;
    auto at = [&](const BlockInfo& b, int r, int c = 0) { return I[b.offset + r * b.cols + c]; };
    auto gain = [&](const char* name, int k = 0) { return g[gblk(name).offset + k]; };
    const double ks = gain("k_s"), kn7 = gain("k_n7"), kn8 = gain("k_n8");
    const Eigen::VectorXd eta = TrueEta(info, pt, I);
    Eigen::VectorXd Km(n), Jk(n), Bk(n);
    for (int i = 0; i < n; ++i) {
      Km[i] = gain("K_m", i);
      Jk[i] = gain("J", i);
      Bk[i] = gain("B", i);
    }
    Eigen::MatrixXd Om2(n, n), Om4(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        Om2(i, j) = at(O2, i, j);
        Om4(i, j) = at(O4, i, j);
      }
    Eigen::VectorXd eL(n), ea(n), x1t(n), x2t(n);
    for (int i = 0; i < n; ++i) {
      eL[i] = at(etaL, i);
      ea[i] = at(etaa, i);
      x1t[i] = pt.q_m[i] - at(x1, i);
      x2t[i] = pt.q_m_dot[i] - pt.x[x2.offset + i];
    }
    const Eigen::MatrixXd Om2K = Om2 + 2 * Eigen::MatrixXd(Km.asDiagonal());
    const Eigen::VectorXd dampL = kn7 * Om2K * (Om2K.transpose() * eL), dampA = kn8 * Om4 * (Om4.transpose() * ea);
    const Eigen::VectorXd cross_L = (Om2 + Eigen::MatrixXd(Km.asDiagonal())) * eta, cross_a = Om4 * eta;
    auto identities = [&](const std::vector<double>& rates, bool) {
      auto d = [&](const BlockInfo& b, int r, int c = 0) { return rates[b.offset + r * b.cols + c]; };
      std::vector<IdentityResidual> id(kCount);
      LinkIdentities(info, pt, I, rates, eta, &id[kYdot], &id[kYddot], &id[kY], &id[kPhi]);
      for (Id k : {kQmd, kX1, kX2d, kEtaL, kEtaA, kObs1, kObs2}) {
        id[k].lhs.resize(n);
        id[k].rhs.resize(n);
      }
      const Eigen::VectorXd o2 = Om2 * eta, o4 = Om4 * eta;
      for (int i = 0; i < n; ++i) {
        id[kQmd].lhs[i] = d(qmd, i);
        id[kQmd].rhs[i] = at(O1, i) + o2[i];
        id[kX1].lhs[i] = d(x1, i);
        id[kX1].rhs[i] = pt.x[x2.offset + i] - Km[i] * eta[i];
        id[kX2d].lhs[i] = d(x2d, i);
        id[kX2d].rhs[i] = at(O3, i) + o4[i];
        // η̇_L = −k_s η_L − k_n7 (Ω2 + 2K_m)(Ω2 + 2K_m)ᵀ η_L + η_a + (Ω2 + K_m) η.
        id[kEtaL].lhs[i] = d(etaL, i);
        id[kEtaL].rhs[i] = -ks * eL[i] - dampL[i] + ea[i] + cross_L[i];
        id[kEtaL].terms = std::max({id[kEtaL].terms, std::abs(at(O1, i)), std::abs(o2[i]), std::abs(dampL[i])});
        // η̇_a = −k_s η_a − η_L + Ω4 η − k_n8 Ω4 Ω4ᵀ η_a.
        id[kEtaA].lhs[i] = d(etaa, i);
        id[kEtaA].rhs[i] = -ks * ea[i] - eL[i] + cross_a[i] - dampA[i];
        id[kEtaA].terms = std::max({id[kEtaA].terms, std::abs(at(O3, i)), std::abs(ev.u[i] / Jk[i])});
        // Observer error with the true plant (known J, B, K_m equal to the truth here).
        id[kObs1].lhs[i] = pt.q_m_dot[i] - d(x1, i);
        id[kObs1].rhs[i] = x2t[i] + Km[i] * eta[i];
        id[kObs2].lhs[i] = Jk[i] * (ev.q_m_ddot[i] - ev.x_dot[x2.offset + i]);
        id[kObs2].rhs[i] = -Km[i] * x1t[i] - Bk[i] * x2t[i];
        id[kObs2].terms = std::max(id[kObs2].terms, std::abs(ev.u[i]));
      }
      return id;
    };
    CheckIdentitiesAtPoint(cloop, pt, ev, {}, kCount, identities, cs, fd);
  }
  VerifyReport report;
  report.subject = "controller " + robot.name + " (ofb)";
  for (int id = 0; id < kCount; ++id) {
    const bool direct = id == kObs2;  // built from x_dot and the plant, no derivative taken
    report.checks.push_back(Summarise(names[id], direct ? "direct" : "complex-step", cs[id], 1e-12));
    if (!direct)
      report.checks.push_back(Summarise(names[id], "4th-order FD", fd[id], 1e-6,
                                        id == 0 ? "FD: best of time steps 1e-2 ... 1e-5 s per point" : ""));
  }
  return report;
}

}  // namespace

VerifyReport VerifyController(const RobotModel& robot, const ControllerCheckOptions& options) {
  robot.Controller(options.kind);  // throws when the robot has no such controller
  const std::vector<ClosedLoopPoint> pts =
      options.at.empty() ? RandomClosedLoopPoints(robot, options.points, options.seed, options.kind) : options.at;
  for (const ClosedLoopPoint& pt : pts)
    if (pt.kind != options.kind)
      throw std::invalid_argument("controller check: a point of controller '" + pt.kind + "' given for '" +
                                  options.kind + "'");
  return options.kind == "ofb" ? VerifyOfb(robot, pts) : VerifyPsfb(robot, pts);
}

}  // namespace rlfj
