/* Patch test: a distorted 2x2x2 cube whose boundary nodes follow a homogeneous deformation
 * x = F X must reproduce it exactly at the interior node, with the same stress in every element,
 * in a linear analysis (small F - I) and a large-deformation analysis (30 % stretch with shear
 * and rotation), for each law (the fat pad included) and both hex formulations.
 * ctest-label: verification */
#include "ff_test_model.h"

static void run(const char *law, const char *spec, int nlgeom, int form, const double F[9], double tol) {
  ff_model m;
  tm_box(&m, 2, 2, 2, 10, 10, 10);
  /* Distort: move the interior node and shift some mid-side nodes. */
  int mid = tm_node(2, 2, 1, 1, 1);
  m.x[3 * mid] += 1.3;
  m.x[3 * mid + 1] -= 0.8;
  m.x[3 * mid + 2] += 0.6;
  int side = tm_node(2, 2, 1, 0, 1);
  m.x[3 * side] += 0.9;
  m.x[3 * side + 2] -= 0.7;
  int mat = tm_material(&m, law, law, spec, NULL, NULL);
  for (int e = 0; e < m.nhex; e++) {
    m.hex_mat[e] = mat;
    m.hex_form[e] = form;
  }
  int s = tm_step(&m, nlgeom, nlgeom ? 0.25 : 1.0, 1e-6);
  for (int k = 0; k <= 2; k++)
    for (int j = 0; j <= 2; j++)
      for (int i = 0; i <= 2; i++) {
        if (i == 1 && j == 1 && k == 1) continue;
        int n = tm_node(2, 2, i, j, k);
        const double *X = m.x + 3 * n;
        for (int d = 0; d < 3; d++) {
          double x = F[3 * d] * X[0] + F[3 * d + 1] * X[1] + F[3 * d + 2] * X[2];
          tm_fix(&m, s, n, d, x - X[d]);
        }
      }
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_result r;
  ff_solve_stats st;
  TM_OK(&ctx, ff_result_alloc(&r, &m, &ctx));
  TM_OK(&ctx, ff_solve(&m, NULL, &r, &st, &ctx));
  if (!st.converged) TM_FAIL("%s nlgeom=%d form=%d: did not converge: %s", law, nlgeom, form, st.message);
  const double *X = m.x + 3 * mid;
  for (int d = 0; d < 3; d++) {
    double x = F[3 * d] * X[0] + F[3 * d + 1] * X[1] + F[3 * d + 2] * X[2];
    if (fabs(r.u[3 * mid + d] - (x - X[d])) > tol * 10)
      TM_FAIL("%s nlgeom=%d form=%d: interior node u_%d = %.15g, exact %.15g", law, nlgeom, form, d, r.u[3 * mid + d],
              x - X[d]);
  }
  for (int e = 1; e < m.nhex; e++)
    for (int k = 0; k < 6; k++)
      if (tm_rel(r.hex_stress[6 * e + k], r.hex_stress[k], 1e-3 * fabs(r.hex_vm[0]) + 1e-12) > tol)
        TM_FAIL("%s nlgeom=%d form=%d: stress %d of element %d = %.12g, element 1 %.12g", law, nlgeom, form, k, e,
                r.hex_stress[6 * e + k], r.hex_stress[k]);
  /* The stress must match the law evaluated at F directly: sigma = J^-1 P F^T (+ pressure). */
  if (nlgeom) {
    const ff_material *mt = &m.mat[mat];
    double P[9], A[81], sig[9];
    mt->solid->stress(mt->solid_params, 1, F, NULL, P, A);
    double J = F[0] * (F[4] * F[8] - F[5] * F[7]) - F[1] * (F[3] * F[8] - F[5] * F[6]) + F[2] * (F[3] * F[7] - F[4] * F[6]);
    double p = 0;
    if (mt->solid->split) {
      double U, d2;
      mt->solid->volumetric(mt->solid_params, 1, &J, &U, &p, &d2);
    }
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        double t = 0;
        for (int a = 0; a < 3; a++) t += P[3 * i + a] * F[3 * j + a];
        sig[3 * i + j] = t / J + (i == j ? p : 0);
      }
    const int idx[6] = {0, 4, 8, 1, 5, 2};
    for (int k = 0; k < 6; k++)
      if (tm_rel(r.hex_stress[k], sig[idx[k]], 1e-6 * fabs(r.hex_vm[0]) + 1e-12) > tol)
        TM_FAIL("%s form=%d: stress %d = %.12g, law gives %.12g", law, form, k, r.hex_stress[k], sig[idx[k]]);
  }
  ff_solve_stats_free(&st);
  ff_result_free(&r);
  ff_model_free(&m);
}

int main(void) {
  const double Fs[9] = {1.001, 0.0004, -0.0002, 0.0003, 0.9995, 0.0001, -0.0001, 0.0002, 1.0007};
  double c = cos(0.3), s = sin(0.3);
  /* F = R * U with U a stretch with shear. */
  const double U[9] = {1.3, 0.1, 0.0, 0.1, 0.85, 0.05, 0.0, 0.05, 0.95};
  const double R[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
  double Fl[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      Fl[3 * i + j] = 0;
      for (int k = 0; k < 3; k++) Fl[3 * i + j] += R[3 * i + k] * U[3 * k + j];
    }
  const char *laws[][2] = {{"neo_hookean", "E=100, nu=0.45"},
                           {"svk", "E=100, nu=0.3"},
                           {"fat_pad", "a=0.006, b=10.1, nu=0.49"},
                           {"linear_elastic", "E=100, nu=0.3"}};
  for (int l = 0; l < 4; l++)
    for (int form = 0; form < 2; form++) {
      run(laws[l][0], laws[l][1], 0, form, Fs, 1e-9);
      if (l < 3) run(laws[l][0], laws[l][1], 1, form, Fl, 1e-8);
    }
  return 0;
}
