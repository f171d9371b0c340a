/* The implementer's side of ff_linsol (solver/linsol.h): a generic object { content, ops } whose
 * ops a backend's create function fills, as SUNDIALS' SUNLinearSolver does. The generic layer
 * (linsol.c) checks the arguments and the pattern, keeps the timings and counters, and wraps every
 * backend call in the runtime hooks (core/runtime_private.h); a backend does the numbers only. */
#ifndef FF_LINSOL_IMPL_H
#define FF_LINSOL_IMPL_H

#include "solver/linsol.h"

typedef struct ff_linsol_ops {
  /* Factorise the values val of the pattern: status, *bad_dof and *beta as ff_linsol_factor
   * documents them (the generic layer has set them to FF_LINSOL_OK, -1 and 0). Returns FF_OK or an
   * error code with the backend's message recorded in ctx. */
  int (*factor)(ff_linsol ls, const double *val, int allow_damped, ff_linsol_status *status, int *bad_dof,
                double *beta, ff_ctx *ctx);
  /* x = F^-1 b for the last successful factorisation; x and b may alias. */
  int (*solve)(ff_linsol ls, const double *b, double *x, ff_ctx *ctx);
  /* Free the content (ls itself is freed by the generic layer). */
  void (*destroy)(ff_linsol ls);
} ff_linsol_ops;

struct ff_linsol_private {
  void *content;            /* the backend's own state */
  const ff_linsol_ops *ops; /* filled by the backend's create */
  int n;                    /* rows = columns */
  ff_linsol_storage storage;
  const int *colptr;        /* the caller's pattern (n + 1, colptr[n]) */
  const int *rowind;
  int factored;             /* the last factorisation can be solved with */
  ff_linsol_stats st;       /* the backend fills nnz_factor, flops, ordering, neg_pivots, minor,
                               t_analyse; the generic layer the rest */
};

/* A backend's create: given ls with n, storage and the pattern set (and checked), set ls->content
 * and ls->ops (as soon as the content is allocated, so that on failure ff_linsol_destroy frees
 * whatever it holds), do the symbolic analysis and set the statistics it owns. */
typedef int (*ff_linsol_create_fn)(ff_linsol ls, ff_ctx *ctx);

int ff_linsol_cholmod_create(ff_linsol ls, ff_ctx *ctx);
int ff_linsol_umfpack_create(ff_linsol ls, ff_ctx *ctx);

/* A fill-reducing permutation of the dofs of an upper-triangle pattern whose dofs come in nodes
 * of three (dof d on node d / 3): METIS nested dissection of the node graph, each node p expanded
 * to dofs 3p, 3p+1, 3p+2 (linsol_order.c). perm[k] is the dof eliminated k-th. Returns the
 * permutation (malloc'd), or NULL when n is not a multiple of 3, memory is short or METIS fails:
 * then the backend uses an ordering of its own. */
int *ff_linsol_node_ordering(int n, const int *colptr, const int *rowind);

#endif
