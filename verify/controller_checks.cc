#include "verify/controller_checks.h"

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <stdexcept>

#include "codegen/uniform.h"
#include "runtime/psfb_gains.h"
#include "verify/closed_loop.h"

namespace rlfj {
namespace {

using Cplx = std::complex<double>;
constexpr double kComplexStep = 1e-30;

// Residual relative to the largest of both sides and of `terms`, the largest
// summand of the identity: where big terms cancel (J⁻¹u in r̃̇, say), rounding
// is relative to them, not to their small difference.
double Rel(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double terms = 0) {
  const double scale = std::max({a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff(), terms});
  const double diff = (a - b).cwiseAbs().maxCoeff();
  return scale == 0 ? diff : diff / scale;
}

}  // namespace

std::vector<ClosedLoopPoint> RandomClosedLoopPoints(const RobotModel& robot, int count, uint64_t seed) {
  if (!robot.psfb.available) throw std::invalid_argument("robot '" + robot.name + "' has no generated PSFB controller");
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
    for (const BlockInfo& b : robot.psfb.gain_blocks) {
      if (b.name == "J_bar" || b.name == "K_m_bar") continue;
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
    pt.gains = PackPsfbGains(robot, g);
    pt.q = draw(n, -M_PI, M_PI);
    pt.q_dot = draw(n, -1, 1);
    pt.q_m = draw(n, -M_PI, M_PI);
    pt.q_m_dot = draw(n, -1, 1);
    pt.jet = draw(6 * n, -1, 1);
    pt.x = draw(robot.psfb.num_states, -1, 1);
    // p = k e + y with |y| <= 0.8 keeps the tanh filter inside its domain.
    const BlockInfo& p = PsfbInfo::Find(robot.psfb.state_blocks, "p");
    const BlockInfo& k = PsfbInfo::Find(robot.psfb.gain_blocks, "k");
    for (int i = 0; i < n; ++i)
      pt.x[p.offset + i] = pt.gains[k.offset + i] * (pt.jet[i] - pt.q[i]) + rnd(-0.8, 0.8);
  }
  return pts;
}

VerifyReport VerifyController(const RobotModel& robot, const ControllerCheckOptions& options) {
  if (!robot.psfb.available) throw std::invalid_argument("robot '" + robot.name + "' has no generated PSFB controller");
  const int n = robot.dof;
  const PsfbInfo& info = robot.psfb;
  const std::vector<ClosedLoopPoint> pts =
      options.at.empty() ? RandomClosedLoopPoints(robot, options.points, options.seed) : options.at;
  ClosedLoop<double> loop(robot);
  ClosedLoop<Cplx> cloop(robot);
  auto blk = [&](const char* name) { return PsfbInfo::Find(info.intermediate_blocks, name); };
  auto gblk = [&](const char* name) { return PsfbInfo::Find(info.gain_blocks, name); };
  auto sblk = [&](const char* name) { return PsfbInfo::Find(info.state_blocks, name); };
  const BlockInfo Yx = blk("Y_dx"), Yxd = blk("Y_dx_dot"), Yxdd = blk("Y_dx_ddot"), Phi = blk("Phi_v_hat"),
                  qmd = blk("q_md"), a = blk("a"), O1 = blk("Omega_1"), YL = blk("Y_L"), etaL = blk("eta_L"),
                  etam = blk("eta_m"), O2 = blk("Omega_2"), O3 = blk("Omega_3"), O4 = blk("Omega_4"),
                  Yf = blk("Y_f"), y = blk("y"), e = blk("e"), um = blk("u_m");
  const int np = Phi.size();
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
  std::vector<double> cs[kCount], fd[kCount], ylth, upd_L, upd_f, v02;

  for (const ClosedLoopPoint& pt : pts) {
    const ClosedLoopEval<double> ev = loop(pt.q, pt.q_dot, pt.q_m, pt.q_m_dot, pt.x, {pt.jet.begin(), pt.jet.begin() + 5 * n},
                                 pt.gains);
    if (ev.status) throw std::runtime_error("controller check: tanh filter out of its domain at a check point");
    const auto& g = pt.gains;
    const auto& I = ev.inter;
    auto at = [&](const BlockInfo& b, int r, int c = 0) { return I[b.offset + r * b.cols + c]; };
    auto gain = [&](const char* name, int k = 0) { return g[gblk(name).offset + k]; };
    auto state = [&](const char* name, int k) { return pt.x[sblk(name).offset + k]; };
    const double alpha1 = gain("alpha1"), alpha2 = gain("alpha2"), alpha3 = gain("alpha3"), kf1 = gain("k_f1"),
                 kf2 = gain("k_f2");
    // True signals the controller cannot see.
    Eigen::VectorXd eta(n), rt2(n), rt1(n);
    for (int i = 0; i < n; ++i) {
      eta[i] = (pt.jet[n + i] - pt.q_dot[i]) + alpha1 * std::tanh(at(e, i)) + alpha2 * at(y, i);  // (21)
      const double Ji = robot.J[i], Bi = robot.B[i], Ki = robot.K_m[i];
      rt1[i] = pt.q_m[i] - state("eps_01", i) + (Bi * state("eps_11", i) + Ki * state("eps_21", i) - state("v_01", i)) / Ji;
      rt2[i] = pt.q_m_dot[i] + Bi / Ji * pt.q_m[i] - state("eps_02", i) +
               (Bi * state("eps_12", i) + Ki * state("eps_22", i) - state("v_02", i)) / Ji;  // (46)
    }
    // Time derivatives of every intermediate along the flow.
    std::vector<double> Xdot_q = pt.q_dot, Xdot_qm = pt.q_m_dot;
    auto shifted = [&](double hs, bool complex_step) {
      std::vector<Cplx> q(n), qd(n), qm(n), qmd_(n), x(pt.x.size()), jet(5 * n), gc(g.begin(), g.end());
      const Cplx h = complex_step ? Cplx(0, hs) : Cplx(hs, 0);
      for (int i = 0; i < n; ++i) {
        q[i] = pt.q[i] + h * pt.q_dot[i];
        qd[i] = pt.q_dot[i] + h * ev.q_ddot[i];
        qm[i] = pt.q_m[i] + h * pt.q_m_dot[i];
        qmd_[i] = pt.q_m_dot[i] + h * ev.q_m_ddot[i];
      }
      for (size_t k = 0; k < x.size(); ++k) x[k] = pt.x[k] + h * ev.x_dot[k];
      for (int k = 0; k < 5 * n; ++k) jet[k] = pt.jet[k] + h * pt.jet[k + n];
      return std::tuple{q, qd, qm, qmd_, x, jet, gc};
    };
    auto derivative = [&](bool complex_step, double h) {
      // d/dt of the intermediates, of r̃ and of y.
      std::vector<double> dI(I.size()), drt(2 * n);
      auto rt_of = [&](const std::vector<Cplx>& qm, const std::vector<Cplx>& qmdot, const std::vector<Cplx>& x) {
        std::vector<Cplx> r(2 * n);
        auto s = [&](const char* name, int k) { return x[sblk(name).offset + k]; };
        for (int i = 0; i < n; ++i) {
          const double Ji = robot.J[i], Bi = robot.B[i], Ki = robot.K_m[i];
          r[i] = qm[i] - s("eps_01", i) + (Bi * s("eps_11", i) + Ki * s("eps_21", i) - s("v_01", i)) / Ji;
          r[n + i] = qmdot[i] + Bi / Ji * qm[i] - s("eps_02", i) + (Bi * s("eps_12", i) + Ki * s("eps_22", i) - s("v_02", i)) / Ji;
        }
        return r;
      };
      if (complex_step) {
        auto [q, qd, qm, qmdot, x, jet, gc] = shifted(kComplexStep, true);
        const ClosedLoopEval<Cplx> c = cloop(q, qd, qm, qmdot, x, jet, gc);
        for (size_t k = 0; k < I.size(); ++k) dI[k] = c.inter[k].imag() / kComplexStep;
        const auto r = rt_of(qm, qmdot, x);
        for (int k = 0; k < 2 * n; ++k) drt[k] = r[k].imag() / kComplexStep;
      } else {
        // Fourth-order central difference along the tangent X + s Ẋ.
        const double weights[4] = {1.0 / 12, -8.0 / 12, 8.0 / 12, -1.0 / 12}, steps[4] = {-2, -1, 1, 2};
        for (int j = 0; j < 4; ++j) {
          auto [q, qd, qm, qmdot, x, jet, gc] = shifted(steps[j] * h, false);
          const ClosedLoopEval<Cplx> c = cloop(q, qd, qm, qmdot, x, jet, gc);
          for (size_t k = 0; k < I.size(); ++k) dI[k] += weights[j] * c.inter[k].real() / h;
          const auto r = rt_of(qm, qmdot, x);
          for (int k = 0; k < 2 * n; ++k) drt[k] += weights[j] * r[k].real() / h;
        }
      }
      return std::pair{dI, drt};
    };
    // Finite differences at several time steps; each identity keeps its best
    // one, which separates truncation from rounding error.
        std::vector<double> best_fd(kCount, INFINITY);
    for (double step : {0.0, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5}) {
      const bool complex_step = step == 0;
      const auto [dI, drt] = derivative(complex_step, step);
      auto d = [&](const BlockInfo& b, int r, int c = 0) { return dI[b.offset + r * b.cols + c]; };
      Eigen::VectorXd lhs[kCount], rhs[kCount];
      lhs[kYdot].resize(Yx.size());
      rhs[kYdot].resize(Yx.size());
      lhs[kYddot].resize(Yx.size());
      rhs[kYddot].resize(Yx.size());
      for (int k = 0; k < Yx.size(); ++k) {
        lhs[kYdot][k] = dI[Yx.offset + k];
        rhs[kYdot][k] = I[Yxd.offset + k];
        lhs[kYddot][k] = dI[Yxd.offset + k];
        rhs[kYddot][k] = I[Yxdd.offset + k];
      }
      for (Id id : {kQmd, kY, kEtaL, kEtaM}) {
        lhs[id].resize(n);
        rhs[id].resize(n);
      }
      lhs[kPhi].resize(np);
      rhs[kPhi].resize(np);
      lhs[kRt].resize(2 * n);
      rhs[kRt].resize(2 * n);
      double terms[kCount] = {};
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
        lhs[kQmd][i] = d(qmd, i);
        rhs[kQmd][i] = at(a, i) + o1;
        const double yi = at(y, i);
        lhs[kY][i] = d(y, i);
        rhs[kY][i] = (1 - yi * yi) * (alpha2 * std::tanh(at(e, i)) - alpha3 * yi) - gain("k", i) * eta[i];
        lhs[kEtaL][i] = d(etaL, i);
        rhs[kEtaL][i] = ylth_i / Ji + o1 - rt2[i] - state("v_02", i) / Ji;
        // η̇_m + u = u̇_m + k_f2 v01 (eq. 59 with v̇02 = −k_f2 v01 + u), checked
        // on u̇_m so that the large u does not hide a wrong term.
        lhs[kEtaM][i] = d(um, i);
        rhs[kEtaM][i] = at(O2, i) - kf2 * state("v_01", i) + yf + o3 + o4;
        lhs[kRt][i] = drt[i];
        rhs[kRt][i] = -kf1 * rt1[i] + rt2[i];
        lhs[kRt][n + i] = drt[n + i];
        rhs[kRt][n + i] = -kf2 * rt1[i];
        // d/dt r̃2 contains q̈_m = J⁻¹u − ... and −J⁻¹v̇02 = −J⁻¹u + ..., which cancel.
        terms[kRt] = std::max(terms[kRt], std::abs(ev.u[i]) / Ji);
        terms[kEtaL] = std::max({terms[kEtaL], std::abs(ylth_i / Ji), std::abs(o1), std::abs(rt2[i]),
                                 std::abs(state("v_02", i) / Ji)});
        terms[kEtaM] = std::max({terms[kEtaM], std::abs(at(O2, i)), std::abs(yf), std::abs(o3), std::abs(o4)});
        if (complex_step) {
          const double def = robot.J[i] * (at(a, i) - state("eps_02", i)) + robot.B[i] * (pt.q_m[i] + state("eps_12", i)) +
                             robot.K_m[i] * state("eps_22", i);
          ylth.push_back(std::abs(ylth_i - def) / std::max({std::abs(def), std::abs(ylth_i), 1e-300}));
        }
      }
      for (int k = 0; k < np; ++k) {
        const int i = k / (np / n);
        lhs[kPhi][k] = d(Phi, k);
        rhs[kPhi][k] = g[gblk("Gamma").offset + k] * I[Yx.offset + i * np + k] * eta[i];
      }
      for (int id = 0; id < kCount; ++id) {
        const double r = Rel(lhs[id], rhs[id], terms[id]);
        if (complex_step)
          cs[id].push_back(r);
        else
          best_fd[id] = std::min(best_fd[id], r);
      }
    }
    for (int id = 0; id < kCount; ++id) fd[id].push_back(best_fd[id]);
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
  report.subject = "controller " + robot.name;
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

}  // namespace rlfj
