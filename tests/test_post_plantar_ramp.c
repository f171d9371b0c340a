/* ctest-label: verification */
/* Plantar pressure grid, a linear pressure ramp p = a + b x + c y (a = 0.1 MPa, b = 1e-3 MPa/mm,
 * c = -8e-4 MPa/mm) over [10.6, 91.2] x [-31.3, 22.4] mm, with a linear tangential traction
 * (tx = 0.02 + 1e-4 y, ty = -0.01 + 2e-4 x MPa), on a regular and a jiggled mesh (interior nodes
 * moved by up to 0.2 h). The isoparametric bilinear interpolation reproduces a linear field
 * exactly on any quads, and the degree-5 rule integrates it exactly, so:
 * - a sensor wholly inside reads the field at its centre (the mean of a linear function over a
 *   square) to 1e-12 MPa, pressure and traction;
 * - total force = the field's integral A (a + b xc + c yc) to 1e-12 relative, nodal and grid;
 * - centre of pressure = the analytic centroid (int x p / int p) to 1e-9 mm;
 * - shear force = int t dA to 1e-12 relative. */
#include "ff_test_plantar.h"
#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static const double X0 = 10.6, X1 = 91.2, Y0 = -31.3, Y1 = 22.4;
static const double A = 0.1, B = 1e-3, C = -8e-4;

static double ramp(double x, double y, const void *d) { return A + B * x + C * y; }
static double tx_of(double x, double y) { return 0.02 + 1e-4 * y; }
static double ty_of(double x, double y) { return -0.01 + 2e-4 * x; }

static void check_sensors(const char *what, const ff_plantar_grid *g) {
  double s = g->pitch;
  int inside = 0;
  for (int j = 0; j < g->ny; j++)
    for (int i = 0; i < g->nx; i++) {
      double xl = g->x0 + i * s, yl = g->y0 + j * s;
      if (!(xl >= X0 && xl + s <= X1 && yl >= Y0 && yl + s <= Y1)) continue;
      long k = (long)j * g->nx + i;
      double xc = xl + 0.5 * s, yc = yl + 0.5 * s, p = ramp(xc, yc, NULL);
      inside++;
      CHECK(fabs(g->pressure[k] - p) <= 1e-12, "%s: sensor (%d,%d) reads %.17g, expected %.17g", what, i, j, g->pressure[k], p);
      CHECK(fabs(g->shear[2 * k] - tx_of(xc, yc)) <= 1e-12 && fabs(g->shear[2 * k + 1] - ty_of(xc, yc)) <= 1e-12,
            "%s: sensor (%d,%d) shear (%.17g, %.17g), expected (%.17g, %.17g)", what, i, j, g->shear[2 * k],
            g->shear[2 * k + 1], tx_of(xc, yc), ty_of(xc, yc));
    }
  CHECK(inside > 100, "%s: only %d sensors inside", what, inside);
}

static void check_totals(const char *what, const ff_plantar_grid *g) {
  double area = (X1 - X0) * (Y1 - Y0), xc = 0.5 * (X0 + X1), yc = 0.5 * (Y0 + Y1);
  double x2 = (X0 * X0 + X0 * X1 + X1 * X1) / 3, y2 = (Y0 * Y0 + Y0 * Y1 + Y1 * Y1) / 3;
  double F = area * (A + B * xc + C * yc);
  double Mx = area * (A * xc + B * x2 + C * xc * yc), My = area * (A * yc + B * xc * yc + C * y2);
  CHECK(fabs(g->force - F) <= 1e-12 * F, "%s: nodal force %.17g, expected %.17g", what, g->force, F);
  CHECK(fabs(g->grid_force - F) <= 1e-12 * F, "%s: grid force %.17g, expected %.17g", what, g->grid_force, F);
  CHECK(fabs(g->cop[0] - Mx / F) <= 1e-9 && fabs(g->cop[1] - My / F) <= 1e-9, "%s: COP (%.15g, %.15g), expected (%.15g, %.15g)",
        what, g->cop[0], g->cop[1], Mx / F, My / F);
  double Tx = area * tx_of(xc, yc), Ty = area * ty_of(xc, yc);
  CHECK(fabs(g->shear_force[0] - Tx) <= 1e-12 * fabs(Tx) && fabs(g->shear_force[1] - Ty) <= 1e-12 * fabs(Ty),
        "%s: shear force (%.17g, %.17g), expected (%.17g, %.17g)", what, g->shear_force[0], g->shear_force[1], Tx, Ty);
}

static void run(const char *what, double jiggle) {
  tp_contact t = {0};
  unsigned long long rng = 0x243F6A8885A308D3ull;
  tp_patch(&t, X0, X1, Y0, Y1, 64, 45, ramp, NULL, 0.0, TP_MIDFOOT, jiggle, &rng);
  t.traction = malloc(2 * sizeof(double) * t.nnode);
  for (int i = 0; i < t.nnode; i++)
    t.traction[2 * i] = tx_of(t.xy[2 * i], t.xy[2 * i + 1]), t.traction[2 * i + 1] = ty_of(t.xy[2 * i], t.xy[2 * i + 1]);
  ff_plantar_contact c = tp_finish(&t);
  ff_plantar_grid g;
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  if (ff_plantar_grid_compute(&c, NULL, &g, &ctx)) {
    CHECK(0, "%s: %s", what, ctx.err_msg);
  } else {
    CHECK(g.shear != NULL, "%s: no shear grid", what);
    if (g.shear) check_sensors(what, &g);
    check_totals(what, &g);
    ff_plantar_grid_free(&g);
  }
  tp_free(&t);
}

int main(void) {
  run("regular mesh", 0.0);
  run("jiggled mesh", 0.2);
  return fails ? 1 : 0;
}
