/* ctest-timeout: 1500 (about 10 s in the release build; the sanitizer build, Debug with ASan and UBSan, takes about 7 minutes alone) */
/* Hertz contact: an elastic body with a paraboloidal sole z = r^2 / (2R) pressed onto a rigid
 * frictionless plane by a force F. Hertz (Johnson, Contact Mechanics, 1985, sec. 4.2, with a rigid
 * plane): contact radius a = (3 F R / (4 E*))^(1/3), E* = E / (1 - nu^2), pressure
 * p(r) = p0 sqrt(1 - r^2/a^2), p0 = 3 F / (2 pi a^2).
 * Model: a quarter (symmetry planes x = 0, y = 0) of a block 20 x 20 x 20 mm = 13 a, linear elastic
 * (small strain, the theory's), graded hex8 mesh with 0.15 mm = a/10 elements over the contact
 * zone, F on the top face by tributary area. a and p0 are fitted to the nodal pressures (contact
 * force over current tributary area) along the sole by least squares of p^2 = p0^2 (1 - r^2/a^2),
 * which is linear in r^2 (documented in docs/contact.md); the tolerance is the 5 % on both,
 * and the force balance is exact to 1e-6. */
/* ctest-label: verification */
#include "test_contact_util.h"


static const double R = 100.0, E = 10.0, NU = 0.3, A_TARGET = 1.5, LEN = 20.0;

/* Graded coordinates: n_fine cells of size h up to x_fine, then a geometric progression to len. */
static int graded(double h, double x_fine, double len, double q, double *c) {
  int n = 0;
  c[n++] = 0.0;
  while (c[n - 1] < x_fine - 1e-9) c[n] = c[n - 1] + h, n++;
  double d = h;
  while (c[n - 1] < len - 1e-9) {
    d *= q;
    double next = c[n - 1] + d;
    if (next > len - 0.5 * d) next = len;
    c[n++] = next;
  }
  return n - 1; /* cells */
}

