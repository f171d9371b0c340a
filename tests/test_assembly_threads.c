/* Assembly is independent of the thread count: the tangent and internal force of a box with
 * rods at a random large displacement agree between 1 and 2 threads to 1e-12 relative (the
 * serial scatter in element order makes them identical), and so does a whole nonlinear solve.
 * ctest-label: unit */
#include <omp.h>

#include "assembly/assembly.h"
#include "ff_test_model.h"

static void build(ff_model *m) {
  tm_box(m, 7, 5, 4, 14, 10, 8);
  int mat = tm_material(m, "tissue", "neo_hookean", "E=10, nu=0.45", NULL, NULL);
  int rod = tm_material(m, "lig", NULL, NULL, "linear", "E=100");
  for (int e = 0; e < m->nhex; e++) m->hex_mat[e] = mat;
  int pairs[12] = {tm_node(7, 5, 0, 0, 4), tm_node(7, 5, 7, 5, 4), tm_node(7, 5, 0, 5, 0), tm_node(7, 5, 7, 0, 0),
                   tm_node(7, 5, 3, 2, 4), tm_node(7, 5, 5, 4, 0), tm_node(7, 5, 1, 1, 1), tm_node(7, 5, 6, 3, 3),
                   tm_node(7, 5, 2, 0, 0), tm_node(7, 5, 2, 5, 4), tm_node(7, 5, 0, 3, 2), tm_node(7, 5, 7, 3, 2)};
  tm_rods(m, 6, pairs, rod, 1.0);
}

int main(void) {
  ff_model m;
  build(&m);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_system S1, S2;
  TM_OK(&ctx, ff_system_create(&m, &S1, &ctx));
  TM_OK(&ctx, ff_system_create(&m, &S2, &ctx));
  int n = 3 * m.nnode;
  double *u = tm_alloc(sizeof(double) * n), *f1 = tm_alloc(sizeof(double) * n), *f2 = tm_alloc(sizeof(double) * n);
  unsigned char *fixed = tm_alloc(n);
  unsigned s = 1;
  for (int i = 0; i < n; i++) {
    s = s * 1664525u + 1013904223u;
    u[i] = 0.3 * ((s >> 9) / 8388608.0 - 0.5);
  }
  ff_assembly_args a = {.u = u, .nlgeom = 1, .want_K = 1, .fixed = fixed, .diag_fixed = 1, .fint = f1, .nthreads = 1};
  double e1, e2;
  int bad;
  TM_OK(&ctx, ff_system_assemble(&S1, &m, &a, &e1, &bad));
  a.fint = f2;
  a.nthreads = 2;
  TM_OK(&ctx, ff_system_assemble(&S2, &m, &a, &e2, &bad));
  double kmax = 0, fm = 0, dk = 0, df = 0;
  for (long k = 0; k < S1.nnz; k++) {
    kmax = fmax(kmax, fabs(S1.val[k]));
    dk = fmax(dk, fabs(S1.val[k] - S2.val[k]));
  }
  for (int i = 0; i < n; i++) {
    fm = fmax(fm, fabs(f1[i]));
    df = fmax(df, fabs(f1[i] - f2[i]));
  }
  if (dk > 1e-12 * kmax || df > 1e-12 * fm || fabs(e1 - e2) > 1e-12 * fabs(e1))
    TM_FAIL("1 vs 2 threads: tangent %.3e, force %.3e, energy %.3e (relative)", dk / kmax, df / fm, fabs(e1 - e2) / fabs(e1));

  /* A whole solve: clamp one end, pull and twist the other. */
  int st_ = tm_step(&m, 1, 0.5, 1e-3);
  for (int k = 0; k <= 4; k++)
    for (int j = 0; j <= 5; j++) {
      int n0 = tm_node(7, 5, 0, j, k), n1 = tm_node(7, 5, 7, j, k);
      for (int d = 0; d < 3; d++) tm_fix(&m, st_, n0, d, 0);
      tm_fix(&m, st_, n1, 0, 2.0);
      tm_fix(&m, st_, n1, 1, 0.3 * (m.x[3 * n1 + 2] - 4));
      tm_fix(&m, st_, n1, 2, -0.3 * (m.x[3 * n1 + 1] - 5));
    }
  double *ur[2];
  for (int t = 0; t < 2; t++) {
    ff_solver_options o;
    ff_solver_options_default(&o);
    o.nthreads = t + 1;
    ff_result r;
    ff_solve_stats st;
    TM_OK(&ctx, ff_result_alloc(&r, &m, &ctx));
    TM_OK(&ctx, ff_solve(&m, &o, &r, &st, &ctx));
    if (!st.converged) TM_FAIL("solve with %d threads did not converge: %s", t + 1, st.message);
    ur[t] = tm_alloc(sizeof(double) * n);
    memcpy(ur[t], r.u, sizeof(double) * n);
    ff_solve_stats_free(&st);
    ff_result_free(&r);
  }
  double um = 0, du = 0;
  for (int i = 0; i < n; i++) {
    um = fmax(um, fabs(ur[0][i]));
    du = fmax(du, fabs(ur[0][i] - ur[1][i]));
  }
  if (du > 1e-12 * um) TM_FAIL("solution differs between 1 and 2 threads: %.3e relative", du / um);
  free(ur[0]);
  free(ur[1]);
  free(u);
  free(f1);
  free(f2);
  free(fixed);
  ff_system_destroy(&S1);
  ff_system_destroy(&S2);
  ff_model_free(&m);
  return 0;
}
