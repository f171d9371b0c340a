/* The umfpack backend of ff_linsol (see linsol.h): UMFPACK's multifrontal LU with threshold
 * partial pivoting, for any square nonsingular matrix (indefinite, saddle-point, unsymmetric).
 *
 * A symmetric matrix given by its upper triangle is expanded to full storage once per pattern
 * (with a map from each full entry to its upper one, so each factorisation only gathers values)
 * and analysed with UMFPACK's symmetric strategy on the node-graph METIS ordering of cholmod's
 * backend, which UMFPACK keeps as it is while preferring diagonal pivots. A matrix in full storage
 * gets UMFPACK's automatic strategy on METIS. The values are copied at each factorisation, as
 * UMFPACK's iterative refinement (its default, up to 2 steps) reads A again in every solve.
 *
 * The long-index interface (umfpack_dl_*) is used throughout: with int indices UMFPACK's
 * workspace is counted in int units, and the LU of the default foot's tangent at h = 2
 * (241 269 dofs) ran out of them ("out of memory", status -1) with memory to spare. The pattern
 * is therefore always held here as SuiteSparse_long (a copy of a full-storage caller's). */
#include "solver/linsol_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <umfpack.h>

/* A pivot below this fraction of the largest (in U's diagonal) means a singular matrix: the same
 * threshold as cholmod's LDL' applies to its pivots. */
#define FF_UMFPACK_TINY_PIVOT 1e-13

typedef SuiteSparse_long uf_int;

typedef struct umfpack_content {
  uf_int *Ap, *Ai;       /* the full pattern (owned): the caller's, copied, or the expansion */
  uf_int *map;           /* expansion: Ax[k] = val[map[k]] (NULL for a full-storage caller) */
  double *Ax;            /* values of the last factorisation in the full pattern */
  double *w;             /* n: a copy of the right-hand side (UMFPACK's x and b must differ) */
  void *symbolic, *numeric;
  double control[UMFPACK_CONTROL];
  double info[UMFPACK_INFO];
} umfpack_content;

/* Record an UMFPACK failure by what UMFPACK said and return the matching code. */
static int umfpack_failed(ff_ctx *ctx, int line, const char *what, int status) {
  int code = FF_ERR_INTERNAL;
  const char *said = "unexpected status";
  switch (status) {
    case UMFPACK_ERROR_out_of_memory: code = FF_ERR_MEMORY, said = "out of memory"; break;
    case UMFPACK_ERROR_invalid_matrix: said = "invalid matrix"; break;
    case UMFPACK_ERROR_invalid_Symbolic_object: said = "invalid symbolic object"; break;
    case UMFPACK_ERROR_invalid_Numeric_object: said = "invalid numeric object"; break;
    case UMFPACK_ERROR_argument_missing: said = "argument missing"; break;
    case UMFPACK_ERROR_n_nonpositive: said = "matrix size not positive"; break;
    case UMFPACK_ERROR_different_pattern: said = "pattern changed since the analysis"; break;
    case UMFPACK_ERROR_invalid_permutation: said = "invalid permutation"; break;
    case UMFPACK_ERROR_ordering_failed: said = "ordering failed"; break;
    case UMFPACK_ERROR_internal_error: said = "internal error"; break;
    default: break;
  }
  return ff_error(ctx, code, __FILE__, line, "UMFPACK %s failed: %s (status %d)", what, said, status);
}

static void umfpack_destroy(ff_linsol ls) {
  umfpack_content *c = ls->content;
  if (!c) return;
  if (c->numeric) umfpack_dl_free_numeric(&c->numeric);
  if (c->symbolic) umfpack_dl_free_symbolic(&c->symbolic);
  free(c->Ap);
  free(c->Ai);
  free(c->map);
  free(c->Ax);
  free(c->w);
  free(c);
  ls->content = NULL;
}

/* The full pattern of the symmetric matrix whose upper triangle ls holds, rows ascending in each
 * column: column j is the upper column j (rows <= j) followed by row j of the upper columns
 * after j (their rows > j, ascending as those columns are visited in order). */
