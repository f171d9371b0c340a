/* Newton converges quadratically with the consistent tangent: one neo-Hookean element
 * stretched by 40 % in a single increment (and a fat-pad element compressed by 30 %) converges
 * in a handful of iterations, and in the asymptotic range each relative residual is at most
 * C r^2 of the previous one (log r_{k+1} / log r_k >= 1.8 once r_k < 1e-2). The uniaxial stress
 * must match the law's own closed form at that stretch: sigma = J^-1 P F^T with the lateral
 * stretch from the solution.
 * ctest-label: verification */
#include "ff_test_model.h"

typedef struct {
  double r[64];
  int n;
} history;

static void record(void *data, const ff_progress *p) {
  history *h = data;
  if (h->n < 64) h->r[h->n++] = p->residual;
}

static void run(const char *law, const char *spec, double stretch) {
  ff_model m;
  int mat;
  int s = tm_sym_cube(&m, law, spec, &mat);
  /* the face x = 10 moves to 10 * stretch */
  for (int k = 0; k <= 1; k++)
    for (int j = 0; j <= 1; j++) tm_fix(&m, s, tm_node(1, 1, 1, j, k), 0, 10.0 * (stretch - 1));
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_result r;
  ff_solve_stats st;
  history h = {{0}, 0};
  ff_solver_options o;
  ff_solver_options_default(&o);
  o.tol_force = 1e-10; /* converge to round-off: the stress is compared with the closed form */
  o.tol_energy = 1e-16;
  o.method = FF_METHOD_NEWTON; /* the quadratic rate is full Newton's */
  o.progress = record;
  o.progress_data = &h;
  TM_OK(&ctx, ff_result_alloc(&r, &m, &ctx));
  TM_OK(&ctx, ff_solve(&m, &o, &r, &st, &ctx));
  if (!st.converged) TM_FAIL("%s: did not converge in one increment: %s", law, st.message);
  if (getenv("FF_TEST_VERBOSE"))
    for (int k = 0; k < h.n; k++) printf("%s iteration %d residual %.3e\n", law, k + 1, h.r[k]);
  if (h.n > 8) TM_FAIL("%s: %d iterations for one increment", law, h.n);
  int checked = 0;
  for (int k = 0; k + 1 < h.n; k++)
    if (h.r[k] < 1e-2 && h.r[k + 1] > 1e-13) {
      double order = log(h.r[k + 1]) / log(h.r[k]);
      if (order < 1.8) TM_FAIL("%s: residual %.3e -> %.3e: convergence order %.2f < 1.8", law, h.r[k], h.r[k + 1], order);
      checked++;
    }
  if (checked == 0) TM_FAIL("%s: no iteration in the asymptotic range to check (%d iterations)", law, h.n);
  /* Closed form: the homogeneous F = diag(stretch, l2, l3) of the solution, stress from the law. */
  int n = tm_node(1, 1, 1, 1, 1);
  double F[9] = {stretch, 0, 0, 0, 1 + r.u[3 * n + 1] / 10, 0, 0, 0, 1 + r.u[3 * n + 2] / 10};
  double P[9], A[81], J = F[0] * F[4] * F[8], p = 0;
  m.mat[mat].solid->stress(m.mat[mat].solid_params, 1, F, NULL, P, A);
  if (m.mat[mat].solid->split) {
    double U, d2;
    m.mat[mat].solid->volumetric(m.mat[mat].solid_params, 1, &J, &U, &p, &d2);
  }
  double s11 = P[0] * F[0] / J + p, s22 = P[4] * F[4] / J + p;
  if (tm_rel(r.hex_stress[0], s11, 1e-9) > 1e-8) TM_FAIL("%s: s11 = %.12g, law %.12g", law, r.hex_stress[0], s11);
  if (fabs(r.hex_stress[1]) > 1e-8 * fabs(s11) || fabs(s22) > 1e-8 * fabs(s11))
    TM_FAIL("%s: lateral stress not free: %.3e (law %.3e)", law, r.hex_stress[1], s22);
  /* The reaction on the moving face equals s11 times the current face area. */
  double area = 100 * F[4] * F[8], rf = 0;
  for (int k = 0; k <= 1; k++)
    for (int j = 0; j <= 1; j++) rf += r.rf[3 * tm_node(1, 1, 1, j, k)];
  if (tm_rel(rf, s11 * area, 1e-9) > 1e-8) TM_FAIL("%s: reaction %.12g, stress x area %.12g", law, rf, s11 * area);
  ff_solve_stats_free(&st);
  ff_result_free(&r);
  ff_model_free(&m);
}

int main(void) {
  run("neo_hookean", "E=100, nu=0.45", 1.4);
  run("svk", "E=100, nu=0.3", 1.3);
  run("fat_pad", "a=0.006, b=10.1, nu=0.49", 0.7);
  return 0;
}
