/* ctest-label: unit */
/* The footprint picture and the CSV files on a foot-like synthetic contact: the plantar regions
 * of meshes/foot.yaml (read with ff_foot_read), nodes on a 2 mm grid under the whole foot, a
 * pressure made of elliptic-paraboloid-like caps (heel, lateral midfoot band, metatarsal heads,
 * toes). Checks:
 * - plantar_pressure.png has the default size 700 x 1000 and libpng reads it; at the centre of
 *   at least 97 % of the loaded sensors the pixel is the reversed colour map at p / peak (to
 *   2/255; the rest lie under region names, outlines or the COP mark), at least 97 % of the
 *   sensors without pressure are white; the medial side (+y) is on the left (frame); the pixel
 *   at the centre of pressure is red (the COP mark);
 * - plantar_pressure.csv has one row per sensor after its '#' header and the pitch and units in
 *   it; the pressures it holds (9 digits) times s^2 add up to the grid force to 1e-8;
 * - regions.csv has a row per region plus (none) and (total), the heel row's force equals the
 *   grid's heel force to 1e-8;
 * - sip.csv has an empty value for an absent SIP.
 * FF_TEST_KEEP=1 keeps the files (the directory is printed) to look at them. */
#include "ff_test_plantar.h"
#include "ff_test_util.h"
#include "footfe/foot.h"

static int fails = 0;
#define CHECK(cond, ...) TU_CHECK(fails, cond, __VA_ARGS__)

/* A cap p0 sqrt(1 - q) over the ellipse q = ((x-cx)/ax)^2 + ((y-cy)/ay)^2 < 1. */
static double cap(double x, double y, double cx, double cy, double ax, double ay, double p0) {
  double q = (x - cx) * (x - cx) / (ax * ax) + (y - cy) * (y - cy) / (ay * ay);
  return q < 1 ? p0 * sqrt(1 - q) : 0.0;
}

static double foot_pressure(double x, double y, const void *d) {
  double p = cap(x, y, 18, 3, 30, 25, 0.22);             /* heel */
  p = fmax(p, cap(x, y, 95, -32, 55, 13, 0.045));         /* lateral midfoot band */
  p = fmax(p, cap(x, y, 168, -6, 22, 44, 0.13));          /* forefoot under the heads */
  p = fmax(p, cap(x, y, 178, 28, 12, 13, 0.21));          /* first metatarsal head */
  p = fmax(p, cap(x, y, 235, 30, 16, 12, 0.12));          /* hallux */
  for (int t = 0; t < 4; t++) p = fmax(p, cap(x, y, 222 - 12 * t, 5 - 13 * t, 8, 5, 0.05)); /* lesser toes */
  return p;
}

static int read_foot(ff_foot *f) {
  char path[1024];
  const char *src = getenv("FF_SOURCE_DIR");
  snprintf(path, sizeof(path), "%s/meshes/foot.yaml", src ? src : FF_SOURCE_DIR);
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_foot_init(f);
  if (ff_foot_read(path, f, &ctx)) {
    fprintf(stderr, "test_post_plantar_png: %s\n", ctx.err_msg);
    return -1;
  }
  return 0;
}

static void check_png(const char *path, const ff_plantar_grid *g, const ff_view_frame *f) {
  int w, h;
  unsigned char *rgb;
  if (tp_png_read(path, &w, &h, &rgb)) {
    CHECK(0, "%s: libpng cannot read it", path);
    return;
  }
  CHECK(w == 700 && h == 1000 && f->width == 700, "%s: %d x %d, expected 700 x 1000", path, w, h);
  int nload = 0, okload = 0, nzero = 0, okzero = 0;
  for (long k = 0; k < (long)g->nx * g->ny; k++) {
    double c[3] = {g->x0 + (k % g->nx + 0.5) * g->pitch, g->y0 + (k / g->nx + 0.5) * g->pitch, 0}, px, py, want[3];
    ff_view_frame_project(f, c, &px, &py);
    const unsigned char *p = tp_px(rgb, w, (int)px, (int)py);
    if (g->pressure[k] > 0) {
      ff_colormap(g->pressure[k] / g->peak, 1, want);
      nload++;
      okload += fabs(p[0] - 255 * want[0]) <= 2 && fabs(p[1] - 255 * want[1]) <= 2 && fabs(p[2] - 255 * want[2]) <= 2;
    } else {
      nzero++;
      okzero += p[0] == 255 && p[1] == 255 && p[2] == 255;
    }
  }
  CHECK(nload > 300 && okload >= 0.97 * nload, "%s: %d of %d loaded sensors have their colour", path, okload, nload);
  CHECK(nzero > 100 && okzero >= 0.97 * nzero, "%s: %d of %d unloaded sensors are white", path, okzero, nzero);
  double cop[3] = {g->cop[0], g->cop[1], 0}, qx, qy;
  ff_view_frame_project(f, cop, &qx, &qy);
  const unsigned char *pc = tp_px(rgb, w, (int)lround(qx), (int)lround(qy));
  CHECK(pc[0] > 150 && pc[1] < 80 && pc[2] < 80, "%s: COP pixel (%d %d %d) is not red", path, pc[0], pc[1], pc[2]);
  double med[3] = {100, 40, 0}, lat[3] = {100, -40, 0}, xm, ym, xl, yl;
  ff_view_frame_project(f, med, &xm, &ym);
  ff_view_frame_project(f, lat, &xl, &yl);
  CHECK(xm < xl && fabs(ym - yl) < 1e-9, "%s: medial at x = %g px, lateral at %g px (medial must be left)", path, xm, xl);
  free(rgb);
}

