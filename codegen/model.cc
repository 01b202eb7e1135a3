#include "codegen/model.h"

#include <cln/cln.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>

#include "codegen/emitter.h"
#include "codegen/kinematic_chain.h"
#include "core/input_error.h"
#include "core/uniform.h"

namespace rlfj::codegen {
namespace {

using GiNaC::ex;
// ---------------------------------------------------------------- RNE ----

struct RneInputs {
  std::vector<ex> qd, qdd;
  SymVec3 gravity;
};

// Newton–Euler over a KinematicChain (codegen/kinematic_chain.h), every
// vector component a named DAG node. Constant transforms enter with their
// exact entries, so zero components and unit factors vanish before any node
// is made (the "customised" Newton–Euler of SYMORO: no work on exact zeros).
class SerialChainBuilder {
 public:
  // u_matrices: ω̇ × v + ω × (ω × v) as U v with U = [ω̇]× + ω ωᵀ − |ω|² 1
  // formed once per link (SYMORO's customisation), for the link's first
  // moments and the offset to the next origin alike.
  SerialChainBuilder(const KinematicChain& chain, SymbolicModel& m, bool u_matrices = false)
      : chain_(chain), m_(m), u_matrices_(u_matrices) {
    for (int i = 0; i < m.n; ++i) {
      const ChainJoint& j = chain.joints[i];
      const ex angle = m.q[i] + j.offset;
      const ex c = m.dag.Add(GiNaC::cos(angle)), s = m.dag.Add(GiNaC::sin(angle));
      R_.push_back(Multiply(Multiply(j.A.R, AxisRotation(j.axis, c, s)), j.C.R));
      axis_.push_back(MultiplyTransposed(j.C.R, j.axis));
      d_.push_back(MultiplyTransposed(j.C.R, j.C.p));
    }
  }

