/* The cholmod backend on an indefinite matrix of more than 20 000 dofs (solver/linsol.h): the
 * vector Laplacian of a 20 x 20 x 18 grid of nodes (three dofs a node, 21 600 dofs, Dirichlet
 * boundary), shifted by sigma = 1.5, between its eigenvalues (sums of 2 - 2 cos(pi m / (N + 1))
 * over the axes: 657 of them negative, the nearest 0.0053 from sigma). Without damping the
 * supernodal Cholesky fails and the exact fallback for a system this large is UMFPACK's LU:
 * status INDEFINITE, the inertia unknown (-1), and the solution of A x = b for a known x to 1e-8
 * relative in the max norm (cond_2 of A is 1950: the bound of two backward-stable solves,
 * 10 n eps cond, is 9e-9); a second factorisation with other values (sigma = 0.9, cond 1270) on
 * the same pattern solves as well.
 * With damping allowed the backend factorises A + beta diag(A) instead (status DAMPED).
 * ctest-label: unit */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "ff_test_util.h"
#include "solver/linsol.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

enum { NX = 20, NY = 20, NZ = 18, NN = NX * NY * NZ, N = 3 * NN };

static int node(int i, int j, int k) { return (k * NY + j) * NX + i; }

/* Upper triangle in CSC: per dof column, the entries of rows <= column, sorted: the same dof of
 * the node's lower neighbours, then the diagonal. */
static void pattern(int *colptr, int *rowind) {
  int nz = 0;
  for (int c = 0; c < N; c++) {
    const int v = c / 3, d = c % 3, i = v % NX, j = (v / NX) % NY, k = v / (NX * NY);
    colptr[c] = nz;
    if (k > 0) rowind[nz++] = 3 * node(i, j, k - 1) + d;
    if (j > 0) rowind[nz++] = 3 * node(i, j - 1, k) + d;
    if (i > 0) rowind[nz++] = 3 * node(i - 1, j, k) + d;
    rowind[nz++] = c;
  }
  colptr[N] = nz;
}

static void values(const int *colptr, const int *rowind, double sigma, double *val) {
  for (int c = 0; c < N; c++)
    for (int p = colptr[c]; p < colptr[c + 1]; p++) val[p] = rowind[p] == c ? 6.0 - sigma : -1.0;
}

/* y = A x from the upper triangle. */
static void matvec(const int *colptr, const int *rowind, const double *val, const double *x, double *y) {
  for (int r = 0; r < N; r++) y[r] = 0;
  for (int c = 0; c < N; c++)
    for (int p = colptr[c]; p < colptr[c + 1]; p++) {
      const int r = rowind[p];
      y[r] += val[p] * x[c];
      if (r != c) y[c] += val[p] * x[r];
    }
}

static void check_solve(ff_linsol ls, const int *colptr, const int *rowind, const double *val, const char *what) {
  double *x = malloc(sizeof(double) * N), *b = malloc(sizeof(double) * N), *y = malloc(sizeof(double) * N);
  for (int r = 0; r < N; r++) x[r] = sin(0.37 * r) + 0.25;
  matvec(colptr, rowind, val, x, b);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  CHECK(ff_linsol_solve(ls, b, y, &ctx) == FF_OK, "%s: solve failed: %s", what, ctx.err_msg);
  double err = 0, xmax = 0;
  for (int r = 0; r < N; r++) {
    err = fmax(err, fabs(y[r] - x[r]));
    xmax = fmax(xmax, fabs(x[r]));
  }
  CHECK(err <= 1e-8 * xmax, "%s: error %.3g of %.3g", what, err, xmax);
  free(x);
  free(b);
  free(y);
}

/* How many eigenvalues of the shifted Laplacian are negative (each counted for its three dofs). */
static int negatives(double sigma) {
  int n = 0;
  for (int a = 1; a <= NX; a++)
    for (int b = 1; b <= NY; b++)
      for (int c = 1; c <= NZ; c++) {
        const double l = 6 - 2 * cos(M_PI * a / (NX + 1)) - 2 * cos(M_PI * b / (NY + 1)) - 2 * cos(M_PI * c / (NZ + 1));
        n += l < sigma;
      }
  return 3 * n;
}

int main(void) {
  int *colptr = malloc(sizeof(int) * (N + 1)), *rowind = malloc(sizeof(int) * 4 * N);
  double *val = malloc(sizeof(double) * 4 * N);
  pattern(colptr, rowind);
  CHECK(negatives(1.5) > 0 && negatives(1.5) < N / 4 && negatives(0.9) > 0, "test bug: sigma gives %d negatives",
        negatives(1.5));
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_linsol ls = NULL;
  CHECK(ff_linsol_create(N, colptr, rowind, &ls, &ctx) == FF_OK, "create: %s", ctx.err_msg);
  if (ls) {
    const double sig[2] = {1.5, 0.9};
    for (int t = 0; t < 2; t++) {
      values(colptr, rowind, sig[t], val);
      ff_linsol_status st;
      int bad;
      double beta;
      char what[64];
      snprintf(what, sizeof(what), "sigma %g", sig[t]);
      CHECK(ff_linsol_factor(ls, val, 0, &st, &bad, &beta, &ctx) == FF_OK, "%s: factor: %s", what, ctx.err_msg);
      CHECK(st == FF_LINSOL_INDEFINITE, "%s: status %d, expected INDEFINITE", what, st);
      CHECK(ff_linsol_get_stats(ls)->neg_pivots == -1, "%s: inertia %d, expected unknown (-1) from the LU", what,
            ff_linsol_get_stats(ls)->neg_pivots);
      if (st == FF_LINSOL_INDEFINITE) check_solve(ls, colptr, rowind, val, what);
    }
    ff_linsol_status st;
    int bad;
    double beta = 0;
    CHECK(ff_linsol_factor(ls, val, 1, &st, &bad, &beta, &ctx) == FF_OK, "damped: factor: %s", ctx.err_msg);
    CHECK(st == FF_LINSOL_DAMPED && beta > 0, "damped: status %d, beta %g", st, beta);
    ff_linsol_destroy(&ls);
  }
  free(colptr);
  free(rowind);
  free(val);
  return fails ? 1 : 0;
}
