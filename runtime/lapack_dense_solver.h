#pragma once
// A SUNDIALS direct linear solver on a SUNDenseMatrix whose LU factorisation
// and solves are LAPACK's dgetrf / dgetrs (through LAPACKE). Debian 12's
// libsundials-dev is built without SUNLinSol_LapackDense; this is the same
// thing: the matrix CVODE hands to setup (M = I - gamma J) is factored in
// place, with partial pivoting, and solve applies the factors.
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_nvector.h>

namespace rlfj {

// Free with SUNLinSolFree. y only gives the length.
SUNLinearSolver LapackDenseSolver(N_Vector y, SUNContext ctx);

}  // namespace rlfj
