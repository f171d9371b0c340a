/* Conformance of every registered linear-solver backend (solver/linsol.h): each one goes through
 * the same checks, on the same matrices, against a dense LU with partial pivoting as reference.
 *
 *   spd          a vector Laplacian on a 6x5x4 grid of nodes (3 dofs a node, 9-entry node blocks
 *                with explicit zeros, as a mesh tangent has them): status OK
 *   hex8         the tangent of a neo-Hookean hex8 box, clamped at one end, at a stretched and
 *                sheared state (through the public footfe/diag.h, as the tools use it): status OK
 *   indefinite   the Laplacian shifted between its eigenvalues (known in closed form, so the count
 *                of negative ones is exact): status OK or INDEFINITE with that inertia; never OK
 *                from a backend that reports inertia (which would claim positive definite);
 *                with allow_damped, DAMPED solves A + beta |diag A| instead
 *   saddle       [K B'; B 0] (K the Laplacian, 7 constraints; n not a multiple of 3, so the
 *                backends' own orderings are used): a backend that takes full storage (an LU)
 *                must solve it; LDL' without pivoting may report it singular, never solve it wrong
 *   singular     one dof with a zero row and column (status SINGULAR at that dof) and the
 *                Neumann Laplacian (rank n - 3, no zero pivot in exact arithmetic): SINGULAR, and a
 *                solve after it is an error, not a crash
 *   unsymmetric  the Laplacian plus a convection term and one entry without its mirror, in full
 *                storage: solved by the backends that take full storage, refused (FF_ERR_INPUT) by
 *                the others; a symmetric matrix in full storage solves as in upper storage
 *   repeated     five factorisations with new values on one pattern (SPD, indefinite, scaled,
 *                singular, SPD): each solve right, the analysis done once, the statistics'
 *                strings still valid after the solver is destroyed
 * plus malformed patterns and names refused with FF_ERR_INPUT, and x and b aliasing.
 *
 * Tolerances: the solutions agree with the dense reference to 10 n eps cond_inf(A) (relative, in
 * the max norm), the bound on the forward error of two backward-stable solves with a backward
 * error of n eps each (Higham, Accuracy and Stability of Numerical Algorithms, 2nd ed., Thms 7.2
 * and 9.5), with cond_inf computed from the dense inverse; the residual is below n eps
 * (|A| |x| + |b|) in the max norm, the backward error such a solver attains (ibid., sec. 9.4).
 * ctest-label: unit */
#include <float.h>

#include "ff_test_model.h"
#include "ff_test_util.h"
#include "footfe/diag.h"
#include "solver/linsol.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

/* A test matrix: dense (column-major) with the pattern it is stored with. */
typedef struct tmat {
  int n;
  double *a;           /* n*n, a[i + n*j] */
  unsigned char *mask; /* n*n: 1 where the pattern has an entry (its value may be 0) */
  double cond;         /* cond_inf(A); 0 if singular */
} tmat;

static tmat tmat_new(int n) {
  tmat A = {n, tm_alloc(sizeof(double) * (size_t)n * n), tm_alloc((size_t)n * n), 0};
  return A;
}

static void tmat_free(tmat *A) {
  free(A->a);
  free(A->mask);
}

static void set(tmat *A, int i, int j, double v) {
  A->a[i + (size_t)A->n * j] = v;
  A->mask[i + (size_t)A->n * j] = 1;
}

/* ---- dense reference ---------------------------------------------------------------------- */

/* LU with partial pivoting in place; -1 if a pivot is exactly zero. */
static int lu(int n, double *a, int *piv) {
  for (int k = 0; k < n; k++) {
    int p = k;
    for (int i = k + 1; i < n; i++)
      if (fabs(a[i + (size_t)n * k]) > fabs(a[p + (size_t)n * k])) p = i;
    piv[k] = p;
    if (a[p + (size_t)n * k] == 0) return -1;
    for (int j = 0; j < n; j++) {
      double t = a[k + (size_t)n * j];
      a[k + (size_t)n * j] = a[p + (size_t)n * j];
      a[p + (size_t)n * j] = t;
    }
    for (int i = k + 1; i < n; i++) a[i + (size_t)n * k] /= a[k + (size_t)n * k];
    for (int j = k + 1; j < n; j++)
      for (int i = k + 1; i < n; i++) a[i + (size_t)n * j] -= a[i + (size_t)n * k] * a[k + (size_t)n * j];
  }
  return 0;
}

