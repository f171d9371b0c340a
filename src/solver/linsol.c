/* CHOLMOD behind the ff_linsol interface (see linsol.h). */
#include "solver/linsol.h"

#include <dlfcn.h>
#include <omp.h>
#include <pthread.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cholmod.h>

/* Systems up to this many dofs count as small (supernode amalgamation, see ff_linsol_create). */
#define FF_SMALL_SYSTEM 15000

struct ff_linsol_private {
  cholmod_common cm;
  cholmod_sparse A;     /* header only: arrays belong to the caller */
  cholmod_factor *L;    /* supernodal LL' */
  cholmod_factor *Ldl;  /* simplicial LDL' fallback, analysed on first need */
  int *perm;            /* the node-graph METIS ordering given to CHOLMOD (NULL: CHOLMOD's own) */
  int blas_threads;     /* OpenBLAS's thread count before this solver set it to 1 (0: untouched) */
  int use_ldl;          /* the last factorisation is Ldl */
  int damped;           /* the last factorisation is of S (A + beta diag A) S, S = diag(A)^-1/2 */
  double *scale;        /* n: S */
  double *sval;         /* nnz: values of S A S */
  cholmod_dense *B, *X; /* work vectors */
  int n;
  ff_linsol_stats st;
};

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

/* The graph of the nodes (dof d belongs to node d / 3), upper triangle: nodes I <= J are
 * adjacent when any dof of I couples with any dof of J. Returns 0 and G (its p and i malloc'd),
 * or -1 (out of memory, or a pattern not in 3-dof blocks). */
static int node_graph(int n, const int *colptr, const int *rowind, cholmod_sparse *G) {
  const int nn = n / 3;
  size_t nz = 0, cap = (size_t)colptr[n] / 3 + (size_t)nn;
  int *mark = malloc(sizeof(int) * (size_t)nn), *np = malloc(sizeof(int) * ((size_t)nn + 1)),
      *ni = malloc(sizeof(int) * cap);
  if (!mark || !np || !ni) goto fail;
  for (int j = 0; j < nn; j++) mark[j] = -1;
  /* Column J collects the nodes of the rows of its dofs' columns (every row index <= the
   * column's dof, so the node <= J). */
  for (int J = 0; J < nn; J++) {
    np[J] = (int)nz;
    for (int c = 3 * J; c < 3 * J + 3; c++)
      for (int k = colptr[c]; k < colptr[c + 1]; k++) {
        int I = rowind[k] / 3;
        if (mark[I] == J) continue;
        mark[I] = J;
        if (nz == cap) goto fail;
        ni[nz++] = I;
      }
  }
  np[nn] = (int)nz;
  free(mark);
  memset(G, 0, sizeof(*G));
  G->nrow = G->ncol = (size_t)nn;
  G->nzmax = nz;
  G->p = np;
  G->i = ni;
  G->stype = 1;
  G->itype = CHOLMOD_INT;
  G->xtype = CHOLMOD_PATTERN;
  G->dtype = CHOLMOD_DOUBLE;
  G->sorted = 0;
  G->packed = 1;
  return 0;
fail:
  free(mark);
  free(np);
  free(ni);
  return -1;
}

/* A fill-reducing permutation of the dofs from METIS nested dissection of the node graph G, each
 * node p expanded to dofs 3p, 3p+1, 3p+2. Returns the permutation (malloc'd) or NULL. */
static int *node_ordering(cholmod_sparse *G, cholmod_common *cm) {
  const int nn = (int)G->nrow;
  int *nperm = malloc(sizeof(int) * (size_t)nn), *perm = malloc(sizeof(int) * 3 * (size_t)nn);
  int ok = nperm && perm && cholmod_metis(G, NULL, 0, 0, nperm, cm);
  if (ok)
    for (int p = 0; p < nn; p++)
      for (int k = 0; k < 3; k++) perm[3 * p + k] = 3 * nperm[p] + k;
  free(nperm);
  if (!ok) {
    free(perm);
    cm->status = CHOLMOD_OK;
    return NULL;
  }
  return perm;
}