static int expand_upper(ff_linsol ls, umfpack_content *c, ff_ctx *ctx) {
  int err = FF_OK;
  const int n = ls->n, *up = ls->colptr, *ui = ls->rowind;
  uf_int *next = NULL;
  long nfull = 2L * up[n];
  for (int j = 0; j < n; j++)
    if (up[j + 1] > up[j] && ui[up[j + 1] - 1] == j) nfull--; /* the diagonal, once */
  FF_CALLOC(ctx, c->Ap, n + 1);
  FF_CALLOC(ctx, c->Ai, nfull);
  FF_CALLOC(ctx, c->map, nfull);
  FF_CALLOC(ctx, next, n);
  for (int j = 0; j < n; j++)
    for (int k = up[j]; k < up[j + 1]; k++) {
      c->Ap[j + 1]++;
      if (ui[k] != j) c->Ap[ui[k] + 1]++;
    }
  for (int j = 0; j < n; j++) c->Ap[j + 1] += c->Ap[j];
  for (int j = 0; j < n; j++) next[j] = c->Ap[j];
  for (int j = 0; j < n; j++)
    for (int k = up[j]; k < up[j + 1]; k++) {
      const int i = ui[k];
      c->Ai[next[j]] = i;
      c->map[next[j]++] = k;
      if (i != j) {
        c->Ai[next[i]] = j;
        c->map[next[i]++] = k;
      }
    }
cleanup:
  free(next);
  return err;
}

/* The ordering and strategy UMFPACK used, in words: static strings, as the statistics must outlive
 * the solver (ff_solve reports them after it is gone). */
static const char *ordering_words(double ordering, double strategy) {
  static const char *const words[][2] = {
      {"AMD/COLAMD, unsymmetric strategy", "AMD/COLAMD, symmetric strategy"},
      {"METIS (node graph), unsymmetric strategy", "METIS (node graph), symmetric strategy"},
      {"METIS, unsymmetric strategy", "METIS, symmetric strategy"},
      {"CHOLMOD's choice, unsymmetric strategy", "CHOLMOD's choice, symmetric strategy"},
      {"natural, unsymmetric strategy", "natural, symmetric strategy"},
      {"unknown, unsymmetric strategy", "unknown, symmetric strategy"}};
  int row;
  switch ((int)ordering) {
    case UMFPACK_ORDERING_AMD: row = 0; break;
    case UMFPACK_ORDERING_GIVEN: row = 1; break;
    case UMFPACK_ORDERING_METIS: row = 2; break;
    case UMFPACK_ORDERING_CHOLMOD: row = 3; break;
    case UMFPACK_ORDERING_NONE: row = 4; break;
    default: row = 5; break;
  }
  return words[row][strategy == UMFPACK_STRATEGY_SYMMETRIC];
}

/* The symbolic analysis: the node-graph ordering for a symmetric matrix whose dofs come in
 * threes, UMFPACK's METIS otherwise (and AMD/COLAMD should METIS fail). */
static int analyse(ff_linsol ls, umfpack_content *c, ff_ctx *ctx) {
  const int n = ls->n;
  int status = UMFPACK_ERROR_ordering_failed;
  umfpack_dl_defaults(c->control);
  if (ls->storage == FF_LINSOL_UPPER) {
    c->control[UMFPACK_STRATEGY] = UMFPACK_STRATEGY_SYMMETRIC;
    int *perm = ff_linsol_node_ordering(n, ls->colptr, ls->rowind);
    uf_int *lperm = perm ? malloc(sizeof(uf_int) * (size_t)n) : NULL;
    if (lperm) {
      for (int k = 0; k < n; k++) lperm[k] = perm[k];
      status = (int)umfpack_dl_qsymbolic(n, n, c->Ap, c->Ai, NULL, lperm, &c->symbolic, c->control, c->info);
    }
    free(lperm);
    free(perm);
  }
  if (status != UMFPACK_OK) {
    if (c->symbolic) umfpack_dl_free_symbolic(&c->symbolic);
    c->control[UMFPACK_ORDERING] = UMFPACK_ORDERING_METIS;
    status = (int)umfpack_dl_symbolic(n, n, c->Ap, c->Ai, NULL, &c->symbolic, c->control, c->info);
  }
  if (status == UMFPACK_ERROR_ordering_failed) {
    c->control[UMFPACK_ORDERING] = UMFPACK_ORDERING_AMD;
    status = (int)umfpack_dl_symbolic(n, n, c->Ap, c->Ai, NULL, &c->symbolic, c->control, c->info);
  }
  if (status != UMFPACK_OK) return umfpack_failed(ctx, __LINE__, "analysis", status);
  ls->st.ordering = ordering_words(c->info[UMFPACK_ORDERING_USED], c->info[UMFPACK_STRATEGY_USED]);
  ls->st.flops = c->info[UMFPACK_FLOPS_ESTIMATE];
  ls->st.nnz_factor = c->info[UMFPACK_LNZ_ESTIMATE] + c->info[UMFPACK_UNZ_ESTIMATE] - n;
  return FF_OK;
}

