/* Sparse direct linear solver: one interface, several backends behind an ops table (the
 * implementer's side is solver/linsol_impl.h; CHOLMOD and UMFPACK appear only in the backends).
 *
 *   cholmod  symmetric matrices (upper triangle): supernodal Cholesky on a METIS ordering of the
 *            node graph; for a matrix that is not positive definite a damped Cholesky of
 *            A + beta diag(A) on request, or the exact simplicial LDL' of the same ordering
 *            (above 20 000 dofs UMFPACK's LU instead)
 *   umfpack  any square matrix, symmetric (upper triangle, expanded inside) or full: LU with
 *            threshold partial pivoting, e.g. for indefinite, saddle-point or unsymmetric systems
 *
 * For every backend the symbolic analysis (fill-reducing ordering, factor structure) is done once
 * per pattern, at create, and reused by every numerical factorisation; a (numerically) singular
 * matrix is reported as such through the status, not as an error. Errors (FF_ERR_*) are what the
 * backend library reported: out of memory, a matrix too large for its integers, invalid input.
 * Nothing here changes the process (allocators, BLAS threads, OpenMP) unless the host asked for it
 * with ff_runtime_tune (footfe/runtime.h). */
#ifndef FF_LINSOL_H
#define FF_LINSOL_H

#include "footfe/core.h"

typedef struct ff_linsol_private *ff_linsol;

typedef enum {
  FF_LINSOL_OK = 0,        /* factorised exactly by the backend's first method: cholmod's supernodal
                              Cholesky (so A is positive definite), umfpack's LU (any nonsingular A) */
  FF_LINSOL_INDEFINITE = 1,/* not positive definite: factorised by LDL' instead (cholmod; above 20 000
                              dofs by UMFPACK's LU, the inertia then unknown) */
  FF_LINSOL_SINGULAR = 2,  /* singular (zero or tiny pivot at dof *bad_dof, -1 if unknown): no usable factor */
  FF_LINSOL_DAMPED = 3     /* not positive definite: A + beta diag(A) factorised by Cholesky instead (cholmod) */
} ff_linsol_status;

/* How the pattern is stored: the upper triangle of a symmetric matrix (row <= column), or every
 * entry of a general one. */
typedef enum { FF_LINSOL_UPPER = 0, FF_LINSOL_FULL = 1 } ff_linsol_storage;

/* The statistics; backend and ordering are static strings (they outlive the solver). */
typedef struct ff_linsol_stats {
  const char *backend; /* "cholmod", "umfpack" */
  double nnz_factor;   /* entries of the factor (L; L and U for LU) */
  double flops;        /* flops of one factorisation (the backend's count; an estimate before the first) */
  double t_analyse;    /* s */
  double t_factor;     /* s, accumulated */
  double t_solve;      /* s, accumulated */
  int nfactor;         /* factorisations done */
  int neg_pivots;      /* negative pivots of the last LDL' factorisation (its inertia); -1: not known (LU) */
  int minor;           /* dof (original numbering) where the last failed Cholesky stopped, -1 if none */
  const char *ordering;/* ordering chosen */
} ff_linsol_stats;

/* The cholmod backend on an n x n symmetric matrix given by its upper triangle in CSC
 * (colptr[n+1], rowind sorted within each column). The arrays must stay alive as long as the
 * solver; values are passed to each factorisation. */
int ff_linsol_create(int n, const int *colptr, const int *rowind, ff_linsol *ls, ff_ctx *ctx);
/* The backend called `backend` (NULL: "cholmod") on a matrix stored as `storage`, the same
 * arrays as above (for FF_LINSOL_FULL every entry, rows sorted within each column). FF_ERR_INPUT
 * for an unknown name, a storage the backend does not take or a malformed pattern. */
int ff_linsol_create_by_name(const char *backend, ff_linsol_storage storage, int n, const int *colptr,
                             const int *rowind, ff_linsol *ls, ff_ctx *ctx);
/* Factorise A (values val, in the order of rowind). cholmod: supernodal Cholesky; if A is not
 * positive definite and allow_damped is set, A + beta diag(A) is tried by supernodal Cholesky for
 * beta = 1e-6, 1e-4, 1e-2, 1 (a Levenberg-Marquardt step, damped relative to each dof's own
 * stiffness so soft tissue next to bone is not swamped, as a scalar shift would); otherwise, or
 * if that fails, the exact but slower simplicial LDL' (above 20 000 dofs UMFPACK's multifrontal LU,
 * far faster there). umfpack: LU of A whatever allow_damped.
 * *beta receives the damping used (0 if none). */
int ff_linsol_factor(ff_linsol ls, const double *val, int allow_damped, ff_linsol_status *status, int *bad_dof,
                     double *beta, ff_ctx *ctx);
/* x = F^-1 b with F the last factorisation (A, or A + beta diag(A) after FF_LINSOL_DAMPED; x and b
 * may alias). FF_ERR_INTERNAL if there is no usable factorisation. */
int ff_linsol_solve(ff_linsol ls, const double *b, double *x, ff_ctx *ctx);
const ff_linsol_stats *ff_linsol_get_stats(ff_linsol ls);
void ff_linsol_destroy(ff_linsol *ls);

/* The registered backends, for a caller that offers the choice or tests them all: their number,
 * the name of backend i (NULL out of range), and whether backend i takes a storage. */
int ff_linsol_backend_count(void);
const char *ff_linsol_backend_name(int i);
int ff_linsol_backend_takes(int i, ff_linsol_storage storage);

#endif
