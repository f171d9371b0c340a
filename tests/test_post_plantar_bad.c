/* ctest-label: unit */
/* Bad input to the plantar post-processing is FF_ERR_INPUT with a message naming what is wrong:
 * a negative, NaN or infinite force, a NaN coordinate, a negative area, a force on zero area, a
 * NaN traction, a face index out of range, a region label out of range, a zero, negative or NaN
 * pitch, a negative threshold, a grid too fine for the footprint, no faces, missing arrays; the
 * output grid is left empty (safe to free). A folded face (a bow tie) is skipped and counted,
 * not an error; its force is then missing from the grid force. Also the SIP comparison's and
 * the pictures' own input checks. */
#include "ff_test_plantar.h"
#include "ff_test_util.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

/* A 2 x 2 patch (9 nodes, 4 faces) at p = 0.1 MPa. */
static tp_contact base;
static ff_plantar_contact good(void) { return tp_finish(&base); }

static void expect_bad(const char *what, const ff_plantar_contact *c, const ff_plantar_opts *o, const char *needle) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_plantar_grid g;
  int err = ff_plantar_grid_compute(c, o, &g, &ctx);
  CHECK(err == FF_ERR_INPUT, "%s: error %d (expected FF_ERR_INPUT), message '%s'", what, err, ctx.err_msg);
  CHECK(strstr(ctx.err_msg, needle) != NULL, "%s: message '%s' does not say '%s'", what, ctx.err_msg, needle);
  CHECK(g.pressure == NULL && g.regions == NULL && g.nx == 0, "%s: grid not left empty", what);
  ff_plantar_grid_free(&g);
}

static void bad_nodes(void) {
  ff_plantar_contact c = good();
  double force[9], area[9], xy[18], tr[18];
  memcpy(force, c.force, sizeof(force));
  memcpy(area, c.area, sizeof(area));
  memcpy(xy, c.xy, sizeof(xy));
  memset(tr, 0, sizeof(tr));
  ff_plantar_contact b = c;
  b.force = force, b.area = area, b.xy = xy;
  force[4] = -1.0;
  expect_bad("negative force", &b, NULL, "node 4: normal contact force -1 N is negative");
  force[4] = NAN;
  expect_bad("NaN force", &b, NULL, "node 4: normal force nan is not a finite number");
  force[4] = INFINITY;
  expect_bad("infinite force", &b, NULL, "node 4: normal force inf");
  force[4] = c.force[4];
  xy[7] = NAN;
  expect_bad("NaN coordinate", &b, NULL, "node 3: coordinates");
  xy[7] = c.xy[7];
  area[2] = -3.0;
  expect_bad("negative area", &b, NULL, "node 2: tributary area -3");
  area[2] = 0.0;
  expect_bad("force on zero area", &b, NULL, "node 2: force");
  area[2] = c.area[2];
  tr[11] = NAN;
  b.traction = tr;
  expect_bad("NaN traction", &b, NULL, "node 5: tangential traction");
}

static void bad_faces_and_labels(void) {
  ff_plantar_contact c = good();
  int face[16], region[9];
  memcpy(face, c.face, sizeof(face));
  memcpy(region, c.region, sizeof(region));
  ff_plantar_contact b = c;
  b.face = face, b.region = region;
  face[6] = 9;
  expect_bad("face index past the end", &b, NULL, "face 1 corner 2: node index 9 out of range (expected 0..8)");
  face[6] = -1;
  expect_bad("negative face index", &b, NULL, "face 1 corner 2: node index -1 out of range");
  face[6] = c.face[6];
  region[8] = 12;
  expect_bad("region label past the list", &b, NULL, "node 8: region label 12 out of range (expected -1 or 0..11)");
  region[8] = -2;
  expect_bad("region label below -1", &b, NULL, "node 8: region label -2");
  region[8] = c.region[8];
  b.nface = 0;
  expect_bad("no faces", &b, NULL, "0 faces");
  b.nface = c.nface, b.area = NULL;
  expect_bad("no areas", &b, NULL, "one is NULL");
  b.area = c.area, b.region_names = NULL;
  expect_bad("regions without names", &b, NULL, "12 regions without region_names");
  expect_bad("no input", NULL, NULL, "no input");
}