/* OpenBLAS's thread controls, looked up once at run time (NULL when the BLAS is another). */
static struct {
  pthread_once_t once;
  int (*get_threads)(void);
  void (*set_threads)(int);
  void (*shutdown)(void);
} openblas = {.once = PTHREAD_ONCE_INIT};

static void openblas_lookup(void) {
  *(void **)&openblas.get_threads = dlsym(RTLD_DEFAULT, "openblas_get_num_threads");
  *(void **)&openblas.set_threads = dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
  *(void **)&openblas.shutdown = dlsym(RTLD_DEFAULT, "blas_thread_shutdown_");
}

void ff_linsol_park_blas(void) {
  /* OpenBLAS's own fork handler stops the pool this way; OpenBLAS restarts it by itself at the
   * next call that wants threads (exec_blas: "lazy re-init of the thread-pool"). */
  pthread_once(&openblas.once, openblas_lookup);
  if (openblas.shutdown) openblas.shutdown();
}

/* Set OpenBLAS's thread count (which restarts its pool) and park the pool again. */
static void blas_set_threads(int n) {
  pthread_once(&openblas.once, openblas_lookup);
  if (!openblas.set_threads) return;
  openblas.set_threads(n);
  ff_linsol_park_blas();
}

int ff_linsol_create(int n, const int *colptr, const int *rowind, ff_linsol *out, ff_ctx *ctx) {
  int err = FF_OK;
  struct ff_linsol_private *ls = NULL;
  *out = NULL;
  FF_CALLOC(ctx, ls, 1);
  /* CHOLMOD's large blocks (the factor above all) on transparent huge pages, as footfe's own
   * (ff_calloc in footfe/core.h). Only if nobody else has installed allocators. */
  if (SuiteSparse_config.malloc_func == malloc) SuiteSparse_config.malloc_func = ff_malloc;
  if (SuiteSparse_config.calloc_func == calloc) SuiteSparse_config.calloc_func = ff_calloc;
  if (SuiteSparse_config.realloc_func == realloc) SuiteSparse_config.realloc_func = ff_realloc;
  cholmod_start(&ls->cm);
  ls->cm.print = 0;
  ls->cm.supernodal = CHOLMOD_SUPERNODAL;
  ls->cm.final_ll = 1;
  ls->cm.quick_return_if_not_posdef = 1;
  /* Relaxed supernode amalgamation twice CHOLMOD's default (nrelax 4/16/48, zrelax
   * 0.8/0.1/0.05): bigger dense blocks for BLAS at the price of a few explicit zeros. Measured
   * with one thread on footfe tangents: 15 % faster factorisation on the 8k cantilever of
   * ffbench, 7 % on the 27k one, 20 % on the standing foot at h = 4, the same at h = 2. Small
   * systems, whose supernodes are all small and whose factorisation is dominated by the cost of
   * each BLAS call, amalgamate eight times as much (nrelax 32/128/512, zrelax 0.9/0.4/0.3):
   * repeated factorisations of the 1k cantilever's tangent 25 -> 20.4 ms (both in two runs of
   * 25); on the 8k one it makes no difference repeated and costs memory the first time. */
  const int small = n <= FF_SMALL_SYSTEM;
  ls->cm.nrelax[0] = small ? 32 : 8;
  ls->cm.nrelax[1] = small ? 128 : 32;
  ls->cm.nrelax[2] = small ? 512 : 128;
  ls->cm.zrelax[0] = small ? 0.9 : 0.8;
  ls->cm.zrelax[1] = small ? 0.4 : 0.2;
  ls->cm.zrelax[2] = small ? 0.3 : 0.1;
  ls->n = n;
  cholmod_sparse *A = &ls->A;
  A->nrow = A->ncol = (size_t)n;
  A->nzmax = (size_t)colptr[n];
  A->p = (void *)colptr;
  A->i = (void *)rowind;
  A->nz = NULL;
  A->x = NULL;
  A->z = NULL;
  A->stype = 1; /* upper triangle stored */
  A->itype = CHOLMOD_INT;
  A->xtype = CHOLMOD_PATTERN;
  A->dtype = CHOLMOD_DOUBLE;
  A->sorted = 1;
  A->packed = 1;
  double t0 = ff_wtime();
  /* METIS nested dissection of the node graph, expanded to the three dofs of each node: the
   * same ordering quality as METIS on the dof graph (which has nine times the edges) at a
   * fraction of the time, and no AMD run beside it (CHOLMOD's default tries both; on meshes
   * AMD orders far worse, e.g. a 10x10x10 block: 4.8e8 flops against 2.7e8). Should that fail
   * (a pattern not in 3-dof blocks, METIS missing), CHOLMOD's default choice. */
  ls->L = NULL;
  cholmod_sparse G;
  if (n % 3 == 0 && n > 0 && node_graph(n, colptr, rowind, &G) == 0) {
    ls->cm.nmethods = 1;
    ls->cm.method[0].ordering = CHOLMOD_GIVEN;
    ls->perm = node_ordering(&G, &ls->cm);
    free(G.p);
    free(G.i);
    ls->cm.status = CHOLMOD_OK;
    if (ls->perm) ls->L = cholmod_analyze_p(A, ls->perm, NULL, 0, &ls->cm);
    if (!ls->L) {
      free(ls->perm);
      ls->perm = NULL;
    }
  }
  if (!ls->L) {
    ls->cm.nmethods = 0;
    ls->cm.status = CHOLMOD_OK;
    ls->L = cholmod_analyze(A, &ls->cm);
  }
  FF_CHECK(ctx, ls->L != NULL, FF_ERR_MEMORY, "CHOLMOD analysis failed (status %d)", ls->cm.status);
  ls->st.t_analyse = ff_wtime() - t0;
  ls->st.flops = ls->cm.fl; /* of the analysis kept: the last one */
  ls->st.nnz_factor = ls->cm.lnz;
  ls->st.ordering = ls->perm ? "METIS (node graph)" : ordering_name(ls->L->ordering);
  /* Small factorisations run on one BLAS thread: below a few 1e9 flops a second OpenBLAS
   * thread does not make the factorisation faster (measured, repeated factorisations with one
   * and two threads: a 14^3 block, 1.7e9 flops, 148 and 146 ms; the 1k cantilever of ffbench,
   * 1.4e8 flops, slower with two), from there on it does (the 8k cantilever, 6.0e9 flops: 380
   * and 310 ms; the 27k one, 5.1e10 flops: 2.2 and 1.7 s). The count is set for the solver's
   * life and restored by ff_linsol_destroy. Only when the BLAS is OpenBLAS (looked up at run
   * time) and OPENBLAS_NUM_THREADS is not set. */
  pthread_once(&openblas.once, openblas_lookup);
  if (openblas.get_threads && openblas.set_threads && ls->st.flops < 3e9 && !getenv("OPENBLAS_NUM_THREADS") &&
      openblas.get_threads() > 1) {
    ls->blas_threads = openblas.get_threads();
    blas_set_threads(1);
  }
  ls->B = cholmod_allocate_dense((size_t)n, 1, (size_t)n, CHOLMOD_REAL, &ls->cm);
  FF_CHECK(ctx, ls->B != NULL, FF_ERR_MEMORY, "out of memory (CHOLMOD work vector)");
  *out = ls;
cleanup:
  if (err && ls) {
    ff_linsol *p = &ls;
    ff_linsol_destroy(p);
  }
  return err;
}

