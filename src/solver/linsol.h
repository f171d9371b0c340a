/* Sparse symmetric linear solver: a small wrapper around CHOLMOD (the only file that includes
 * it is linsol.c). The symbolic analysis (fill-reducing ordering, supernodal structure) is done
 * once per pattern and reused by every numerical factorisation. If the matrix is not positive
 * definite, the wrapper falls back to a simplicial LDL' factorisation of the same ordering and
 * says so through status; a (numerically) singular matrix is reported as such. */
#ifndef FF_LINSOL_H
#define FF_LINSOL_H

#include "footfe/core.h"

typedef struct ff_linsol_private *ff_linsol;

typedef enum {
  FF_LINSOL_OK = 0,        /* factorised by supernodal Cholesky */
  FF_LINSOL_INDEFINITE = 1,/* not positive definite: factorised by LDL' instead */
  FF_LINSOL_SINGULAR = 2,  /* singular (zero or tiny pivot at dof *bad_dof): no factor */
  FF_LINSOL_DAMPED = 3     /* not positive definite: A + beta diag(A) factorised by Cholesky instead */
} ff_linsol_status;

typedef struct ff_linsol_stats {
  double nnz_factor;   /* entries of L */
  double flops;        /* flops of one Cholesky factorisation (CHOLMOD's count) */
  double t_analyse;    /* s */
  double t_factor;     /* s, accumulated */
  double t_solve;      /* s, accumulated */
  int nfactor;         /* factorisations done */
  int neg_pivots;      /* negative pivots of the last LDL' factorisation (its inertia) */
  int minor;           /* dof (original numbering) where the last failed Cholesky stopped, -1 if none */
  const char *ordering;/* ordering chosen */
} ff_linsol_stats;

/* n x n symmetric matrix given by its upper triangle in CSC (colptr[n+1], rowind sorted). The
 * arrays must stay alive as long as the solver; values are passed to each factorisation. */
int ff_linsol_create(int n, const int *colptr, const int *rowind, ff_linsol *ls, ff_ctx *ctx);
/* Factorise A (values val): supernodal Cholesky. If A is not positive definite and allow_damped
 * is set, A + beta diag(A) is tried by supernodal Cholesky for beta = 1e-6, 1e-4, 1e-2, 1 (a
 * Levenberg-Marquardt step, damped relative to each dof's own stiffness so soft tissue next to
 * bone is not swamped, as a scalar shift would); otherwise, or if that fails, the exact but
 * slower simplicial LDL'. *beta receives the damping used (0 if none). */
int ff_linsol_factor(ff_linsol ls, const double *val, int allow_damped, ff_linsol_status *status, int *bad_dof,
                     double *beta, ff_ctx *ctx);
/* x = A^-1 b (x and b may alias). */
int ff_linsol_solve(ff_linsol ls, const double *b, double *x, ff_ctx *ctx);
const ff_linsol_stats *ff_linsol_get_stats(ff_linsol ls);
void ff_linsol_destroy(ff_linsol *ls);

/* Stop OpenBLAS's worker threads, if the BLAS is OpenBLAS (looked up at run time). Its workers
 * wait for work by spinning on sched_yield for about 0.1 s (2^28 cycles) after they start and
 * after each threaded call, and on a 2-core machine that spinning takes a core from the OpenMP
 * assembly that follows: measured on the 1k cantilever of ffbench, the spinning worker got 100
 * of the 150 ms the solve took, while the assembly ran at half speed on the other core.
 * OpenBLAS starts the workers again at the next call that wants them (a pthread_create, tens
 * of microseconds). ff_linsol_factor and ff_linsol_solve call this when they are done; the
 * command-line program calls it once at start, as the pool is started when OpenBLAS loads.
 * Not to be called while another thread of the process is inside a BLAS call: a program that
 * calls BLAS from threads of its own while footfe factorises should set OPENBLAS_NUM_THREADS=1. */
void ff_linsol_park_blas(void);

#endif