/* b = A^-1 b from lu's factors: the row interchanges first (lu swaps whole rows, L included, so
 * L is that of the finally permuted A), then L and U. */
static void lu_solve(int n, const double *a, const int *piv, double *b) {
  for (int k = 0; k < n; k++) {
    double t = b[k];
    b[k] = b[piv[k]];
    b[piv[k]] = t;
  }
  for (int k = 0; k < n; k++)
    for (int i = k + 1; i < n; i++) b[i] -= a[i + (size_t)n * k] * b[k];
  for (int k = n - 1; k >= 0; k--) {
    b[k] /= a[k + (size_t)n * k];
    for (int i = 0; i < k; i++) b[i] -= a[i + (size_t)n * k] * b[k];
  }
}

static double norm_inf_mat(int n, const double *a) {
  double m = 0;
  for (int i = 0; i < n; i++) {
    double s = 0;
    for (int j = 0; j < n; j++) s += fabs(a[i + (size_t)n * j]);
    m = fmax(m, s);
  }
  return m;
}

/* cond_inf(A) = ||A|| ||A^-1|| from the dense inverse (0 if A is exactly singular). */
static double cond_inf(const tmat *A) {
  int n = A->n, *piv = tm_alloc(sizeof(int) * n);
  double *f = tm_alloc(sizeof(double) * (size_t)n * n), *inv = tm_alloc(sizeof(double) * (size_t)n * n);
  memcpy(f, A->a, sizeof(double) * (size_t)n * n);
  double c = 0;
  if (lu(n, f, piv) == 0) {
    for (int j = 0; j < n; j++) {
      inv[j + (size_t)n * j] = 1;
      lu_solve(n, f, piv, inv + (size_t)n * j);
    }
    c = norm_inf_mat(n, A->a) * norm_inf_mat(n, inv);
  }
  free(piv);
  free(f);
  free(inv);
  return c;
}

static void dense_solve(const tmat *A, const double *b, double *x) {
  int n = A->n, *piv = tm_alloc(sizeof(int) * n);
  double *f = tm_alloc(sizeof(double) * (size_t)n * n);
  memcpy(f, A->a, sizeof(double) * (size_t)n * n);
  memcpy(x, b, sizeof(double) * n);
  if (lu(n, f, piv) != 0) TM_FAIL("dense reference: singular matrix");
  lu_solve(n, f, piv, x);
  free(piv);
  free(f);
}

/* ---- test matrices ------------------------------------------------------------------------ */

enum { GX = 6, GY = 5, GZ = 4, GN = GX * GY * GZ };

static int gnode(int i, int j, int k) { return i + GX * (j + GY * k); }

/* Vector Laplacian (7-point stencil per component) minus sigma I; Dirichlet rows have diagonal 6,
 * Neumann ones the node's number of neighbours. Node blocks of neighbours are full 3x3 in the
 * pattern (the cross-component entries explicit zeros), as in a mesh tangent. */
static tmat laplacian(double sigma, int neumann) {
  tmat A = tmat_new(3 * GN);
  for (int k = 0; k < GZ; k++)
    for (int j = 0; j < GY; j++)
      for (int i = 0; i < GX; i++) {
        int p = gnode(i, j, k), nb[6], nn = 0;
        if (i > 0) nb[nn++] = gnode(i - 1, j, k);
        if (i < GX - 1) nb[nn++] = gnode(i + 1, j, k);
        if (j > 0) nb[nn++] = gnode(i, j - 1, k);
        if (j < GY - 1) nb[nn++] = gnode(i, j + 1, k);
        if (k > 0) nb[nn++] = gnode(i, j, k - 1);
        if (k < GZ - 1) nb[nn++] = gnode(i, j, k + 1);
        for (int c = 0; c < 3; c++)
          for (int d = 0; d < 3; d++) {
            set(&A, 3 * p + c, 3 * p + d, c == d ? (neumann ? nn : 6) - sigma : 0);
            for (int q = 0; q < nn; q++) set(&A, 3 * p + c, 3 * nb[q] + d, c == d ? -1 : 0);
          }
      }
  return A;
}

