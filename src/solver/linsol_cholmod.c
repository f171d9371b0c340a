/* The cholmod backend of ff_linsol (see linsol.h): supernodal Cholesky on the node-graph METIS
 * ordering, a damped Cholesky or the simplicial LDL' of the same ordering for a matrix that is not
 * positive definite, and singularity detected from the pivots. */
#include "solver/linsol_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cholmod.h>

/* Systems up to this many dofs count as small (supernode amalgamation, see set_amalgamation). */
#define FF_SMALL_SYSTEM 15000
/* An indefinite matrix of more dofs than this is factorised by UMFPACK's multifrontal LU instead
 * of the simplicial LDL' (factor_indefinite). */
#define FF_LDL_SIMPLICIAL_MAX 20000

typedef struct cholmod_content {
  cholmod_common cm;
  cholmod_sparse A;     /* header only: arrays belong to the caller */
  cholmod_factor *L;    /* supernodal LL' */
  cholmod_factor *Ldl;  /* simplicial LDL' fallback, analysed on first need */
  int *perm;            /* the node-graph METIS ordering given to CHOLMOD (NULL: CHOLMOD's own) */
  int use_ldl;          /* the last factorisation is Ldl */
  int damped;           /* the last factorisation is of S (A + beta diag A) S, S = diag(A)^-1/2 */
  double *scale;        /* n: S */
  double *sval;         /* nnz: values of S A S */
  cholmod_dense *B;     /* work vector */
  ff_linsol lu;         /* umfpack on the same pattern: the indefinite fallback of large systems */
  int use_lu;           /* the last factorisation is lu's */
  int lu_failed;        /* umfpack could not factorise (memory): the LDL' from then on */
} cholmod_content;

static const char *ordering_name(int ord) {
  switch (ord) {
    case CHOLMOD_GIVEN: return "given";
    case CHOLMOD_NATURAL: return "natural";
    case CHOLMOD_AMD: return "AMD";
    case CHOLMOD_METIS: return "METIS";
    case CHOLMOD_NESDIS: return "NESDIS";
    case CHOLMOD_COLAMD: return "COLAMD";
    default: return "unknown";
  }
}

/* Record a CHOLMOD failure by what CHOLMOD said (cm->status) and return the matching code. */
static int cholmod_failed(ff_ctx *ctx, int line, const char *what, int status) {
  int code = FF_ERR_INTERNAL;
  const char *said = "unexpected status";
  switch (status) {
    case CHOLMOD_OUT_OF_MEMORY: code = FF_ERR_MEMORY, said = "out of memory"; break;
    case CHOLMOD_TOO_LARGE: code = FF_ERR_MEMORY, said = "problem too large (its sizes overflow CHOLMOD's integers)"; break;
    case CHOLMOD_INVALID: said = "invalid input"; break;
    case CHOLMOD_NOT_INSTALLED: said = "method not installed"; break;
    case CHOLMOD_GPU_PROBLEM: said = "GPU failure"; break;
    case CHOLMOD_NOT_POSDEF: said = "matrix not positive definite"; break;
    default: break;
  }
  return ff_error(ctx, code, __FILE__, line, "CHOLMOD %s failed: %s (status %d)", what, said, status);
}

static void cholmod_destroy(ff_linsol ls) {
  cholmod_content *c = ls->content;
  if (!c) return;
  if (c->L) cholmod_free_factor(&c->L, &c->cm);
  if (c->Ldl) cholmod_free_factor(&c->Ldl, &c->cm);
  if (c->lu) ff_linsol_destroy(&c->lu);
  if (c->B) cholmod_free_dense(&c->B, &c->cm);
  free(c->perm);
  free(c->scale);
  free(c->sval);
  cholmod_finish(&c->cm);
  free(c);
  ls->content = NULL;
}

/* Relaxed supernode amalgamation twice CHOLMOD's default (nrelax 4/16/48, zrelax 0.8/0.1/0.05):
 * bigger dense blocks for BLAS at the price of a few explicit zeros. Measured with one thread on
 * footfe tangents: 15 % faster factorisation on the 8k cantilever of ffbench, 7 % on the 27k one,
 * 20 % on the standing foot at h = 4, the same at h = 2. Small systems, whose supernodes are all
 * small and whose factorisation is dominated by the cost of each BLAS call, amalgamate eight times
 * as much (nrelax 32/128/512, zrelax 0.9/0.4/0.3): repeated factorisations of the 1k cantilever's
 * tangent 25 -> 20.4 ms (both in two runs of 25); on the 8k one it makes no difference repeated
 * and costs memory the first time. */