/* The original column of the first pivot of U below the singularity threshold (-1 if none). */
static int tiny_pivot_dof(ff_linsol ls, umfpack_content *c) {
  const int n = ls->n;
  uf_int *Q = malloc(sizeof(uf_int) * (size_t)n), do_recip;
  int bad = -1;
  double *D = malloc(sizeof(double) * (size_t)n);
  if (Q && D &&
      umfpack_dl_get_numeric(NULL, NULL, NULL, NULL, NULL, NULL, NULL, Q, D, &do_recip, NULL, c->numeric) == UMFPACK_OK) {
    double dmax = 0;
    for (int k = 0; k < n; k++) dmax = fmax(dmax, fabs(D[k]));
    for (int k = 0; k < n && bad < 0; k++)
      if (!(fabs(D[k]) > FF_UMFPACK_TINY_PIVOT * dmax)) bad = (int)Q[k];
  }
  free(Q);
  free(D);
  return bad;
}

static int umfpack_factor_values(ff_linsol ls, const double *val, int allow_damped, ff_linsol_status *status,
                                 int *bad_dof, double *beta, ff_ctx *ctx) {
  umfpack_content *c = ls->content;
  const int n = ls->n;
  const uf_int nnz = c->Ap[n];
  if (c->map)
    for (uf_int k = 0; k < nnz; k++) c->Ax[k] = val[c->map[k]];
  else
    memcpy(c->Ax, val, sizeof(double) * (size_t)nnz);
  if (c->numeric) umfpack_dl_free_numeric(&c->numeric);
  const int rc = (int)umfpack_dl_numeric(c->Ap, c->Ai, c->Ax, c->symbolic, &c->numeric, c->control, c->info);
  if (rc < 0) return umfpack_failed(ctx, __LINE__, "factorisation", rc);
  ls->st.flops = c->info[UMFPACK_FLOPS];
  ls->st.nnz_factor = c->info[UMFPACK_LNZ] + c->info[UMFPACK_UNZ] - n;
  /* UMFPACK's rcond is min |u_ii| / max |u_ii| of the (row-scaled) factor; an exactly zero pivot
   * is also its singular-matrix warning. */
  if (rc == UMFPACK_WARNING_singular_matrix || !(c->info[UMFPACK_RCOND] > FF_UMFPACK_TINY_PIVOT)) {
    *status = FF_LINSOL_SINGULAR;
    *bad_dof = tiny_pivot_dof(ls, c);
  }
  return FF_OK;
}

static int umfpack_solve_values(ff_linsol ls, const double *b, double *x, ff_ctx *ctx) {
  umfpack_content *c = ls->content;
  memcpy(c->w, b, sizeof(double) * (size_t)ls->n);
  const int rc = (int)umfpack_dl_solve(UMFPACK_A, c->Ap, c->Ai, c->Ax, x, c->w, c->numeric, c->control, c->info);
  if (rc < 0) return umfpack_failed(ctx, __LINE__, "solve", rc);
  return FF_OK;
}

static const ff_linsol_ops umfpack_ops = {
    .factor = umfpack_factor_values,
    .solve = umfpack_solve_values,
    .destroy = umfpack_destroy,
};

int ff_linsol_umfpack_create(ff_linsol ls, ff_ctx *ctx) {
  int err = FF_OK;
  umfpack_content *c;
  FF_CALLOC(ctx, c, 1);
  ls->content = c;
  ls->ops = &umfpack_ops;
  ls->st.neg_pivots = -1; /* LU does not give the inertia */
  if (ls->storage == FF_LINSOL_UPPER) {
    FF_TRY(expand_upper(ls, c, ctx));
  } else {
    const int n = ls->n, nnz = ls->colptr[n];
    FF_CALLOC(ctx, c->Ap, n + 1);
    FF_CALLOC(ctx, c->Ai, nnz);
    for (int j = 0; j <= n; j++) c->Ap[j] = ls->colptr[j];
    for (int k = 0; k < nnz; k++) c->Ai[k] = ls->rowind[k];
  }
  FF_CALLOC(ctx, c->Ax, c->Ap[ls->n]);
  FF_CALLOC(ctx, c->w, ls->n);
  FF_TRY(analyse(ls, c, ctx));
cleanup:
  return err;
}
