// The stiff continuous high-gain scenarios (issue 15, item 5): integrators
// for the closed loop of scenarios/paper_imi2_damped_continuous.yaml and of
// the stabilising Table II variant (k_n2 = 0.15, k_f1 = 2, Ψ = [1.3, 3.7],
// k = [3.05, 3.25]) on a short piece [t0, t0 + L] started on the desired
// motion (t0 = 40 s / 10 s, length 0.02 s; STIFF_T0_DAMPED, STIFF_T0_VARIANT,
// STIFF_PIECE and STIFF_REF_TOL override them), every method at the
// scenarios' rtol = atol = 1e-10 against a CVODE BDF reference at 1e-11
// (plant states at every 1 ms: the largest difference, counter
// max_state_error): CVODE BDF as rlfj runs it (dense LU,
// complex-step Jacobian), with stability-limit detection, with max order 2,
// with KLU on the Jacobian's sparsity; ARKODE ARKStep with L-stable DIRK /
// ESDIRK tables (same Jacobian, dense LU). Counters: steps, RHS, Jacobians,
// error-test and convergence failures, the Jacobian's nonzeros and the
// number of groups of structurally orthogonal columns (greedy colouring:
// the complex evaluations a sparse Jacobian would need instead of N).
// Compare the times within one run (the machine is shared).
#include <arkode/arkode_arkstep.h>
#include <benchmark/benchmark.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/complex_step.h"
#include "runtime/feedforward.h"
#include "runtime/plant.h"
#include "runtime/scenario.h"

namespace {

using Complex = std::complex<double>;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void Replace(std::string* s, const std::string& from, const std::string& to) {
  const size_t at = s->find(from);
  if (at == std::string::npos) throw std::runtime_error("stiff_bench: no '" + from + "' in the scenario");
  s->replace(at, from.size(), to);
}

rlfj::Scenario Load(const std::string& which) {
  std::string text = ReadFile(RLFJ_SOURCE_DIR "/scenarios/paper_imi2_damped_continuous.yaml");
  if (which == "variant") {
    Replace(&text, "k: [3.05, 1.625]", "k: [3.05, 3.25]");
    Replace(&text, "Psi: [1.3, 1.85]", "Psi: [1.3, 3.7]");
    Replace(&text, "k_f1: 1\n", "k_f1: 2\n");
    Replace(&text, "k_n3: 0.0001", "k_n3: 1.0e-6");
    Replace(&text, "k_n4: 0.0005", "k_n4: 5.0e-6");
    Replace(&text, "k_n5: 0.0075", "k_n5: 7.5e-5");
    Replace(&text, "k_n6: 0.01", "k_n6: 1.0e-4");
  }
  return rlfj::ParseScenario(text, which + ".yaml");
}

// The continuous closed loop X = (q, q̇, q_m, q̇_m, x_c), as simulator.cc builds it.
struct Loop {
  explicit Loop(const rlfj::Scenario& s)
      : sc(s), plant(*s.robot, s.plant), n(s.robot->dof), nc(s.controller->num_states()), N(4 * n + nc) {}
  const rlfj::Scenario& sc;
  rlfj::Plant plant;
  int n, nc, N;
  long complex_evals = 0;
  std::vector<bool> pattern;  // column-major structural nonzeros (and the diagonal)
  long outside_pattern = 0;   // nonzeros met outside it (there are none if it is right)