static void bad_opts(void) {
  ff_plantar_contact c = good();
  ff_plantar_opts o;
  ff_plantar_opts_default(&o);
  o.pitch = 0.0;
  expect_bad("zero pitch", &c, &o, "sensor pitch 0 mm (expected a finite number > 0)");
  o.pitch = -5.0;
  expect_bad("negative pitch", &c, &o, "sensor pitch -5 mm");
  o.pitch = NAN;
  expect_bad("NaN pitch", &c, &o, "sensor pitch nan mm");
  o.pitch = 1e-4;
  expect_bad("pitch too fine", &c, &o, "expected a larger pitch");
  ff_plantar_opts_default(&o);
  o.threshold = -0.01;
  expect_bad("negative threshold", &c, &o, "contact threshold -0.01 MPa");
}

/* A bow tie (corners 1 and 2 swapped) beside a good face: skipped and counted. */
static void folded_face(void) {
  double xy[12] = {0, 0, 5, 0, 5, 5, 0, 5, 10, 0, 10, 5};
  int face[8] = {0, 1, 2, 3, 1, 4, 2, 5}; /* second face: 1 (5,0), 4 (10,0), 2 (5,5), 5 (10,5): a bow tie */
  double force[6] = {1, 1, 1, 1, 1, 1}, area[6] = {6.25, 6.25, 6.25, 6.25, 6.25, 6.25};
  ff_plantar_contact c = {.nnode = 6, .xy = xy, .force = force, .area = area, .nface = 2, .face = face};
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_plantar_grid g;
  int err = ff_plantar_grid_compute(&c, NULL, &g, &ctx);
  CHECK(err == FF_OK, "folded face: %s", ctx.err_msg);
  if (err) return;
  CHECK(g.nface_folded == 1, "folded face: %d counted, expected 1", g.nface_folded);
  CHECK(fabs(g.force - 6.0) < 1e-12 && fabs(g.grid_force - 0.16 * 25) < 1e-12,
        "folded face: force %g (expected 6), grid force %g (expected 4: the good face only)", g.force, g.grid_force);
  ff_plantar_grid_free(&g);
}

static void bad_other(void) {
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_sip_comparison cmp;
  CHECK(ff_sip_compare(1.0, 1.0, 0.0, 36, &cmp, &ctx) == FF_ERR_INPUT && strstr(ctx.err_msg, "sd > 0"), "compare sd 0: '%s'",
        ctx.err_msg);
  ff_ctx_init(&ctx);
  CHECK(ff_sip_compare(1.0, 1.0, 0.1, 1, &cmp, &ctx) == FF_ERR_INPUT && strstr(ctx.err_msg, "1 measurements"),
        "compare n 1: '%s'", ctx.err_msg);
  ff_ctx_init(&ctx);
  ff_view v;
  CHECK(ff_view_from_name("oblique", &v, &ctx) == FF_ERR_INPUT && strstr(ctx.err_msg, "'oblique'"), "view name: '%s'",
        ctx.err_msg);
  ff_ctx_init(&ctx);
  double xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  int tri[4] = {0, 1, 3, -1};
  ff_view_surface s = {.nnode = 3, .xyz = xyz, .nface = 1, .face = tri};
  CHECK(ff_view_write_png("/tmp/ff_never_written.png", &s, NULL, NULL, &ctx) == FF_ERR_INPUT &&
            strstr(ctx.err_msg, "face 0 corner 2: node index 3 out of range"),
        "view face index: '%s'", ctx.err_msg);
  CHECK(!tu_exists("/tmp/ff_never_written.png"), "a picture was written for bad input");
  ff_ctx_init(&ctx);
  ff_chart ch = {0};
  CHECK(ff_chart_write_png("/tmp/ff_never_written.png", &ch, NULL, &ctx) == FF_ERR_INPUT && strstr(ctx.err_msg, "no series"),
        "empty chart: '%s'", ctx.err_msg);
}

int main(void) {
  tp_patch(&base, 0, 10, 0, 10, 2, 2, NULL, NULL, 0.1, TP_HEEL, 0, NULL);
  bad_nodes();
  bad_faces_and_labels();
  bad_opts();
  folded_face();
  bad_other();
  tp_free(&base);
  return fails ? 1 : 0;
}
