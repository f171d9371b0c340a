/* ctest-label: verification */
/* Plantar pressure grid, a Hertz-like contact p = p0 sqrt(1 - r^2/a^2) (p0 = 0.3 MPa, a = 30 mm,
 * centred on sensor centre (2.5, 2.5)) sampled at the nodes of a regular mesh of [-a, a]^2
 * around the centre, h = a/30 and a/60. The exact load is 2/3 p0 pi a^2.
 * - Conservation: grid force = sum of nodal forces to 1e-12 relative (same field integrated);
 *   on the mesh jiggled by up to 0.2 h (non-affine faces, where the bilinear field is not a
 *   polynomial in x, y and the degree-5 rule is not exact) to 1e-9 (measured 3.4e-11 at h = a/30).
 * - Load: |F - 2/3 p0 pi a^2| / (2/3 p0 pi a^2) <= 2e-3 at h = a/60 (measured 6.0e-4; the
 *   bilinear interpolant of the square-root edge converges as h^1.5) and the error falls by more
 *   than 2x from h = a/30 to a/60 (measured 2.8x = 2^1.5).
 * - COP at the centre to 1e-9 mm (the mesh is symmetric about it).
 * - Peak: the centre sensor, reading the exact mean of p over its square to 2e-4 relative
 *   (interpolation error ~ h^2 |p"| / 8 = 3e-5 at h = 0.5 mm; measured 4.7e-5).
 * - Contact (threshold 10 kPa) within one sensor ring of the disc: the sensors wholly inside the
 *   disc r < a - s sqrt 2 are all in contact, none beyond r > a + s sqrt 2. */
#include "ff_test_plantar.h"
#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static const double P0 = 0.3, RA = 30.0, CX = 2.5, CY = 2.5;

static double hertz(double x, double y, const void *d) {
  double r2 = ((x - CX) * (x - CX) + (y - CY) * (y - CY)) / (RA * RA);
  return r2 < 1.0 ? P0 * sqrt(1.0 - r2) : 0.0;
}

/* The exact mean of p over a square of side s centred at the disc centre (10 x 10 Gauss-Legendre
 * product rule on 4 x 4 sub-squares; p is smooth there). */
static double centre_mean(double s) {
  static const double x5[5] = {0.1488743389816312, 0.4333953941292472, 0.6794095682990244, 0.8650633666889845,
                               0.9739065285171717};
  static const double w5[5] = {0.2955242247147529, 0.2692667193099963, 0.2190863625159820, 0.1494513491505806,
                               0.0666713443086881};
  double sum = 0;
  const int nsub = 4;
  double hs = s / nsub;
  for (int a = 0; a < nsub; a++)
    for (int b = 0; b < nsub; b++)
      for (int i = 0; i < 10; i++)
        for (int j = 0; j < 10; j++) {
          double xi = (i < 5 ? -x5[i] : x5[i - 5]), wi = w5[i % 5], eta = (j < 5 ? -x5[j] : x5[j - 5]), wj = w5[j % 5];
          double x = CX - 0.5 * s + (a + 0.5 + 0.5 * xi) * hs, y = CY - 0.5 * s + (b + 0.5 + 0.5 * eta) * hs;
          sum += 0.25 * wi * wj * hertz(x, y, NULL);
        }
  return sum / (nsub * nsub);
}

static double run(int ne, int checks, double jiggle) {
  tp_contact t = {0};
  unsigned long long rng = 0x13198A2E03707344ull;
  tp_patch(&t, CX - RA, CX + RA, CY - RA, CY + RA, ne, ne, hertz, NULL, 0.0, TP_HEEL, jiggle, &rng);
  ff_plantar_contact c = tp_finish(&t);
  ff_plantar_grid g;
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  double F = 2.0 / 3.0 * P0 * M_PI * RA * RA, rel = -1;
  if (ff_plantar_grid_compute(&c, NULL, &g, &ctx)) {
    CHECK(0, "h = a/%d: %s", ne / 2, ctx.err_msg);
    tp_free(&t);
    return rel;
  }
  rel = fabs(g.grid_force - F) / F;
  double tol = jiggle > 0 ? 1e-9 : 1e-12;
  CHECK(fabs(g.grid_force - g.force) <= tol * g.force, "h = a/%d, jiggle %g: grid force %.17g, nodal %.17g", ne / 2, jiggle,
        g.grid_force, g.force);
  if (getenv("FF_TEST_VERBOSE"))
    printf("h = a/%d, jiggle %g: grid vs nodal force %.3g relative\n", ne / 2, jiggle, fabs(g.grid_force - g.force) / g.force);
  if (checks) {
    double s = g.pitch, pc = centre_mean(s);
    CHECK(rel <= 5e-4, "load %.10g, exact %.10g (relative error %.3g)", g.grid_force, F, rel);
    CHECK(fabs(g.cop[0] - CX) <= 1e-9 && fabs(g.cop[1] - CY) <= 1e-9, "COP (%.15g, %.15g)", g.cop[0], g.cop[1]);
    double sx, sy;
    long pk = g.peak_sensor;
    sx = g.x0 + (pk % g.nx + 0.5) * s, sy = g.y0 + (pk / g.nx + 0.5) * s;
    CHECK(fabs(sx - CX) < 1e-9 && fabs(sy - CY) < 1e-9, "peak sensor at (%g, %g)", sx, sy);
    CHECK(fabs(g.peak - pc) <= 2e-4 * pc, "peak %.10g, exact sensor mean %.10g", g.peak, pc);
    if (getenv("FF_TEST_VERBOSE")) printf("peak %.10g, exact sensor mean %.10g (relative %.3g)\n", g.peak, pc, fabs(g.peak - pc) / pc);
    for (long k = 0; k < (long)g.nx * g.ny; k++) {
      double x = g.x0 + (k % g.nx + 0.5) * s - CX, y = g.y0 + (k / g.nx + 0.5) * s - CY, r = sqrt(x * x + y * y);
      if (r < RA - s * M_SQRT2) CHECK(g.contact[k], "sensor at r = %g not in contact", r);
      if (r > RA + s * M_SQRT2) CHECK(!g.contact[k] && g.pressure[k] == 0, "sensor at r = %g has pressure %g", r, g.pressure[k]);
    }
  }
  ff_plantar_grid_free(&g);
  tp_free(&t);
  return rel;
}

int main(void) {
  double e30 = run(60, 0, 0.0), e60 = run(120, 1, 0.0);
  run(60, 0, 0.2);
  CHECK(e30 > 0 && e60 > 0 && e30 / e60 > 2.0, "load error %.3g at h = a/30 and %.3g at a/60: not converging", e30, e60);
  if (getenv("FF_TEST_VERBOSE")) printf("relative load error: h = a/30 %.3g, a/60 %.3g (ratio %.2f)\n", e30, e60, e30 / e60);
  return fails ? 1 : 0;
}