  template <typename S>
  void Field(double t, const rlfj::TrajectoryJet<S>& jet, const S* X, S* X_dot) const {
    std::vector<S> u(static_cast<size_t>(n)), xc_dot(static_cast<size_t>(nc));
    sc.controller->Evaluate(t, jet, X, X + 2 * n, X + 4 * n, u.data(), xc_dot.data());
    plant.Derivative(X, u.data(), X_dot);
    for (int i = 0; i < nc; ++i) X_dot[4 * n + i] = xc_dot[i];
  }
  void Rhs(double t, const double* X, double* X_dot) const {
    rlfj::TrajectoryJet<double> jet;
    sc.trajectory->Evaluate(t, &jet);
    Field(t, jet, X, X_dot);
  }
  // Column-major dense Jacobian by complex step.
  void Jacobian(double t, const double* X, double* J) {
    rlfj::TrajectoryJet<double> jet;
    sc.trajectory->Evaluate(t, &jet);
    rlfj::TrajectoryJet<Complex> jc;
    for (size_t k = 0; k < jet.size(); ++k) jc[k].assign(jet[k].begin(), jet[k].end());
    std::vector<Complex> Xc(X, X + N), F(static_cast<size_t>(N));
    for (int j = 0; j < N; ++j) {
      Xc[j] = Complex(X[j], rlfj::kComplexStep);
      Field(t, jc, Xc.data(), F.data());
      ++complex_evals;
      Xc[j] = X[j];
      for (int i = 0; i < N; ++i) J[j * N + i] = F[i].imag() / rlfj::kComplexStep;
    }
  }
  std::vector<double> Initial(double t0) const {
    const rlfj::TrajectoryJet<double> jet = sc.trajectory->At(t0);
    rlfj::MotorFeedforward<double> ff;
    rlfj::FlexibleJointFeedforward(*sc.robot, sc.plant).Evaluate(jet, &ff);
    std::vector<double> X;
    const std::vector<double>* blocks[] = {&jet[0], &jet[1], &ff.q_md, &ff.qdot_md};
    for (const std::vector<double>* v : blocks) X.insert(X.end(), v->begin(), v->end());
    std::vector<double> xc(static_cast<size_t>(nc));
    sc.controller->InitialState(t0, jet, X.data(), X.data() + 2 * n, xc.data());
    X.insert(X.end(), xc.begin(), xc.end());
    return X;
  }
};

int RhsFn(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
  static_cast<Loop*>(data)->Rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  return 0;
}
int DenseJacFn(sunrealtype t, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector, N_Vector) {
  static_cast<Loop*>(data)->Jacobian(t, N_VGetArrayPointer(y), SUNDenseMatrix_Data(J));
  return 0;
}
// Sparse (CSC) Jacobian on the structural pattern loop->pattern: the dense
// complex-step columns compressed (the cost compared here is the linear
// solver's; the colouring counter says what a coloured Jacobian would save).
int SparseJacFn(sunrealtype t, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector, N_Vector) {
  auto* loop = static_cast<Loop*>(data);
  const int N = loop->N;
  std::vector<double> D(static_cast<size_t>(N) * N);
  loop->Jacobian(t, N_VGetArrayPointer(y), D.data());
  sunindextype* colptrs = SUNSparseMatrix_IndexPointers(J);
  sunindextype* rows = SUNSparseMatrix_IndexValues(J);
  double* vals = SUNSparseMatrix_Data(J);
  sunindextype nz = 0;
  for (int j = 0; j < N; ++j) {
    colptrs[j] = nz;
    for (int i = 0; i < N; ++i)
      if (loop->pattern[j * N + i]) {
        rows[nz] = i, vals[nz] = D[j * N + i], ++nz;
      } else if (D[j * N + i] != 0) {
        ++loop->outside_pattern;
      }
  }
  colptrs[N] = nz;
  return 0;
}

enum class Method { kCvodeBdf, kCvodeBdfStald, kCvodeBdfMaxOrd2, kCvodeBdfKlu, kArkDirk };

struct Result {
  std::vector<std::vector<double>> rows;  // plant states at every output
  long steps = 0, rhs = 0, jacs = 0, etf = 0, ncf = 0;
  bool ok = true;
};

struct Sparsity {
  long nnz = 0, colours = 0;
};

// The structural pattern: the union of the Jacobian's nonzeros at X and at
// three states perturbed by up to 50 % of each state's magnitude (+ 0.1).
Sparsity MeasureSparsity(Loop* loop, double t, const std::vector<double>& X) {
  const int N = loop->N;
  std::vector<double> D(static_cast<size_t>(N) * N);
  loop->pattern.assign(static_cast<size_t>(N) * N, false);
  for (int j = 0; j < N; ++j) loop->pattern[j * N + j] = true;
  unsigned seed = 12345;
  for (int trial = 0; trial < 4; ++trial) {
    std::vector<double> Xp = X;
    if (trial > 0)
      for (double& v : Xp) {
        seed = seed * 1103515245u + 12345u;
        v += (static_cast<double>(seed % 2001) / 1000.0 - 1.0) * (0.5 * std::abs(v) + 0.1);
      }
    loop->Jacobian(t, Xp.data(), D.data());
    for (size_t k = 0; k < D.size(); ++k)
      if (D[k] != 0) loop->pattern[k] = true;
  }
  Sparsity s;
  std::vector<std::vector<int>> col_rows(static_cast<size_t>(N));
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i)
      if (loop->pattern[j * N + i]) ++s.nnz, col_rows[j].push_back(i);
  // Greedy colouring: columns sharing no row go in one group.
  std::vector<std::vector<bool>> used;
  for (int j = 0; j < N; ++j) {
    size_t c = 0;
    for (; c < used.size(); ++c)
      if (std::none_of(col_rows[j].begin(), col_rows[j].end(), [&](int i) { return used[c][i]; })) break;
    if (c == used.size()) used.emplace_back(static_cast<size_t>(N), false);
    for (int i : col_rows[j]) used[c][i] = true;
  }
  s.colours = static_cast<long>(used.size());
  return s;
}