static void set_amalgamation(cholmod_common *cm, int n) {
  const int small = n <= FF_SMALL_SYSTEM;
  cm->nrelax[0] = small ? 32 : 8;
  cm->nrelax[1] = small ? 128 : 32;
  cm->nrelax[2] = small ? 512 : 128;
  cm->zrelax[0] = small ? 0.9 : 0.8;
  cm->zrelax[1] = small ? 0.4 : 0.2;
  cm->zrelax[2] = small ? 0.3 : 0.1;
}

/* The supernodal analysis on the node-graph METIS ordering; should that fail (a pattern not in
 * 3-dof blocks, METIS missing), CHOLMOD's default choice. */
static int analyse(ff_linsol ls, cholmod_content *c, ff_ctx *ctx) {
  c->perm = ff_linsol_node_ordering(ls->n, ls->colptr, ls->rowind);
  if (c->perm) {
    c->cm.nmethods = 1;
    c->cm.method[0].ordering = CHOLMOD_GIVEN;
    c->L = cholmod_analyze_p(&c->A, c->perm, NULL, 0, &c->cm);
    if (!c->L) {
      free(c->perm);
      c->perm = NULL;
    }
  }
  if (!c->L) {
    c->cm.nmethods = 0;
    c->cm.status = CHOLMOD_OK;
    c->L = cholmod_analyze(&c->A, &c->cm);
    if (!c->L) return cholmod_failed(ctx, __LINE__, "analysis", c->cm.status);
  }
  ls->st.flops = c->cm.fl; /* of the analysis kept: the last one */
  ls->st.nnz_factor = c->cm.lnz;
  ls->st.ordering = c->perm ? "METIS (node graph)" : ordering_name(c->L->ordering);
  return FF_OK;
}

/* Supernodal Cholesky of A + beta diag(A) through the symmetric scaling S A S + beta I.
 * FF_ERR_NUMERIC (no message) when no beta up to 1 gives a positive definite matrix. */
static int factor_damped(ff_linsol ls, cholmod_content *c, const double *val, double *beta_used, ff_ctx *ctx) {
  const int n = ls->n;
  const int *Ap = ls->colptr, *Ai = ls->rowind;
  if (!c->scale) c->scale = malloc(sizeof(double) * (size_t)n);
  if (!c->sval) c->sval = malloc(sizeof(double) * (size_t)Ap[n]);
  if (!c->scale || !c->sval)
    return ff_error(ctx, FF_ERR_MEMORY, __FILE__, __LINE__, "out of memory (damped factorisation)");
  double dmean = 0;
  for (int j = 0; j < n; j++) dmean += fabs(val[Ap[j + 1] - 1]);
  dmean = n ? dmean / n : 1.0;
  for (int j = 0; j < n; j++) {
    double d = fabs(val[Ap[j + 1] - 1]); /* the diagonal is the last entry of each column */
    c->scale[j] = 1.0 / sqrt(d > 1e-12 * dmean ? d : dmean);
  }
  for (int j = 0; j < n; j++)
    for (int p = Ap[j]; p < Ap[j + 1]; p++) c->sval[p] = val[p] * c->scale[Ai[p]] * c->scale[j];
  c->A.x = c->sval;
  int err = FF_ERR_NUMERIC;
  for (double f = 1e-6; f <= 1.0; f *= 100) {
    double beta[2] = {f, 0};
    cholmod_factorize_p(&c->A, beta, NULL, 0, c->L, &c->cm);
    if (c->cm.status == CHOLMOD_OK) {
      c->damped = 1;
      *beta_used = f;
      err = FF_OK;
      break;
    }
    if (c->cm.status < CHOLMOD_OK) {
      err = cholmod_failed(ctx, __LINE__, "damped factorisation", c->cm.status);
      break;
    }
  }
  c->A.x = (void *)val;
  return err;
}