int main(void) {
  const double Es = E / (1 - NU * NU);
  const double F = 4.0 * Es * A_TARGET * A_TARGET * A_TARGET / (3.0 * R); /* full-body force */
  const double a_h = pow(3 * F * R / (4 * Es), 1.0 / 3.0), p0_h = 3 * F / (2 * M_PI * a_h * a_h);
  double cx[256], cz[256];
  const double h = A_TARGET / 10;
  int nx = graded(h, 1.1 * A_TARGET, LEN, 1.5, cx), nz = graded(h, 1.0, LEN, 1.5, cz);
  ff_model m;
  tm_box(&m, nx, nx, nz, 1, 1, 1);
  /* Map the unit box onto the graded block with the paraboloidal sole. */
  for (int k = 0; k <= nz; k++)
    for (int j = 0; j <= nx; j++)
      for (int i = 0; i <= nx; i++) {
        int v = tm_node(nx, nx, i, j, k);
        double x = cx[i], y = cx[j], z0 = (x * x + y * y) / (2 * R), t = cz[k] / LEN;
        m.x[3 * v] = x;
        m.x[3 * v + 1] = y;
        m.x[3 * v + 2] = z0 + t * (LEN - z0);
      }
  char spec[64];
  snprintf(spec, sizeof(spec), "E=%g, nu=%g", E, NU);
  int mat = tm_material(&m, "body", "linear_elastic", spec, NULL, NULL);
  for (int e = 0; e < m.nhex; e++) m.hex_mat[e] = mat;
  int st = tm_step(&m, 0, 1.0, 1e-4);
  for (int v = 0; v < m.nnode; v++) {
    if (m.x[3 * v] == 0.0) tm_fix(&m, st, v, 0, 0.0);
    if (m.x[3 * v + 1] == 0.0) tm_fix(&m, st, v, 1, 0.0);
  }
  /* Sole: the k = 0 layer. Load F/4 on the quarter's top, by tributary area. */
  int *sole = tm_alloc(sizeof(int) * (size_t)(nx + 1) * (nx + 1)), ns = 0;
  for (int j = 0; j <= nx; j++)
    for (int i = 0; i <= nx; i++) sole[ns++] = tm_node(nx, nx, i, j, 0);
  int set = tc_nset(&m, "SOLE", ns, sole);
  tc_plane(&m, set, (double[3]){0, 0, 0}, (double[3]){0, 0, 1}, 0.0);
  for (int j = 0; j <= nx; j++)
    for (int i = 0; i <= nx; i++) {
      double wx = 0.5 * ((i > 0 ? cx[i] - cx[i - 1] : 0) + (i < nx ? cx[i + 1] - cx[i] : 0));
      double wy = 0.5 * ((j > 0 ? cx[j] - cx[j - 1] : 0) + (j < nx ? cx[j + 1] - cx[j] : 0));
      tm_load(&m, st, tm_node(nx, nx, i, j, nz), 2, -0.25 * F * wx * wy / (LEN * LEN));
    }
  ff_result r;
  ff_solve_stats ss;
  tc_solve(&m, &r, &ss, NULL);
  CHECK(ss.converged, "not converged: %s", ss.message);
  /* Least squares of p^2 against r^2 over the loaded sole nodes (the outermost loaded ring, which
   * straddles the contact edge, left out). */
  double total = 0, Sx = 0, Sy = 0, Sxx = 0, Sxy = 0, rmax = 0;
  int n = 0;
  for (int q = 0; q < ns; q++) {
    int v = sole[q];
    total += r.fc[3 * v + 2];
    if (r.fc[3 * v + 2] > 0) {
      double rr = hypot(m.x[3 * v], m.x[3 * v + 1]);
      if (rr > rmax) rmax = rr;
    }
  }
  for (int q = 0; q < ns; q++) {
    int v = sole[q];
    double rr = hypot(m.x[3 * v], m.x[3 * v + 1]);
    if (!(r.fc[3 * v + 2] > 0) || rr > rmax - 1.5 * h || r.contact_area[v] <= 0) continue;
    double p = r.fc[3 * v + 2] / r.contact_area[v];
    double X = rr * rr, Y = p * p;
    Sx += X, Sy += Y, Sxx += X * X, Sxy += X * Y, n++;
  }
  double slope = (n * Sxy - Sx * Sy) / (n * Sxx - Sx * Sx), icpt = (Sy - slope * Sx) / n;
  double p0 = sqrt(icpt), a = sqrt(-icpt / slope);
  double pc = r.fc[3 * sole[0] + 2] / r.contact_area[sole[0]];
  CHECK(fabs(total - 0.25 * F) < 1e-6 * 0.25 * F, "contact force %.9g, applied %.9g", total, 0.25 * F);
  CHECK(fabs(a - a_h) < 0.05 * a_h, "contact radius %.4f mm, Hertz %.4f mm (%.1f %%)", a, a_h, 100 * (a / a_h - 1));
  CHECK(fabs(p0 - p0_h) < 0.05 * p0_h, "peak pressure %.4f MPa, Hertz %.4f MPa (%.1f %%)", p0, p0_h,
        100 * (p0 / p0_h - 1));
  CHECK(fabs(pc - p0_h) < 0.05 * p0_h, "centre node pressure %.4f MPa, Hertz %.4f MPa", pc, p0_h);
  if (getenv("FF_TEST_VERBOSE"))
    printf("%d x %d x %d hex8, F = %.4f N: a = %.4f mm (Hertz %.4f, %+.2f %%), p0 = %.4f MPa (Hertz %.4f, %+.2f %%), "
           "centre node %.4f MPa, outermost loaded node r = %.3f mm, %d fitted nodes; %d iterations, %d augmentations, "
           "%.2f s\n",
           nx, nx, nz, F, a, a_h, 100 * (a / a_h - 1), p0, p0_h, 100 * (p0 / p0_h - 1), pc, rmax, n, ss.niterations,
           ss.naugment, ss.t_total);
  free(sole);
  ff_result_free(&r);
  ff_solve_stats_free(&ss);
  ff_model_free(&m);
  return fails ? 1 : 0;
}