/* Supernodal Cholesky of A + beta diag(A) through the symmetric scaling S A S + beta I. */
static int factor_damped(struct ff_linsol_private *ls, const double *val, double *beta_used, ff_ctx *ctx) {
  const int n = ls->n;
  const int *Ap = ls->A.p, *Ai = ls->A.i;
  if (!ls->scale) {
    ls->scale = malloc(sizeof(double) * (size_t)n);
    ls->sval = malloc(sizeof(double) * (size_t)Ap[n]);
    if (!ls->scale || !ls->sval)
      return ff_error(ctx, FF_ERR_MEMORY, __FILE__, __LINE__, "out of memory (damped factorisation)");
  }
  double dmean = 0;
  for (int j = 0; j < n; j++) dmean += fabs(val[Ap[j + 1] - 1]);
  dmean = n ? dmean / n : 1.0;
  for (int j = 0; j < n; j++) {
    double d = fabs(val[Ap[j + 1] - 1]); /* the diagonal is the last entry of each column */
    ls->scale[j] = 1.0 / sqrt(d > 1e-12 * dmean ? d : dmean);
  }
  for (int j = 0; j < n; j++)
    for (int p = Ap[j]; p < Ap[j + 1]; p++) ls->sval[p] = val[p] * ls->scale[Ai[p]] * ls->scale[j];
  ls->A.x = ls->sval;
  for (double f = 1e-6; f <= 1.0; f *= 100) {
    double beta[2] = {f, 0};
    cholmod_factorize_p(&ls->A, beta, NULL, 0, ls->L, &ls->cm);
    if (ls->cm.status == CHOLMOD_OK) {
      ls->damped = 1;
      *beta_used = f;
      ls->A.x = (void *)val;
      return FF_OK;
    }
  }
  ls->A.x = (void *)val;
  return FF_ERR_NUMERIC;
}

