/* hex8 element: shape functions (partition of unity, derivatives), zero force at u = 0, internal
 * force against finite differences of the energy, the 24x24 tangent against central finite
 * differences of the force (relative error < 1e-6) and its symmetry, for every solid law in
 * both formulations; the linear variant's f = K u.
 * ctest-label: unit */
#include "ff_test_model.h"

static double frand(unsigned *s) {
  *s = *s * 1103515245u + 12345u;
  return ((*s >> 8) & 0xFFFF) / 65535.0 * 2.0 - 1.0;
}

static void check_shape(void) {
  unsigned seed = 7;
  for (int t = 0; t < 20; t++) {
    double xi[3] = {frand(&seed), frand(&seed), frand(&seed)}, N[8], dN[24];
    ff_hex8_shape(xi, N, dN);
    double sum = 0, ds[3] = {0};
    for (int a = 0; a < 8; a++) {
      sum += N[a];
      for (int j = 0; j < 3; j++) ds[j] += dN[3 * a + j];
    }
    if (fabs(sum - 1) > 1e-14) TM_FAIL("partition of unity: sum N = %.17g", sum);
    for (int j = 0; j < 3; j++)
      if (fabs(ds[j]) > 1e-14) TM_FAIL("sum dN/dxi_%d = %g", j, ds[j]);
    for (int j = 0; j < 3; j++) {
      double h = 1e-6, xp[3] = {xi[0], xi[1], xi[2]}, xm[3] = {xi[0], xi[1], xi[2]}, Np[8], Nm[8], d[24];
      xp[j] += h;
      xm[j] -= h;
      ff_hex8_shape(xp, Np, d);
      ff_hex8_shape(xm, Nm, d);
      for (int a = 0; a < 8; a++) {
        double fd = (Np[a] - Nm[a]) / (2 * h);
        if (fabs(fd - dN[3 * a + j]) > 1e-9) TM_FAIL("dN_%d/dxi_%d = %g, finite difference %g", a, j, dN[3 * a + j], fd);
      }
    }
  }
  /* Kronecker property at the nodes. */
  static const double s[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                 {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  for (int b = 0; b < 8; b++) {
    double N[8], dN[24];
    ff_hex8_shape(s[b], N, dN);
    for (int a = 0; a < 8; a++)
      if (fabs(N[a] - (a == b)) > 1e-15) TM_FAIL("N_%d at node %d = %g", a, b, N[a]);
  }
}

static void check_law(const char *law, const char *spec, double umag) {
  ff_model m;
  tm_box(&m, 1, 1, 1, 10, 10, 10);
  int mat = tm_material(&m, law, law, spec, NULL, NULL);
  unsigned seed = 12345;
  double X[24], u[24];
  for (int a = 0; a < 8; a++)
    for (int i = 0; i < 3; i++) X[3 * a + i] = m.x[3 * m.hex[a] + i] + 1.5 * frand(&seed);
  /* A rotation plus stretch plus noise, so the state is genuinely large. */
  double c = cos(0.4), sn = sin(0.4);
  for (int a = 0; a < 8; a++) {
    double x = X[3 * a], y = X[3 * a + 1], z = X[3 * a + 2];
    double xr = c * x - sn * y, yr = sn * x + c * y;
    u[3 * a] = umag * (xr * 1.1 - x) + umag * frand(&seed);
    u[3 * a + 1] = umag * (yr * 0.95 - y) + umag * frand(&seed);
    u[3 * a + 2] = umag * (z * 0.9 - z) + umag * frand(&seed);
  }
  for (int form = 0; form < 2; form++) {
    ff_hex8_out o, op, om;
    double X0u[24] = {0};
    if (ff_hex8_eval(X, X0u, &m.mat[mat], form, 1, 1, 1, &o) != FF_OK) TM_FAIL("%s: eval at u=0 failed", law);
    for (int k = 0; k < 24; k++)
      if (fabs(o.f[k]) > 1e-10) TM_FAIL("%s form %d: force at u = 0 is %g", law, form, o.f[k]);
    if (ff_hex8_eval(X, u, &m.mat[mat], form, 1, 1, 1, &o) != FF_OK) TM_FAIL("%s: eval failed", law);
    double kmax = 0, fmax_ = 0;
    for (int k = 0; k < 576; k++) kmax = fmax(kmax, fabs(o.K[k]));
    for (int k = 0; k < 24; k++) fmax_ = fmax(fmax_, fabs(o.f[k]));
    double h = 1e-6;
    double errK = 0, errf = 0, asym = 0;
    for (int q = 0; q < 24; q++) {
      double up[24], um[24];
      memcpy(up, u, sizeof(u));
      memcpy(um, u, sizeof(u));
      up[q] += h;
      um[q] -= h;
      if (ff_hex8_eval(X, up, &m.mat[mat], form, 1, 0, 0, &op) != FF_OK ||
          ff_hex8_eval(X, um, &m.mat[mat], form, 1, 0, 0, &om) != FF_OK)
        TM_FAIL("%s: perturbed eval failed", law);
      double fd_e = (op.energy - om.energy) / (2 * h);
      errf = fmax(errf, fabs(fd_e - o.f[q]));
      for (int r = 0; r < 24; r++) {
        double fd = (op.f[r] - om.f[r]) / (2 * h);
        errK = fmax(errK, fabs(fd - o.K[24 * r + q]));
      }
    }
    for (int r = 0; r < 24; r++)
      for (int q = 0; q < 24; q++) asym = fmax(asym, fabs(o.K[24 * r + q] - o.K[24 * q + r]));
    if (errK / kmax > 1e-6) TM_FAIL("%s form %d: tangent vs finite differences: rel error %.3e", law, form, errK / kmax);
    if (errf / fmax_ > 1e-6) TM_FAIL("%s form %d: force vs energy derivative: rel error %.3e", law, form, errf / fmax_);
    if (asym / kmax > 1e-10) TM_FAIL("%s form %d: tangent not symmetric: %.3e", law, form, asym / kmax);

    /* Linear variant: f = K u with K the tangent at u = 0. */
    ff_hex8_out l0, l1;
    if (ff_hex8_eval(X, X0u, &m.mat[mat], form, 1, 1, 0, &l0) != FF_OK) TM_FAIL("eval");
    if (ff_hex8_eval(X, u, &m.mat[mat], form, 0, 1, 1, &l1) != FF_OK) TM_FAIL("linear eval");
    double e = 0;
    for (int r = 0; r < 24; r++) {
      double s = 0;
      for (int q = 0; q < 24; q++) {
        s += l0.K[24 * r + q] * u[q];
        e = fmax(e, fabs(l0.K[24 * r + q] - l1.K[24 * r + q]));
      }
      e = fmax(e, fabs(s - l1.f[r]) / (umag > 0 ? 1 : 1));
    }
    double k0 = 0;
    for (int k = 0; k < 576; k++) k0 = fmax(k0, fabs(l0.K[k]));
    if (e / k0 > 1e-10) TM_FAIL("%s form %d: linear element differs from the tangent at u = 0: %.3e", law, form, e / k0);
  }
  ff_model_free(&m);
}

int main(void) {
  check_shape();
  check_law("linear_elastic", "E=100, nu=0.3", 0.5);
  check_law("svk", "E=100, nu=0.3", 0.5);
  check_law("neo_hookean", "E=100, nu=0.45", 1.0);
  check_law("neo_hookean", "C10=0.5, D1=0.01", 1.0);
  check_law("fat_pad", "a=0.006, b=10.1, nu=0.49", 1.0);
  return 0;
}