/* The eigenvalues of the Dirichlet Laplacian: sums of 2 - 2 cos(pi m / (N + 1)) over the axes,
 * each three times (one per component). The number below sigma. */
static int count_below(double sigma) {
  int cnt = 0;
  for (int a = 1; a <= GX; a++)
    for (int b = 1; b <= GY; b++)
      for (int c = 1; c <= GZ; c++) {
        double l = 6 - 2 * cos(M_PI * a / (GX + 1)) - 2 * cos(M_PI * b / (GY + 1)) - 2 * cos(M_PI * c / (GZ + 1));
        cnt += 3 * (l < sigma);
      }
  return cnt;
}

/* [K B'; B 0]: K the Laplacian, B seven rows each tying two dofs of distant nodes. */
static tmat saddle(void) {
  tmat K = laplacian(0, 0), A = tmat_new(3 * GN + 7);
  for (int j = 0; j < K.n; j++)
    for (int i = 0; i < K.n; i++)
      if (K.mask[i + (size_t)K.n * j]) set(&A, i, j, K.a[i + (size_t)K.n * j]);
  for (int r = 0; r < 7; r++) {
    int c = 3 * GN + r, d1 = 3 * (17 * r + 3) + r % 3, d2 = 3 * (GN - 1 - 11 * r) + (r + 1) % 3;
    set(&A, c, d1, 1.0), set(&A, d1, c, 1.0);
    set(&A, c, d2, -0.5), set(&A, d2, c, -0.5);
    set(&A, c, c, 0.0); /* the zero block's diagonal is in the pattern, as an assembled one has it */
  }
  tmat_free(&K);
  return A;
}

/* The Laplacian plus central convection 0.8 d/dx (skew: -1 -+ 0.4 beside the diagonal in x) and
 * one entry without its mirror. */
static tmat unsymmetric(void) {
  tmat A = laplacian(0, 0);
  for (int k = 0; k < GZ; k++)
    for (int j = 0; j < GY; j++)
      for (int i = 0; i + 1 < GX; i++)
        for (int c = 0; c < 3; c++) {
          int p = 3 * gnode(i, j, k) + c, q = 3 * gnode(i + 1, j, k) + c;
          A.a[p + (size_t)A.n * q] += 0.4;
          A.a[q + (size_t)A.n * p] -= 0.4;
        }
  set(&A, 5, 3 * (GN - 1), 0.7);
  return A;
}

/* The hex8 tangent: a 4x3x3 neo-Hookean box (E 10 MPa, nu 0.45), clamped at x = 0, at a 5 %
 * stretch with shear, through the public diagnostic assembly. */
static tmat hex8_tangent(void) {
  ff_model m;
  tm_box(&m, 4, 3, 3, 8, 6, 6);
  int mat = tm_material(&m, "tissue", "neo_hookean", "E=10, nu=0.45", NULL, NULL);
  for (int e = 0; e < m.nhex; e++) m.hex_mat[e] = mat;
  int n = 3 * m.nnode;
  double *u = tm_alloc(sizeof(double) * n);
  unsigned char *fixed = tm_alloc(n);
  for (int v = 0; v < m.nnode; v++) {
    const double *x = m.x + 3 * v;
    u[3 * v] = 0.05 * x[0], u[3 * v + 1] = 0.03 * x[2], u[3 * v + 2] = -0.01 * x[0] * x[1] / 6;
    if (x[0] == 0) fixed[3 * v] = fixed[3 * v + 1] = fixed[3 * v + 2] = 1, u[3 * v] = u[3 * v + 1] = u[3 * v + 2] = 0;
  }
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_diag_assembler as;
  ff_csc K = {0};
  TM_OK(&ctx, ff_diag_assembler_create(&m, &as, &ctx));
  ff_diag_state st = {.u = u, .nlgeom = 1, .fixed = fixed, .diag_fixed = 0};
  TM_OK(&ctx, ff_diag_assemble(as, &st, &K, NULL, NULL, &ctx));
  tmat A = tmat_new(n);
  for (int j = 0; j < n; j++)
    for (int p = K.colptr[j]; p < K.colptr[j + 1]; p++)
      set(&A, K.rowind[p], j, K.val[p]), set(&A, j, K.rowind[p], K.val[p]);
  ff_csc_free(&K);
  ff_diag_assembler_destroy(&as);
  ff_model_free(&m);
  free(u);
  free(fixed);
  return A;
}