/* Not positive definite: slack rods, a softening law or an instability. LDL' without pivoting on
 * the same fill-reducing ordering handles indefinite but nonsingular matrices; a zero or tiny
 * pivot means a singular one (e.g. an unconstrained rigid-body mode). */
static int factor_ldl(ff_linsol ls, cholmod_content *c, ff_linsol_status *status, int *bad_dof, ff_ctx *ctx) {
  if (!c->Ldl) {
    int save = c->cm.supernodal;
    c->cm.supernodal = CHOLMOD_SIMPLICIAL;
    c->cm.final_ll = 0;
    c->A.xtype = CHOLMOD_PATTERN;
    c->Ldl = cholmod_analyze_p(&c->A, c->perm, NULL, 0, &c->cm); /* the same ordering */
    c->A.xtype = CHOLMOD_REAL;
    c->cm.supernodal = save;
    c->cm.final_ll = 1;
    if (!c->Ldl) return cholmod_failed(ctx, __LINE__, "LDL' analysis", c->cm.status);
  }
  c->cm.final_ll = 0;
  c->cm.quick_return_if_not_posdef = 0;
  cholmod_factorize(&c->A, c->Ldl, &c->cm);
  c->cm.final_ll = 1;
  c->cm.quick_return_if_not_posdef = 1;
  if (c->cm.status < CHOLMOD_OK) return cholmod_failed(ctx, __LINE__, "LDL' factorisation", c->cm.status);
  c->use_ldl = 1;
  *status = FF_LINSOL_INDEFINITE;
  const int *Lp = c->Ldl->p;
  const double *Lx = c->Ldl->x;
  const int *perm = c->Ldl->Perm;
  double dmax = 0;
  ls->st.neg_pivots = 0;
  for (int j = 0; j < ls->n; j++) {
    double d = fabs(Lx[Lp[j]]);
    if (d > dmax) dmax = d;
    ls->st.neg_pivots += Lx[Lp[j]] < 0;
  }
  for (int j = 0; j < ls->n; j++) {
    double d = fabs(Lx[Lp[j]]);
    if (!(d > 1e-13 * dmax)) {
      *status = FF_LINSOL_SINGULAR;
      *bad_dof = perm ? perm[j] : j;
      break;
    }
  }
  return FF_OK;
}

/* The exact factorisation of an indefinite matrix. Small systems: the simplicial LDL' (which gives
 * the inertia). Large ones: UMFPACK's LU on the same pattern (analysed on first need), whose
 * frontal matrices go through dense BLAS where the simplicial factorisation works column by
 * column: measured on heel strike's tangents, at h = 2 (241 269 dofs) the LDL' took 6-8 minutes
 * where the supernodal Cholesky takes 20 s (README.md, "Linear algebra"). The inertia is then
 * not known. */
static int factor_indefinite(ff_linsol ls, cholmod_content *c, const double *val, ff_linsol_status *status,
                             int *bad_dof, ff_ctx *ctx) {
  if (ls->n <= FF_LDL_SIMPLICIAL_MAX || c->lu_failed) return factor_ldl(ls, c, status, bad_dof, ctx);
  int err = FF_OK;
  ff_linsol_status st = FF_LINSOL_OK;
  double beta;
  if (!c->lu) err = ff_linsol_create_by_name("umfpack", FF_LINSOL_UPPER, ls->n, ls->colptr, ls->rowind, &c->lu, ctx);
  if (!err) err = ff_linsol_factor(c->lu, val, 0, &st, bad_dof, &beta, ctx);
  if (err == FF_ERR_MEMORY) {
    /* Should UMFPACK run out of memory on the largest tangents (its int version ran out of its
     * integers on push-off at h = 2; the long one, used now, did not): the LDL', slow but within
     * CHOLMOD's own memory, from then on. */
    ff_log(ctx, FF_LOG_WARN, "LU of the indefinite tangent failed (%s): using the simplicial LDL' instead",
           ctx->err_msg);
    ff_error_clear(ctx);
    ff_linsol_destroy(&c->lu);
    c->lu_failed = 1;
    return factor_ldl(ls, c, status, bad_dof, ctx);
  }
  FF_TRY(err);
  *status = st == FF_LINSOL_SINGULAR ? FF_LINSOL_SINGULAR : FF_LINSOL_INDEFINITE;
  c->use_lu = st != FF_LINSOL_SINGULAR;
  ls->st.neg_pivots = -1;
cleanup:
  return err;
}