static void check_pressure_csv(const char *path, const ff_plantar_grid *g) {
  char *text = tu_slurp(path, NULL);
  if (!text) {
    CHECK(0, "%s: cannot read it", path);
    return;
  }
  CHECK(strstr(text, "# pitch_mm = 5,") && strstr(text, "MPa") && strstr(text, "kPa"), "%s: header lacks pitch or units", path);
  long rows = 0;
  double force = 0;
  char *save = NULL;
  for (char *line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
    if (line[0] == '#' || strncmp(line, "x_mm,", 5) == 0) continue;
    double x, y, p;
    int i, j;
    if (sscanf(line, "%lf,%lf,%d,%d,%lf", &x, &y, &i, &j, &p) == 5) rows++, force += p * g->pitch * g->pitch;
  }
  CHECK(rows == (long)g->nx * g->ny, "%s: %ld rows, expected %d", path, rows, g->nx * g->ny);
  CHECK(fabs(force - g->grid_force) <= 1e-8 * g->grid_force, "%s: pressures add up to %.12g N, grid force %.12g", path, force,
        g->grid_force);
  free(text);
}

static void check_regions_csv(const char *path, const ff_plantar_grid *g) {
  char *text = tu_slurp(path, NULL);
  if (!text) {
    CHECK(0, "%s: cannot read it", path);
    return;
  }
  const char *heel = strstr(text, "\nheel,");
  double force = -1;
  CHECK(heel && sscanf(heel + 6, "%lf", &force) == 1 && fabs(force - g->regions[TP_HEEL].force) <= 1e-8 * force,
        "%s: heel force %g, expected %g", path, force, g->regions[TP_HEEL].force);
  CHECK(strstr(text, "\n(none),") && strstr(text, "\n(total),") && strstr(text, "\ntoe_5,"), "%s: rows missing", path);
  free(text);
}

int main(void) {
  ff_foot foot;
  if (read_foot(&foot)) return 1;
  double *box = malloc(4 * sizeof(double) * foot.nplantar);
  const char **names = malloc(sizeof(char *) * foot.nplantar);
  for (int b = 0; b < foot.nplantar; b++) {
    box[4 * b] = foot.plantar[b].x[0], box[4 * b + 1] = foot.plantar[b].x[1];
    box[4 * b + 2] = foot.plantar[b].y[0], box[4 * b + 3] = foot.plantar[b].y[1];
    names[b] = foot.plantar[b].name;
  }
  CHECK(foot.nplantar == TP_NREGION && strcmp(names[0], "heel") == 0, "foot.yaml: %d plantar regions", foot.nplantar);
  tp_contact t = {0};
  tp_patch(&t, -12, 266, -56, 46, 139, 51, foot_pressure, NULL, 0, -1, 0, NULL);
  ff_plantar_label_nodes(t.nnode, t.xy, foot.nplantar, box, t.region);
  ff_plantar_contact c = tp_finish(&t);
  c.nregion = foot.nplantar, c.region_names = names;
  char dir[256], path[600];
  ff_ctx ctx;
  ff_ctx_init(&ctx);
  ff_plantar_grid g;
  ff_sip sip;
  if (tu_mkdtemp(dir, sizeof(dir), "ff_plantar_png") || ff_plantar_grid_compute(&c, NULL, &g, &ctx) ||
      ff_sip_compute(&g, NULL, &sip, &ctx)) {
    fprintf(stderr, "test_post_plantar_png: %s\n", ctx.err_msg);
    return 1;
  }
  ff_plantar_png_opts po;
  ff_plantar_png_opts_default(&po);
  po.title = "synthetic midstance footprint";
  po.sip = &sip;
  ff_view_frame f;
  snprintf(path, sizeof(path), "%s/plantar_pressure.png", dir);
  if (ff_plantar_write_png(path, &g, &po, &f, &ctx)) CHECK(0, "%s", ctx.err_msg);
  else check_png(path, &g, &f);
  snprintf(path, sizeof(path), "%s/plantar_pressure.csv", dir);
  if (ff_plantar_write_csv(path, &g, &ctx)) CHECK(0, "%s", ctx.err_msg);
  else check_pressure_csv(path, &g);
  snprintf(path, sizeof(path), "%s/regions.csv", dir);
  if (ff_plantar_write_regions_csv(path, &g, &ctx)) CHECK(0, "%s", ctx.err_msg);
  else check_regions_csv(path, &g);
  snprintf(path, sizeof(path), "%s/sip.csv", dir);
  sip.defined[FF_SIP_H] = 0, sip.why[FF_SIP_H] = "no heel contact, say";
  const char *sub = "midstance";
  if (ff_sip_write_csv(path, 1, &sub, &sip, &ctx)) CHECK(0, "%s", ctx.err_msg);
  else {
    char *text = tu_slurp(path, NULL);
    CHECK(text && strstr(text, "\nh,midstance,,no heel contact, say\n") == NULL && strstr(text, "\nh,midstance,,\"no heel contact, say\"\n"),
          "%s: absent h not written as an empty, quoted-note row", path);
    CHECK(text && strstr(text, "\nf,midstance,"), "%s: no f row", path);
    free(text);
  }
  if (getenv("FF_TEST_KEEP")) printf("files kept in %s\n", dir);
  else tu_rmrf(dir);
  ff_plantar_grid_free(&g);
  tp_free(&t);
  free(box), free(names);
  ff_foot_free(&foot);
  return fails ? 1 : 0;
}
