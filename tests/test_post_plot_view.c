/* ctest-label: unit */
/* The 3-D surface view (ff_view_write_png), read back with libpng:
 * - a sphere (icosphere, 1280 triangles, r = 40 mm, value = z per node) from each of the six
 *   views: the PNG has the requested size; the pixel at the projected centre shows the front of
 *   the sphere (the colour of z there, lit head-on: within 12/255 of it); pixels within
 *   0.9 r of the centre are coloured and pixels beyond r + 6 px are white; the frame's axes are
 *   the documented ones;
 * - a box whose +y face has value 1 and -y face value 0, the back face listed last so that
 *   drawing in input order would put it on top: seen from medial (+y) the centre shows the
 *   value-1 colour, from lateral (-y) the value-0 colour (front faces hide back faces);
 * - an arrow drawn on top: a pixel half way along it is red; seen end-on (dorsal view of a
 *   vertical arrow) it is a red circle of radius 6 px around its head.
 * FF_TEST_KEEP=1 keeps the pictures (the directory is printed) to look at them. */
#include "ff_test_plantar.h"
#include "ff_test_util.h"
#include "footfe/mesh.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

static const double C[3] = {100, 20, 50}, R = 40;

static int near_rgb(const unsigned char *px, const double rgb[3], double tol) {
  for (int d = 0; d < 3; d++)
    if (fabs(px[d] - 255.0 * rgb[d]) > tol) return 0;
  return 1;
}
static int is_white(const unsigned char *px) { return px[0] == 255 && px[1] == 255 && px[2] == 255; }

static void sphere_view(const char *dir, ff_view v, const ff_view_surface *s) {
  char path[512];
  snprintf(path, sizeof(path), "%s/sphere_%s.png", dir, ff_view_name(v));
  ff_view_opts o;
  ff_view_opts_default(&o);
  o.view = v, o.title = "icosphere r = 40 mm, coloured by z", o.value_label = "z (mm)", o.width = 800, o.height = 600;
  ff_view_frame f;
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  if (ff_view_write_png(path, s, &o, &f, &ctx)) {
    CHECK(0, "%s: %s", path, ctx.err_msg);
    return;
  }
  int w, h;
  unsigned char *rgb;
  if (tp_png_read(path, &w, &h, &rgb)) {
    CHECK(0, "%s: libpng cannot read it", path);
    return;
  }
  CHECK(w == 800 && h == 600, "%s: %d x %d, expected 800 x 600", path, w, h);
  double cx, cy, mid[3];
  ff_view_frame_project(&f, C, &cx, &cy);
  ff_colormap(0.5 + 0.5 * f.toward[2], 0, mid); /* the value z of the point facing the viewer */
  double rp = R * f.scale;
  const unsigned char *pc = tp_px(rgb, w, (int)cx, (int)cy);
  CHECK(near_rgb(pc, mid, 12), "%s: centre pixel (%d %d %d), expected about (%.0f %.0f %.0f)", path, pc[0], pc[1], pc[2],
        255 * mid[0], 255 * mid[1], 255 * mid[2]);
  for (int a = 0; a < 16; a++) {
    double ang = 2 * M_PI * a / 16, ux = cos(ang), uy = sin(ang);
    const unsigned char *pin = tp_px(rgb, w, (int)(cx + 0.9 * rp * ux), (int)(cy + 0.9 * rp * uy));
    const unsigned char *pout = tp_px(rgb, w, (int)(cx + (rp + 6) * ux), (int)(cy + (rp + 6) * uy));
    CHECK(!is_white(pin), "%s: pixel at 0.9 r, angle %d/16, is white", path, a);
    CHECK(is_white(pout), "%s: pixel at r + 6 px, angle %d/16, is (%d %d %d)", path, a, pout[0], pout[1], pout[2]);
  }
  double t[3] = {f.right[1] * f.up[2] - f.right[2] * f.up[1], f.right[2] * f.up[0] - f.right[0] * f.up[2],
                 f.right[0] * f.up[1] - f.right[1] * f.up[0]};
  CHECK(fabs(t[0] - f.toward[0]) + fabs(t[1] - f.toward[1]) + fabs(t[2] - f.toward[2]) < 1e-15, "%s: toward != right x up", path);
  free(rgb);
}

static void spheres(const char *dir) {
  ff_surface sp;
  ff_surface_init(&sp);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  if (ff_surface_make_sphere(&sp, C, R, 3, &ctx)) {
    CHECK(0, "sphere: %s", ctx.err_msg);
    return;
  }
  int *face = malloc(4 * sizeof(int) * sp.ntri);
  double *z = malloc(sizeof(double) * sp.nvert);
  for (int k = 0; k < sp.ntri; k++)
    for (int c = 0; c < 4; c++) face[4 * k + c] = c < 3 ? sp.tri[3 * k + c] : -1;
  for (int i = 0; i < sp.nvert; i++) z[i] = sp.x[3 * i + 2];
  ff_view_surface s = {.nnode = sp.nvert, .xyz = sp.x, .nface = sp.ntri, .face = face, .value = z, .value_per_node = 1};
  for (int v = 0; v < FF_NVIEW; v++) sphere_view(dir, (ff_view)v, &s);
  free(face), free(z);
  ff_surface_free(&sp);
}