/* ---- running a backend -------------------------------------------------------------------- */

/* A's pattern and values in CSC, upper triangle or every entry. */
typedef struct csc {
  int n, *p, *i;
  double *x;
} csc;

static csc to_csc(const tmat *A, ff_linsol_storage storage) {
  int n = A->n, nz = 0;
  csc C = {n, tm_alloc(sizeof(int) * (n + 1)), tm_alloc(sizeof(int) * ((size_t)n * n + 1)),
           tm_alloc(sizeof(double) * ((size_t)n * n + 1))};
  for (int j = 0; j < n; j++) {
    C.p[j] = nz;
    for (int i = 0; i <= (storage == FF_LINSOL_UPPER ? j : n - 1); i++)
      if (A->mask[i + (size_t)n * j]) C.i[nz] = i, C.x[nz++] = A->a[i + (size_t)n * j];
  }
  C.p[n] = nz;
  return C;
}

static void csc_free(csc *C) {
  free(C->p);
  free(C->i);
  free(C->x);
}

static void rhs(int n, double *b) {
  unsigned s = 12345u;
  for (int i = 0; i < n; i++) {
    s = s * 1664525u + 1013904223u;
    b[i] = (s >> 8) / 16777216.0 - 0.5 + (i % 7 == 0);
  }
}

/* x against the dense solution of A x = b and its residual, with the tolerances of the header. */
static void check_solution(const char *be, const char *what, const tmat *A, const double *b, const double *x) {
  int n = A->n;
  double *xr = tm_alloc(sizeof(double) * n), dx = 0, xm = 0, res = 0;
  dense_solve(A, b, xr);
  for (int i = 0; i < n; i++) {
    dx = fmax(dx, fabs(x[i] - xr[i]));
    xm = fmax(xm, fabs(xr[i]));
    double r = b[i], s = fabs(b[i]);
    for (int j = 0; j < n; j++) r -= A->a[i + (size_t)n * j] * x[j], s += fabs(A->a[i + (size_t)n * j] * x[j]);
    res = fmax(res, fabs(r) / s);
  }
  const double tol_fwd = 10.0 * n * DBL_EPSILON * A->cond, tol_res = n * DBL_EPSILON;
  CHECK(dx <= tol_fwd * xm, "%s, %s: |x - x_dense| / |x_dense| = %.3e > %.3e (cond %.3e)", be, what, dx / xm, tol_fwd,
        A->cond);
  CHECK(res <= tol_res, "%s, %s: componentwise residual %.3e > %.3e", be, what, res, tol_res);
  free(xr);
}

/* Factorise C's values (A's, possibly another matrix on the same pattern) and return the status;
 * FF_OK is required of the call itself. */
static ff_linsol_status factor(const char *be, const char *what, ff_linsol ls, const double *val, int damped,
                               int *bad, double *beta) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_linsol_status st = FF_LINSOL_OK;
  int rc = ff_linsol_factor(ls, val, damped, &st, bad, beta, &ctx);
  CHECK(rc == FF_OK, "%s, %s: factor returned %d: %s", be, what, rc, ctx.err_msg);
  return st;
}

