/* ctest-label: verification */
/* Plantar pressure grid, uniform pressure p0 = 0.2 MPa over a rectangular patch whose edges are
 * not on sensor lines ([3.3, 63.7] x [-21.4, 27.9] mm), on a regular mesh, on a jiggled mesh
 * (interior nodes moved by up to 0.2 h in x and y: non-affine faces, still convex) and with another pitch and origin:
 * - every sensor wholly inside reads p0 to 1e-12 MPa (a constant is integrated exactly on any
 *   polygon; what is left is round-off of the clipped areas) and every sensor outside reads 0;
 * - grid force = sum of nodal forces = p0 * patch area to 1e-12 relative (tributary areas are
 *   the faces' shape-function integrals, so both are the integral of the same field);
 * - contact area between the sensors wholly inside and the sensors touching the patch (one
 *   sensor row of the exact area);
 * - centre of pressure at the patch centre to 1e-9 mm, and the nodal centre on the regular mesh;
 * - peak p0 to 1e-12, coverage 1 inside. */
#include "ff_test_plantar.h"
#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static const double X0 = 3.3, X1 = 63.7, Y0 = -21.4, Y1 = 27.9, P0 = 0.2;

static void check_grid(const char *what, const ff_plantar_grid *g, int regular) {
  double s = g->pitch, area = (X1 - X0) * (Y1 - Y0);
  int inside = 0, touching = 0;
  for (int j = 0; j < g->ny; j++)
    for (int i = 0; i < g->nx; i++) {
      long k = (long)j * g->nx + i;
      double xl = g->x0 + i * s, yl = g->y0 + j * s;
      int in = xl >= X0 && xl + s <= X1 && yl >= Y0 && yl + s <= Y1;
      int touch = xl < X1 && xl + s > X0 && yl < Y1 && yl + s > Y0;
      inside += in, touching += touch;
      if (in) {
        CHECK(fabs(g->pressure[k] - P0) <= 1e-12, "%s: sensor (%d,%d) inside reads %.17g, expected %g", what, i, j,
              g->pressure[k], P0);
        CHECK(fabs(g->coverage[k] - 1.0) <= 1e-12, "%s: sensor (%d,%d) coverage %.17g", what, i, j, g->coverage[k]);
      }
      if (!touch) CHECK(g->pressure[k] == 0.0, "%s: sensor (%d,%d) outside reads %g", what, i, j, g->pressure[k]);
    }
  CHECK(inside > 0, "%s: no sensor inside the patch", what);
  CHECK(fabs(g->force - P0 * area) <= 1e-12 * P0 * area, "%s: nodal force %.17g, expected %.17g", what, g->force, P0 * area);
  CHECK(fabs(g->grid_force - g->force) <= 1e-12 * g->force, "%s: grid force %.17g vs nodal %.17g", what, g->grid_force,
        g->force);
  CHECK(g->contact_area >= inside * s * s && g->contact_area <= touching * s * s,
        "%s: contact area %g outside [%g, %g] (exact %g)", what, g->contact_area, inside * s * s, touching * s * s, area);
  double xc = 0.5 * (X0 + X1), yc = 0.5 * (Y0 + Y1);
  CHECK(fabs(g->cop[0] - xc) <= 1e-9 && fabs(g->cop[1] - yc) <= 1e-9, "%s: COP (%.12g, %.12g), expected (%g, %g)", what,
        g->cop[0], g->cop[1], xc, yc);
  if (regular)
    CHECK(fabs(g->cop_nodes[0] - xc) <= 1e-9 && fabs(g->cop_nodes[1] - yc) <= 1e-9, "%s: nodal COP (%.12g, %.12g)", what,
          g->cop_nodes[0], g->cop_nodes[1]);
  CHECK(fabs(g->peak - P0) <= 1e-12, "%s: peak %.17g", what, g->peak);
  CHECK(g->nface_folded == 0, "%s: %d faces folded", what, g->nface_folded);
  CHECK(fabs(g->regions[TP_HEEL].force - g->force) <= 1e-12 * g->force && fabs(g->regions[TP_HEEL].share - 1) < 1e-12,
        "%s: heel force %g share %g", what, g->regions[TP_HEEL].force, g->regions[TP_HEEL].share);
}

static void run(const char *what, double jiggle, double pitch, double ox, double oy) {
  tp_contact t = {0};
  unsigned long long rng = 0x9E3779B97F4A7C15ull;
  tp_patch(&t, X0, X1, Y0, Y1, 60, 49, NULL, NULL, P0, TP_HEEL, jiggle, &rng);
  ff_plantar_contact c = tp_finish(&t);
  ff_plantar_opts o;
  ff_plantar_opts_default(&o);
  o.pitch = pitch, o.origin[0] = ox, o.origin[1] = oy;
  ff_plantar_grid g;
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  if (ff_plantar_grid_compute(&c, &o, &g, &ctx)) {
    CHECK(0, "%s: %s", what, ctx.err_msg);
  } else {
    check_grid(what, &g, jiggle == 0);
    ff_plantar_grid_free(&g);
  }
  tp_free(&t);
}

int main(void) {
  run("regular mesh", 0.0, 5.0, 0.0, 0.0);
  run("jiggled mesh", 0.2, 5.0, 0.0, 0.0);
  run("pitch 2 mm, origin (0.7, -0.3)", 0.2, 2.0, 0.7, -0.3);
  run("pitch 7.5 mm", 0.0, 7.5, 0.0, 0.0);
  return fails ? 1 : 0;
}
