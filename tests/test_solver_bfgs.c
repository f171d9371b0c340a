/* BFGS against full Newton on the same problems (footfe/solver.h, FF_METHOD_BFGS):
 *  1. the large-deflection cantilever of test_solver_cantilever (PL^2/EI = 3, 10 fixed
 *     increments) and
 *  2. a fat-pad block compressed by 40 % with automatic increments (nearly incompressible,
 *     exponentially stiffening),
 * both solved to a tight tolerance (relative residual 1e-9): the two methods must give the same
 * displacements to 1e-6 (relative to the largest displacement), BFGS must take fewer
 * factorisations than full Newton and some quasi-Newton iterations, and full Newton none.
 *  3. With at most 4 iterations per increment and the same tight tolerance, one increment of a
 *     30 % stretch is beyond BFGS's (superlinear) rate but within Newton's (quadratic): the
 *     solver must retry the increment with full Newton and converge without a cut back.
 * ctest-label: verification */
#include "ff_test_model.h"

typedef struct {
  ff_model m;
  int probe; /* node whose displacement is reported */
} problem;

static void cantilever(problem *p) {
  const double L = 100, b = 4, h = 4, E = 1000, I = b * h * h * h / 12, P = 3 * E * I / (L * L);
  const int nx = 100, ny = 2, nz = 4;
  tm_box(&p->m, nx, ny, nz, L, b, h);
  int mat = tm_material(&p->m, "svk", "svk", "E=1000, nu=0", NULL, NULL);
  for (int e = 0; e < p->m.nhex; e++) p->m.hex_mat[e] = mat;
  int s = tm_step(&p->m, 1, 0.1, 1e-4);
  p->m.step[s].direct = 1;
  for (int k = 0; k <= nz; k++)
    for (int j = 0; j <= ny; j++) {
      for (int d = 0; d < 3; d++) tm_fix(&p->m, s, tm_node(nx, ny, 0, j, k), d, 0.0);
      double wj = (j == 0 || j == ny) ? 0.5 : 1.0, wk = (k == 0 || k == nz) ? 0.5 : 1.0;
      tm_load(&p->m, s, tm_node(nx, ny, nx, j, k), 2, -P * wj * wk / (ny * nz));
    }
  p->probe = tm_node(nx, ny, nx, ny / 2, nz / 2);
}

static void pad_block(problem *p) {
  const int n = 4;
  tm_box(&p->m, n, n, n, 20, 20, 10);
  int mat = tm_material(&p->m, "pad", "fat_pad", "a=0.006, b=10.1, nu=0.49", NULL, NULL);
  for (int e = 0; e < p->m.nhex; e++) p->m.hex_mat[e] = mat;
  int s = tm_step(&p->m, 1, 0.2, 1e-5);
  /* Bottom fixed; top pressed down by 4 mm (40 %), free to bulge sideways. */
  for (int j = 0; j <= n; j++)
    for (int i = 0; i <= n; i++) {
      for (int d = 0; d < 3; d++) tm_fix(&p->m, s, tm_node(n, n, i, j, 0), d, 0.0);
      tm_fix(&p->m, s, tm_node(n, n, i, j, n), 2, -4.0);
    }
  p->probe = tm_node(n, n, n, n / 2, n / 2);
}

static void stretch(problem *p) {
  tm_box(&p->m, 1, 1, 1, 10, 10, 10);
  int mat = tm_material(&p->m, "neo", "neo_hookean", "E=100, nu=0.45", NULL, NULL);
  p->m.hex_mat[0] = mat;
  int s = tm_step(&p->m, 1, 1.0, 1e-6);
  p->m.step[s].max_iter = 4;
  for (int k = 0; k <= 1; k++)
    for (int j = 0; j <= 1; j++)
      for (int i = 0; i <= 1; i++) {
        int q = tm_node(1, 1, i, j, k);
        if (i == 0) tm_fix(&p->m, s, q, 0, 0.0);
        if (j == 0) tm_fix(&p->m, s, q, 1, 0.0);
        if (k == 0) tm_fix(&p->m, s, q, 2, 0.0);
        if (i == 1) tm_fix(&p->m, s, q, 0, 3.0);
      }
  p->probe = tm_node(1, 1, 1, 1, 1);
}

typedef struct {
  double *u;
  int n;
  ff_solve_stats st;
} outcome;

static outcome run(void (*build)(problem *), int method, const char *what) {
  problem p;
  build(&p);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_result r;
  outcome o;
  ff_solver_options opt;
  ff_solver_options_default(&opt);
  opt.method = method;
  opt.tol_force = 1e-9;
  opt.tol_energy = 1e-14;
  TM_OK(&ctx, ff_result_alloc(&r, &p.m, &ctx));
  TM_OK(&ctx, ff_solve(&p.m, &opt, &r, &o.st, &ctx));
  if (!o.st.converged)
    TM_FAIL("%s (%s): did not converge: %s", what, method == FF_METHOD_BFGS ? "BFGS" : "Newton", o.st.message);
  o.n = 3 * p.m.nnode;
  o.u = tm_alloc(sizeof(double) * (size_t)o.n);
  memcpy(o.u, r.u, sizeof(double) * (size_t)o.n);
  if (getenv("FF_TEST_VERBOSE"))
    printf("%s %s: %d increments, %d iterations, %d factorisations, %d quasi-Newton, %d retries, probe uz %.9g\n", what,
           method == FF_METHOD_BFGS ? "BFGS" : "Newton", o.st.nincrements, o.st.niterations, o.st.nfactorisations,
           o.st.nquasi, o.st.nretries, r.u[3 * p.probe + 2]);
  ff_result_free(&r);
  ff_model_free(&p.m);
  return o;
}

static void compare(void (*build)(problem *), const char *what) {
  outcome b = run(build, FF_METHOD_BFGS, what), n = run(build, FF_METHOD_NEWTON, what);
  double umax = 0, dmax = 0;
  for (int d = 0; d < n.n; d++) {
    umax = fmax(umax, fabs(n.u[d]));
    dmax = fmax(dmax, fabs(n.u[d] - b.u[d]));
  }
  if (!(dmax <= 1e-6 * umax)) TM_FAIL("%s: BFGS and Newton differ by %.3e (largest displacement %.3e)", what, dmax, umax);
  if (n.st.nquasi != 0 || n.st.nfactorisations != n.st.niterations)
    TM_FAIL("%s: full Newton took %d quasi-Newton iterations and %d factorisations in %d iterations", what,
            n.st.nquasi, n.st.nfactorisations, n.st.niterations);
  if (b.st.nquasi == 0 || b.st.nfactorisations >= n.st.nfactorisations)
    TM_FAIL("%s: BFGS took %d factorisations and %d quasi-Newton iterations (Newton %d factorisations)", what,
            b.st.nfactorisations, b.st.nquasi, n.st.nfactorisations);
  free(b.u);
  free(n.u);
  ff_solve_stats_free(&b.st);
  ff_solve_stats_free(&n.st);
}

int main(void) {
  compare(cantilever, "large-deflection cantilever");
  compare(pad_block, "fat-pad block");
  outcome o = run(stretch, FF_METHOD_BFGS, "30 % stretch, 4 iterations");
  if (o.st.nretries != 1 || o.st.ncutbacks != 0)
    TM_FAIL("30 %% stretch: %d retries with full Newton and %d cut backs (expected 1 and 0)", o.st.nretries,
            o.st.ncutbacks);
  free(o.u);
  ff_solve_stats_free(&o.st);
  return 0;
}
