// runtime/lapack_dense_solver.h: the LAPACK LU behind CVODE's Newton solves.
#include "runtime/lapack_dense_solver.h"

#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <random>
#include <vector>

namespace rlfj {
namespace {

struct Fixture {
  Fixture() { SUNContext_Create(nullptr, &ctx); }
  ~Fixture() { SUNContext_Free(&ctx); }
  SUNContext ctx = nullptr;
};

// A fills A; x_true gives b = A x_true (exact in the sense that the residual
// of a backward-stable solve is at rounding level).
double SolveError(SUNContext ctx, int n, const std::vector<double>& A_cm, const std::vector<double>& x_true,
                  bool lapack, std::vector<double>* x_out) {
  N_Vector x = N_VNew_Serial(n, ctx), b = N_VNew_Serial(n, ctx);
  SUNMatrix A = SUNDenseMatrix(n, n, ctx);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) SUNDenseMatrix_Column(A, j)[i] = A_cm[j * n + i];
  for (int i = 0; i < n; ++i) {
    double s = 0;
    for (int j = 0; j < n; ++j) s += A_cm[j * n + i] * x_true[j];
    NV_Ith_S(b, i) = s;
  }
  SUNLinearSolver LS = lapack ? LapackDenseSolver(x, ctx) : SUNLinSol_Dense(x, A, ctx);
  EXPECT_EQ(SUNLinSolInitialize(LS), SUNLS_SUCCESS);
  EXPECT_EQ(SUNLinSolSetup(LS, A), SUNLS_SUCCESS);
  EXPECT_EQ(SUNLinSolSolve(LS, A, x, b, 0.0), SUNLS_SUCCESS);
  double worst = 0;
  x_out->assign(N_VGetArrayPointer(x), N_VGetArrayPointer(x) + n);
  for (int i = 0; i < n; ++i) worst = std::max(worst, std::abs(NV_Ith_S(x, i) - x_true[i]));
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(x);
  N_VDestroy(b);
  return worst;
}

// M = I - gamma J with a J whose entries span 12 orders of magnitude, as
// CVODE forms it on the stiff closed loops (48 states), and a first pivot
// that is zero (so pivoting is exercised).
TEST(LapackDenseSolver, SolvesNewtonMatrixLikeSundialsDense) {
  Fixture f;
  const int n = 48;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> A(n * n), x_true(n);
  const double gamma = 1e-6;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) A[j * n + i] = (i == j ? 1.0 : 0.0) - gamma * u(rng) * std::pow(10.0, 6.0 * u(rng));
  A[0] = 0;  // M_00 = 0: the LU must pivot
  for (double& v : x_true) v = u(rng);
  std::vector<double> x_lapack, x_dense;
  const double e_lapack = SolveError(f.ctx, n, A, x_true, true, &x_lapack);
  const double e_dense = SolveError(f.ctx, n, A, x_true, false, &x_dense);
  EXPECT_LT(e_lapack, 1e-9);
  // Same algorithm (LU with partial pivoting): the two solutions agree to
  // the conditioning of M times rounding, far below either's error bound.
  for (int i = 0; i < n; ++i) EXPECT_NEAR(x_lapack[i], x_dense[i], 1e-9 + 10 * e_dense) << i;
}

// An exactly singular M: setup reports a recoverable failure (positive),
// so CVODE retries with a smaller step, as with SUNLinSol_Dense.
TEST(LapackDenseSolver, SingularMatrixIsRecoverableFailure) {
  Fixture f;
  const int n = 3;
  N_Vector y = N_VNew_Serial(n, f.ctx);
  SUNMatrix A = SUNDenseMatrix(n, n, f.ctx);
  const double rows[3][3] = {{1, 2, 3}, {2, 4, 6}, {1, 0, 1}};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) SUNDenseMatrix_Column(A, j)[i] = rows[i][j];
  SUNLinearSolver LS = LapackDenseSolver(y, f.ctx);
  ASSERT_NE(LS, nullptr);
  EXPECT_EQ(SUNLinSolGetType(LS), SUNLINEARSOLVER_DIRECT);
  const int flag = SUNLinSolSetup(LS, A);
  EXPECT_GT(flag, 0);
  EXPECT_EQ(flag, SUNLS_LUFACT_FAIL);
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(y);
}

}  // namespace
}  // namespace rlfj