static int factor(struct ff_linsol_private *ls, const double *val, int allow_damped, ff_linsol_status *status,
                  int *bad_dof, double *beta_used, ff_ctx *ctx) {
  int err = FF_OK;
  *status = FF_LINSOL_OK;
  *bad_dof = -1;
  *beta_used = 0;
  ls->damped = 0;
  ls->A.x = (void *)val;
  ls->A.xtype = CHOLMOD_REAL;
  double t0 = ff_wtime();
  ls->use_ldl = 0;
  cholmod_factorize(&ls->A, ls->L, &ls->cm);
  FF_CHECK(ctx, ls->cm.status >= CHOLMOD_OK || ls->cm.status == CHOLMOD_NOT_POSDEF, FF_ERR_MEMORY,
           "CHOLMOD factorisation failed (status %d)", ls->cm.status);
  ls->st.minor = -1;
  if (ls->cm.status == CHOLMOD_NOT_POSDEF) {
    {
      const int *perm = ls->L->Perm;
      size_t k = ls->L->minor;
      ls->st.minor = k < (size_t)ls->n ? (perm ? perm[k] : (int)k) : -1;
    }
    if (allow_damped) {
      int rc = factor_damped(ls, val, beta_used, ctx);
      if (rc == FF_OK) {
        *status = FF_LINSOL_DAMPED;
        ls->st.t_factor += ff_wtime() - t0;
        ls->st.nfactor++;
        return FF_OK;
      }
      if (rc != FF_ERR_NUMERIC) return rc;
    }
    /* Not positive definite: slack rods, a softening law or an instability. LDL' without
     * pivoting on the same fill-reducing ordering handles indefinite but nonsingular tangents. */
    if (!ls->Ldl) {
      int save = ls->cm.supernodal;
      ls->cm.supernodal = CHOLMOD_SIMPLICIAL;
      ls->cm.final_ll = 0;
      ls->A.xtype = CHOLMOD_PATTERN;
      ls->Ldl = cholmod_analyze_p(&ls->A, ls->perm, NULL, 0, &ls->cm); /* the same ordering */
      ls->A.xtype = CHOLMOD_REAL;
      ls->cm.supernodal = save;
      FF_CHECK(ctx, ls->Ldl != NULL, FF_ERR_MEMORY, "CHOLMOD LDL' analysis failed (status %d)", ls->cm.status);
    }
    ls->cm.final_ll = 0;
    ls->cm.quick_return_if_not_posdef = 0;
    cholmod_factorize(&ls->A, ls->Ldl, &ls->cm);
    ls->cm.final_ll = 1;
    ls->cm.quick_return_if_not_posdef = 1;
    ls->use_ldl = 1;
    *status = FF_LINSOL_INDEFINITE;
    /* A zero or tiny pivot means a singular matrix (e.g. an unconstrained rigid-body mode). */
    const int *Lp = ls->Ldl->p;
    const double *Lx = ls->Ldl->x;
    const int *perm = ls->Ldl->Perm;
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
  } else {
    /* Supernodal Cholesky succeeded; check the conditioning through the factor's diagonal
     * estimate that CHOLMOD keeps (rcond). */
    double rc = cholmod_rcond(ls->L, &ls->cm);
    if (!(rc > 1e-15)) {
      *status = FF_LINSOL_SINGULAR;
      *bad_dof = -1;
    }
  }
  ls->st.t_factor += ff_wtime() - t0;
  ls->st.nfactor++;
cleanup:
  return err;
}