  SymVec3 Node(const SymVec3& v) { return {m_.dag.Add(v[0]), m_.dag.Add(v[1]), m_.dag.Add(v[2])}; }
  static SymVec3 Cross(const SymVec3& a, const SymVec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  }
  static SymVec3 Plus(const SymVec3& a, const SymVec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
  static SymVec3 Scale(const ex& k, const SymVec3& a) { return {k * a[0], k * a[1], k * a[2]}; }

  // Recursive Newton–Euler with inertial parameters about each link-frame
  // origin O_i. Frame i's rotation in frame i−1 is R_i = R_A Rot R_C; the
  // joint axis in frame i is a_i = R_Cᵀ axis; O_J, the origin of the frame
  // after A (on the joint axis), is at p_A from O_{i−1} (frame i−1) and at
  // d_i = R_Cᵀ p_C from O_i (frame i). Returns joint torques.
  struct Motion {
    std::vector<SymVec3> w, dw, dv;  // ω_i, ω̇_i, v̇ of O_i (gravity included), frame i
    std::vector<SymMat3> U;          // u_matrices: U_i
  };
  static bool AllZero(const SymVec3& v) { return v[0].is_zero() && v[1].is_zero() && v[2].is_zero(); }
  SymMat3 UMatrix(const SymVec3& w, const SymVec3& dw) {
    SymMat3 U;
    ex sq[3];
    for (int a = 0; a < 3; ++a) sq[a] = m_.dag.Add(w[a] * w[a]);
    for (int a = 0; a < 3; ++a) {
      U[a][a] = m_.dag.Add(-(sq[(a + 1) % 3] + sq[(a + 2) % 3]));
      for (int b = a + 1; b < 3; ++b) {
        const ex ww = m_.dag.Add(w[a] * w[b]);
        const ex& d = dw[3 - a - b];  // [ω̇]×: (0,1) −ω̇z, (0,2) +ω̇y, (1,2) −ω̇x
        const int sign = (a == 0 && b == 2) ? 1 : -1;
        U[a][b] = m_.dag.Add(ww + sign * d);
        U[b][a] = m_.dag.Add(ww - sign * d);
      }
    }
    return U;
  }
  // ω̇ × v + ω × (ω × v) of link i.
  SymVec3 Accel(const Motion& mo, int i, const SymVec3& v) const {
    if (u_matrices_) return Multiply(mo.U[i], v);
    return Plus(Cross(mo.dw[i], v), Cross(mo.w[i], Cross(mo.w[i], v)));
  }
  Motion Forward(const RneInputs& in) {
    const int n = m_.n;
    Motion mo;
    std::vector<SymVec3>&w = mo.w, &dw = mo.dw, &dv = mo.dv;
    w.resize(n);
    dw.resize(n);
    dv.resize(n);
    if (u_matrices_) mo.U.resize(n);
    const SymVec3 zero{ex(0), ex(0), ex(0)};
    SymVec3 w_prev = zero, dw_prev = zero, dv_prev = Scale(-1, in.gravity);
    for (int i = 0; i < n; ++i) {
      const SymMat3& R = R_[i];
      const SymVec3& a = axis_[i];
      const SymVec3& pA = chain_.joints[i].A.p;
      const SymVec3 wr = Node(MultiplyTransposed(R, w_prev));
      w[i] = Node(Plus(wr, Scale(in.qd[i], a)));
      dw[i] = Node(Plus(Plus(MultiplyTransposed(R, dw_prev), Scale(in.qd[i], Cross(wr, a))), Scale(in.qdd[i], a)));
      if (u_matrices_) mo.U[i] = UMatrix(w[i], dw[i]);
      const SymVec3 aJ = i == 0 || AllZero(pA) ? dv_prev : Plus(Accel(mo, i - 1, pA), dv_prev);  // O_J, frame i−1
      dv[i] = Node(Plus(MultiplyTransposed(R, aJ), Accel(mo, i, d_[i])));
      w_prev = w[i];
      dw_prev = dw[i];
      dv_prev = dv[i];
    }
    return mo;
  }

  // Link i's inertial wrench about O_i in frame i: F = m v̇ + ω̇ × h + ω × (ω × h),
  // N = I ω̇ + ω × (I ω) + h × v̇, with (I, h, m) = θ of link i (linear in them).
  void Wrench(const Motion& mo, int i, SymVec3& F, SymVec3& N) const {
    const GiNaC::symbol* t = &m_.theta[10 * i];  // xx xy xz yy yz zz mx my mz m
    const SymMat3 I{SymVec3{t[0], t[1], t[2]}, SymVec3{t[1], t[3], t[4]}, SymVec3{t[2], t[4], t[5]}};
    const SymVec3 hvec{t[6], t[7], t[8]};
    const SymVec3 &w = mo.w[i], &dw = mo.dw[i], &dv = mo.dv[i];
    F = Plus(Plus(Scale(t[9], dv), Cross(dw, hvec)), Cross(w, Cross(w, hvec)));
    N = Plus(Plus(Multiply(I, dw), Cross(w, Multiply(I, w))), Cross(hvec, dv));
  }

  // The regressor link by link: τ_i = Σ_{j ≥ i} (a_i · N_j + l_ij · F_j),
  // where (a_i, l_ij) is joint i's unit screw in frame j at O_j (l = a × r,
  // r from a point of axis i to O_j), propagated outwards frame by frame;
  // each column of link j is then the screw dotted with ∂(F_j, N_j)/∂θ, so
  // no wrench is carried back through the chain per parameter. Friction
  // columns last. Row-major n × p.
  std::vector<ex> LinkRegressor(const RneInputs& in) {
    const int n = m_.n;
    const size_t p = m_.theta.size();
    const Motion mo = Forward(in);
    std::vector<ex> Y(n * p, ex(0));
    std::vector<SymVec3> a(n), l(n);  // screws of joints 0..j in frame j
    for (int j = 0; j < n; ++j) {
      const SymVec3 step = Plus(MultiplyTransposed(R_[j], chain_.joints[j].A.p), d_[j]);  // O_j − O_{j−1}, frame j
      for (int i = 0; i < j; ++i) {
        a[i] = Node(MultiplyTransposed(R_[j], a[i]));
        l[i] = Node(Plus(MultiplyTransposed(R_[j], l[i]), Cross(a[i], step)));
      }
      a[j] = axis_[j];
      l[j] = Cross(axis_[j], d_[j]);
      SymVec3 F, N;
      Wrench(mo, j, F, N);
      for (int k = 0; k < 10; ++k) {
        const GiNaC::symbol& th = m_.theta[10 * j + k];
        SymVec3 dF, dN;
        for (int c = 0; c < 3; ++c) {
          dF[c] = m_.dag.Add(F[c].diff(th));
          dN[c] = m_.dag.Add(N[c].diff(th));
        }
        for (int i = 0; i <= j; ++i) {
          ex y = 0;
          for (int c = 0; c < 3; ++c) y += a[i][c] * dN[c] + l[i][c] * dF[c];
          Y[i * p + 10 * j + k] = m_.dag.Add(y);
        }
      }
    }
    for (int i = 0; i < n; ++i) Y[i * p + 10 * n + i] = in.qd[i];
    return Y;
  }

  // M(q) by composite rigid bodies: (m, h, I) of links i..n−1 about O_i in
  // frame i, built inwards with the parallel-axis theorem; column j is the
  // momentum of composite j moving with unit q̇_j, carried inwards like a
  // Newton–Euler wrench and projected on each joint axis. Row-major n × n.
  std::vector<ex> CompositeRigidBody() {
    const int n = m_.n;
    std::vector<ex> mc(n);
    std::vector<SymVec3> hc(n);
    std::vector<SymMat3> Ic(n);
    for (int i = n - 1; i >= 0; --i) {
      const GiNaC::symbol* t = &m_.theta[10 * i];
      mc[i] = t[9];
      hc[i] = SymVec3{t[6], t[7], t[8]};
      Ic[i] = SymMat3{SymVec3{t[0], t[1], t[2]}, SymVec3{t[1], t[3], t[4]}, SymVec3{t[2], t[4], t[5]}};
      if (i + 1 == n) continue;
      const SymMat3& R = R_[i + 1];
      const SymVec3 r = Node(Plus(chain_.joints[i + 1].A.p, Multiply(R, d_[i + 1])));  // O_{i+1} − O_i, frame i
      const SymVec3 h = Node(Multiply(R, hc[i + 1]));
      SymMat3 RI;  // R I Rᵀ
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) RI[a][b] = R[a][0] * Ic[i + 1][0][b] + R[a][1] * Ic[i + 1][1][b] + R[a][2] * Ic[i + 1][2][b];
      const ex& m = mc[i + 1];
      const ex rh = m_.dag.Add(r[0] * h[0] + r[1] * h[1] + r[2] * h[2]);
      const ex rr = m_.dag.Add(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
      mc[i] = m_.dag.Add(mc[i] + m);
      for (int a = 0; a < 3; ++a) hc[i][a] = m_.dag.Add(hc[i][a] + h[a] + m * r[a]);
      for (int a = 0; a < 3; ++a)
        for (int b = a; b < 3; ++b) {
          // I about O_i: R I Rᵀ + 2 (r·h) 1 − h rᵀ − r hᵀ + m (|r|² 1 − r rᵀ).
          const ex rot = m_.dag.Add(RI[a][0] * R[b][0] + RI[a][1] * R[b][1] + RI[a][2] * R[b][2]);
          const ex shift = (a == b ? 2 * rh + m * rr : ex(0)) - h[a] * r[b] - r[a] * h[b] - m * r[a] * r[b];
          Ic[i][a][b] = Ic[i][b][a] = m_.dag.Add(Ic[i][a][b] + rot + shift);
        }
    }
    std::vector<ex> M(n * n, ex(0));
    for (int j = 0; j < n; ++j) {
      const SymVec3& a = axis_[j];
      const SymVec3 v = Cross(a, d_[j]);  // velocity of O_j for unit q̇_j
      SymVec3 f = Node(Plus(Scale(mc[j], v), Cross(a, hc[j])));
      SymVec3 nO = Node(Plus(Multiply(Ic[j], a), Cross(hc[j], v)));
      for (int k = j; k >= 0; --k) {
        const SymVec3 mJ = Node(Plus(nO, Cross(d_[k], f)));  // about O_J of joint k, frame k
        const SymVec3& ak = axis_[k];
        M[k * n + j] = M[j * n + k] = m_.dag.Add(ak[0] * mJ[0] + ak[1] * mJ[1] + ak[2] * mJ[2]);
        if (k == 0) break;
        const SymVec3 Rf = Node(Multiply(R_[k], f));
        nO = Node(Plus(Multiply(R_[k], mJ), Cross(chain_.joints[k].A.p, Rf)));
        f = Rf;
      }
    }
    return M;
  }

  std::vector<ex> Rne(const RneInputs& in) {
    const int n = m_.n;
    const Motion motion = Forward(in);
    const std::vector<SymVec3>&w = motion.w, &dw = motion.dw, &dv = motion.dv;
    const SymVec3 zero{ex(0), ex(0), ex(0)};
    std::vector<ex> tau(n);
    SymVec3 f_next = zero, m_next = zero;
    for (int i = n - 1; i >= 0; --i) {
      const GiNaC::symbol* t = &m_.theta[10 * i];  // xx xy xz yy yz zz mx my mz m
      const SymMat3 I{SymVec3{t[0], t[1], t[2]}, SymVec3{t[1], t[3], t[4]}, SymVec3{t[2], t[4], t[5]}};
      const SymVec3 hvec{t[6], t[7], t[8]};
      const ex& mass = t[9];
      const SymVec3 F = Node(Plus(Scale(mass, dv[i]), Accel(motion, i, hvec)));
      const SymVec3 Iw = Node(Multiply(I, w[i]));
      const SymVec3 N = Node(Plus(Plus(Multiply(I, dw[i]), Cross(w[i], Iw)), Cross(hvec, dv[i])));
      SymVec3 f, mo;  // force on link i from link i−1; its moment about O_J (frame i)
      if (i + 1 < n) {
        const SymVec3 Rf = Node(Multiply(R_[i + 1], f_next));
        f = Node(Plus(F, Rf));
        mo = Node(Plus(Plus(Plus(N, Multiply(R_[i + 1], m_next)), Cross(chain_.joints[i + 1].A.p, Rf)),
                       Cross(d_[i], f)));
      } else {
        f = F;
        mo = Node(Plus(N, Cross(d_[i], f)));
      }
      const SymVec3& a = axis_[i];
      tau[i] = m_.dag.Add(a[0] * mo[0] + a[1] * mo[1] + a[2] * mo[2]);
      f_next = f;
      m_next = mo;
    }
    return tau;
  }

 private:
  const KinematicChain& chain_;
  SymbolicModel& m_;
  std::vector<SymMat3> R_;
  std::vector<SymVec3> axis_, d_;
  bool u_matrices_;
};

// ------------------------------------------------------------ helpers ----

void RequireOnly(const SourcedExpr& e, const std::vector<GiNaC::symbol>& allowed_a,
                 const std::vector<GiNaC::symbol>& allowed_b, const std::string& file,
                 const std::string& what) {
  GiNaC::exmap zero;
  for (const auto& s : allowed_a) zero[s] = 0;
  for (const auto& s : allowed_b) zero[s] = 0;
  // Any symbol left after removing the allowed ones is not allowed here.
  for (const auto& s : Dag().SymbolsOf(e.expr))
    if (!zero.count(s)) throw InputError(file, e.line, e.key, what + " must not depend on '" + s.get_name() + "'");
}

void RequireLinear(const SourcedExpr& e, const std::vector<GiNaC::symbol>& theta, const std::string& file) {
  for (size_t a = 0; a < theta.size(); ++a)
    for (size_t b = a; b < theta.size(); ++b)
      if (!e.expr.diff(theta[a]).diff(theta[b]).expand().is_zero())
        throw InputError(file, e.line, e.key,
                         "the link dynamics must be linear in the parameters, but '" + ToString(e.expr.expand()) +
                             "' is not linear in '" + theta[a].get_name() + "' and '" + theta[b].get_name() + "'");
}

std::vector<ex> Sym(const std::vector<GiNaC::symbol>& s) { return std::vector<ex>(s.begin(), s.end()); }

// Flops of `values` emitted as one function, after the emitter's CSE: the
// measure by which a formulation is chosen.
size_t EmittedFlops(const SymbolicModel& m, const std::vector<ex>& values) {
  EmitFunction f{"candidate", "", {"out"}, {}, {{"out", values}}, {}};
  for (const auto* v : {&m.q, &m.qd, &m.qdd, &m.q3, &m.q4, &m.theta})
    for (const auto& s : *v) f.inputs.emplace_back(s, s.get_name());
  EmitStats st;
  EmitCpp(m.dag, f, &st);
  return st.flops;
}

// Records the candidates for `output` and returns the one with the fewest
// emitted flops (the first on a tie, so the choice is deterministic).
const std::vector<ex>& Choose(SymbolicModel& m, const std::string& output,
                              std::vector<std::pair<std::string, std::vector<ex>>> candidates) {
  Formulation f;
  f.output = output;
  for (auto& [name, values] : candidates) {
    f.names.push_back(name);
    f.flops.push_back(EmittedFlops(m, values));
    f.values.push_back(std::move(values));
    if (f.flops.back() < f.flops[f.kept]) f.kept = f.flops.size() - 1;
  }
  m.formulations.push_back(std::move(f));
  return m.formulations.back().values[m.formulations.back().kept];
}

void BuildExplicit(const PlantDescription& d, SymbolicModel& m) {
  const int n = m.n;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const SourcedExpr& e = d.mass_matrix[i][j];
      RequireOnly(e, d.q, d.theta, d.file, "a mass-matrix entry");
      RequireLinear(e, d.theta, d.file);
    }
  RequireOnly(d.potential_energy, d.q, d.theta, d.file, "the potential energy");
  RequireLinear(d.potential_energy, d.theta, d.file);
  for (const auto& f : d.friction) {
    RequireOnly(f, {}, d.theta, d.file, "a friction coefficient");
    RequireLinear(f, d.theta, d.file);
  }
  m.M.resize(n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m.M[i * n + j] = m.dag.Add(d.mass_matrix[std::min(i, j)][std::max(i, j)].expr);
  for (int i = 0; i < n; ++i) m.G.push_back(m.dag.Add(d.potential_energy.expr.diff(d.q[i])));
  for (int i = 0; i < n; ++i) m.F_d_qd.push_back(m.dag.Add(d.friction[i].expr * m.qd[i]));
}

// V_m from Christoffel symbols of the first kind:
//   V_m,ij = Σ_k ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) q̇_k.
void BuildCoriolis(SymbolicModel& m) {
  const int n = m.n;
  std::vector<std::vector<ex>> dM(n);  // dM[k][i*n+j] = ∂M_ij/∂q_k
  for (int k = 0; k < n; ++k) {
    Dag::Direction dir({{m.q[k], 1}});
    for (int ij = 0; ij < n * n; ++ij) dM[k].push_back(m.dag.Derivative(m.M[ij], dir));
  }
  m.V_m.resize(n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      ex v = 0;
      for (int k = 0; k < n; ++k) v += (dM[k][i * n + j] + dM[j][i * n + k] - dM[i][j * n + k]) * m.qd[k];
      m.V_m[i * n + j] = m.dag.Add(v / 2);
    }
}

// ---------------------------------------------------- base parameters ----

cln::cl_F ToFloat(const ex& v, const cln::float_format_t& fmt) {
  const GiNaC::numeric num = GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(v));
  return cln::cl_float(cln::the<cln::cl_R>(num.to_cl_N()), fmt);
}

// Column-pivot-free Gram–Schmidt in 50-digit arithmetic over the stacked
// regressor: columns are taken in θ order, a column is kept when its residual
// is not negligible, otherwise its coefficients on the kept columns give β.
// The high precision makes β recoverable as exact rationals where it is one.
BaseParameters ComputeBase(SymbolicModel& m) {
  const size_t n = m.n, p = m.theta.size();
  const long digits = 50;
  const cln::float_format_t fmt = cln::float_format(digits);
  GiNaC::Digits = digits + 10;
  const size_t samples = (2 * p + n - 1) / n + 3;
  Uniform rnd(0x5eed0001);
  std::vector<std::vector<cln::cl_F>> col(p);  // col[j][row]
  for (size_t s = 0; s < samples; ++s) {
    GiNaC::exmap values;
    for (size_t i = 0; i < n; ++i) {
      values[m.q[i]] = GiNaC::numeric(rnd(-3.1, 3.1));
      values[m.qd[i]] = GiNaC::numeric(rnd(-2.0, 2.0));
      values[m.qdd[i]] = GiNaC::numeric(rnd(-2.0, 2.0));
    }
    std::map<size_t, ex> cache;
    for (size_t i = 0; i < n; ++i)
      for (size_t j = 0; j < p; ++j) col[j].push_back(ToFloat(m.dag.Evaluate(m.Y_full[i * p + j], values, cache), fmt));
  }
  GiNaC::Digits = 17;
  const size_t rows = col[0].size();
  auto dot = [&](const std::vector<cln::cl_F>& a, const std::vector<cln::cl_F>& b) {
    cln::cl_F s = cln::cl_float(0, fmt);
    for (size_t r = 0; r < rows; ++r) s = s + a[r] * b[r];
    return s;
  };
  std::vector<std::vector<cln::cl_F>> Q;     // orthonormal basis of kept columns
  std::vector<std::vector<cln::cl_F>> Rcol;  // R's columns for kept ones (upper triangular)
  BaseParameters base;
  std::vector<std::vector<cln::cl_F>> beta_of(p);  // for dependent columns
  const cln::cl_F tol = cln::cl_float(cln::expt(cln::cl_RA(10), -30), fmt);
  for (size_t j = 0; j < p; ++j) {
    std::vector<cln::cl_F> v = col[j];
    const cln::cl_F norm0 = cln::sqrt(dot(v, v));
    std::vector<cln::cl_F> r(Q.size(), cln::cl_float(0, fmt));
    for (int pass = 0; pass < 2; ++pass)
      for (size_t k = 0; k < Q.size(); ++k) {
        const cln::cl_F c = dot(Q[k], v);
        r[k] = r[k] + c;
        for (size_t t = 0; t < rows; ++t) v[t] = v[t] - c * Q[k][t];
      }
    const cln::cl_F res = cln::sqrt(dot(v, v));
    if (cln::zerop(norm0) || res <= tol * norm0) {
      // Solve R_S β = r by back substitution.
      std::vector<cln::cl_F> beta(Q.size(), cln::cl_float(0, fmt));
      for (size_t k = Q.size(); k-- > 0;) {
        cln::cl_F acc = r[k];
        for (size_t l = k + 1; l < Q.size(); ++l) acc = acc - Rcol[l][k] * beta[l];
        beta[k] = acc / Rcol[k][k];
      }
      beta_of[j] = beta;
      if (cln::zerop(norm0) || norm0 < tol) base.unidentifiable.push_back(j);
      continue;
    }
    for (auto& x : v) x = x / res;
    Q.push_back(v);
    r.push_back(res);
    Rcol.push_back(r);
    base.independent.push_back(j);
  }
  // θ_b,k = θ_{S_k} + Σ_j β_kj θ_j over dependent j.
  std::vector<std::map<size_t, GiNaC::numeric>> terms(base.independent.size());
  for (size_t k = 0; k < base.independent.size(); ++k) terms[k][base.independent[k]] = 1;
  for (size_t j = 0; j < p; ++j) {
    for (size_t k = 0; k < beta_of[j].size(); ++k) {
      const cln::cl_F& b = beta_of[j][k];
      if (cln::abs(b) < tol) continue;
      // The simplest rational within 30 digits of b (β is a polynomial in the
      // exact constants of the description, so a small-denominator rational
      // that close is β itself; rationalising all 50 digits would keep the
      // Gram–Schmidt round-off, e.g. 1 − 1e-45 instead of 1).
      const cln::cl_RA exact = cln::rationalize(cln::cl_float(b, cln::float_format(30)));
      const bool nice = cln::denominator(exact) < cln::cl_I("1000000000000000000") &&
                        cln::abs(cln::cl_float(exact, fmt) - b) < tol * cln::abs(b);
      terms[k][j] = GiNaC::numeric(nice ? cln::cl_N(exact) : cln::cl_N(cln::rational(b)));
    }
  }
  for (const auto& t : terms) base.terms.emplace_back(t.begin(), t.end());
  return base;
}

void CheckPositiveDefinite(const PlantDescription& d, SymbolicModel& m) {
  const int n = m.n;
  Uniform rnd(0x5eed0002);
  GiNaC::exmap theta;
  for (size_t j = 0; j < m.theta.size(); ++j) theta[m.theta[j]] = GiNaC::numeric(d.parameters[j].value);
  for (int s = 0; s < 25; ++s) {
    GiNaC::exmap values = theta;
    std::vector<double> qv(n);
    for (int i = 0; i < n; ++i) values[m.q[i]] = GiNaC::numeric(qv[i] = rnd(-M_PI, M_PI));
    std::map<size_t, ex> cache;
    Eigen::MatrixXd Mn(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        Mn(i, j) = GiNaC::ex_to<GiNaC::numeric>(m.dag.Evaluate(m.M[i * n + j], values, cache)).to_double();
    const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Mn).eigenvalues().minCoeff();
    if (!(lmin > 1e-12 * Mn.norm())) {
      std::ostringstream os;
      os << "mass matrix is not positive definite at the true parameters: at q = [";
      for (int i = 0; i < n; ++i) os << (i ? ", " : "") << qv[i];
      os << "] its smallest eigenvalue is " << lmin;
      const bool expl = d.form == PlantDescription::Form::kExplicit;
      throw InputError(d.file, d.mass_matrix_line, expl ? "mass_matrix" : "links", os.str());
    }
  }
}

}  // namespace

GiNaC::ex BaseParameters::Combination(size_t k, const std::vector<GiNaC::symbol>& theta) const {
  GiNaC::ex e = 0;
  for (const auto& [j, c] : terms[k]) e += c * theta[j];
  return e;
}

std::string BaseParameters::Name(size_t k, const std::vector<std::string>& param_names) const {
  std::string s;
  for (const auto& [j, c] : terms[k]) {
    const double v = c.to_double();
    if (!s.empty()) s += v < 0 ? " - " : " + ";
    else if (v < 0) s += "-";
    if (std::abs(v) != 1.0) s += DoubleLiteral(std::abs(v)) + "*";
    s += param_names[j];
  }
  return s;
}

SymbolicModel BuildModel(const PlantDescription& d) {
  if (d.form == PlantDescription::Form::kUrdf) return BuildModel(d, *d.chain);
  return BuildModel(d, d.form == PlantDescription::Form::kSerialChain ? ChainFromDh(d.convention, d.dh)
                                                                      : KinematicChain{});
}

SymbolicModel BuildModel(const PlantDescription& d, const KinematicChain& chain) {
  if (d.form != PlantDescription::Form::kExplicit && chain.joints.size() != d.joint_names.size())
    throw std::invalid_argument("BuildModel: the kinematic chain has " + std::to_string(chain.joints.size()) +
                                " joints, the description " + std::to_string(d.joint_names.size()) + " links");
  SymbolicModel m;
  m.n = d.dof();
  m.q = d.q;
  m.qd = d.qd;
  m.theta = d.theta;
  for (int i = 1; i <= m.n; ++i) {
    m.qdd.emplace_back("qdd" + std::to_string(i));
    m.q3.emplace_back("q3d" + std::to_string(i));
    m.q4.emplace_back("q4d" + std::to_string(i));
  }
  const int n = m.n;
  const std::vector<ex> zeros(n, ex(0));
  std::vector<ex> b_rne_full;   // serial chain: Newton–Euler with (q̇, q̈, g)
  std::vector<ex> u_rne_full;   // the same with U matrices
  std::vector<ex> Y_link_full;  // serial chain: the regressor link by link
  // Serial chain: outputs rewritten in base parameters (θ_S → θ_b, the rest → 0).
  GiNaC::exmap grouped;
  std::map<size_t, ex> grouped_memo;
  auto in_base = [&m, &grouped, &grouped_memo](const std::vector<ex>& v) {
    std::vector<ex> out;
    for (const ex& e : v) out.push_back(m.dag.Add(m.dag.Substitute(e, grouped, grouped_memo)));
    return out;
  };
  if (d.form == PlantDescription::Form::kExplicit) {
    BuildExplicit(d, m);
    BuildCoriolis(m);
    for (int i = 0; i < n; ++i) {
      ex v = m.G[i];
      for (int j = 0; j < n; ++j) v += m.V_m[i * n + j] * m.qd[j];
      m.h.push_back(m.dag.Add(v));
    }
  } else {
    SerialChainBuilder b(chain, m);
    const SymVec3 g{d.gravity[0], d.gravity[1], d.gravity[2]}, g0{ex(0), ex(0), ex(0)};
    for (int i = 0; i < n; ++i) m.F_d_qd.push_back(m.dag.Add(m.theta[10 * n + i] * m.qd[i]));
    // Base parameters first, from the link-by-link regressor (Y_full = ∂τ/∂θ is
    // the same for every formulation of τ; this DAG is the cheapest to evaluate).
    Y_link_full = b.LinkRegressor({Sym(m.qd), Sym(m.qdd), g});
    m.Y_full = Y_link_full;
    m.base = ComputeBase(m);
    // Grouping before emission: τ(θ) = Y_S θ_b = τ(θ') with θ'_S = θ_b and the
    // other parameters 0, for every q, q̇, q̈; so each θ-linear output has a
    // candidate that computes θ_b once and does no work on grouped parameters.
    for (const auto& t : m.theta) grouped[t] = 0;
    for (size_t k = 0; k < m.base.independent.size(); ++k)
      grouped[m.theta[m.base.independent[k]]] = m.dag.Add(m.base.Combination(k, m.theta));
    // M_ij = ∂τ_i/∂q̈_j of the acceleration-only pass, for i ≥ j; the upper
    // triangle is the same node (Property 1 holds by construction).
    const std::vector<ex> tau_a = b.Rne({zeros, Sym(m.qdd), g0});
    std::vector<ex> M_ne(n * n, ex(0));
    for (int j = 0; j < n; ++j) {
      Dag::Direction dir({{m.qdd[j], 1}});
      for (int i = j; i < n; ++i) M_ne[i * n + j] = M_ne[j * n + i] = m.dag.Derivative(tau_a[i], dir);
    }
    const std::vector<ex> M_crb = b.CompositeRigidBody();
    m.M = Choose(m, "mass_matrix",
                 {{"∂/∂q̈ newton_euler", M_ne},
                  {"composite_rigid_body", M_crb},
                  {"∂/∂q̈ newton_euler, base parameters", in_base(M_ne)},
                  {"composite_rigid_body, base parameters", in_base(M_crb)}});
    const std::vector<ex> h_ne = b.Rne({Sym(m.qd), zeros, g}), G_ne = b.Rne({zeros, zeros, g});
    SerialChainBuilder bu(chain, m, /*u_matrices=*/true);
    const std::vector<ex> h_u = bu.Rne({Sym(m.qd), zeros, g});
    m.h = Choose(m, "coriolis_gravity",
                 {{"newton_euler", h_ne},
                  {"newton_euler, base parameters", in_base(h_ne)},
                  {"newton_euler with U matrices", h_u},
                  {"newton_euler with U matrices, base parameters", in_base(h_u)}});
    m.G = Choose(m, "gravity", {{"newton_euler", G_ne}, {"newton_euler, base parameters", in_base(G_ne)}});
    b_rne_full = b.Rne({Sym(m.qd), Sym(m.qdd), g});
    u_rne_full = bu.Rne({Sym(m.qd), Sym(m.qdd), g});
    BuildCoriolis(m);
  }
  std::vector<ex> tau_composed;
  for (int i = 0; i < n; ++i) {
    ex t = m.h[i] + m.F_d_qd[i];
    for (int j = 0; j < n; ++j) t += m.M[i * n + j] * m.qdd[j];
    tau_composed.push_back(m.dag.Add(t));
  }
  CheckPositiveDefinite(d, m);
  const size_t p = m.theta.size();
  // Y_full = ∂τ/∂θ of one formulation of τ (the regressor is linear in θ, so
  // every formulation gives the same Y_full; each gives its own DAG).
  auto regressor_of = [&](const std::vector<ex>& tau) {
    std::vector<Dag::Direction> dirs;
    for (size_t j = 0; j < p; ++j) dirs.emplace_back(GiNaC::exmap{{m.theta[j], 1}});
    std::vector<ex> Y(n * p);
    for (int i = 0; i < n; ++i)
      for (size_t j = 0; j < p; ++j) Y[i * p + j] = m.dag.Derivative(tau[i], dirs[j]);
    return Y;
  };
  auto base_columns = [&](const std::vector<ex>& Y_full) {
    std::vector<ex> Y;
    for (int i = 0; i < n; ++i)
      for (size_t k = 0; k < m.base.independent.size(); ++k) Y.push_back(Y_full[i * p + m.base.independent[k]]);
    return Y;
  };
  if (d.form == PlantDescription::Form::kExplicit) {
    m.tau = tau_composed;
    m.Y_full = regressor_of(m.tau);
    m.base = ComputeBase(m);
    m.Y = base_columns(m.Y_full);
  } else {
    // Customised Newton–Euler in one pass with (q̇, q̈, g), against the sum of
    // the M and h passes.
    const std::vector<ex> ne = b_rne_full;
    std::vector<ex> tau_ne, tau_u;
    for (int i = 0; i < n; ++i) tau_ne.push_back(m.dag.Add(ne[i] + m.F_d_qd[i]));
    for (int i = 0; i < n; ++i) tau_u.push_back(m.dag.Add(u_rne_full[i] + m.F_d_qd[i]));
    const std::vector<ex> Y_ne = regressor_of(tau_ne);
    m.tau = Choose(m, "inverse_dynamics",
                   {{"M q̈ + (V_m q̇ + G) + F_d q̇", tau_composed},
                    {"newton_euler", tau_ne},
                    {"newton_euler, base parameters", in_base(tau_ne)},
                    {"newton_euler with U matrices", tau_u},
                    {"newton_euler with U matrices, base parameters", in_base(tau_u)}});
    m.Y = Choose(m, "regressor",
                 {{"∂/∂θ newton_euler", base_columns(Y_ne)},
                  {"link by link (joint screws in link frames)", base_columns(Y_link_full)}});
  }
  GiNaC::exmap seeds1, seeds2;
  for (int i = 0; i < n; ++i) {
    seeds1[m.q[i]] = m.qd[i];
    seeds1[m.qd[i]] = m.qdd[i];
    seeds1[m.qdd[i]] = m.q3[i];
  }
  seeds2 = seeds1;
  for (int i = 0; i < n; ++i) seeds2[m.q3[i]] = m.q4[i];
  Dag::Direction d1(seeds1), d2(seeds2);
  std::vector<ex> Yd_fwd, Ydd_fwd;
  for (const auto& y : m.Y) Yd_fwd.push_back(m.dag.Derivative(y, d1));
  for (const auto& y : Yd_fwd) Ydd_fwd.push_back(m.dag.Derivative(y, d2));
  // The same by truncated Taylor coefficients through the regressor's own
  // program: q(t) = q + q̇ t + q̈ t²/2 (and likewise q̇, q̈), Ẏ = Y_1, Ÿ = 2 Y_2.
  std::map<ex, std::vector<ex>, GiNaC::ex_is_less> series_seeds;
  for (int i = 0; i < n; ++i) {
    series_seeds[m.q[i]] = {m.qd[i], m.qdd[i] / 2};
    series_seeds[m.qd[i]] = {m.qdd[i], m.q3[i] / 2};
    series_seeds[m.qdd[i]] = {m.q3[i], m.q4[i] / 2};
  }
  std::vector<ex> Yd_taylor, Ydd_taylor;
  try {
    Dag::Series series(series_seeds, 2);
    for (const auto& y : m.Y) {
      const std::vector<ex> c = m.dag.Taylor(y, series);
      Yd_taylor.push_back(c[1]);
      Ydd_taylor.push_back(m.dag.Add(2 * c[2]));
    }
  } catch (const std::domain_error&) {  // a function without a recurrence: derivatives only
    Yd_taylor.clear();
    Ydd_taylor.clear();
  }
  if (Yd_taylor.empty()) {
    m.Y_dot = Yd_fwd;
    m.Y_ddot = Ydd_fwd;
  } else {
    m.Y_dot = Choose(m, "regressor_dot", {{"forward derivative", Yd_fwd}, {"taylor coefficients", Yd_taylor}});
    m.Y_ddot = Choose(m, "regressor_ddot",
                      {{"forward derivative of the forward derivative", Ydd_fwd}, {"taylor coefficients", Ydd_taylor}});
  }
  if (d.printed_coriolis) {
    std::vector<ex> v;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) v.push_back(m.dag.Add((*d.printed_coriolis)[i][j].expr));
    m.V_m_printed = v;
  }
  return m;
}

}  // namespace rlfj::codegen