/* Factor A with backend b from its own storage, solve and compare; returns the status. */
static ff_linsol_status factor_and_solve(int b, const char *what, const tmat *A, ff_linsol_storage storage,
                                         int damped, int must_solve) {
  const char *be = ff_linsol_backend_name(b);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  csc C = to_csc(A, storage);
  ff_linsol ls;
  TM_OK(&ctx, ff_linsol_create_by_name(be, storage, C.n, C.p, C.i, &ls, &ctx));
  int bad;
  double beta;
  ff_linsol_status st = factor(be, what, ls, C.x, damped, &bad, &beta);
  double *bb = tm_alloc(sizeof(double) * C.n), *x = tm_alloc(sizeof(double) * C.n);
  rhs(C.n, bb);
  if (st != FF_LINSOL_SINGULAR) {
    TM_OK(&ctx, ff_linsol_solve(ls, bb, x, &ctx));
    if (st == FF_LINSOL_DAMPED) { /* the solve is of A + beta |diag A| */
      tmat D = tmat_new(A->n);
      memcpy(D.a, A->a, sizeof(double) * (size_t)A->n * A->n);
      for (int i = 0; i < A->n; i++) D.a[i + (size_t)A->n * i] *= 1 + beta * (D.a[i + (size_t)A->n * i] < 0 ? -1 : 1);
      D.cond = cond_inf(&D);
      CHECK(beta > 0, "%s, %s: damped with beta %g", be, what, beta);
      check_solution(be, what, &D, bb, x);
      tmat_free(&D);
    } else {
      check_solution(be, what, A, bb, x);
    }
  }
  CHECK(!(must_solve && st == FF_LINSOL_SINGULAR), "%s, %s: reported singular (dof %d)", be, what, bad);
  free(bb);
  free(x);
  ff_linsol_destroy(&ls);
  csc_free(&C);
  return st;
}

/* ---- the checks --------------------------------------------------------------------------- */

static void check_spd(int b, const tmat *spd, const tmat *hex) {
  const char *be = ff_linsol_backend_name(b);
  CHECK(factor_and_solve(b, "spd", spd, FF_LINSOL_UPPER, 0, 1) == FF_LINSOL_OK, "%s: spd not OK", be);
  CHECK(factor_and_solve(b, "hex8", hex, FF_LINSOL_UPPER, 1, 1) == FF_LINSOL_OK, "%s: hex8 tangent not OK", be);
}

static void check_indefinite(int b, const tmat *A, int negatives) {
  const char *be = ff_linsol_backend_name(b);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  csc C = to_csc(A, FF_LINSOL_UPPER);
  ff_linsol ls;
  TM_OK(&ctx, ff_linsol_create_by_name(be, FF_LINSOL_UPPER, C.n, C.p, C.i, &ls, &ctx));
  int bad;
  double beta;
  ff_linsol_status st = factor(be, "indefinite", ls, C.x, 0, &bad, &beta);
  const ff_linsol_stats *s = ff_linsol_get_stats(ls);
  CHECK(st == FF_LINSOL_OK || st == FF_LINSOL_INDEFINITE, "%s: indefinite: status %d", be, st);
  CHECK(!(st == FF_LINSOL_OK && s->neg_pivots >= 0), "%s: indefinite matrix factorised as positive definite", be);
  CHECK(st != FF_LINSOL_INDEFINITE || s->neg_pivots == negatives, "%s: inertia %d negative pivots, expected %d", be,
        s->neg_pivots, negatives);
  ff_linsol_destroy(&ls);
  csc_free(&C);
  factor_and_solve(b, "indefinite", A, FF_LINSOL_UPPER, 0, 1);
  factor_and_solve(b, "indefinite, damping allowed", A, FF_LINSOL_UPPER, 1, 1);
}

static void check_saddle(int b, const tmat *A) {
  const int lu = ff_linsol_backend_takes(b, FF_LINSOL_FULL);
  factor_and_solve(b, "saddle", A, FF_LINSOL_UPPER, 0, lu);
}

