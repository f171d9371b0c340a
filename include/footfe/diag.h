/* Diagnostics for programs beside the solver (benchmarks, stability analyses, tests): the tangent
 * and internal force of a model at a displacement state as a sparse matrix the caller owns, and
 * footfe's sparse direct solvers on such a matrix, by backend name.
 *
 * A thin and stable layer over the library's assembly and linear solvers: what it hands out are
 * copies in plain compressed sparse columns, so the internals behind it may change. Units: the
 * tangent in N/mm, forces in N, displacements in mm. */
#ifndef FOOTFE_DIAG_H
#define FOOTFE_DIAG_H

#include "footfe/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* An n x n sparse matrix in compressed sparse columns; the arrays are malloc'd and belong to
 * whoever holds the struct (ff_csc_free). */
typedef struct ff_csc {
  int n;          /* rows = columns */
  int symmetric;  /* 1: symmetric, only the upper triangle stored (row <= column); 0: every entry */
  int *colptr;    /* n + 1 */
  int *rowind;    /* colptr[n], ascending within each column */
  double *val;    /* colptr[n] */
} ff_csc;

/* Free the arrays and zero the struct (A may be NULL). */
void ff_csc_free(ff_csc *A);
/* y = A x (y of length n, not aliasing x); a symmetric A counts its upper triangle twice. */
void ff_csc_mult(const ff_csc *A, const double *x, double *y);

/* Assembly of a model's tangent: the pattern and each element's place in it are built once, at
 * create; m must stay alive and unchanged (its nodes, elements and materials) until destroy. */
typedef struct ff_diag_assembler_private *ff_diag_assembler;

int ff_diag_assembler_create(const ff_model *m, ff_diag_assembler *a, ff_ctx *ctx);
void ff_diag_assembler_destroy(ff_diag_assembler *a);

/* The state to linearise at. */
typedef struct ff_diag_state {
  const double *u;             /* 3*nnode displacement (mm); NULL: the reference state */
  int nlgeom;                  /* 1: large deformation (as a step with NLGEOM); 0: linear */
  const unsigned char *fixed;  /* 3*nnode, 1 where a dof is prescribed: its row and column are those
                                  of the identity times diag_fixed, as the solver has them; NULL: none */
  double diag_fixed;           /* that diagonal (N/mm); <= 0: the mean diagonal of the free dofs */
  int nthreads;                /* assembly threads; <= 0: the runtime default */
} ff_diag_state;

/* K (symmetric, upper triangle, 3*nnode dofs in node-major order: dof 3 i + k is node i along
 * axis k) and, if fint is not NULL, the internal force fint (3*nnode, N; the residual of a load
 * f is f - fint on the free dofs) at state s. On the first call K must be zeroed ({0}): its arrays
 * are allocated, for the caller to free with ff_csc_free; later calls with the same assembler may
 * pass it again to get only new values. energy (may be NULL): the strain energy (N mm).
 * FF_ERR_NUMERIC naming the element if an element is inverted at s. */
int ff_diag_assemble(ff_diag_assembler a, const ff_diag_state *s, ff_csc *K, double *fint, double *energy,
                     ff_ctx *ctx);

/* A sparse direct solver on the pattern of a matrix, by backend name (README, Linear algebra):
 * "cholmod" (symmetric only: Cholesky, with the damped and LDL' fallbacks) or "umfpack"
 * (symmetric or full: LU). The symbolic analysis is done at create; A's colptr and rowind must
 * stay alive and unchanged until destroy. */
typedef struct ff_linsol_private *ff_diag_linsol;

/* The backends: their number and the name of backend i (NULL out of range). */
int ff_diag_linsol_count(void);
const char *ff_diag_linsol_name(int i);

/* The outcome of a factorisation (values as the solver's own, FF_DIAG_FACTOR_*). */
typedef enum {
  FF_DIAG_FACTOR_OK = 0,         /* factorised exactly (cholmod: A is positive definite) */
  FF_DIAG_FACTOR_INDEFINITE = 1, /* cholmod: not positive definite, factorised by LDL' (inertia known) */
  FF_DIAG_FACTOR_SINGULAR = 2,   /* singular: no usable factor */
  FF_DIAG_FACTOR_DAMPED = 3      /* cholmod: A + beta diag(A) factorised instead */
} ff_diag_factor_status;

typedef struct ff_diag_factor_info {
  ff_diag_factor_status status;
  int bad_dof;     /* singular: the dof of the zero or tiny pivot, -1 if not known */
  double beta;     /* damped: the damping used */
  int neg_pivots;  /* negative pivots of an LDL' factorisation (the inertia of A); -1 if not known */
} ff_diag_factor_info;

typedef struct ff_diag_linsol_stats {
  const char *backend, *ordering;
  double nnz_factor, flops;          /* factor entries, flops of one factorisation */
  double t_analyse, t_factor, t_solve; /* s (factor and solve accumulated) */
  int nfactor;
} ff_diag_linsol_stats;

int ff_diag_linsol_create(const char *backend, const ff_csc *A, ff_diag_linsol *ls, ff_ctx *ctx);
/* Factorise the values val (in A's pattern); allow_damped as in the solver (cholmod only). */
int ff_diag_linsol_factor(ff_diag_linsol ls, const double *val, int allow_damped, ff_diag_factor_info *info,
                          ff_ctx *ctx);
/* x = A^-1 b with the last usable factorisation (x and b may alias). */
int ff_diag_linsol_solve(ff_diag_linsol ls, const double *b, double *x, ff_ctx *ctx);
void ff_diag_linsol_get_stats(ff_diag_linsol ls, ff_diag_linsol_stats *st);
void ff_diag_linsol_destroy(ff_diag_linsol *ls);

#ifdef __cplusplus
}
#endif
#endif