/* CHOLMOD of SuiteSparse 5 opens OpenMP parallel regions of a fixed four threads inside its
 * factorisation: to clear a work array and to zero each supernode of more than 1024 entries
 * before the numbers are copied in, hundreds of regions a factorisation. On two cores four
 * threads a region, each woken and joined for a few microseconds of memory clearing, cost more
 * than the clearing; footfe runs these regions on the calling thread alone (OpenMP's
 * max-active-levels 0 while CHOLMOD works). OpenBLAS's own threads are not affected. */
static int cholmod_regions_serial(void) {
  int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(0);
  return levels;
}

int ff_linsol_factor(ff_linsol ls, const double *val, int allow_damped, ff_linsol_status *status, int *bad_dof,
                     double *beta_used, ff_ctx *ctx) {
  int levels = cholmod_regions_serial();
  int rc = factor(ls, val, allow_damped, status, bad_dof, beta_used, ctx);
  omp_set_max_active_levels(levels);
  ff_linsol_park_blas();
  return rc;
}

int ff_linsol_solve(ff_linsol ls, const double *b, double *x, ff_ctx *ctx) {
  int err = FF_OK;
  double t0 = ff_wtime();
  double *bx = ls->B->x;
  if (ls->damped)
    for (int i = 0; i < ls->n; i++) bx[i] = ls->scale[i] * b[i];
  else
    memcpy(bx, b, sizeof(double) * (size_t)ls->n);
  int levels = cholmod_regions_serial();
  cholmod_dense *X = cholmod_solve(CHOLMOD_A, ls->use_ldl ? ls->Ldl : ls->L, ls->B, &ls->cm);
  omp_set_max_active_levels(levels);
  FF_CHECK(ctx, X != NULL, FF_ERR_MEMORY, "CHOLMOD solve failed (status %d)", ls->cm.status);
  {
    const double *xx = X->x;
    if (ls->damped)
      for (int i = 0; i < ls->n; i++) x[i] = ls->scale[i] * xx[i];
    else
      memcpy(x, xx, sizeof(double) * (size_t)ls->n);
  }
  cholmod_free_dense(&X, &ls->cm);
  ls->st.t_solve += ff_wtime() - t0;
cleanup:
  ff_linsol_park_blas();
  return err;
}

const ff_linsol_stats *ff_linsol_get_stats(ff_linsol ls) { return &ls->st; }

void ff_linsol_destroy(ff_linsol *p) {
  if (!p || !*p) return;
  struct ff_linsol_private *ls = *p;
  if (ls->L) cholmod_free_factor(&ls->L, &ls->cm);
  if (ls->Ldl) cholmod_free_factor(&ls->Ldl, &ls->cm);
  free(ls->perm);
  if (ls->blas_threads > 1) blas_set_threads(ls->blas_threads);
  if (ls->B) cholmod_free_dense(&ls->B, &ls->cm);
  free(ls->scale);
  free(ls->sval);
  cholmod_finish(&ls->cm);
  free(ls);
  *p = NULL;
}