static void check_singular(int b, const tmat *A, int expect_dof, const char *what) {
  const char *be = ff_linsol_backend_name(b);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  csc C = to_csc(A, FF_LINSOL_UPPER);
  ff_linsol ls;
  TM_OK(&ctx, ff_linsol_create_by_name(be, FF_LINSOL_UPPER, C.n, C.p, C.i, &ls, &ctx));
  int bad;
  double beta, *x = tm_alloc(sizeof(double) * C.n);
  ff_linsol_status st = factor(be, what, ls, C.x, 0, &bad, &beta);
  CHECK(st == FF_LINSOL_SINGULAR, "%s, %s: status %d, expected singular", be, what, st);
  CHECK(expect_dof < 0 || bad == expect_dof, "%s, %s: singular at dof %d, expected %d", be, what, bad, expect_dof);
  int rc = ff_linsol_solve(ls, x, x, &ctx);
  CHECK(rc == FF_ERR_INTERNAL, "%s, %s: solve after a singular factorisation returned %d", be, what, rc);
  free(x);
  ff_linsol_destroy(&ls);
  csc_free(&C);
}

static void check_full(int b, const tmat *uns, const tmat *sym) {
  const char *be = ff_linsol_backend_name(b);
  if (!ff_linsol_backend_takes(b, FF_LINSOL_FULL)) {
    ff_ctx ctx;
    ff_ctx_init(&ctx);
    csc C = to_csc(uns, FF_LINSOL_FULL);
    ff_linsol ls = NULL;
    int rc = ff_linsol_create_by_name(be, FF_LINSOL_FULL, C.n, C.p, C.i, &ls, &ctx);
    CHECK(rc == FF_ERR_INPUT && ls == NULL, "%s: full storage not refused (%d)", be, rc);
    csc_free(&C);
    return;
  }
  CHECK(factor_and_solve(b, "unsymmetric", uns, FF_LINSOL_FULL, 0, 1) == FF_LINSOL_OK, "%s: unsymmetric not OK", be);
  CHECK(factor_and_solve(b, "symmetric in full storage", sym, FF_LINSOL_FULL, 0, 1) == FF_LINSOL_OK,
        "%s: symmetric in full storage not OK", be);
}

/* Five value sets on one pattern, in one solver: the analysis is not redone, every solve is right,
 * and x and b may alias. */
static void check_repeated(int b, tmat *seq, int nseq, const int *singular) {
  const char *be = ff_linsol_backend_name(b);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  csc C0 = to_csc(&seq[0], FF_LINSOL_UPPER);
  ff_linsol ls;
  TM_OK(&ctx, ff_linsol_create_by_name(be, FF_LINSOL_UPPER, C0.n, C0.p, C0.i, &ls, &ctx));
  const ff_linsol_stats *s = ff_linsol_get_stats(ls);
  double t_analyse = s->t_analyse, *bb = tm_alloc(sizeof(double) * C0.n), *x = tm_alloc(sizeof(double) * C0.n);
  CHECK(!strcmp(s->backend, be) && s->ordering && s->ordering[0] && s->nnz_factor >= C0.n && s->flops > 0,
        "%s: statistics after the analysis: backend %s, ordering '%s', %g entries, %g flops", be, s->backend,
        s->ordering ? s->ordering : "(null)", s->nnz_factor, s->flops);
  for (int k = 0; k < nseq; k++) {
    csc C = to_csc(&seq[k], FF_LINSOL_UPPER);
    CHECK(C.p[C.n] == C0.p[C0.n], "test bug: value set %d on another pattern", k);
    int bad;
    double beta;
    ff_linsol_status st = factor(be, "repeated", ls, C.x, 0, &bad, &beta);
    CHECK((st == FF_LINSOL_SINGULAR) == singular[k], "%s: repeated factorisation %d: status %d", be, k, st);
    if (st != FF_LINSOL_SINGULAR) {
      rhs(C.n, bb);
      TM_OK(&ctx, ff_linsol_solve(ls, bb, x, &ctx));
      check_solution(be, "repeated", &seq[k], bb, x);
      TM_OK(&ctx, ff_linsol_solve(ls, bb, bb, &ctx)); /* in place */
      CHECK(!memcmp(bb, x, sizeof(double) * C.n), "%s: the in-place solve differs", be);
    }
    csc_free(&C);
  }
  CHECK(s->nfactor == nseq && s->t_analyse == t_analyse, "%s: %d factorisations counted for %d, analysis %g -> %g s",
        be, s->nfactor, nseq, t_analyse, s->t_analyse);
  free(bb);
  free(x);
  const char *ordering = s->ordering, *name = s->backend;
  ff_linsol_destroy(&ls);
  /* The strings outlive the solver (ff_solve reports them after destroying it; ASan checks). */
  CHECK(strlen(ordering) > 0 && !strcmp(name, be), "%s: statistics strings after destroy", be);
  csc_free(&C0);
}

