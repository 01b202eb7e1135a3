// The stiff continuous high-gain scenarios (issue 15, item 5): integrators
// for the closed loop of scenarios/paper_imi2_damped_continuous.yaml and of
// the stabilising Table II variant (k_n2 = 0.15, k_f1 = 2, Ψ = [1.3, 3.7],
// k = [3.05, 3.25]) on a short piece [t0, t0 + L] started on the desired
// motion (t0 = 40 s / 10 s, length 0.02 s; STIFF_T0_DAMPED, STIFF_T0_VARIANT,
// STIFF_PIECE and STIFF_REF_TOL override them) or, with STIFF_LOG_DAMPED /
// STIFF_LOG_VARIANT naming a run's log.csv, on the run's own state at t0, every method at the
// scenarios' rtol = atol = 1e-10 against a CVODE BDF reference at 1e-11
// (plant states at every 1 ms: the largest difference, counter
// max_state_error): CVODE BDF with SUNDIALS' dense LU and the complex-step
// Jacobian (what rlfj ran before), with stability-limit detection, with max order 2,
// with KLU on the Jacobian's sparsity, with LAPACK's LU
// (runtime/lapack_dense_solver.h, what rlfj runs now), with a coloured
// complex-step Jacobian (one evaluation per group of structurally orthogonal
// columns), with a looser atol on the controller states or on the
// velocities, with CVODE's nonlinear convergence coefficient 0.3 or a
// Jacobian/LU update every 5 steps; ARKODE ARKStep with L-stable DIRK /
// ESDIRK tables (same Jacobian, dense LU). *Diagnose: which state's weighted
// local error estimate is the largest at each step (the state the step
// size is chosen for), counters lim_<state>. Counters: steps, RHS, Jacobians,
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
#include "runtime/lapack_dense_solver.h"
#include "runtime/plant.h"
#include "runtime/scenario.h"
#include "verify/eigenvalues.h"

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
  // The same Jacobian from one complex evaluation per group of structurally
  // orthogonal columns (groups from MeasureSparsity): the imaginary parts of
  // a group's evaluation are split by row over its columns' patterns.
  std::vector<std::vector<int>> groups;
  void ColouredJacobian(double t, const double* X, double* J) {
    rlfj::TrajectoryJet<double> jet;
    sc.trajectory->Evaluate(t, &jet);
    rlfj::TrajectoryJet<Complex> jc;
    for (size_t k = 0; k < jet.size(); ++k) jc[k].assign(jet[k].begin(), jet[k].end());
    std::vector<Complex> Xc(X, X + N), F(static_cast<size_t>(N));
    std::fill(J, J + static_cast<ptrdiff_t>(N) * N, 0.0);
    for (const std::vector<int>& g : groups) {
      for (int j : g) Xc[j] = Complex(X[j], rlfj::kComplexStep);
      Field(t, jc, Xc.data(), F.data());
      ++complex_evals;
      for (int j : g) {
        Xc[j] = X[j];
        for (int i = 0; i < N; ++i)
          if (pattern[j * N + i]) J[j * N + i] = F[i].imag() / rlfj::kComplexStep;
      }
    }
  }
  // The run's own state at t0: the row of a log.csv written by rlfj
  // simulate (every state logged to round-trip precision) whose t is
  // nearest t0, if `log` is set; else started on the desired motion.
  std::string log;
  std::vector<double> Initial(double t0) const {
    if (!log.empty()) return FromLog(t0);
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
  std::vector<double> FromLog(double t0) const {
    std::ifstream in(log);
    if (!in) throw std::runtime_error("stiff_bench: cannot read " + log);
    auto split = [](const std::string& line) {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
      return cells;
    };
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> header = split(line);
    std::vector<std::string> best;
    double best_dt = HUGE_VAL;
    while (std::getline(in, line)) {
      std::vector<std::string> row = split(line);
      if (row.empty()) continue;
      const double dt = std::abs(std::stod(row[0]) - t0);
      if (dt < best_dt) best_dt = dt, best = std::move(row);
    }
    std::vector<std::string> names;
    for (const char* b : {"q", "qdot", "q_m", "q_mdot"})
      for (int i = 1; i <= n; ++i) names.push_back(b + std::to_string(i));
    for (const std::string& c : sc.controller->state_names()) names.push_back(c);
    std::vector<double> X;
    for (const std::string& name : names) {
      const auto at = std::find(header.begin(), header.end(), name);
      if (at == header.end()) throw std::runtime_error("stiff_bench: no column " + name + " in " + log);
      X.push_back(std::stod(best[static_cast<size_t>(at - header.begin())]));
    }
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
int ColouredJacFn(sunrealtype t, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector, N_Vector) {
  static_cast<Loop*>(data)->ColouredJacobian(t, N_VGetArrayPointer(y), SUNDenseMatrix_Data(J));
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

enum class Method { kCvodeBdf, kArkDirk };
enum class Linear { kDense, kKlu, kLapack };

// One integrator configuration (the default: what rlfj runs).
struct Config {
  Method method = Method::kCvodeBdf;
  int dirk_table = 0;
  bool stald = false;
  int max_order = 0;  // 0: CVODE's 5
  Linear linear = Linear::kDense;
  bool coloured = false;
  // atol of the controller states (x_c) and of the plant's velocities;
  // 0: the scenario's 1e-10 like every state.
  double atol_controller = 0, atol_velocity = 0;
  double nonlin_conv_coef = 0;  // 0: CVODE's 0.1
  int max_nonlin_iters = 0;     // 0: CVODE's 3
  int lsetup_frequency = 0;     // 0: CVODE's 20
  bool diagnose = false;        // which state's local error limits each step
};

struct Result {
  std::vector<std::vector<double>> rows;  // plant states at every output
  long steps = 0, rhs = 0, jacs = 0, etf = 0, ncf = 0, nni = 0, setups = 0;
  std::vector<long> limiting;  // per state: steps where it had the largest weighted local error
  std::vector<long> orders = std::vector<long>(6, 0);  // steps taken at each BDF order (diagnosis)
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
  loop->groups.clear();
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i)
      if (loop->pattern[j * N + i]) ++s.nnz, col_rows[j].push_back(i);
  // Greedy colouring: columns sharing no row go in one group.
  std::vector<std::vector<bool>> used;
  for (int j = 0; j < N; ++j) {
    size_t c = 0;
    for (; c < used.size(); ++c)
      if (std::none_of(col_rows[j].begin(), col_rows[j].end(), [&](int i) { return used[c][i]; })) break;
    if (c == used.size()) used.emplace_back(static_cast<size_t>(N), false), loop->groups.emplace_back();
    for (int i : col_rows[j]) used[c][i] = true;
    loop->groups[c].push_back(j);
  }
  s.colours = static_cast<long>(used.size());
  return s;
}

Result Integrate(Loop* loop, const Config& cf, double t0, double L, double tol, long nnz) {
  SUNContext ctx = nullptr;
  SUNContext_Create(nullptr, &ctx);
  const int N = loop->N;
  const std::vector<double> X0 = loop->Initial(t0);
  N_Vector y = N_VNew_Serial(N, ctx);
  for (int i = 0; i < N; ++i) NV_Ith_S(y, i) = X0[i];
  N_Vector atol = N_VNew_Serial(N, ctx);
  const int n = loop->n;
  for (int i = 0; i < N; ++i) {
    double a = tol;
    if (i >= 4 * n && cf.atol_controller > 0) a = cf.atol_controller;
    if (((i >= n && i < 2 * n) || (i >= 3 * n && i < 4 * n)) && cf.atol_velocity > 0) a = cf.atol_velocity;
    NV_Ith_S(atol, i) = a;
  }
  const bool klu = cf.linear == Linear::kKlu;
  SUNMatrix A = klu ? SUNSparseMatrix(N, N, nnz, CSC_MAT, ctx) : SUNDenseMatrix(N, N, ctx);
  SUNLinearSolver LS = klu ? SUNLinSol_KLU(y, A, ctx)
                           : (cf.linear == Linear::kLapack ? rlfj::LapackDenseSolver(y, ctx) : SUNLinSol_Dense(y, A, ctx));
  void* mem = nullptr;
  Result r;
  const bool ark = cf.method == Method::kArkDirk;
  auto* jac = klu ? SparseJacFn : (cf.coloured ? ColouredJacFn : DenseJacFn);
  if (ark) {
    mem = ARKStepCreate(nullptr, RhsFn, t0, y, ctx);
    ARKStepSetUserData(mem, loop);
    ARKStepSVtolerances(mem, tol, atol);
    ARKStepSetTableNum(mem, static_cast<ARKODE_DIRKTableID>(cf.dirk_table), ARKODE_ERK_NONE);
    ARKStepSetLinearSolver(mem, LS, A);
    ARKStepSetJacFn(mem, jac);
    ARKStepSetMaxNumSteps(mem, 100000000);
    ARKStepSetStopTime(mem, t0 + L);
  } else {
    mem = CVodeCreate(CV_BDF, ctx);
    CVodeInit(mem, RhsFn, t0, y);
    CVodeSetUserData(mem, loop);
    CVodeSVtolerances(mem, tol, atol);
    CVodeSetLinearSolver(mem, LS, A);
    CVodeSetJacFn(mem, jac);
    CVodeSetMaxNumSteps(mem, 100000000);
    CVodeSetStopTime(mem, t0 + L);
    if (cf.stald) CVodeSetStabLimDet(mem, SUNTRUE);
    if (cf.max_order > 0) CVodeSetMaxOrd(mem, cf.max_order);
    if (cf.nonlin_conv_coef > 0) CVodeSetNonlinConvCoef(mem, cf.nonlin_conv_coef);
    if (cf.max_nonlin_iters > 0) CVodeSetMaxNonlinIters(mem, cf.max_nonlin_iters);
    if (cf.lsetup_frequency > 0) CVodeSetLSetupFrequency(mem, cf.lsetup_frequency);
  }
  N_Vector ele = N_VNew_Serial(N, ctx), ewt = N_VNew_Serial(N, ctx);
  r.limiting.assign(static_cast<size_t>(N), 0);
  const int outputs = static_cast<int>(std::lround(L / 1e-3));
  for (int k = 1; k <= outputs && r.ok; ++k) {
    const double tout = t0 + L * k / outputs;
    double t = 0;
    if (cf.diagnose && !ark) {
      // One step at a time: after each, the state with the largest
      // weighted local error estimate |ele_i| ewt_i is the one the step
      // size was chosen for.
      CVodeSetStopTime(mem, tout);
      do {
        if (CVode(mem, tout, y, &t, CV_ONE_STEP) < 0) { r.ok = false; break; }
        CVodeGetEstLocalErrors(mem, ele);
        CVodeGetErrWeights(mem, ewt);
        int worst = 0;
        for (int i = 1; i < N; ++i)
          if (std::abs(NV_Ith_S(ele, i) * NV_Ith_S(ewt, i)) > std::abs(NV_Ith_S(ele, worst) * NV_Ith_S(ewt, worst)))
            worst = i;
        ++r.limiting[worst];
        int q = 0;
        CVodeGetLastOrder(mem, &q);
        ++r.orders[static_cast<size_t>(std::clamp(q, 0, 5))];
      } while (t < tout);
    } else {
      const int flag = ark ? ARKStepEvolve(mem, tout, y, &t, ARK_NORMAL) : CVode(mem, tout, y, &t, CV_NORMAL);
      if (flag < 0) r.ok = false;
    }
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
    ARKStepGetNumNonlinSolvIters(mem, &r.nni);
    ARKStepGetNumLinSolvSetups(mem, &r.setups);
    ARKStepFree(&mem);
  } else {
    CVodeGetNumSteps(mem, &r.steps);
    CVodeGetNumRhsEvals(mem, &r.rhs);
    CVodeGetNumJacEvals(mem, &r.jacs);
    CVodeGetNumErrTestFails(mem, &r.etf);
    CVodeGetNumNonlinSolvConvFails(mem, &r.ncf);
    CVodeGetNumNonlinSolvIters(mem, &r.nni);
    CVodeGetNumLinSolvSetups(mem, &r.setups);
    CVodeFree(&mem);
  }
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(y);
  N_VDestroy(atol);
  N_VDestroy(ele);
  N_VDestroy(ewt);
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
  if (const char* log = std::getenv(c.scenario == "variant" ? "STIFF_LOG_VARIANT" : "STIFF_LOG_DAMPED")) p.loop->log = log;
  p.sparsity = MeasureSparsity(p.loop.get(), c.t0, p.loop->Initial(c.t0));
  p.ref = Integrate(p.loop.get(), Config{}, c.t0, c.L, kReferenceTolerance, 0);
  return pieces.emplace(key, std::move(p)).first->second;
}

void Run(benchmark::State& state, Case c, Config cf) {
  Piece& p = GetPiece(c);
  Result r;
  for (auto _ : state) r = Integrate(p.loop.get(), cf, c.t0, c.L, 1e-10, p.sparsity.nnz);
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
  state.counters["nni"] = static_cast<double>(r.nni);
  state.counters["setups"] = static_cast<double>(r.setups);
  if (cf.diagnose) {
    // Steps limited by each block of the state: q, q̇, q_m, q̇_m, and each
    // named controller state.
    const int n = p.loop->n;
    const char* plant[] = {"q", "qdot", "q_m", "qdot_m"};
    const std::vector<std::string> names = p.s->controller->state_names();
    for (int q = 1; q <= 5; ++q) state.counters["order" + std::to_string(q)] = static_cast<double>(r.orders[q]);
    for (int i = 0; i < p.loop->N; ++i) {
      if (r.limiting[i] == 0) continue;
      std::string name = i < 4 * n ? std::string(plant[i / n]) + std::to_string(i % n + 1) : names[i - 4 * n];
      state.counters["lim_" + name] += static_cast<double>(r.limiting[i]);
    }
  }
}

// The closed loop's spectrum at the piece's initial state (balanced LAPACK
// solver): the fastest mode, and the fast modes (|lambda| > 1e5 1/s) with the
// least damping ratio -Re/|lambda| -- a lightly damped fast pair that the
// trajectory keeps exciting has to be resolved by the step at any order.
void Spectrum(benchmark::State& state, Case c) {
  Piece& p = GetPiece(c);
  const int N = p.loop->N;
  const std::vector<double> X = p.loop->Initial(c.t0);
  Eigen::MatrixXd J(N, N);
  std::vector<rlfj::verify::Eigenvalue> ev;
  for (auto _ : state) {
    p.loop->Jacobian(c.t0, X.data(), J.data());
    ev = rlfj::verify::BalancedEigenvalues(J);
  }
  double fastest = 0, least_zeta = HUGE_VAL, least_abs = 0, least_im = 0;
  int fast = 0;
  for (const auto& e : ev) {
    const double a = std::abs(e.value);
    fastest = std::max(fastest, a);
    if (a > 1e5) {
      ++fast;
      const double zeta = -e.value.real() / a;
      if (zeta < least_zeta) least_zeta = zeta, least_abs = a, least_im = std::abs(e.value.imag());
    }
  }
  state.counters["fastest_abs"] = fastest;
  state.counters["fast_modes"] = fast;
  state.counters["least_damped_zeta"] = least_zeta;
  state.counters["least_damped_abs"] = least_abs;
  state.counters["least_damped_im"] = least_im;
}
void BM_DampedSpectrum(benchmark::State& state);
void BM_VariantSpectrum(benchmark::State& state);

double Env(const char* name, double fallback) { return std::getenv(name) ? std::atof(std::getenv(name)) : fallback; }
const Case kDamped{"damped", Env("STIFF_T0_DAMPED", 40.0), kPiece};
const Case kVariant{"variant", Env("STIFF_T0_VARIANT", 10.0), kPiece};

#define RLFJ_STIFF(name, c, ...)                                             \
  void BM_##name(benchmark::State& state) { Run(state, c, Config{__VA_ARGS__}); } \
  BENCHMARK(BM_##name)->Unit(benchmark::kMillisecond)->Iterations(1)

// Designated initialisers in Config's member order.
#define STALD .stald = true
#define DIRK(t) .method = Method::kArkDirk, .dirk_table = t

void BM_DampedSpectrum(benchmark::State& state) { Spectrum(state, kDamped); }
void BM_VariantSpectrum(benchmark::State& state) { Spectrum(state, kVariant); }
BENCHMARK(BM_DampedSpectrum)->Iterations(1);
BENCHMARK(BM_VariantSpectrum)->Iterations(1);
RLFJ_STIFF(DampedCvodeBdf, kDamped);
RLFJ_STIFF(DampedCvodeBdfStald, kDamped, STALD);
RLFJ_STIFF(DampedCvodeBdfMaxOrd2, kDamped, .max_order = 2);
RLFJ_STIFF(DampedCvodeBdfKlu, kDamped, .linear = Linear::kKlu);
RLFJ_STIFF(DampedCvodeBdfLapack, kDamped, .linear = Linear::kLapack);
RLFJ_STIFF(DampedCvodeBdfColoured, kDamped, .coloured = true);
RLFJ_STIFF(DampedCvodeBdfAtolCtrl1e9, kDamped, .atol_controller = 1e-9);
RLFJ_STIFF(DampedCvodeBdfAtolVel1e9, kDamped, .atol_velocity = 1e-9);
RLFJ_STIFF(DampedCvodeBdfNlsCoef03, kDamped, .nonlin_conv_coef = 0.3);
RLFJ_STIFF(DampedCvodeBdfLsetup5, kDamped, .lsetup_frequency = 5);
RLFJ_STIFF(DampedCvodeBdfDiagnose, kDamped, .diagnose = true);
RLFJ_STIFF(DampedEsdirk325, kDamped, DIRK(ARKODE_ESDIRK325L2SA_5_2_3));
RLFJ_STIFF(DampedEsdirk436, kDamped, DIRK(ARKODE_ESDIRK436L2SA_6_3_4));
RLFJ_STIFF(DampedEsdirk547, kDamped, DIRK(ARKODE_ESDIRK547L2SA2_7_4_5));
RLFJ_STIFF(DampedKvaerno745, kDamped, DIRK(ARKODE_KVAERNO_7_4_5));
RLFJ_STIFF(VariantCvodeBdf, kVariant);
RLFJ_STIFF(VariantCvodeBdfStald, kVariant, STALD);
RLFJ_STIFF(VariantCvodeBdfMaxOrd2, kVariant, .max_order = 2);
RLFJ_STIFF(VariantCvodeBdfKlu, kVariant, .linear = Linear::kKlu);
RLFJ_STIFF(VariantCvodeBdfLapack, kVariant, .linear = Linear::kLapack);
RLFJ_STIFF(VariantCvodeBdfStaldLapack, kVariant, STALD, .linear = Linear::kLapack);
RLFJ_STIFF(VariantCvodeBdfColoured, kVariant, .coloured = true);
RLFJ_STIFF(VariantCvodeBdfAtolCtrl1e9, kVariant, .atol_controller = 1e-9);
RLFJ_STIFF(VariantCvodeBdfAtolVel1e9, kVariant, .atol_velocity = 1e-9);
RLFJ_STIFF(VariantCvodeBdfNlsCoef03, kVariant, .nonlin_conv_coef = 0.3);
RLFJ_STIFF(VariantCvodeBdfLsetup5, kVariant, .lsetup_frequency = 5);
RLFJ_STIFF(VariantCvodeBdfDiagnose, kVariant, .diagnose = true);
RLFJ_STIFF(VariantCvodeBdfStaldDiagnose, kVariant, STALD, .diagnose = true);
RLFJ_STIFF(VariantEsdirk325, kVariant, DIRK(ARKODE_ESDIRK325L2SA_5_2_3));
RLFJ_STIFF(VariantEsdirk436, kVariant, DIRK(ARKODE_ESDIRK436L2SA_6_3_4));
RLFJ_STIFF(VariantEsdirk547, kVariant, DIRK(ARKODE_ESDIRK547L2SA2_7_4_5));
RLFJ_STIFF(VariantKvaerno745, kVariant, DIRK(ARKODE_KVAERNO_7_4_5));

}  // namespace

BENCHMARK_MAIN();