Result Integrate(Loop* loop, Method m, int dirk_table, double t0, double L, double tol, long nnz) {
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  const int N = loop->N;
  const std::vector<double> X0 = loop->Initial(t0);
  N_Vector y = N_VNew_Serial(N, ctx);
  for (int i = 0; i < N; ++i) NV_Ith_S(y, i) = X0[i];
  const bool klu = m == Method::kCvodeBdfKlu;
  SUNMatrix A = klu ? SUNSparseMatrix(N, N, nnz, CSC_MAT, ctx) : SUNDenseMatrix(N, N, ctx);
  SUNLinearSolver LS = klu ? SUNLinSol_KLU(y, A, ctx) : SUNLinSol_Dense(y, A, ctx);
  void* mem = nullptr;
  Result r;
  const bool ark = m == Method::kArkDirk;
  if (ark) {
    mem = ARKStepCreate(nullptr, RhsFn, t0, y, ctx);
    ARKStepSetUserData(mem, loop);
    ARKStepSStolerances(mem, tol, tol);
    ARKStepSetTableNum(mem, static_cast<ARKODE_DIRKTableID>(dirk_table), ARKODE_ERK_NONE);
    ARKStepSetLinearSolver(mem, LS, A);
    ARKStepSetJacFn(mem, DenseJacFn);
    ARKStepSetMaxNumSteps(mem, 100000000);
    ARKStepSetStopTime(mem, t0 + L);
  } else {
    mem = CVodeCreate(CV_BDF, ctx);
    CVodeInit(mem, RhsFn, t0, y);
    CVodeSetUserData(mem, loop);
    CVodeSStolerances(mem, tol, tol);
    CVodeSetLinearSolver(mem, LS, A);
    CVodeSetJacFn(mem, klu ? SparseJacFn : DenseJacFn);
    CVodeSetMaxNumSteps(mem, 100000000);
    CVodeSetStopTime(mem, t0 + L);
    if (m == Method::kCvodeBdfStald) CVodeSetStabLimDet(mem, SUNTRUE);
    if (m == Method::kCvodeBdfMaxOrd2) CVodeSetMaxOrd(mem, 2);
  }
  const int outputs = static_cast<int>(std::lround(L / 1e-3));
  for (int k = 1; k <= outputs && r.ok; ++k) {
    const double tout = t0 + L * k / outputs;
    double t = 0;
    const int flag = ark ? ARKStepEvolve(mem, tout, y, &t, ARK_NORMAL) : CVode(mem, tout, y, &t, CV_NORMAL);
    if (flag < 0) r.ok = false;
    r.rows.emplace_back(N_VGetArrayPointer(y), N_VGetArrayPointer(y) + 4 * loop->n);
  }
  if (ark) {
    long nfe = 0, nfi = 0;
    ARKStepGetNumSteps(mem, &r.steps);
    ARKStepGetNumRhsEvals(mem, &nfe, &nfi);
    r.rhs = nfi;
    ARKStepGetNumJacEvals(mem, &r.jacs);
    ARKStepGetNumErrTestFails(mem, &r.etf);
    ARKStepGetNumNonlinSolvConvFails(mem, &r.ncf);
    ARKStepFree(&mem);
  } else {
    CVodeGetNumSteps(mem, &r.steps);
    CVodeGetNumRhsEvals(mem, &r.rhs);
    CVodeGetNumJacEvals(mem, &r.jacs);
    CVodeGetNumErrTestFails(mem, &r.etf);
    CVodeGetNumNonlinSolvConvFails(mem, &r.ncf);
    CVodeFree(&mem);
  }
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return r;
}

// Tighter than 1e-11 the reference cannot be had: CVODE's error test fails on
// rounding at t0 (the step underflows to 1e-15 s) on these high-gain loops.
const double kReferenceTolerance = std::getenv("STIFF_REF_TOL") ? std::atof(std::getenv("STIFF_REF_TOL")) : 1e-11;
const double kPiece = std::getenv("STIFF_PIECE") ? std::atof(std::getenv("STIFF_PIECE")) : 0.02;

struct Case {
  std::string scenario;
  double t0, L;
};

// Reference and sparsity per piece, computed once.
struct Piece {
  std::unique_ptr<rlfj::Scenario> s;
  std::unique_ptr<Loop> loop;
  Result ref;
  Sparsity sparsity;
};

