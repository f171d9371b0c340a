/* The diagnostic API (footfe/diag.h): copies out of ff_system_create / ff_system_assemble, and the
 * linear solvers of solver/linsol.h under public names. */
#include "footfe/diag.h"

#include <stdlib.h>
#include <string.h>

#include "assembly/assembly.h"
#include "solver/linsol.h"

_Static_assert(FF_DIAG_FACTOR_OK == (int)FF_LINSOL_OK && FF_DIAG_FACTOR_INDEFINITE == (int)FF_LINSOL_INDEFINITE &&
                   FF_DIAG_FACTOR_SINGULAR == (int)FF_LINSOL_SINGULAR && FF_DIAG_FACTOR_DAMPED == (int)FF_LINSOL_DAMPED,
               "the public factorisation outcomes are the solver's");

void ff_csc_free(ff_csc *A) {
  if (!A) return;
  free(A->colptr);
  free(A->rowind);
  free(A->val);
  memset(A, 0, sizeof(*A));
}

void ff_csc_mult(const ff_csc *A, const double *x, double *y) {
  memset(y, 0, sizeof(double) * (size_t)A->n);
  for (int j = 0; j < A->n; j++)
    for (int p = A->colptr[j]; p < A->colptr[j + 1]; p++) {
      const int i = A->rowind[p];
      y[i] += A->val[p] * x[j];
      if (A->symmetric && i != j) y[j] += A->val[p] * x[i];
    }
}

struct ff_diag_assembler_private {
  const ff_model *m;
  ff_system S;
  double *zero_u;        /* 3*nnode zeros, for u = NULL */
  unsigned char *nofix;  /* 3*nnode zeros, for fixed = NULL */
  double *fint;          /* scratch for fint = NULL */
};

int ff_diag_assembler_create(const ff_model *m, ff_diag_assembler *out, ff_ctx *ctx) {
  int err = FF_OK;
  struct ff_diag_assembler_private *a = NULL;
  *out = NULL;
  FF_CALLOC(ctx, a, 1);
  a->m = m;
  FF_TRY(ff_system_create(m, &a->S, ctx));
  FF_CALLOC(ctx, a->zero_u, a->S.n);
  FF_CALLOC(ctx, a->nofix, a->S.n);
  FF_CALLOC(ctx, a->fint, a->S.n);
  *out = a;
  a = NULL;
cleanup:
  ff_diag_assembler_destroy(&a);
  return err;
}

void ff_diag_assembler_destroy(ff_diag_assembler *p) {
  if (!p || !*p) return;
  struct ff_diag_assembler_private *a = *p;
  ff_system_destroy(&a->S);
  free(a->zero_u);
  free(a->nofix);
  free(a->fint);
  free(a);
  *p = NULL;
}

/* K's arrays for the assembler's pattern: allocated and the pattern copied on the first call,
 * checked to be that pattern's size on later ones. */
static int prepare_matrix(const ff_system *S, ff_csc *K, ff_ctx *ctx) {
  int err = FF_OK;
  const size_t nnz = (size_t)S->colptr[S->n];
  if (K->colptr) {
    FF_CHECK(ctx, K->n == S->n && K->symmetric && K->val && K->colptr[K->n] == S->colptr[S->n], FF_ERR_INPUT,
             "ff_diag_assemble: the matrix passed holds another pattern (n = %d, expected %d)", K->n, S->n);
    return FF_OK;
  }
  K->n = S->n;
  K->symmetric = 1;
  FF_CALLOC(ctx, K->colptr, S->n + 1);
  FF_CALLOC(ctx, K->rowind, nnz);
  FF_CALLOC(ctx, K->val, nnz);
  memcpy(K->colptr, S->colptr, sizeof(int) * ((size_t)S->n + 1));
  memcpy(K->rowind, S->rowind, sizeof(int) * nnz);
cleanup:
  if (err && !K->val) ff_csc_free(K);
  return err;
}

int ff_diag_assemble(ff_diag_assembler a, const ff_diag_state *s, ff_csc *K, double *fint, double *energy,
                     ff_ctx *ctx) {
  int err = FF_OK;
  FF_TRY(prepare_matrix(&a->S, K, ctx));
  ff_assembly_args args = {.u = s->u ? s->u : a->zero_u,
                           .nlgeom = s->nlgeom,
                           .want_K = 1,
                           .fixed = s->fixed ? s->fixed : a->nofix,
                           .diag_fixed = s->diag_fixed,
                           .fint = fint ? fint : a->fint,
                           .nthreads = s->nthreads};
  double e = 0;
  int bad = -1;
  int rc = ff_system_assemble(&a->S, a->m, &args, &e, &bad);
  if (rc == FF_ERR_NUMERIC) {
    const ff_model *m = a->m;
    FF_RAISE(ctx, FF_ERR_NUMERIC, "ff_diag_assemble: %s element %d is inverted at this state",
             bad < m->nhex ? "hex8" : "rod", bad < m->nhex ? m->hex_id[bad] : m->rod_id[bad - m->nhex]);
  }
  FF_TRY(rc);
  memcpy(K->val, a->S.val, sizeof(double) * (size_t)a->S.colptr[a->S.n]);
  if (energy) *energy = e;
cleanup:
  return err;
}

int ff_diag_linsol_count(void) { return ff_linsol_backend_count(); }

const char *ff_diag_linsol_name(int i) { return ff_linsol_backend_name(i); }

int ff_diag_linsol_create(const char *backend, const ff_csc *A, ff_diag_linsol *ls, ff_ctx *ctx) {
  return ff_linsol_create_by_name(backend, A->symmetric ? FF_LINSOL_UPPER : FF_LINSOL_FULL, A->n, A->colptr,
                                  A->rowind, ls, ctx);
}

int ff_diag_linsol_factor(ff_diag_linsol ls, const double *val, int allow_damped, ff_diag_factor_info *info,
                          ff_ctx *ctx) {
  ff_linsol_status st = FF_LINSOL_OK;
  int bad = -1;
  double beta = 0;
  int err = ff_linsol_factor(ls, val, allow_damped, &st, &bad, &beta, ctx);
  const ff_linsol_stats *s = ff_linsol_get_stats(ls);
  info->status = (int)st;
  info->bad_dof = bad;
  info->beta = beta;
  info->neg_pivots = st == FF_LINSOL_INDEFINITE ? s->neg_pivots : st == FF_LINSOL_OK && s->neg_pivots >= 0 ? 0 : -1;
  return err;
}

int ff_diag_linsol_solve(ff_diag_linsol ls, const double *b, double *x, ff_ctx *ctx) {
  return ff_linsol_solve(ls, b, x, ctx);
}

void ff_diag_linsol_get_stats(ff_diag_linsol ls, ff_diag_linsol_stats *out) {
  const ff_linsol_stats *s = ff_linsol_get_stats(ls);
  *out = (ff_diag_linsol_stats){.backend = s->backend,
                                .ordering = s->ordering,
                                .nnz_factor = s->nnz_factor,
                                .flops = s->flops,
                                .t_analyse = s->t_analyse,
                                .t_factor = s->t_factor,
                                .t_solve = s->t_solve,
                                .nfactor = s->nfactor};
}

void ff_diag_linsol_destroy(ff_diag_linsol *ls) { ff_linsol_destroy(ls); }
