#include "codegen/model.h"

#include <cln/cln.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <random>
#include <sstream>

#include "codegen/emitter.h"
#include "core/input_error.h"
#include "core/uniform.h"

namespace rlfj {
namespace {

using GiNaC::ex;
using Vec3 = std::array<ex, 3>;

// ---------------------------------------------------------------- RNE ----

struct RneInputs {
  std::vector<ex> qd, qdd;
  Vec3 gravity;
};

class SerialChainBuilder {
 public:
  SerialChainBuilder(const PlantDescription& d, SymbolicModel& m) : d_(d), m_(m) {
    for (int i = 0; i < m.n; ++i) {
      const ex angle = m.q[i] + d.dh[i].theta_offset;
      c_.push_back(m.dag.Add(GiNaC::cos(angle)));
      s_.push_back(m.dag.Add(GiNaC::sin(angle)));
    }
  }

  Vec3 Node(const Vec3& v) { return {m_.dag.Add(v[0]), m_.dag.Add(v[1]), m_.dag.Add(v[2])}; }
  static Vec3 Cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  }
  static Vec3 Plus(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
  static Vec3 Scale(const ex& k, const Vec3& a) { return {k * a[0], k * a[1], k * a[2]}; }

  // Rotation of frame i in frame i-1, R[r][c].
  std::array<Vec3, 3> Rotation(int i) const {
    const ex ca = GiNaC::cos(d_.dh[i].alpha), sa = GiNaC::sin(d_.dh[i].alpha);
    const ex c = c_[i], s = s_[i];
    if (d_.convention == DhConvention::kStandard)  // Rz(θ) Rx(α)
      return {Vec3{c, -s * ca, s * sa}, Vec3{s, c * ca, -c * sa}, Vec3{ex(0), sa, ca}};
    return {Vec3{c, -s, ex(0)}, Vec3{s * ca, c * ca, -sa}, Vec3{s * sa, c * sa, ca}};  // Rx(α) Rz(θ)
  }
  static Vec3 Mul(const std::array<Vec3, 3>& R, const Vec3& v) {
    return {R[0][0] * v[0] + R[0][1] * v[1] + R[0][2] * v[2], R[1][0] * v[0] + R[1][1] * v[1] + R[1][2] * v[2],
            R[2][0] * v[0] + R[2][1] * v[1] + R[2][2] * v[2]};
  }
  static Vec3 MulT(const std::array<Vec3, 3>& R, const Vec3& v) {
    return {R[0][0] * v[0] + R[1][0] * v[1] + R[2][0] * v[2], R[0][1] * v[0] + R[1][1] * v[1] + R[2][1] * v[2],
            R[0][2] * v[0] + R[1][2] * v[1] + R[2][2] * v[2]};
  }

  // Link-frame origin offset: standard DH, O_i − O_{i−1} in frame i;
  // modified DH, O_i − O_{i−1} in frame i−1.
  Vec3 Offset(int i) const {
    const DhRow& r = d_.dh[i];
    if (d_.convention == DhConvention::kStandard)
      return {r.a, r.d * GiNaC::sin(r.alpha), r.d * GiNaC::cos(r.alpha)};
    return {r.a, -r.d * GiNaC::sin(r.alpha), r.d * GiNaC::cos(r.alpha)};
  }

  // Recursive Newton–Euler with inertial parameters about each frame origin,
  // every vector component a named DAG node. Returns joint torques.
  std::vector<ex> Rne(const RneInputs& in) {
    const int n = m_.n;
    const Vec3 z{ex(0), ex(0), ex(1)};
    std::vector<std::array<Vec3, 3>> R(n);
    std::vector<Vec3> w(n), dw(n), dv(n);
    Vec3 w_prev{ex(0), ex(0), ex(0)}, dw_prev = w_prev, dv_prev = Scale(-1, in.gravity);
    for (int i = 0; i < n; ++i) {
      R[i] = Rotation(i);
      const Vec3 p = Offset(i);
      if (d_.convention == DhConvention::kStandard) {
        w[i] = Node(MulT(R[i], Plus(w_prev, Scale(in.qd[i], z))));
        dw[i] = Node(MulT(R[i], Plus(Plus(dw_prev, Scale(in.qdd[i], z)), Scale(in.qd[i], Cross(w_prev, z)))));
        dv[i] = Node(Plus(Plus(Cross(dw[i], p), Cross(w[i], Cross(w[i], p))), MulT(R[i], dv_prev)));
      } else {
        const Vec3 wr = Node(MulT(R[i], w_prev));
        w[i] = Node(Plus(wr, Scale(in.qd[i], z)));
        dw[i] = Node(Plus(Plus(MulT(R[i], dw_prev), Scale(in.qd[i], Cross(wr, z))), Scale(in.qdd[i], z)));
        dv[i] = Node(MulT(R[i], Plus(Plus(Cross(dw_prev, p), Cross(w_prev, Cross(w_prev, p))), dv_prev)));
      }
      w_prev = w[i];
      dw_prev = dw[i];
      dv_prev = dv[i];
    }
    std::vector<ex> tau(n);
    Vec3 f_next{ex(0), ex(0), ex(0)}, n_next = f_next;
    for (int i = n - 1; i >= 0; --i) {
      const GiNaC::symbol* t = &m_.theta[10 * i];  // xx xy xz yy yz zz mx my mz m
      const std::array<Vec3, 3> I{Vec3{t[0], t[1], t[2]}, Vec3{t[1], t[3], t[4]}, Vec3{t[2], t[4], t[5]}};
      const Vec3 hvec{t[6], t[7], t[8]};
      const ex& mass = t[9];
      const Vec3 F = Node(Plus(Plus(Scale(mass, dv[i]), Cross(dw[i], hvec)), Cross(w[i], Cross(w[i], hvec))));
      const Vec3 Iw = Node(Mul(I, w[i]));
      const Vec3 N = Node(Plus(Plus(Mul(I, dw[i]), Cross(w[i], Iw)), Cross(hvec, dv[i])));
      Vec3 f, nm;
      if (i + 1 < n) {
        const Vec3 Rf = Node(Mul(R[i + 1], f_next)), Rn = Mul(R[i + 1], n_next);
        f = Node(Plus(F, Rf));
        if (d_.convention == DhConvention::kStandard)
          nm = Node(Plus(Plus(N, Rn), Cross(Offset(i), f)));
        else
          nm = Node(Plus(Plus(N, Rn), Cross(Offset(i + 1), Rf)));
      } else {
        f = F;
        nm = d_.convention == DhConvention::kStandard ? Node(Plus(N, Cross(Offset(i), f))) : N;
      }
      // Joint axis z_{i−1} in frame i (standard) or z_i (modified).
      tau[i] = d_.convention == DhConvention::kStandard
                   ? m_.dag.Add(R[i][2][0] * nm[0] + R[i][2][1] * nm[1] + R[i][2][2] * nm[2])
                   : nm[2];
      f_next = f;
      n_next = nm;
    }
    return tau;
  }

 private:
  const PlantDescription& d_;
  SymbolicModel& m_;
  std::vector<ex> c_, s_;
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
      const cln::cl_RA exact = cln::rationalize(b);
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
  if (d.form == PlantDescription::Form::kExplicit) {
    BuildExplicit(d, m);
    BuildCoriolis(m);
    for (int i = 0; i < n; ++i) {
      ex v = m.G[i];
      for (int j = 0; j < n; ++j) v += m.V_m[i * n + j] * m.qd[j];
      m.h.push_back(m.dag.Add(v));
    }
  } else {
    SerialChainBuilder b(d, m);
    const Vec3 g{d.gravity[0], d.gravity[1], d.gravity[2]}, g0{ex(0), ex(0), ex(0)};
    // M columns from the acceleration-only pass; h and G from passes with q̈ = 0.
    const std::vector<ex> tau_a = b.Rne({zeros, Sym(m.qdd), g0});
    // M_ij = ∂τ_i/∂q̈_j for i ≥ j; the upper triangle is the same node
    // (Property 1 holds by construction).
    m.M.assign(n * n, ex(0));
    for (int j = 0; j < n; ++j) {
      Dag::Direction dir({{m.qdd[j], 1}});
      for (int i = j; i < n; ++i) m.M[i * n + j] = m.M[j * n + i] = m.dag.Derivative(tau_a[i], dir);
    }
    m.h = b.Rne({Sym(m.qd), zeros, g});
    m.G = b.Rne({zeros, zeros, g});
    for (int i = 0; i < n; ++i) m.F_d_qd.push_back(m.dag.Add(m.theta[10 * n + i] * m.qd[i]));
    BuildCoriolis(m);
  }
  for (int i = 0; i < n; ++i) {
    ex t = m.h[i] + m.F_d_qd[i];
    for (int j = 0; j < n; ++j) t += m.M[i * n + j] * m.qdd[j];
    m.tau.push_back(m.dag.Add(t));
  }
  CheckPositiveDefinite(d, m);
  const size_t p = m.theta.size();
  std::vector<Dag::Direction> dirs;
  for (size_t j = 0; j < p; ++j) dirs.emplace_back(GiNaC::exmap{{m.theta[j], 1}});
  m.Y_full.resize(n * p);
  for (int i = 0; i < n; ++i)
    for (size_t j = 0; j < p; ++j) m.Y_full[i * p + j] = m.dag.Derivative(m.tau[i], dirs[j]);
  m.base = ComputeBase(m);
  const size_t pb = m.base.independent.size();
  for (int i = 0; i < n; ++i)
    for (size_t k = 0; k < pb; ++k) m.Y.push_back(m.Y_full[i * p + m.base.independent[k]]);
  GiNaC::exmap seeds1, seeds2;
  for (int i = 0; i < n; ++i) {
    seeds1[m.q[i]] = m.qd[i];
    seeds1[m.qd[i]] = m.qdd[i];
    seeds1[m.qdd[i]] = m.q3[i];
  }
  seeds2 = seeds1;
  for (int i = 0; i < n; ++i) seeds2[m.q3[i]] = m.q4[i];
  Dag::Direction d1(seeds1), d2(seeds2);
  for (const auto& y : m.Y) m.Y_dot.push_back(m.dag.Derivative(y, d1));
  for (const auto& y : m.Y_dot) m.Y_ddot.push_back(m.dag.Derivative(y, d2));
  if (d.printed_coriolis) {
    std::vector<ex> v;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) v.push_back(m.dag.Add((*d.printed_coriolis)[i][j].expr));
    m.V_m_printed = v;
  }
  return m;
}

}  // namespace rlfj