/* Malformed patterns, an unknown name, and full storage where only upper is taken. */
static void check_refusals(void) {
  const int cp[4] = {0, 1, 3, 5}, bad_order[5] = {0, 1, 0, 2, 1}, lower[5] = {0, 0, 1, 2, 1};
  const int ok_rows[5] = {0, 0, 1, 1, 2};
  ff_ctx ctx;
  ff_linsol ls = NULL;
  for (int b = 0; b < ff_linsol_backend_count(); b++) {
    const char *be = ff_linsol_backend_name(b);
    ff_ctx_init(&ctx);
    CHECK(ff_linsol_create_by_name(be, FF_LINSOL_UPPER, 3, cp, bad_order, &ls, &ctx) == FF_ERR_INPUT && !ls,
          "%s: unsorted rows accepted", be);
    ff_ctx_init(&ctx);
    CHECK(ff_linsol_create_by_name(be, FF_LINSOL_UPPER, 3, cp, lower, &ls, &ctx) == FF_ERR_INPUT && !ls,
          "%s: a lower-triangle entry accepted as upper storage", be);
  }
  ff_ctx_init(&ctx);
  CHECK(ff_linsol_create_by_name("superlu", FF_LINSOL_UPPER, 3, cp, ok_rows, &ls, &ctx) == FF_ERR_INPUT && !ls &&
            strstr(ctx.err_msg, "cholmod"),
        "an unknown backend accepted, or the message does not list the backends: %s", ctx.err_msg);
  ff_ctx_init(&ctx);
  TM_OK(&ctx, ff_linsol_create(3, cp, ok_rows, &ls, &ctx));
  CHECK(!strcmp(ff_linsol_get_stats(ls)->backend, "cholmod"), "ff_linsol_create is not cholmod");
  ff_linsol_destroy(&ls);
}

int main(void) {
  const double sigma = 2.0; /* between eigenvalues of the Laplacian (checked below) */
  tmat spd = laplacian(0, 0), hex = hex8_tangent(), ind = laplacian(sigma, 0), sad = saddle(),
       zero = laplacian(0, 0), neu = laplacian(0, 1), uns = unsymmetric();
  const int zdof = 3 * gnode(2, 1, 1) + 1;
  for (int i = 0; i < zero.n; i++) zero.a[i + (size_t)zero.n * zdof] = zero.a[zdof + (size_t)zero.n * i] = 0;
  CHECK(count_below(sigma - 1e-3) == count_below(sigma + 1e-3), "test bug: sigma is near an eigenvalue");
  tmat *all[] = {&spd, &hex, &ind, &sad, &uns};
  for (int k = 0; k < 5; k++) all[k]->cond = cond_inf(all[k]);
  tmat scaled = laplacian(-1.5, 0);
  for (size_t k = 0; k < (size_t)scaled.n * scaled.n; k++) scaled.a[k] *= 1e3;
  scaled.cond = cond_inf(&scaled);
  tmat seq[5] = {spd, ind, scaled, zero, spd};
  const int seq_singular[5] = {0, 0, 0, 1, 0};

  check_refusals();
  for (int b = 0; b < ff_linsol_backend_count(); b++) {
    check_spd(b, &spd, &hex);
    check_indefinite(b, &ind, count_below(sigma));
    check_saddle(b, &sad);
    check_singular(b, &zero, zdof, "zero row and column");
    check_singular(b, &neu, -1, "Neumann Laplacian");
    check_full(b, &uns, &spd);
    check_repeated(b, seq, 5, seq_singular);
  }
  tmat *owned[] = {&spd, &hex, &ind, &sad, &zero, &neu, &uns, &scaled};
  for (int k = 0; k < 8; k++) tmat_free(owned[k]);
  if (fails) fprintf(stderr, "test_solver_linsol_conformance: %d checks failed\n", fails);
  return fails ? 1 : 0;
}