/* The box [60,140] x [0,40] x [30,70] with the -y face last in the list. */
static void box(const char *dir) {
  double xyz[24];
  for (int k = 0; k < 8; k++)
    xyz[3 * k] = (k & 1) ? 140 : 60, xyz[3 * k + 1] = (k & 2) ? 40 : 0, xyz[3 * k + 2] = (k & 4) ? 70 : 30;
  int face[24] = {2, 3, 7, 6, /* +y */ 0, 2, 6, 4, /* -x */ 1, 5, 7, 3, /* +x */ 0, 1, 3, 2, /* -z */
                  4, 6, 7, 5, /* +z */ 0, 4, 5, 1 /* -y, last */};
  double val[6] = {1, 0.5, 0.5, 0.5, 0.5, 0};
  ff_view_surface s = {.nnode = 8, .xyz = xyz, .nface = 6, .face = face, .value = val};
  ff_view_arrow arrow = {{100, 40, 75}, {0, 0, 100}, "load 100 N"};
  const ff_view views[2] = {FF_VIEW_MEDIAL, FF_VIEW_LATERAL};
  const double want[2] = {1.0, 0.0};
  for (int a = 0; a < 2; a++) {
    char path[512];
    snprintf(path, sizeof(path), "%s/box_%s.png", dir, ff_view_name(views[a]));
    ff_view_opts o;
    ff_view_opts_default(&o);
    o.view = views[a], o.title = "box: +y face 1, -y face 0", o.value_label = "value", o.width = 700, o.height = 500;
    o.narrow = 1, o.arrows = &arrow, o.arrow_scale = 0.3, o.edges = 1;
    ff_view_frame f;
    ff_ctx ctx;
    ff_ctx_init(&ctx);
    int w, h;
    unsigned char *rgb;
    if (ff_view_write_png(path, &s, &o, &f, &ctx) || tp_png_read(path, &w, &h, &rgb)) {
      CHECK(0, "%s: %s", path, ctx.err_msg[0] ? ctx.err_msg : "cannot read it back");
      continue;
    }
    double c[3] = {100, 20, 50}, px, py, col[3];
    ff_view_frame_project(&f, c, &px, &py);
    ff_colormap(want[a], 0, col);
    const unsigned char *p = tp_px(rgb, w, (int)px, (int)py);
    CHECK(near_rgb(p, col, 2), "%s: centre (%d %d %d), expected the front face's (%.0f %.0f %.0f)", path, p[0], p[1], p[2],
          255 * col[0], 255 * col[1], 255 * col[2]);
    double m[3] = {100, 40, 75 + 0.5 * 0.3 * 100}, ax, ay;
    ff_view_frame_project(&f, m, &ax, &ay);
    p = tp_px(rgb, w, (int)lround(ax), (int)lround(ay));
    CHECK(p[0] > 150 && p[1] < 80 && p[2] < 80, "%s: arrow pixel (%d %d %d) is not red", path, p[0], p[1], p[2]);
    free(rgb);
  }
  char path[512];
  snprintf(path, sizeof(path), "%s/box_dorsal.png", dir);
  ff_view_opts o;
  ff_view_opts_default(&o);
  o.view = FF_VIEW_DORSAL, o.narrow = 1, o.arrows = &arrow, o.arrow_scale = 0.3;
  ff_view_frame f;
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  int w, h;
  unsigned char *rgb;
  if (ff_view_write_png(path, &s, &o, &f, &ctx) || tp_png_read(path, &w, &h, &rgb)) {
    CHECK(0, "%s: %s", path, ctx.err_msg[0] ? ctx.err_msg : "cannot read it back");
    return;
  }
  CHECK(w == 1000 && h == 700, "%s: default size %d x %d", path, w, h);
  double head[3] = {100, 40, 105}, px, py;
  ff_view_frame_project(&f, head, &px, &py);
  const unsigned char *p = tp_px(rgb, w, (int)lround(px + 6), (int)lround(py));
  CHECK(p[0] > 150 && p[1] < 80 && p[2] < 80, "%s: end-on arrow circle pixel (%d %d %d) is not red", path, p[0], p[1], p[2]);
  free(rgb);
}

/* The diverging map: blue at 0, the neutral grey at 1/2, red at 1, lightness rising to the middle
 * and falling after it on both arms (no band darker than its neighbours towards the centre). */
static void diverging(void) {
  double lo[3], mid[3], hi[3], prev = -1;
  ff_colormap_diverging(0.0, lo);
  ff_colormap_diverging(0.5, mid);
  ff_colormap_diverging(1.0, hi);
  CHECK(lo[2] > lo[0] + 0.3 && hi[0] > hi[2] + 0.3, "diverging ends: (%.2f %.2f %.2f) should be blue, (%.2f %.2f %.2f) red",
        lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]);
  CHECK(fabs(mid[0] - mid[1]) < 0.02 && fabs(mid[1] - mid[2]) < 0.02 && mid[0] > 0.8, "diverging middle (%.3f %.3f %.3f) "
        "should be a light neutral grey", mid[0], mid[1], mid[2]);
  for (int i = 0; i <= 100; i++) {
    double c[3];
    ff_colormap_diverging(i / 100.0, c);
    double Y = 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
    if (i > 0 && i <= 50) CHECK(Y >= prev - 1e-9, "diverging: darker towards the middle at t = %.2f", i / 100.0);
    if (i > 50) CHECK(Y <= prev + 1e-9, "diverging: lighter away from the middle at t = %.2f", i / 100.0);
    prev = Y;
  }
}

int main(void) {
  diverging();
  char dir[256];
  if (tu_mkdtemp(dir, sizeof(dir), "ff_view")) {
    fprintf(stderr, "test_post_plot_view: no scratch directory\n");
    return 1;
  }
  spheres(dir);
  box(dir);
  if (getenv("FF_TEST_KEEP")) printf("pictures kept in %s\n", dir);
  else tu_rmrf(dir);
  return fails ? 1 : 0;
}