static int cholmod_factor_values(ff_linsol ls, const double *val, int allow_damped, ff_linsol_status *status,
                                 int *bad_dof, double *beta_used, ff_ctx *ctx) {
  cholmod_content *c = ls->content;
  c->damped = 0;
  c->use_ldl = 0;
  c->use_lu = 0;
  c->A.x = (void *)val;
  c->A.xtype = CHOLMOD_REAL;
  cholmod_factorize(&c->A, c->L, &c->cm);
  if (c->cm.status < CHOLMOD_OK) return cholmod_failed(ctx, __LINE__, "factorisation", c->cm.status);
  ls->st.minor = -1;
  if (c->cm.status != CHOLMOD_NOT_POSDEF) {
    /* Supernodal Cholesky succeeded; check the conditioning through the estimate CHOLMOD takes
     * from the factor's diagonal (rcond). */
    double rc = cholmod_rcond(c->L, &c->cm);
    if (!(rc > 1e-15)) *status = FF_LINSOL_SINGULAR;
    return FF_OK;
  }
  const int *perm = c->L->Perm;
  size_t k = c->L->minor;
  ls->st.minor = k < (size_t)ls->n ? (perm ? perm[k] : (int)k) : -1;
  if (allow_damped) {
    int rc = factor_damped(ls, c, val, beta_used, ctx);
    if (rc == FF_OK) *status = FF_LINSOL_DAMPED;
    if (rc != FF_ERR_NUMERIC) return rc;
  }
  return factor_indefinite(ls, c, val, status, bad_dof, ctx);
}

static int cholmod_solve_values(ff_linsol ls, const double *b, double *x, ff_ctx *ctx) {
  cholmod_content *c = ls->content;
  const int n = ls->n;
  if (c->use_lu) return ff_linsol_solve(c->lu, b, x, ctx);
  double *bx = c->B->x;
  if (c->damped)
    for (int i = 0; i < n; i++) bx[i] = c->scale[i] * b[i];
  else
    memcpy(bx, b, sizeof(double) * (size_t)n);
  cholmod_dense *X = cholmod_solve(CHOLMOD_A, c->use_ldl ? c->Ldl : c->L, c->B, &c->cm);
  if (!X) return cholmod_failed(ctx, __LINE__, "solve", c->cm.status);
  const double *xx = X->x;
  if (c->damped)
    for (int i = 0; i < n; i++) x[i] = c->scale[i] * xx[i];
  else
    memcpy(x, xx, sizeof(double) * (size_t)n);
  cholmod_free_dense(&X, &c->cm);
  return FF_OK;
}

static const ff_linsol_ops cholmod_ops = {
    .factor = cholmod_factor_values,
    .solve = cholmod_solve_values,
    .destroy = cholmod_destroy,
};

int ff_linsol_cholmod_create(ff_linsol ls, ff_ctx *ctx) {
  int err = FF_OK;
  cholmod_content *c;
  FF_CALLOC(ctx, c, 1);
  cholmod_start(&c->cm);
  ls->content = c;
  ls->ops = &cholmod_ops;
  c->cm.print = 0;
  c->cm.supernodal = CHOLMOD_SUPERNODAL;
  c->cm.final_ll = 1;
  c->cm.quick_return_if_not_posdef = 1;
  set_amalgamation(&c->cm, ls->n);
  cholmod_sparse *A = &c->A;
  A->nrow = A->ncol = (size_t)ls->n;
  A->nzmax = (size_t)ls->colptr[ls->n];
  A->p = (void *)ls->colptr;
  A->i = (void *)ls->rowind;
  A->stype = 1; /* upper triangle stored */
  A->itype = CHOLMOD_INT;
  A->xtype = CHOLMOD_PATTERN;
  A->dtype = CHOLMOD_DOUBLE;
  A->sorted = 1;
  A->packed = 1;
  FF_TRY(analyse(ls, c, ctx));
  c->B = cholmod_allocate_dense((size_t)ls->n, 1, (size_t)ls->n, CHOLMOD_REAL, &c->cm);
  if (!c->B) err = cholmod_failed(ctx, __LINE__, "work vector allocation", c->cm.status);
cleanup:
  return err;
}