Piece& GetPiece(const Case& c) {
  static std::map<std::string, Piece> pieces;
  const std::string key = c.scenario + std::to_string(c.t0) + "+" + std::to_string(c.L);
  auto it = pieces.find(key);
  if (it != pieces.end()) return it->second;
  Piece p;
  p.s = std::make_unique<rlfj::Scenario>(Load(c.scenario));
  p.loop = std::make_unique<Loop>(*p.s);
  p.sparsity = MeasureSparsity(p.loop.get(), c.t0, p.loop->Initial(c.t0));
  p.ref = Integrate(p.loop.get(), Method::kCvodeBdf, 0, c.t0, c.L, kReferenceTolerance, 0);
  return pieces.emplace(key, std::move(p)).first->second;
}

void Run(benchmark::State& state, Case c, Method m, int dirk_table) {
  Piece& p = GetPiece(c);
  Result r;
  for (auto _ : state) r = Integrate(p.loop.get(), m, dirk_table, c.t0, c.L, 1e-10, p.sparsity.nnz);
  double worst = 0;
  for (size_t k = 0; k < std::min(r.rows.size(), p.ref.rows.size()); ++k)
    for (size_t i = 0; i < r.rows[k].size(); ++i) worst = std::max(worst, std::abs(r.rows[k][i] - p.ref.rows[k][i]));
  if (!r.ok) state.SkipWithError("integration failed");
  state.counters["max_state_error"] = worst;
  state.counters["steps"] = static_cast<double>(r.steps);
  state.counters["rhs"] = static_cast<double>(r.rhs);
  state.counters["jacs"] = static_cast<double>(r.jacs);
  state.counters["etf"] = static_cast<double>(r.etf);
  state.counters["ncf"] = static_cast<double>(r.ncf);
  state.counters["ref_steps"] = static_cast<double>(p.ref.steps);
  state.counters["N"] = p.loop->N;
  state.counters["jac_nnz"] = static_cast<double>(p.sparsity.nnz);
  state.counters["jac_colours"] = static_cast<double>(p.sparsity.colours);
  state.counters["outside_pattern"] = static_cast<double>(p.loop->outside_pattern);
}

double Env(const char* name, double fallback) { return std::getenv(name) ? std::atof(std::getenv(name)) : fallback; }
const Case kDamped{"damped", Env("STIFF_T0_DAMPED", 40.0), kPiece};
const Case kVariant{"variant", Env("STIFF_T0_VARIANT", 10.0), kPiece};

#define RLFJ_STIFF(name, c, m, table)                                                   \
  void BM_##name(benchmark::State& state) { Run(state, c, m, table); }                 \
  BENCHMARK(BM_##name)->Unit(benchmark::kMillisecond)->Iterations(1)

RLFJ_STIFF(DampedCvodeBdf, kDamped, Method::kCvodeBdf, 0);
RLFJ_STIFF(DampedCvodeBdfStald, kDamped, Method::kCvodeBdfStald, 0);
RLFJ_STIFF(DampedCvodeBdfMaxOrd2, kDamped, Method::kCvodeBdfMaxOrd2, 0);
RLFJ_STIFF(DampedCvodeBdfKlu, kDamped, Method::kCvodeBdfKlu, 0);
RLFJ_STIFF(DampedEsdirk325, kDamped, Method::kArkDirk, ARKODE_ESDIRK325L2SA_5_2_3);
RLFJ_STIFF(DampedEsdirk436, kDamped, Method::kArkDirk, ARKODE_ESDIRK436L2SA_6_3_4);
RLFJ_STIFF(DampedEsdirk547, kDamped, Method::kArkDirk, ARKODE_ESDIRK547L2SA2_7_4_5);
RLFJ_STIFF(DampedKvaerno745, kDamped, Method::kArkDirk, ARKODE_KVAERNO_7_4_5);
RLFJ_STIFF(VariantCvodeBdf, kVariant, Method::kCvodeBdf, 0);
RLFJ_STIFF(VariantCvodeBdfStald, kVariant, Method::kCvodeBdfStald, 0);
RLFJ_STIFF(VariantCvodeBdfMaxOrd2, kVariant, Method::kCvodeBdfMaxOrd2, 0);
RLFJ_STIFF(VariantCvodeBdfKlu, kVariant, Method::kCvodeBdfKlu, 0);
RLFJ_STIFF(VariantEsdirk325, kVariant, Method::kArkDirk, ARKODE_ESDIRK325L2SA_5_2_3);
RLFJ_STIFF(VariantEsdirk436, kVariant, Method::kArkDirk, ARKODE_ESDIRK436L2SA_6_3_4);
RLFJ_STIFF(VariantEsdirk547, kVariant, Method::kArkDirk, ARKODE_ESDIRK547L2SA2_7_4_5);
RLFJ_STIFF(VariantKvaerno745, kVariant, Method::kArkDirk, ARKODE_KVAERNO_7_4_5);

}  // namespace

BENCHMARK_MAIN();
