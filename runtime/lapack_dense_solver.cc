#include "runtime/lapack_dense_solver.h"

#include <lapacke.h>
#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <vector>

namespace rlfj {
namespace {

struct Content {
  std::vector<lapack_int> pivots;
  int last_flag = 0;
};

Content* Get(SUNLinearSolver S) { return static_cast<Content*>(S->content); }

SUNLinearSolver_Type Type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID Id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int Initialize(SUNLinearSolver S) {
  Get(S)->last_flag = 0;
  return SUNLS_SUCCESS;
}

int Setup(SUNLinearSolver S, SUNMatrix A) {
  const auto n = static_cast<lapack_int>(SUNDenseMatrix_Rows(A));
  Content* c = Get(S);
  c->pivots.resize(static_cast<size_t>(n));
  const lapack_int info = LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, n, n, SUNDenseMatrix_Data(A), n, c->pivots.data());
  // info > 0: an exactly zero pivot; CVODE treats a positive flag as
  // recoverable (it retries with a smaller step), like SUNLinSol_Dense.
  c->last_flag = static_cast<int>(info);
  return info < 0 ? SUNLS_ILL_INPUT : (info > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS);
}

int Solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype) {
  const auto n = static_cast<lapack_int>(SUNDenseMatrix_Rows(A));
  N_VScale(1.0, b, x);
  const lapack_int info = LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', n, 1, SUNDenseMatrix_Data(A), n,
                                              Get(S)->pivots.data(), N_VGetArrayPointer(x), n);
  Get(S)->last_flag = static_cast<int>(info);
  return info == 0 ? SUNLS_SUCCESS : SUNLS_PACKAGE_FAIL_UNREC;
}

sunindextype LastFlag(SUNLinearSolver S) { return Get(S)->last_flag; }

int Free(SUNLinearSolver S) {
  if (!S) return SUNLS_SUCCESS;
  delete Get(S);
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

}  // namespace

SUNLinearSolver LapackDenseSolver(N_Vector y, SUNContext ctx) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return nullptr;
  S->ops->gettype = Type;
  S->ops->getid = Id;
  S->ops->initialize = Initialize;
  S->ops->setup = Setup;
  S->ops->solve = Solve;
  S->ops->lastflag = LastFlag;
  S->ops->free = Free;
  S->content = new Content{std::vector<lapack_int>(static_cast<size_t>(N_VGetLength(y))), 0};
  return S;
}

}  // namespace rlfj
