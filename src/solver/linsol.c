/* The generic linear solver (see linsol.h and linsol_impl.h): the registry of backends, the checks
 * every backend relies on, the counters and timings, and the runtime hooks around each call. */
#include "solver/linsol_impl.h"

#include <stdlib.h>
#include <string.h>

#include "core/runtime_private.h"

static const struct {
  const char *name;
  unsigned storages; /* bit s set: takes ff_linsol_storage s */
  ff_linsol_create_fn create;
} backends[] = {
    {"cholmod", 1u << FF_LINSOL_UPPER, ff_linsol_cholmod_create},
    {"umfpack", 1u << FF_LINSOL_UPPER | 1u << FF_LINSOL_FULL, ff_linsol_umfpack_create},
};
enum { NBACKEND = (int)(sizeof(backends) / sizeof(backends[0])) };

int ff_linsol_backend_count(void) { return NBACKEND; }

const char *ff_linsol_backend_name(int i) { return i >= 0 && i < NBACKEND ? backends[i].name : NULL; }

int ff_linsol_backend_takes(int i, ff_linsol_storage storage) {
  return i >= 0 && i < NBACKEND && (backends[i].storages >> storage & 1u);
}

static int find_backend(const char *name, ff_ctx *ctx) {
  for (int i = 0; i < NBACKEND; i++)
    if (ff_strcasecmp(backends[i].name, name) == 0) return i;
  char list[256] = "";
  for (int i = 0; i < NBACKEND; i++) {
    strncat(list, i ? ", " : "", sizeof(list) - strlen(list) - 1);
    strncat(list, backends[i].name, sizeof(list) - strlen(list) - 1);
  }
  ff_error(ctx, FF_ERR_INPUT, __FILE__, __LINE__, "unknown linear solver '%s' (expected one of: %s)", name, list);
  return -1;
}

/* The pattern must be what every backend assumes: column pointers that start at 0 and never
 * decrease, row indices in range and strictly ascending within a column, only rows <= the column
 * for the upper triangle. */
static int check_pattern(int n, ff_linsol_storage storage, const int *colptr, const int *rowind, ff_ctx *ctx) {
  if (n <= 0 || !colptr || !rowind || colptr[0] != 0)
    return ff_error(ctx, FF_ERR_INPUT, __FILE__, __LINE__, "linear solver: empty or malformed matrix (n = %d)", n);
  for (int j = 0; j < n; j++) {
    if (colptr[j + 1] < colptr[j])
      return ff_error(ctx, FF_ERR_INPUT, __FILE__, __LINE__, "linear solver: column pointers decrease at column %d", j);
    const int last = storage == FF_LINSOL_UPPER ? j : n - 1;
    for (int k = colptr[j]; k < colptr[j + 1]; k++) {
      const int i = rowind[k];
      if (i < 0 || i > last || (k > colptr[j] && i <= rowind[k - 1]))
        return ff_error(ctx, FF_ERR_INPUT, __FILE__, __LINE__,
                        "linear solver: row %d of column %d is out of range, out of order or repeated%s", i, j,
                        storage == FF_LINSOL_UPPER ? " (upper triangle: rows 0 to the column)" : "");
    }
  }
  return FF_OK;
}

int ff_linsol_create_by_name(const char *backend, ff_linsol_storage storage, int n, const int *colptr,
                             const int *rowind, ff_linsol *out, ff_ctx *ctx) {
  int err = FF_OK;
  struct ff_linsol_private *ls = NULL;
  *out = NULL;
  const int b = find_backend(backend ? backend : "cholmod", ctx);
  if (b < 0) return FF_ERR_INPUT;
  FF_CHECK(ctx, storage == FF_LINSOL_UPPER || storage == FF_LINSOL_FULL, FF_ERR_INPUT,
           "linear solver: unknown storage kind %d", (int)storage);
  FF_CHECK(ctx, ff_linsol_backend_takes(b, storage), FF_ERR_INPUT,
           "linear solver %s takes symmetric matrices by their upper triangle only, not full storage",
           backends[b].name);
  FF_TRY(check_pattern(n, storage, colptr, rowind, ctx));
  FF_CALLOC(ctx, ls, 1);
  ls->n = n;
  ls->storage = storage;
  ls->colptr = colptr;
  ls->rowind = rowind;
  ls->st.backend = backends[b].name;
  ls->st.minor = -1;
  ls->st.ordering = "";
  double t0 = ff_wtime();
  FF_TRY(backends[b].create(ls, ctx));
  ls->st.t_analyse = ff_wtime() - t0;
  *out = ls;
cleanup:
  if (err && ls) ff_linsol_destroy(&ls);
  return err;
}

int ff_linsol_create(int n, const int *colptr, const int *rowind, ff_linsol *ls, ff_ctx *ctx) {
  return ff_linsol_create_by_name("cholmod", FF_LINSOL_UPPER, n, colptr, rowind, ls, ctx);
}

int ff_linsol_factor(ff_linsol ls, const double *val, int allow_damped, ff_linsol_status *status, int *bad_dof,
                     double *beta, ff_ctx *ctx) {
  *status = FF_LINSOL_OK;
  *bad_dof = -1;
  *beta = 0;
  ls->factored = 0;
  ff_runtime_section rs;
  ff_runtime_solver_enter(ls->st.flops, &rs);
  double t0 = ff_wtime();
  int err = ls->ops->factor(ls, val, allow_damped, status, bad_dof, beta, ctx);
  if (err == FF_OK) {
    ls->st.t_factor += ff_wtime() - t0;
    ls->st.nfactor++;
    ls->factored = *status != FF_LINSOL_SINGULAR;
  }
  ff_runtime_solver_leave(&rs);
  return err;
}

int ff_linsol_solve(ff_linsol ls, const double *b, double *x, ff_ctx *ctx) {
  if (!ls->factored)
    return ff_error(ctx, FF_ERR_INTERNAL, __FILE__, __LINE__,
                    "linear solver %s: solve without a usable factorisation (none yet, singular, or failed)",
                    ls->st.backend);
  ff_runtime_section rs;
  ff_runtime_solver_enter(ls->st.flops, &rs);
  double t0 = ff_wtime();
  int err = ls->ops->solve(ls, b, x, ctx);
  ls->st.t_solve += ff_wtime() - t0;
  ff_runtime_solver_leave(&rs);
  return err;
}

const ff_linsol_stats *ff_linsol_get_stats(ff_linsol ls) { return &ls->st; }

void ff_linsol_destroy(ff_linsol *p) {
  if (!p || !*p) return;
  struct ff_linsol_private *ls = *p;
  if (ls->ops) ls->ops->destroy(ls);
  free(ls);
  *p = NULL;
}
